// `holistic batch` (batch/batch.h): how arguments become named inputs, and the tool as
// a process: the same results for any -j and as `holistic infer`/`run` give, a killed
// batch resumed to the uninterrupted result, a corrupt input reported and skipped.
#include <gtest/gtest.h>

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "batch/batch.h"
#include "process_run.h"
#include "scene/io.h"
#include "shared_data.h"

extern char** environ;

namespace holistic {
namespace {

namespace fs = std::filesystem;

using Result = testing::ProcessResult;

Result run(const std::string& args) { return testing::run_process("", HOLISTIC_BIN, args); }

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& tag) {
    path = fs::temp_directory_path() / ("holistic_batch_test_" + tag + "_" + std::to_string(::getpid()));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
};

void touch(const fs::path& p, const std::string& text = "{}") {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

// Every file of a result folder but summary.json (which holds timings), by name.
std::map<std::string, std::string> results_of(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file() && e.path().filename() != "summary.json")
      out[fs::relative(e.path(), dir).string()] = slurp(e.path());
  return out;
}

std::map<std::string, std::string> names_of(const BatchPlan& plan) {
  std::map<std::string, std::string> m;
  for (const BatchInput& in : plan.inputs) m[fs::path(in.path).lexically_normal().string()] = in.name;
  return m;
}

TEST(BatchPlan, ExpandsFoldersListsAndTotal3dFolders) {
  TempDir t("plan");
  const fs::path& d = t.path;
  touch(d / "docs/b.json");
  touch(d / "docs/a.json");
  touch(d / "docs/notes.md");
  touch(d / "t3d/room/detections.json", "[]");
  touch(d / "one.json");
  touch(d / "list.txt", "# scenes\n\ndocs/a.json\n  one.json  \nmissing.json\n");
  touch(d / "empty/readme.md");
  const BatchPlan p = plan_batch({(d / "docs").string(), (d / "t3d/room").string(), (d / "empty").string()});
  ASSERT_EQ(p.inputs.size(), 3u);
  EXPECT_EQ(p.inputs[0].name, "a");  // sorted inside the folder
  EXPECT_EQ(p.inputs[1].name, "b");
  EXPECT_EQ(p.inputs[2].name, "room");
  EXPECT_TRUE(p.inputs[2].total3d);
  ASSERT_EQ(p.problems.size(), 1u);
  EXPECT_EQ(p.problems[0].path, (d / "empty").string());
  EXPECT_NE(p.problems[0].message.find("no *.json"), std::string::npos) << p.problems[0].message;

  // A folder of photos and no documents: its photos; beside documents, photos are their
  // images, not inputs.
  touch(d / "photos/IMG_2.JPG");
  touch(d / "photos/img_1.png");
  touch(d / "photos/notes.md");
  touch(d / "docs/a.jpg");
  const BatchPlan ph = plan_batch({(d / "photos").string(), (d / "docs").string()});
  ASSERT_EQ(ph.inputs.size(), 4u);
  EXPECT_EQ(ph.inputs[0].name, "IMG_2");
  EXPECT_EQ(ph.inputs[1].name, "img_1");
  EXPECT_EQ(ph.inputs[2].name, "a");
  EXPECT_EQ(fs::path(ph.inputs[2].path).extension(), ".json");
  EXPECT_TRUE(ph.problems.empty());

  const BatchPlan l = plan_batch({(d / "list.txt").string()});
  ASSERT_EQ(l.inputs.size(), 2u);  // relative to the list's folder, blank and # lines skipped
  EXPECT_EQ(l.inputs[0].path, (d / "docs/a.json").string());
  EXPECT_EQ(l.inputs[1].name, "one");
  ASSERT_EQ(l.problems.size(), 1u);
  EXPECT_EQ(l.problems[0].path, (d / "missing.json").string());
  EXPECT_EQ(l.problems[0].message, "no such file or folder");
}

TEST(BatchPlan, CollidingNamesAreLengthenedWhateverTheOrder) {
  TempDir t("names");
  const fs::path& d = t.path;
  for (const char* f : {"x/init.json", "y/init.json", "z/y/init.json", "w/summary.json", "x/other.json"}) touch(d / f);
  std::vector<std::string> args = {(d / "x/init.json").string(), (d / "y/init.json").string(),
                                   (d / "z/y/init.json").string(), (d / "w/summary.json").string(),
                                   (d / "x/other.json").string()};
  const auto names = names_of(plan_batch(args));
  EXPECT_EQ(names.at((d / "x/init.json").string()), "x__init");
  EXPECT_EQ(names.at((d / "y/init.json").string()), d.filename().string() + "__y__init");
  EXPECT_EQ(names.at((d / "z/y/init.json").string()), "z__y__init");
  EXPECT_EQ(names.at((d / "w/summary.json").string()), "w__summary");  // summary.json is the batch's
  EXPECT_EQ(names.at((d / "x/other.json").string()), "other");
  std::reverse(args.begin(), args.end());
  EXPECT_EQ(names_of(plan_batch(args)), names);
  // The same input twice, even spelt differently, is refused.
  EXPECT_THROW(plan_batch({(d / "x/init.json").string(), (d / "x/../x/init.json").string()}), InputError);
  EXPECT_THROW(plan_batch({(d / "x").string(), (d / "x/other.json").string()}), InputError);
}

// Synthetic scenes, made once: DIR/scene_<seed>/{obs,init,gt}.json.
const fs::path& scenes() {
  static TempDir dir("scenes");
  static bool made = false;
  if (!made) {
    const Result r = run("synth --count 6 --seed 11 --out " + dir.path.string() + " -q");
    EXPECT_EQ(r.code, 0) << r.out;
    made = true;
  }
  return dir.path;
}

std::string init_docs() {
  std::string s;
  for (int i = 11; i < 17; ++i) s += " " + (scenes() / ("scene_0000" + std::to_string(i)) / "init.json").string();
  return s;
}

nlohmann::json summary(const fs::path& out) { return nlohmann::json::parse(slurp(out / "summary.json")); }

TEST(BatchCli, SameResultsForAnyJobsAndAsInfer) {
  TempDir t("jobs");
  const fs::path a = t.path / "a", b = t.path / "b";
  const Result r1 = run("batch" + init_docs() + " -o " + a.string() + " -j 1");
  ASSERT_EQ(r1.code, 0) << r1.out;
  const Result r2 = run("batch" + init_docs() + " -o " + b.string() + " -j 2 -q");
  ASSERT_EQ(r2.code, 0) << r2.out;
  EXPECT_NE(r1.out.find("done"), std::string::npos) << r1.out;
  const auto ra = results_of(a);
  ASSERT_EQ(ra.size(), 6u);
  EXPECT_EQ(ra, results_of(b));
  EXPECT_TRUE(ra.count("scene_000011__init.json"));
  const nlohmann::json s = summary(b);
  EXPECT_EQ(s["counts"]["done"], 6);
  EXPECT_EQ(s["counts"]["failed"], 0);
  EXPECT_EQ(s["threads"], 2);
  EXPECT_GT(s["timings"]["scenes_per_s"].get<double>(), 0);
  // Byte for byte what `holistic infer` writes for the same input and (default) seed.
  const fs::path single = t.path / "single.json";
  ASSERT_EQ(run("infer " + (scenes() / "scene_000013/init.json").string() + " -o " + single.string() + " -q").code, 0);
  EXPECT_EQ(slurp(single), ra.at("scene_000013__init.json"));
  // A second run finds everything done and changes nothing.
  const Result again = run("batch" + init_docs() + " -o " + a.string() + " -j 2 -q");
  ASSERT_EQ(again.code, 0) << again.out;
  EXPECT_EQ(summary(a)["counts"]["skipped"], 6);
  EXPECT_EQ(results_of(a), ra);
}

TEST(BatchCli, RunRouteEqualsRun) {
  TempDir t("route");
  const fs::path obs = scenes() / "scene_000012/obs.json";
  ASSERT_EQ(run("batch " + obs.string() + " --route run -o " + (t.path / "out").string() + " -q").code, 0);
  ASSERT_EQ(run("run " + obs.string() + " -o " + (t.path / "single.json").string() + " -q").code, 0);
  EXPECT_EQ(slurp(t.path / "out/obs.json"), slurp(t.path / "single.json"));
  // infer needs a 3D state: the observations alone are a bad input, named with the reason.
  const Result bad = run("batch " + obs.string() + " -o " + (t.path / "bad").string() + " -q");
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_NE(bad.out.find("obs.json"), std::string::npos) << bad.out;
}

TEST(BatchCli, KilledBatchResumesToTheUninterruptedResult) {
  TempDir t("resume");
  const fs::path whole = t.path / "whole", hooked = t.path / "hooked", killed = t.path / "killed";
  ASSERT_EQ(run("batch" + init_docs() + " -o " + whole.string() + " -j 2 -q").code, 0);
  const auto expected = results_of(whole);

  // Ended abruptly (std::_Exit, as a kill) after two results, the other worker mid-scene.
  const Result cut = run("batch" + init_docs() + " -o " + hooked.string() + " -j 2 -q --abort-after 2");
  EXPECT_EQ(cut.code, 137) << cut.out;
  EXPECT_FALSE(fs::exists(hooked / "summary.json"));
  auto partial = results_of(hooked);
  std::erase_if(partial, [](const auto& kv) { return kv.first.find(".json.tmp.") != std::string::npos; });
  EXPECT_GE(partial.size(), 2u);
  EXPECT_LT(partial.size(), expected.size());
  for (const auto& [name, text] : partial) EXPECT_EQ(text, expected.at(name)) << name;  // whole or absent
  const Result resumed = run("batch" + init_docs() + " -o " + hooked.string() + " -j 2 -q");
  ASSERT_EQ(resumed.code, 0) << resumed.out;
  EXPECT_EQ(results_of(hooked), expected);
  EXPECT_EQ(summary(hooked)["counts"]["skipped"].get<int>(), static_cast<int>(partial.size()));

  // SIGKILL from outside once the first result is there.
  std::vector<std::string> args = {HOLISTIC_BIN, "batch"};
  std::istringstream docs(init_docs());
  for (std::string d; docs >> d;) args.push_back(d);
  for (const char* a : {"-o", killed.c_str(), "-j", "1", "-q"}) args.push_back(a);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ), 0);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!fs::exists(killed / "scene_000011__init.json") && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_EQ(run("batch" + init_docs() + " -o " + killed.string() + " -j 2 -q").code, 0);
  EXPECT_EQ(results_of(killed), expected);
}

TEST(BatchCli, CorruptInputIsReportedAndTheRestFinish) {
  TempDir t("corrupt");
  const fs::path in = t.path / "in", out = t.path / "out";
  fs::create_directories(in);
  for (int i = 11; i < 14; ++i)
    fs::copy_file(scenes() / ("scene_0000" + std::to_string(i)) / "init.json", in / ("s" + std::to_string(i) + ".json"));
  std::string text = slurp(in / "s12.json");
  std::ofstream(in / "s12.json") << text.substr(0, text.size() / 2);  // cut mid-document
  const Result r = run("batch " + in.string() + " -o " + out.string() + " -j 2");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("s12.json"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(out / "s11.json"));
  EXPECT_TRUE(fs::exists(out / "s13.json"));
  EXPECT_FALSE(fs::exists(out / "s12.json"));
  const nlohmann::json s = summary(out);
  EXPECT_EQ(s["counts"]["done"], 2);
  EXPECT_EQ(s["counts"]["failed"], 1);
  ASSERT_EQ(s["failures"].size(), 1u);
  EXPECT_EQ(s["failures"][0]["input"], (in / "s12.json").string());
  const std::string message = s["failures"][0]["message"];
  EXPECT_EQ(message.rfind((in / "s12.json").string() + ": ", 0), 0u) << message;
  EXPECT_NE(message.find("not valid JSON"), std::string::npos) << message;
}

TEST(BatchCli, RenderDrawsEachResultIntoItsFolder) {
  TempDir t("render");
  const fs::path in = scenes() / "scene_000014/init.json", out = t.path / "out";
  const Result r = run("batch " + in.string() + " -o " + out.string() + " --render -q");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* f : {"overlay.png", "topdown.png", "scene.glb", "viewer.html"})
    EXPECT_TRUE(fs::exists(out / "init" / f)) << f;
  EXPECT_FALSE(fs::exists(out / "init.partial"));
  // A result whose pictures are missing is not done: a resumed batch draws them.
  fs::remove_all(out / "init");
  ASSERT_EQ(run("batch " + in.string() + " -o " + out.string() + " --render -q").code, 0);
  EXPECT_TRUE(fs::exists(out / "init/overlay.png"));
  EXPECT_EQ(summary(out)["counts"]["done"], 1);
}

// Photos through the run route, as `holistic run photo.jpg` (the detectors, when
// installed): byte-identical results; the infer route refuses a photo by name.
TEST(BatchCli, PhotosThroughRun) {
  HOLISTIC_REQUIRE_SHARED();
  TempDir t("photos");
  const fs::path photo = testing::shared_dir() / "data/total3d-demo/2/img.jpg";
  const Result infer = run("batch " + photo.string() + " -o " + (t.path / "inf").string() + " -q");
  EXPECT_EQ(infer.code, 2) << infer.out;
  EXPECT_NE(slurp(t.path / "inf/summary.json").find("a photo holds no 3D state"), std::string::npos);
  if (std::system((testing::source_dir() / "scripts/install-photo-deps").string().append(" --check > /dev/null 2>&1").c_str()) != 0)
    GTEST_SKIP() << "photo detectors not installed (run: make photo-deps); the infer route's refusal is checked";
  fs::create_directories(t.path / "photos");
  fs::copy_file(photo, t.path / "photos/room.jpg");
  ASSERT_EQ(run("batch " + (t.path / "photos").string() + " --route run -j 2 -o " + (t.path / "out").string() + " -q").code, 0);
  fs::create_directories(t.path / "single");
  ASSERT_EQ(run("run " + (t.path / "photos/room.jpg").string() + " -o " + (t.path / "single/room.json").string() + " -q").code, 0);
  EXPECT_EQ(slurp(t.path / "out/room.json"), slurp(t.path / "single/room.json"));  // same depth: same image path
}

TEST(BatchCli, Total3dFolderThroughRun) {
  HOLISTIC_REQUIRE_SHARED();
  TempDir t("t3d");
  const fs::path folder = testing::shared_dir() / "data/total3d-demo/1";
  if (!fs::exists(folder / "detections.json")) GTEST_SKIP() << folder << " not found";
  ASSERT_EQ(run("batch " + folder.string() + " --route run -o " + (t.path / "out").string() + " -q").code, 0);
  ASSERT_EQ(run("run " + folder.string() + " -o " + (t.path / "out/single.json").string() + " -q").code, 0);
  EXPECT_EQ(slurp(t.path / "out/1.json"), slurp(t.path / "out/single.json"));
}

}  // namespace
}  // namespace holistic
