// run_batch: the inputs on N threads, resume, and summary.json.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "batch/batch.h"
#include "scene/io.h"

namespace holistic {
namespace fs = std::filesystem;
namespace {

using Clock = std::chrono::steady_clock;

const char* status_name(BatchStatus s) {
  switch (s) {
    case BatchStatus::kDone: return "done";
    case BatchStatus::kSkipped: return "skipped";
    case BatchStatus::kFailed: return "failed";
  }
  return "failed";
}

// What a killed run leaves: write_text_atomic's temporaries (<name>.json.tmp.*) and a
// pictures folder not yet renamed into place (<name>.partial). Only ours are touched.
void remove_leftovers(const BatchOptions& o, const std::vector<BatchInput>& inputs) {
  std::error_code ec;
  std::vector<std::string> prefixes;
  for (const BatchInput& in : inputs) {
    prefixes.push_back(in.name + ".json.tmp.");
    fs::remove_all(batch_picture_dir(o, in.name) + ".partial", ec);
  }
  std::sort(prefixes.begin(), prefixes.end());
  for (const fs::directory_entry& e : fs::directory_iterator(o.out_dir, ec)) {
    const std::string f = e.path().filename().string();
    auto it = std::upper_bound(prefixes.begin(), prefixes.end(), f);
    if (it != prefixes.begin() && f.rfind(*(it - 1), 0) == 0) fs::remove(e.path(), ec);
  }
}

}  // namespace

bool batch_finished_before(const BatchOptions& o, const std::string& name) {
  std::error_code ec;
  if (!fs::is_regular_file(batch_output_path(o, name), ec)) return false;
  return !o.render || fs::is_directory(batch_picture_dir(o, name), ec);
}

void prepare_batch_dir(const BatchOptions& options, const std::vector<BatchInput>& inputs) {
  std::error_code ec;
  fs::create_directories(options.out_dir, ec);
  if (!fs::is_directory(options.out_dir, ec))
    throw std::runtime_error("cannot write " + options.out_dir + ": not a folder" + (ec ? ": " + ec.message() : ""));
  remove_leftovers(options, inputs);
}

void write_batch_summary(const BatchReport& report, const BatchOptions& options) {
  // Replacement, not an exception, for bytes that are not UTF-8 in a failure's message.
  const std::string text = report.to_json(options).dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
  write_text_atomic((fs::path(options.out_dir) / "summary.json").string(), text + "\n");
}

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

bool BatchOptions::validate(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (out_dir.empty()) return fail("no output folder (-o OUTDIR)");
  if (threads < 1 || threads > 256) return fail("threads must be in [1, 256]");
  if (route != "infer" && route != "run") return fail("route must be infer or run");
  return true;
}

std::string batch_output_path(const BatchOptions& o, const std::string& name) {
  return (fs::path(o.out_dir) / (name + ".json")).string();
}
std::string batch_picture_dir(const BatchOptions& o, const std::string& name) {
  return (fs::path(o.out_dir) / name).string();
}

BatchReport run_batch(const BatchPlan& plan, const BatchOptions& options, const BatchJob& job,
                      const BatchProgress& progress) {
  std::string why;
  if (!options.validate(&why)) throw std::invalid_argument(why);
  prepare_batch_dir(options, plan.inputs);

  const auto start = Clock::now();
  BatchReport report;
  report.problems = plan.problems;
  report.threads = options.threads;
  const int total = static_cast<int>(plan.inputs.size());
  report.entries.resize(total);
  for (int i = 0; i < total; ++i) report.entries[i].input = plan.inputs[i];

  std::mutex mutex;  // the finished count, progress calls, the write queue
  int finished = 0, written = 0;
  // Under `mutex`: an input is finished once its outputs are on disk.
  auto finish = [&](BatchEntry& e) {
    ++finished;
    if (e.status == BatchStatus::kDone && ++written == options.abort_after) std::_Exit(137);
    if (progress) progress(finished, total, e);
  };

  // Writers: fsync takes milliseconds, so documents are synced off the workers.
  std::condition_variable queue_changed;
  std::deque<std::pair<int, std::string>> queue;  // entry index, document text
  bool workers_done = false;
  const std::size_t max_queued = 4 * static_cast<std::size_t>(options.threads);
  auto writer = [&] {
    std::unique_lock<std::mutex> lock(mutex);
    for (;;) {
      queue_changed.wait(lock, [&] { return !queue.empty() || workers_done; });
      if (queue.empty()) return;
      auto [i, text] = std::move(queue.front());
      queue.pop_front();
      queue_changed.notify_all();
      BatchEntry& e = report.entries[i];
      lock.unlock();
      try {
        write_text_atomic(batch_output_path(options, e.input.name), text);
      } catch (const std::runtime_error& x) {
        e.status = BatchStatus::kFailed;
        e.message = x.what();
      }
      lock.lock();
      finish(e);
    }
  };

  std::atomic<int> next{0};
  auto worker = [&] {
    for (int i = next.fetch_add(1); i < total; i = next.fetch_add(1)) {
      BatchEntry& e = report.entries[i];
      const std::string name = e.input.name;
      std::string document;
      if (!options.force && batch_finished_before(options, name)) {
        e.status = BatchStatus::kSkipped;
      } else {
        const auto t0 = Clock::now();
        BatchJobResult r;
        try {
          r = job(e.input, batch_output_path(options, name), batch_picture_dir(options, name));
        } catch (const std::exception& x) {
          r.ok = false;
          r.internal = true;
          r.message = std::string("internal error: ") + x.what();
        }
        e.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
        e.status = r.ok ? BatchStatus::kDone : BatchStatus::kFailed;
        e.message = r.message;
        e.warnings = std::move(r.warnings);
        if (r.ok) document = std::move(r.document);
        if (r.internal) {
          std::lock_guard<std::mutex> lock(mutex);
          report.internal_failure = true;
        }
      }
      std::unique_lock<std::mutex> lock(mutex);
      if (document.empty()) {
        finish(e);
        continue;
      }
      queue_changed.wait(lock, [&] { return queue.size() < max_queued; });
      queue.emplace_back(i, std::move(document));
      queue_changed.notify_all();
    }
  };
  const int n = std::max(1, std::min(options.threads, total));
  std::vector<std::thread> writers, workers;
  for (int t = 0; t < n; ++t) writers.emplace_back(writer);
  for (int t = 1; t < n; ++t) workers.emplace_back(worker);
  worker();
  for (std::thread& t : workers) t.join();
  {
    std::lock_guard<std::mutex> lock(mutex);
    workers_done = true;
  }
  queue_changed.notify_all();
  for (std::thread& t : writers) t.join();

  report.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  for (const BatchEntry& e : report.entries) {
    report.done += e.status == BatchStatus::kDone;
    report.skipped += e.status == BatchStatus::kSkipped;
    report.failed += e.status == BatchStatus::kFailed;
  }
  report.failed += static_cast<int>(report.problems.size());
  write_batch_summary(report, options);
  return report;
}

nlohmann::json BatchReport::to_json(const BatchOptions& options) const {
  using nlohmann::json;
  json failures = json::array(), results = json::array();
  std::vector<double> ms;
  for (const BatchProblem& p : problems) failures.push_back({{"input", p.path}, {"message", p.message}});
  for (const BatchEntry& e : entries) {
    json r{{"input", e.input.path}, {"name", e.input.name}, {"status", status_name(e.status)}};
    if (e.status == BatchStatus::kFailed) {
      failures.push_back({{"input", e.input.path}, {"name", e.input.name}, {"message", e.message}});
      r["message"] = e.message;
    } else {
      r["output"] = batch_output_path(options, e.input.name);
    }
    if (e.status != BatchStatus::kSkipped) {
      r["ms"] = 1e3 * e.seconds;
      ms.push_back(1e3 * e.seconds);
    }
    if (!e.warnings.empty()) r["warnings"] = e.warnings;
    results.push_back(std::move(r));
  }
  double sum = 0, worst = 0;
  for (double m : ms) sum += m, worst = std::max(worst, m);
  const int ran = done + (failed - static_cast<int>(problems.size()));
  return json{{"format", "holistic-batch-summary/1"},
              {"out_dir", options.out_dir},
              {"route", options.route},
              {"render", options.render},
              {"threads", threads},
              {"counts",
               {{"inputs", static_cast<int>(entries.size() + problems.size())},
                {"done", done},
                {"skipped", skipped},
                {"failed", failed}}},
              {"failures", failures},
              {"timings",
               {{"wall_s", wall_seconds},
                {"scenes_per_s", wall_seconds > 0 ? ran / wall_seconds : 0.0},
                {"per_scene_ms",
                 {{"mean", ms.empty() ? 0.0 : sum / ms.size()}, {"median", median(ms)}, {"max", worst}}}}},
              {"results", results}};
}

}  // namespace holistic
