#include "learn/action_training.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <ostream>
#include <stdexcept>

namespace holistic {

namespace {

struct Choice {
  Action hands;  // kNumActions: arms at rest
  double weight;
};

// Hand actions per posture: what people plausibly do in each (nobody uses a laptop
// while walking; reading and calling in bed).
const std::vector<Choice>& hand_mix(Posture p) {
  static const std::vector<Choice> stand = {{kNumActions, 0.40}, {kCall, 0.20}, {kHold, 0.25}, {kRead, 0.15}};
  static const std::vector<Choice> walk = {{kNumActions, 0.60}, {kCall, 0.20}, {kHold, 0.20}};
  static const std::vector<Choice> sit = {
      {kNumActions, 0.25}, {kUseLaptop, 0.25}, {kRead, 0.25}, {kCall, 0.10}, {kHold, 0.15}};
  static const std::vector<Choice> bend = {{kNumActions, 0.70}, {kHold, 0.30}};
  static const std::vector<Choice> lie = {{kNumActions, 0.60}, {kRead, 0.25}, {kCall, 0.15}};
  switch (p) {
    case Posture::kStand: return stand;
    case Posture::kWalk: return walk;
    case Posture::kSit: return sit;
    case Posture::kBend: return bend;
    case Posture::kLie: return lie;
  }
  return stand;
}

template <typename Weights>
int pick(const Weights& w, int n, Rng& rng) {
  double total = 0;
  for (int i = 0; i < n; ++i) total += w(i);
  double u = rng.uniform() * total;
  for (int i = 0; i < n; ++i) {
    if ((u -= w(i)) < 0) return i;
  }
  return n - 1;
}

// Probability that a sitter with these hands sits at a table: the laptop always sits
// on one, reading and eating often do, an idle sitter sometimes.
double sit_at_probability(Action hands) {
  switch (hands) {
    case kUseLaptop: return 1.0;
    case kRead: return 0.5;
    case kHold: return 0.3;
    case kCall: return 0.2;
    default: return 0.3;
  }
}

double bce_logit(double z, double y) { return std::max(z, 0.0) - z * y + std::log1p(std::exp(-std::abs(z))); }

}  // namespace

std::vector<ActionSample> make_library_samples(const ActionDataOptions& o, Rng& rng) {
  std::vector<ActionSample> out;
  out.reserve(o.samples);
  for (int i = 0; i < o.samples; ++i) {
    const Posture posture = static_cast<Posture>(pick([&](int k) { return o.posture_weight[k]; }, kNumPostures, rng));
    const std::vector<Choice>& mix = hand_mix(posture);
    const Action hands = mix[pick([&](int k) { return mix[k].weight; }, static_cast<int>(mix.size()), rng)].hands;
    const bool at_table = posture == Posture::kSit && rng.uniform() < sit_at_probability(hands);
    const Joints3 local = random_pose(posture, hands, o.pose_amount, rng);
    ViewOptions vo = o.view;
    if (posture == Posture::kSit) vo.legs_hidden_probability = o.sit_legs_hidden_probability;
    const double pelvis_h = library_pelvis_height(posture, local, rng);
    const PersonView v = random_person_view(local, pelvis_h, rng, vo);
    ActionSample s;
    s.keypoints = v.keypoints;
    s.posture = posture;
    s.labels[posture_action(posture)] = 1.0;
    if (hands != kNumActions) s.labels[hands] = 1.0;
    if (at_table) s.labels[kSitAt] = 1.0;
    out.push_back(s);
  }
  return out;
}

std::vector<ActionSample> view_labelled_poses(const std::vector<LabelledPose>& poses,
                                              const ActionDataOptions& o, Rng& rng) {
  std::vector<ActionSample> out;
  for (const LabelledPose& p : poses) {
    ViewOptions vo = o.view;
    if (p.posture == Posture::kSit) vo.legs_hidden_probability = o.sit_legs_hidden_probability;
    for (int k = 0; k < o.views_per_real_pose; ++k) {
      const PersonView v = random_person_view(p.local, p.pelvis_height_m, rng, vo);
      out.push_back({v.keypoints, p.labels, p.posture});
    }
  }
  return out;
}

bool ActionTrainOptions::validate(std::string* error) const {
  auto fail = [&](const char* m) {
    if (error) *error = m;
    return false;
  };
  if (data.samples < 1) return fail("data.samples must be at least 1");
  if (hidden < 1) return fail("hidden must be at least 1");
  if (epochs < 1) return fail("epochs must be at least 1");
  if (batch_size < 1) return fail("batch_size must be at least 1");
  if (!(learning_rate > 0) || !(final_learning_rate > 0) || final_learning_rate > learning_rate)
    return fail("need 0 < final_learning_rate <= learning_rate");
  if (!(weight_decay >= 0)) return fail("weight_decay must be non-negative");
  if (data.views_per_real_pose < 0) return fail("data.views_per_real_pose must be non-negative");
  double total = 0;
  for (double w : data.posture_weight) {
    if (!(w >= 0)) return fail("data.posture_weight entries must be non-negative");
    total += w;
  }
  if (!(total > 0)) return fail("data.posture_weight must not be all zero");
  return true;
}

nlohmann::json ActionTrainOptions::to_json() const {
  return {{"seed", seed},
          {"samples", data.samples},
          {"pose_amount", data.pose_amount},
          {"posture_weight", data.posture_weight},
          {"views_per_real_pose", data.views_per_real_pose},
          {"keypoint_noise_rel", data.view.keypoint_noise_rel},
          {"drop_probability", data.view.drop_probability},
          {"coco_probability", data.view.coco_probability},
          {"openpose_probability", data.view.openpose_probability},
          {"neck_missing_probability", data.view.neck_missing_probability},
          {"legs_hidden_probability", data.view.legs_hidden_probability},
          {"sit_legs_hidden_probability", data.sit_legs_hidden_probability},
          {"hidden", hidden},
          {"epochs", epochs},
          {"batch_size", batch_size},
          {"learning_rate", learning_rate},
          {"final_learning_rate", final_learning_rate},
          {"weight_decay", weight_decay}};
}

double mlp_bce(const ActionMlp& mlp, const Eigen::MatrixXd& x, const Eigen::MatrixXd& y,
               std::vector<MlpLayer>* gradient) {
  using Eigen::MatrixXd;
  const int m = static_cast<int>(x.cols());
  const int layers = static_cast<int>(mlp.layers.size());
  // Forward, keeping each layer's input and pre-activation for the backward pass.
  std::vector<MatrixXd> in(layers), z(layers);
  MatrixXd a = x;
  for (int l = 0; l < layers; ++l) {
    in[l] = a;
    z[l] = (mlp.layers[l].w * a).colwise() + mlp.layers[l].b;
    a = l + 1 < layers ? z[l].cwiseMax(0.0) : z[l];
  }
  const MatrixXd& logits = z[layers - 1];
  double loss = 0;
  for (int k = 0; k < m; ++k)
    for (int r = 0; r < logits.rows(); ++r) loss += bce_logit(logits(r, k), y(r, k));
  loss /= m;
  if (!gradient) return loss;
  gradient->resize(layers);
  // d(BCE)/d(logit) = sigmoid(logit) - y; ReLU passes the gradient where z > 0.
  MatrixXd delta = (logits.unaryExpr([](double v) { return 1.0 / (1.0 + std::exp(-v)); }) - y) / m;
  for (int l = layers - 1; l >= 0; --l) {
    (*gradient)[l].w = delta * in[l].transpose();
    (*gradient)[l].b = delta.rowwise().sum();
    if (l > 0)
      delta = (mlp.layers[l].w.transpose() * delta).cwiseProduct((z[l - 1].array() > 0).cast<double>().matrix());
  }
  return loss;
}

void ActionTrainOptions::update_from_json(const nlohmann::json& t) {
  if (!t.is_object()) throw std::runtime_error("training options: not an object");
  // A count: a whole number within int (a float outside it has no defined conversion).
  auto count = [](const nlohmann::json& v, const std::string& key) {
    const double x = v.get<double>();
    if (!(x == std::floor(x) && x >= 0 && x <= 1e9))
      throw std::runtime_error("training options: '" + key + "': expected a whole number in [0, 1e9], got " + v.dump());
    return static_cast<int>(x);
  };
  for (const auto& [key, v] : t.items()) {
    try {
      if (key == "seed") {
        if (!v.is_number_unsigned()) throw std::runtime_error("training options: 'seed': expected an unsigned integer");
        seed = v.get<std::uint64_t>();
      }
      else if (key == "samples") data.samples = count(v, key);
      else if (key == "pose_amount") data.pose_amount = v.get<double>();
      else if (key == "posture_weight") data.posture_weight = v.get<std::array<double, kNumPostures>>();
      else if (key == "views_per_real_pose") data.views_per_real_pose = count(v, key);
      else if (key == "keypoint_noise_rel") data.view.keypoint_noise_rel = v.get<double>();
      else if (key == "drop_probability") data.view.drop_probability = v.get<double>();
      else if (key == "coco_probability") data.view.coco_probability = v.get<double>();
      else if (key == "openpose_probability") data.view.openpose_probability = v.get<double>();
      else if (key == "neck_missing_probability") data.view.neck_missing_probability = v.get<double>();
      else if (key == "legs_hidden_probability") data.view.legs_hidden_probability = v.get<double>();
      else if (key == "sit_legs_hidden_probability") data.sit_legs_hidden_probability = v.get<double>();
      else if (key == "hidden") hidden = count(v, key);
      else if (key == "epochs") epochs = count(v, key);
      else if (key == "batch_size") batch_size = count(v, key);
      else if (key == "learning_rate") learning_rate = v.get<double>();
      else if (key == "final_learning_rate") final_learning_rate = v.get<double>();
      else if (key == "weight_decay") weight_decay = v.get<double>();
      else throw std::runtime_error("training options: unknown key '" + key + "'");
    } catch (const nlohmann::json::exception& e) {
      throw std::runtime_error("training options: '" + key + "': " + e.what());
    }
  }
}

ActionTrainResult train_action_mlp(const std::vector<ActionSample>& samples, const ActionTrainOptions& o,
                                   std::ostream* log) {
  using Eigen::MatrixXd;
  using Eigen::VectorXd;
  ActionTrainResult res;
  const int n = static_cast<int>(samples.size());
  res.train_samples = n;
  MatrixXd X(kActionFeatures, n), Y(kNumActions, n);
  for (int i = 0; i < n; ++i) {
    X.col(i) = action_features(samples[i].keypoints);
    for (int a = 0; a < kNumActions; ++a) Y(a, i) = samples[i].labels[a];
  }
  // A separate stream for training: the data's stream then does not depend on the
  // network's size.
  Rng rng(o.seed ^ 0x6a09e667f3bcc909ULL);
  const std::array<int, 4> sizes = {kActionFeatures, o.hidden, o.hidden, kNumActions};
  ActionMlp& mlp = res.mlp;
  for (int l = 0; l < 3; ++l) {
    MlpLayer layer{MatrixXd(sizes[l + 1], sizes[l]), VectorXd::Zero(sizes[l + 1])};
    // He initialisation for the ReLU layers, Xavier-like for the sigmoid output.
    const double sd = std::sqrt((l < 2 ? 2.0 : 1.0) / sizes[l]);
    for (int r = 0; r < layer.w.rows(); ++r)
      for (int c = 0; c < layer.w.cols(); ++c) layer.w(r, c) = sd * rng.normal();
    mlp.layers.push_back(std::move(layer));
  }
  // Adam moments per layer.
  std::vector<MatrixXd> mw, vw;
  std::vector<VectorXd> mb, vb;
  for (const MlpLayer& l : mlp.layers) {
    mw.push_back(MatrixXd::Zero(l.w.rows(), l.w.cols()));
    vw.push_back(MatrixXd::Zero(l.w.rows(), l.w.cols()));
    mb.push_back(VectorXd::Zero(l.b.size()));
    vb.push_back(VectorXd::Zero(l.b.size()));
  }
  constexpr double kBeta1 = 0.9, kBeta2 = 0.999, kEps = 1e-8;
  const int batches = (n + o.batch_size - 1) / o.batch_size;
  const long total_steps = static_cast<long>(batches) * o.epochs;
  long step = 0;
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  MatrixXd xb, yb;
  std::vector<MlpLayer> grad;
  for (int epoch = 0; epoch < o.epochs; ++epoch) {
    for (int i = n - 1; i > 0; --i) std::swap(order[i], order[rng.index(i + 1)]);
    double loss_sum = 0;
    for (int b = 0; b < batches; ++b) {
      const int first = b * o.batch_size, m = std::min(o.batch_size, n - first);
      xb.resize(kActionFeatures, m);
      yb.resize(kNumActions, m);
      for (int k = 0; k < m; ++k) {
        xb.col(k) = X.col(order[first + k]);
        yb.col(k) = Y.col(order[first + k]);
      }
      loss_sum += m * mlp_bce(mlp, xb, yb, &grad);
      ++step;
      const double progress = static_cast<double>(step) / total_steps;
      const double lr = o.final_learning_rate +
                        0.5 * (o.learning_rate - o.final_learning_rate) * (1 + std::cos(std::numbers::pi * progress));
      const double c1 = 1 - std::pow(kBeta1, step), c2 = 1 - std::pow(kBeta2, step);
      for (int l = 0; l < 3; ++l) {
        MlpLayer& layer = mlp.layers[l];
        const MatrixXd gw = grad[l].w + o.weight_decay * layer.w;
        const VectorXd& gb = grad[l].b;
        mw[l] = kBeta1 * mw[l] + (1 - kBeta1) * gw;
        vw[l] = kBeta2 * vw[l] + (1 - kBeta2) * gw.cwiseProduct(gw);
        mb[l] = kBeta1 * mb[l] + (1 - kBeta1) * gb;
        vb[l] = kBeta2 * vb[l] + (1 - kBeta2) * gb.cwiseProduct(gb);
        layer.w -= (lr / c1) * (mw[l].array() / ((vw[l].array() / c2).sqrt() + kEps)).matrix();
        layer.b -= (lr / c1) * (mb[l].array() / ((vb[l].array() / c2).sqrt() + kEps)).matrix();
      }
    }
    res.epoch_loss.push_back(loss_sum / n);
    if (log) *log << "epoch " << epoch + 1 << "/" << o.epochs << "  loss " << loss_sum / n << "\n";
  }
  return res;
}

ActionTrainResult train_actions(const ActionTrainOptions& o, const std::vector<LabelledPose>& real,
                                std::ostream* log) {
  Rng rng(o.seed);
  std::vector<ActionSample> samples = make_library_samples(o.data, rng);
  const std::vector<ActionSample> extra = view_labelled_poses(real, o.data, rng);
  samples.insert(samples.end(), extra.begin(), extra.end());
  if (log) *log << samples.size() << " samples (" << extra.size() << " from real skeletons)\n";
  return train_action_mlp(samples, o, log);
}

Posture predicted_posture(const std::array<double, kNumActions>& p) {
  Posture best = Posture::kStand;
  for (int k = 1; k < kNumPostures; ++k) {
    const Posture q = static_cast<Posture>(k);
    if (p[posture_action(q)] > p[posture_action(best)]) best = q;
  }
  return best;
}

ActionEvaluation evaluate_actions(const ActionDetector& det, const std::vector<ActionSample>& samples) {
  ActionEvaluation e;
  int right = 0;
  double label_right = 0, bce = 0;
  for (const ActionSample& s : samples) {
    const std::array<double, kNumActions> p = det.detect(s.keypoints);
    const Posture q = predicted_posture(p);
    ++e.confusion[static_cast<int>(s.posture)][static_cast<int>(q)];
    right += q == s.posture;
    for (int a = 0; a < kNumActions; ++a) {
      label_right += (p[a] >= 0.5) == (s.labels[a] >= 0.5);
      const double pc = std::clamp(p[a], 1e-12, 1 - 1e-12);
      bce -= s.labels[a] * std::log(pc) + (1 - s.labels[a]) * std::log(1 - pc);
    }
    ++e.n;
  }
  if (e.n) {
    e.posture_accuracy = static_cast<double>(right) / e.n;
    e.label_accuracy = label_right / (static_cast<double>(e.n) * static_cast<double>(kNumActions));
    e.mean_bce = bce / e.n;
  }
  return e;
}

std::string action_weights_text(const ActionMlp& mlp, const ActionTrainOptions& o, const nlohmann::json& metrics) {
  // Written by hand around the layers so that each weight row is one line: the file
  // stays readable and diffs stay small.
  nlohmann::json names = nlohmann::json::array();
  for (int a = 0; a < kNumActions; ++a) names.push_back(std::string(action_name(a)));
  std::string out = "{\n";
  out += "  \"format\": \"holistic-action-mlp/1\",\n";
  out += "  \"about\": \"Concurrent action detector (docs/human-init.md). Written by `holistic train actions`; "
         "do not edit.\",\n";
  out += "  \"features\": \"h36m17 (u, v, seen) about the pelvis over the keypoints' extent\",\n";
  out += "  \"actions\": " + names.dump() + ",\n";
  out += "  \"training\": " + o.to_json().dump() + ",\n";
  out += "  \"metrics\": " + metrics.dump() + ",\n";
  out += "  \"layers\": [\n";
  const nlohmann::json layers = mlp.to_json();
  for (size_t l = 0; l < layers.size(); ++l) {
    const auto& j = layers[l];
    out += "    {\"in\": " + j["in"].dump() + ", \"out\": " + j["out"].dump() + ", \"activation\": " +
           j["activation"].dump() + ",\n     \"bias\": " + j["bias"].dump() + ",\n     \"weights\": [\n";
    for (size_t r = 0; r < j["weights"].size(); ++r)
      out += "      " + j["weights"][r].dump() + (r + 1 < j["weights"].size() ? ",\n" : "\n");
    out += std::string("     ]}") + (l + 1 < layers.size() ? ",\n" : "\n");
  }
  out += "  ]\n}\n";
  return out;
}

}  // namespace holistic
