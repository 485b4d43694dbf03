// Training the concurrent action detector (init/action_detector.h) as the paper does:
// 3D poses of the pose library (and real 3D skeletons where available) projected to 2D
// from random cameras (init/lift_views.h), a three-layer MLP trained on them with Adam
// on the multi-label binary cross-entropy. Everything is drawn from holistic::Rng, so a
// seed and the options give the same weights (`holistic train actions`).
#pragma once

#include <array>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "init/action_detector.h"
#include "init/lift_views.h"
#include "init/pose_library.h"

namespace holistic {

// One training or test example: detector input and its multi-label target.
struct ActionSample {
  Keypoints2 keypoints;
  std::array<double, kNumActions> labels{};  // 0 or 1 per action
  Posture posture = Posture::kStand;          // the body posture (for accuracy figures)
};

// A labelled 3D pose (person frame, scale 1) to be viewed from random cameras.
struct LabelledPose {
  Joints3 local = zero_joints();
  double pelvis_height_m = 0.95;
  Posture posture = Posture::kStand;
  std::array<double, kNumActions> labels{};
};

struct ActionDataOptions {
  int samples = 60000;        // synthetic library views
  double pose_amount = 1.0;   // random_pose's variation
  // Mix of body postures: stand, walk, sit, bend, lie.
  std::array<double, kNumPostures> posture_weight = {0.25, 0.25, 0.30, 0.10, 0.10};
  ViewOptions view;
  double sit_legs_hidden_probability = 0.30;  // desks hide a sitter's legs more often
  int views_per_real_pose = 4;                // copies of each real skeleton
};

// Library poses with hand actions and labels (see action_training.cc for the mix),
// each seen from one random camera.
std::vector<ActionSample> make_library_samples(const ActionDataOptions& options, Rng& rng);
// Each labelled pose seen from `options.views_per_real_pose` random cameras.
std::vector<ActionSample> view_labelled_poses(const std::vector<LabelledPose>& poses,
                                              const ActionDataOptions& options, Rng& rng);

struct ActionTrainOptions {
  std::uint64_t seed = 1;
  ActionDataOptions data;
  int hidden = 64;            // units in each of the two hidden layers
  int epochs = 30;
  int batch_size = 128;
  double learning_rate = 2e-3;
  double final_learning_rate = 1e-4;  // cosine decay to this
  double weight_decay = 1e-5;         // L2 on the weights (not the biases)

  bool validate(std::string* error) const;
  // The keys to_json writes (a weights file's "training"); others are errors. Throws
  // std::runtime_error naming the key.
  void update_from_json(const nlohmann::json& training);
  nlohmann::json to_json() const;
};

struct ActionTrainResult {
  ActionMlp mlp;
  std::vector<double> epoch_loss;  // mean BCE per epoch (training set)
  int train_samples = 0;
};

// Mean over the batch (columns of x) of the summed per-label binary cross-entropy of
// the MLP's outputs against y (0/1 per label), and its gradient per layer (same shapes
// as the layers) when `gradient` is not null. Weight decay is not included.
double mlp_bce(const ActionMlp& mlp, const Eigen::MatrixXd& x, const Eigen::MatrixXd& y,
               std::vector<MlpLayer>* gradient);

// Trains on `samples` (shuffled per epoch by the seed).
ActionTrainResult train_action_mlp(const std::vector<ActionSample>& samples,
                                   const ActionTrainOptions& options, std::ostream* log = nullptr);

// The whole recipe: library samples drawn from the seed, plus views of `real` poses,
// then training. Same options, seed and real poses -> identical weights.
ActionTrainResult train_actions(const ActionTrainOptions& options, const std::vector<LabelledPose>& real,
                                std::ostream* log = nullptr);

// Accuracy figures of a detector on samples: the body posture is the arg max of the
// detector's sit, stand, walk, bend and lie outputs.
struct ActionEvaluation {
  int n = 0;
  double posture_accuracy = 0;
  std::array<std::array<int, kNumPostures>, kNumPostures> confusion{};  // [truth][predicted]
  double label_accuracy = 0;  // per label at threshold 0.5, averaged over labels and samples
  double mean_bce = 0;
};
ActionEvaluation evaluate_actions(const ActionDetector& detector, const std::vector<ActionSample>& samples);
Posture predicted_posture(const std::array<double, kNumActions>& probabilities);

// The weights document (data/action_mlp.json): format, actions, features, the training
// options and seed, `metrics`, then the layers.
std::string action_weights_text(const ActionMlp& mlp, const ActionTrainOptions& options,
                                const nlohmann::json& metrics);

}  // namespace holistic
