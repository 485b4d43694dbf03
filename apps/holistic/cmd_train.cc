// `holistic train actions`: reproduces the shipped action-detector weights
// (data/action_mlp.json) from a seed (learn/action_training.h).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "commands.h"
#include "learn/action_training.h"
#include "learn/i3db.h"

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

}  // namespace

Runner register_train(CLI::App& app);
HOLISTIC_COMMAND("train", "Train the learned parts (the action detector) from a seed", register_train, 85);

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
  return [a, actions]() {
    if (!actions->parsed()) return kExitBadInput;
    return run_train_actions(*a);
  };
}

}  // namespace holistic::cli
