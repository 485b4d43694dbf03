// Concurrent action detection (paper section 5): a three-layer MLP on normalised 2D
// keypoints, multi-label over the scene format's actions (scene/actions.h), one sigmoid
// per label. The shipped weights (data/action_mlp.json, compiled in) come from
// `holistic train actions` (learn/action_training.h), which reproduces them from a seed.
#pragma once

#include <array>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "scene/actions.h"
#include "scene/keypoints.h"

namespace holistic {

// Input of the detector, per H36M joint: (u - cu) / s, (v - cv) / s and a 0/1 flag for
// observed, with (cu, cv) the pelvis (else mid-hips, else the centroid of the observed
// points) and s the larger side of the observed points' bounding box, pixels. Missing
// joints give (0, 0, 0). Invariant to image translation and scale, not to rotation.
constexpr int kActionFeatures = 3 * kNumJoints;
Eigen::VectorXd action_features(const Keypoints2& keypoints, double min_confidence = 0.05);

struct MlpLayer {
  Eigen::MatrixXd w;  // out x in
  Eigen::VectorXd b;  // out
};

// Hidden layers ReLU, the last layer a sigmoid per output.
struct ActionMlp {
  std::vector<MlpLayer> layers;

  int inputs() const { return layers.empty() ? 0 : static_cast<int>(layers.front().w.cols()); }
  int outputs() const { return layers.empty() ? 0 : static_cast<int>(layers.back().w.rows()); }
  // Probabilities for a batch: one sample per column.
  Eigen::MatrixXd forward(const Eigen::MatrixXd& inputs) const;

  // The weights file's layers: [{"in", "out", "activation", "bias": [...],
  // "weights": [[row], ...]}, ...]. Throws std::runtime_error on bad shapes.
  static ActionMlp from_json(const nlohmann::json& layers);
  // The same, weights rounded to `digits` significant digits (the shipped file's size).
  nlohmann::json to_json(int digits = 6) const;
};

class ActionDetector {
 public:
  // The compiled-in weights (data/action_mlp.json).
  static const ActionDetector& builtin();
  // Parses a weights document ({"format": "holistic-action-mlp/1", "actions": [...],
  // "layers": [...], ...}); throws std::runtime_error naming the problem.
  static ActionDetector from_json_text(const std::string& text);
  // The same from a parsed document.
  static ActionDetector from_json(nlohmann::json doc);
  // The same from a network and the document's other fields (format, actions, ...),
  // with from_json's checks of how the two fit.
  static ActionDetector from_parts(ActionMlp mlp, nlohmann::json doc);

  ActionDetector() = default;
  ActionDetector(ActionMlp mlp, nlohmann::json meta);

  // False when the weights document had no layers (a placeholder): detect() then
  // returns zeros.
  bool ready() const { return mlp_.outputs() == kNumActions; }
  // Probability per action (scene/actions.h order).
  std::array<double, kNumActions> detect(const Keypoints2& keypoints, double min_confidence = 0.05) const;
  const ActionMlp& mlp() const { return mlp_; }
  // The document's other fields (training config and metrics).
  const nlohmann::json& meta() const { return meta_; }

 private:
  ActionMlp mlp_;
  nlohmann::json meta_ = nlohmann::json::object();
};

// label -> probability for the actions at or above `min_probability`.
std::map<std::string, double> action_map(const std::array<double, kNumActions>& probabilities,
                                         double min_probability);

}  // namespace holistic
