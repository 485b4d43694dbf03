// `holistic train actions`: reproduces the shipped action-detector weights
// (data/action_mlp.json) from a seed (learn/action_training.h).
// `holistic train priors`: reproduces the shipped prior tables (data/categories.json,
// data/hoi_priors.json) from ../shared/data and data/sources (learn/prior_training.h).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <tuple>

#include "commands.h"
#include "learn/action_training.h"
#include "learn/i3db.h"
#include "learn/prior_training.h"
#include "scene/io.h"

namespace holistic::cli {
namespace {

struct TrainArgs {
  std::string out;
  ActionTrainOptions options;
  std::vector<std::string> real;
  int test_samples = 6000;
  bool quiet = false;
};

nlohmann::json evaluation_json(const ActionEvaluation& e) {
  return {{"n", e.n},
          {"posture_accuracy", std::round(e.posture_accuracy * 1e4) / 1e4},
          {"label_accuracy", std::round(e.label_accuracy * 1e4) / 1e4}};
}

int run_train_actions(const TrainArgs& a) {
  std::string why;
  if (!a.options.validate(&why) || a.test_samples < 0) {
    std::cerr << "holistic train actions: " << (why.empty() ? "--test-samples must be non-negative" : why) << "\n";
    return kExitBadInput;
  }
  std::vector<LabelledPose> real;
  nlohmann::json sources = nlohmann::json::array();
  for (const std::string& dir : a.real) {
    try {
      const I3dbSequence seq = load_i3db(dir);
      const I3dbFloor floor = estimate_i3db_floor(seq);
      const std::vector<LabelledPose> poses = i3db_training_poses(seq, floor);
      real.insert(real.end(), poses.begin(), poses.end());
      sources.push_back({{"i3db", seq.name}, {"poses", poses.size()}});
      if (!a.quiet) std::cerr << seq.name << ": " << poses.size() << " labelled GT skeletons\n";
    } catch (const std::runtime_error& e) {
      std::cerr << "holistic train actions: " << e.what() << "\n";
      return kExitBadInput;
    }
  }
  const ActionTrainResult res = train_actions(a.options, real, a.quiet ? nullptr : &std::cerr);
  // Held out: library views from another stream of the same recipe.
  Rng test_rng(a.options.seed + 1000003);
  ActionDataOptions test_data = a.options.data;
  test_data.samples = a.test_samples;
  const std::vector<ActionSample> test = make_library_samples(test_data, test_rng);
  const ActionDetector det(res.mlp, {});
  const ActionEvaluation ev = evaluate_actions(det, test);
  nlohmann::json metrics = {{"final_train_loss", std::round(res.epoch_loss.back() * 1e4) / 1e4},
                            {"train_samples", res.train_samples},
                            {"heldout_synthetic", evaluation_json(ev)},
                            {"real_sources", sources}};
  const std::string text = action_weights_text(res.mlp, a.options, metrics);
  try {
    // Round trip before writing: the file must load as the builtin would.
    ActionDetector::from_json_text(text);
  } catch (const std::runtime_error& e) {
    std::cerr << "holistic train actions: internal error: " << e.what() << "\n";
    return kExitInternal;
  }
  std::ofstream out(a.out);
  if (!out || !(out << text)) {
    std::cerr << "holistic train actions: " << a.out << ": cannot write\n";
    return kExitBadInput;
  }
  if (!a.quiet) {
    std::cout << "wrote " << a.out << ": " << res.train_samples << " training samples, final loss "
              << res.epoch_loss.back() << "; held-out synthetic posture accuracy " << ev.posture_accuracy
              << ", label accuracy " << ev.label_accuracy << " (n=" << ev.n << ")\n";
  }
  return kExitOk;
}

struct PriorArgs {
  PriorTrainingOptions options;
  std::string out;
  bool check = false;
  bool quiet = false;
};

double mean_energy(const std::vector<SampleSizeScore>& s) {
  double sum = 0;
  for (const SampleSizeScore& x : s) sum += x.energy;
  return s.empty() ? 0.0 : sum / static_cast<double>(s.size());
}

std::string read_or_empty(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return {};
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Names of the categories (or actions) whose entries differ between two table texts.
std::string differing_entries(const std::string& shipped, const std::string& derived) {
  nlohmann::json a, b;
  try {
    a = nlohmann::json::parse(shipped);
    b = nlohmann::json::parse(derived);
  } catch (const nlohmann::json::exception&) {
    return "not valid JSON";
  }
  std::vector<std::string> diff;
  if (a.contains("categories") && b.contains("categories") && a["categories"].is_array()) {
    std::map<std::string, nlohmann::json> old;
    for (const auto& c : a["categories"]) old[c.value("name", std::string())] = c;
    for (const auto& c : b["categories"]) {
      const std::string n = c.value("name", std::string());
      if (!old.count(n)) diff.push_back(n + " (new)");
      else {
        std::string fields;
        for (const auto& [k, v] : c.items())
          if (!old[n].contains(k) || old[n][k] != v) fields += (fields.empty() ? "" : ", ") + k;
        if (!fields.empty()) diff.push_back(n + ": " + fields);
      }
    }
  } else if (a.contains("actions") && b.contains("actions")) {
    for (const auto& [k, v] : b["actions"].items())
      if (!a["actions"].contains(k) || a["actions"][k] != v) diff.push_back(k);
  }
  for (const char* k : {"provenance", "format", "description"})
    if (a.value(k, nlohmann::json()) != b.value(k, nlohmann::json())) diff.push_back(std::string("/") + k);
  std::string out;
  for (const std::string& d : diff) out += (out.empty() ? "" : "; ") + d;
  return out.empty() ? "layout only" : out;
}

int run_train_priors(PriorArgs& a) {
  std::string why;
  if (!a.options.validate(&why)) {
    std::cerr << "holistic train priors: " << why << "\n";
    return kExitBadInput;
  }
  if (a.out.empty()) a.out = a.options.tables_dir;
  PriorTrainingResult r;
  try {
    if (!a.quiet) std::cerr << "reading " << a.options.data_dir << " (i3DB recordings, support counts) ...\n";
    r = train_priors(a.options);
  } catch (const std::runtime_error& e) {
    std::cerr << "holistic train priors: " << e.what() << "\n";
    return kExitBadInput;
  }
  namespace fs = std::filesystem;
  const fs::path tables(a.options.tables_dir), out(a.out);
  const std::string shipped_categories = read_or_empty(tables / "categories.json");
  const std::string shipped_hoi = read_or_empty(tables / "hoi_priors.json");
  if (!a.quiet) {
    const SitMeasurement& m = r.sit;
    std::cout << "sizes: " << r.sizes.published_classes << " categories from published SUN RGB-D statistics, "
              << r.sizes.by_category.size() - r.sizes.published_classes
              << " hand-set; width/depth spread " << r.sizes.xy_relative_std << " x mean\n";
    std::cout << "seat heights (i3DB):";
    for (const auto& [cat, f] : m.seat_fraction) std::cout << " " << cat << " " << f << " (" << m.seat_objects.at(cat) << ")";
    std::cout << "\nsit (i3DB): " << m.frames.size() << " frames, " << m.episodes << " seat visits; mean offset ("
              << m.mean_m.x() << ", " << m.mean_m.y() << ", " << m.mean_m.z() << ") m, std (" << m.std_m.x() << ", "
              << m.std_m.y() << ", " << m.std_m.z() << ") m; pelvis " << m.pelvis_above_seat_mean_m << " +- "
              << m.pelvis_above_seat_std_m << " m above the seat part\n";
    const std::string labels = (fs::path(a.options.data_dir) / "sunrgbd-samples" / "label").string();
    if (fs::is_directory(labels) && !shipped_categories.empty()) {
      try {
        const auto before = score_sunrgbd_sizes(labels, shipped_categories);
        const auto after = score_sunrgbd_sizes(labels, r.categories_text);
        std::cout << "SUN RGB-D samples (" << after.size() << " boxes): mean size energy " << mean_energy(before)
                  << " under " << (tables / "categories.json").string() << ", " << mean_energy(after)
                  << " under the derived table\n";
      } catch (const std::runtime_error& e) {
        std::cerr << "holistic train priors: " << e.what() << "\n";
      }
    }
  }
  if (a.check) {
    int stale = 0;
    for (const auto& [name, shipped, derived] :
         {std::tuple{"categories.json", shipped_categories, r.categories_text},
          std::tuple{"hoi_priors.json", shipped_hoi, r.hoi_priors_text}}) {
      if (shipped == derived) continue;
      ++stale;
      std::cout << (tables / name).string() << ": differs from a fresh derivation"
                << (shipped.empty() ? " (missing)" : ": " + differing_entries(shipped, derived)) << "\n";
    }
    if (stale) {
      std::cout << "run `holistic train priors` (from the repository) to rewrite them\n";
      return kExitInternal;
    }
    if (!a.quiet) std::cout << "the shipped tables are up to date\n";
    return kExitOk;
  }
  try {
    fs::create_directories(out);
    write_text_atomic((out / "categories.json").string(), r.categories_text);
    write_text_atomic((out / "hoi_priors.json").string(), r.hoi_priors_text);
  } catch (const std::exception& e) {
    std::cerr << "holistic train priors: " << a.out << ": cannot write: " << e.what() << "\n";
    return kExitBadInput;
  }
  if (!a.quiet) {
    std::cout << "wrote " << (out / "categories.json").string()
              << (shipped_categories == r.categories_text ? " (unchanged)" : "") << " and "
              << (out / "hoi_priors.json").string() << (shipped_hoi == r.hoi_priors_text ? " (unchanged)" : "") << "\n";
  }
  return kExitOk;
}

}  // namespace

Runner register_train(CLI::App& app);
HOLISTIC_COMMAND("train", "Train the learned parts (the action detector, the prior tables)", register_train, 85);

Runner register_train(CLI::App& app) {
  app.require_subcommand(1);
  CLI::App* actions = app.add_subcommand("actions", "Train the concurrent action detector (data/action_mlp.json)");
  auto a = std::make_shared<TrainArgs>();
  ActionTrainOptions& o = a->options;
  actions->add_option("-o,--out", a->out, "Weights file to write (the shipped one: data/action_mlp.json)")->required();
  actions->add_option("--seed", o.seed, "Seed of the data and the training (default 1)");
  actions->add_option("--samples", o.data.samples, "Synthetic training views (default 60000)");
  actions->add_option("--epochs", o.epochs, "Training epochs (default 30)");
  actions->add_option("--hidden", o.hidden, "Units per hidden layer (default 64)");
  actions->add_option("--batch", o.batch_size, "Mini-batch size (default 128)");
  actions->add_option("--real", a->real,
                      "i3DB recording folders (e.g. ../shared/data/i3db/Scene04) whose GT skeletons join "
                      "the training (repeatable; default none)");
  actions->add_option("--test-samples", a->test_samples, "Held-out synthetic views for the metrics (default 6000)");
  actions->add_flag("-q,--quiet", a->quiet, "Print nothing on success");
  actions->footer(
      "Poses of the pose library (stand, walk, sit, bend, lie with hand actions) are seen from\n"
      "random cameras, corrupted like a detector's keypoints, and train a 51-64-64-10 MLP with\n"
      "Adam on the multi-label cross-entropy. Same options and seed -> the same file.\n"
      "The shipped weights: holistic train actions -o data/action_mlp.json");

  CLI::App* priors = app.add_subcommand(
      "priors", "Reproduce the prior tables (data/categories.json, data/hoi_priors.json) from real data");
  auto p = std::make_shared<PriorArgs>();
  priors->add_option("--data", p->options.data_dir,
                     "The shared real data (default ../shared/data): priors/support_relation.json, i3db/*/, "
                     "sunrgbd-samples/label/ (the size check)");
  priors->add_option("--tables", p->options.tables_dir,
                     "The repository's data folder (default data): the current tables, whose hand-written "
                     "fields are kept, and sources/ (published and hand-set figures)");
  priors->add_option("-o,--out", p->out, "Folder to write categories.json and hoi_priors.json to (default: --tables)");
  priors->add_flag("--check", p->check,
                   "Write nothing; exit 1 when the tables in --tables differ from a fresh derivation (and say where)");
  priors->add_flag("-q,--quiet", p->quiet, "Print nothing on success");
  priors->footer(
      "Derived: each category's size_mean_m / size_std_m (published SUN RGB-D statistics in\n"
      "data/sources/sunrgbd_sizes.json; hand-set ones in data/sources/hand_priors.json, spreads widened),\n"
      "seat_height_fraction (i3DB furniture), support_prior (SUN RGB-D support counts), and\n"
      "hoi_priors.json's sit mean and covariance (i3DB's settled sitting frames). The other actions\n"
      "and every other field are hand-written and kept. Same inputs -> the same bytes; files are\n"
      "written atomically. See docs/priors.md. Run from the repository: holistic train priors");

  return [a, actions, p, priors]() {
    if (priors->parsed()) return run_train_priors(*p);
    if (!actions->parsed()) return kExitBadInput;
    return run_train_actions(*a);
  };
}

}  // namespace holistic::cli
