#include "init/action_detector.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace holistic {

namespace embedded {
extern const unsigned char action_mlp_cbor[];  // the document without its layers
extern const std::size_t action_mlp_cbor_size;
extern const int action_mlp_cbor_layer_count;
extern const int action_mlp_cbor_layer_shapes[];   // in, out of each layer
extern const double action_mlp_cbor_layer_values[];  // weights row by row, then bias
}

Eigen::VectorXd action_features(const Keypoints2& kp, double min_confidence) {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(kActionFeatures);
  auto seen = [&](int j) { return kp.confidence[j] >= min_confidence && kp.uv[j].allFinite(); };
  Vec2 lo(1e300, 1e300), hi(-1e300, -1e300), sum = Vec2::Zero();
  int n = 0;
  for (int j = 0; j < kNumJoints; ++j) {
    if (!seen(j)) continue;
    lo = lo.cwiseMin(kp.uv[j]);
    hi = hi.cwiseMax(kp.uv[j]);
    sum += kp.uv[j];
    ++n;
  }
  if (n == 0) return f;
  Vec2 centre = sum / n;
  if (seen(kPelvis)) {
    centre = kp.uv[kPelvis];
  } else if (seen(kLeftHip) && seen(kRightHip)) {
    centre = 0.5 * (kp.uv[kLeftHip] + kp.uv[kRightHip]);
  }
  const double scale = std::max((hi - lo).maxCoeff(), 1.0);
  for (int j = 0; j < kNumJoints; ++j) {
    if (!seen(j)) continue;
    f[3 * j] = (kp.uv[j].x() - centre.x()) / scale;
    f[3 * j + 1] = (kp.uv[j].y() - centre.y()) / scale;
    f[3 * j + 2] = 1.0;
  }
  return f;
}

Eigen::MatrixXd ActionMlp::forward(const Eigen::MatrixXd& x) const {
  Eigen::MatrixXd a = x;
  for (size_t l = 0; l < layers.size(); ++l) {
    Eigen::MatrixXd z = layers[l].w * a;
    z.colwise() += layers[l].b;
    if (l + 1 < layers.size()) {
      a = z.cwiseMax(0.0);
    } else {
      a = z.unaryExpr([](double v) { return 1.0 / (1.0 + std::exp(-v)); });
    }
  }
  return a;
}

ActionMlp ActionMlp::from_json(const nlohmann::json& layers) {
  if (!layers.is_array()) throw std::runtime_error("layers: not an array");
  ActionMlp mlp;
  int prev_out = -1;
  for (size_t l = 0; l < layers.size(); ++l) {
    const auto& j = layers[l];
    const std::string where = "layers[" + std::to_string(l) + "]";
    const int in = j.at("in").get<int>(), out = j.at("out").get<int>();
    if (in <= 0 || out <= 0) throw std::runtime_error(where + ": sizes must be positive");
    if (prev_out >= 0 && in != prev_out)
      throw std::runtime_error(where + ": 'in' does not match the previous layer's 'out'");
    const std::string act = j.at("activation").get<std::string>();
    const bool last = l + 1 == layers.size();
    if (act != (last ? "sigmoid" : "relu"))
      throw std::runtime_error(where + ": activation must be " + (last ? "sigmoid" : "relu"));
    const auto& w = j.at("weights");
    const auto& b = j.at("bias");
    if (!w.is_array() || static_cast<int>(w.size()) != out || !b.is_array() ||
        static_cast<int>(b.size()) != out)
      throw std::runtime_error(where + ": weights must be out x in and bias out long");
    MlpLayer layer{Eigen::MatrixXd(out, in), Eigen::VectorXd(out)};
    for (int r = 0; r < out; ++r) {
      if (!w[r].is_array() || static_cast<int>(w[r].size()) != in)
        throw std::runtime_error(where + ": weights row " + std::to_string(r) + " must have 'in' entries");
      for (int c = 0; c < in; ++c) layer.w(r, c) = w[r][c].get<double>();
      layer.b[r] = b[r].get<double>();
    }
    mlp.layers.push_back(std::move(layer));
    prev_out = out;
  }
  return mlp;
}

namespace {
// Rounds to `digits` significant digits; the JSON writer then prints the short form.
double round_digits(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return std::strtod(buf, nullptr);
}
}  // namespace

nlohmann::json ActionMlp::to_json(int digits) const {
  nlohmann::json out = nlohmann::json::array();
  for (size_t l = 0; l < layers.size(); ++l) {
    const MlpLayer& layer = layers[l];
    nlohmann::json w = nlohmann::json::array();
    for (int r = 0; r < layer.w.rows(); ++r) {
      nlohmann::json row = nlohmann::json::array();
      for (int c = 0; c < layer.w.cols(); ++c) row.push_back(round_digits(layer.w(r, c), digits));
      w.push_back(std::move(row));
    }
    nlohmann::json b = nlohmann::json::array();
    for (int r = 0; r < layer.b.size(); ++r) b.push_back(round_digits(layer.b[r], digits));
    out.push_back({{"in", layer.w.cols()},
                   {"out", layer.w.rows()},
                   {"activation", l + 1 < layers.size() ? "relu" : "sigmoid"},
                   {"bias", std::move(b)},
                   {"weights", std::move(w)}});
  }
  return out;
}

ActionDetector::ActionDetector(ActionMlp mlp, nlohmann::json meta)
    : mlp_(std::move(mlp)), meta_(std::move(meta)) {}

ActionDetector ActionDetector::from_json_text(const std::string& text) {
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::runtime_error(std::string("action weights: not JSON: ") + e.what());
  }
  return from_json(std::move(doc));
}

ActionDetector ActionDetector::from_json(nlohmann::json doc) {
  if (!doc.is_object() || doc.value("format", "") != "holistic-action-mlp/1")
    throw std::runtime_error("action weights: format must be holistic-action-mlp/1");
  ActionMlp mlp;
  try {
    mlp = ActionMlp::from_json(doc.value("layers", nlohmann::json::array()));
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(std::string("action weights: ") + e.what());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("action weights: ") + e.what());
  }
  doc.erase("layers");
  return from_parts(std::move(mlp), std::move(doc));
}

ActionDetector ActionDetector::from_parts(ActionMlp mlp, nlohmann::json doc) {
  if (!doc.is_object() || doc.value("format", "") != "holistic-action-mlp/1")
    throw std::runtime_error("action weights: format must be holistic-action-mlp/1");
  if (!mlp.layers.empty()) {
    const auto& names = doc.at("actions");
    if (mlp.inputs() != kActionFeatures || mlp.outputs() != kNumActions ||
        static_cast<int>(names.size()) != kNumActions)
      throw std::runtime_error("action weights: need " + std::to_string(kActionFeatures) +
                               " inputs and one output per action");
    for (int a = 0; a < kNumActions; ++a)
      if (names[a].get<std::string>() != action_name(a))
        throw std::runtime_error("action weights: actions must be in scene/actions.h order");
  }
  return ActionDetector(std::move(mlp), std::move(doc));
}

const ActionDetector& ActionDetector::builtin() {
  // The layers as plain arrays (the build checked their shapes and activations), the rest
  // of the document as CBOR: decoding 8,000 weights as a document took 0.5 ms.
  static const ActionDetector detector = [] {
    ActionMlp mlp;
    const double* v = embedded::action_mlp_cbor_layer_values;
    for (int l = 0; l < embedded::action_mlp_cbor_layer_count; ++l) {
      const int in = embedded::action_mlp_cbor_layer_shapes[2 * l], out = embedded::action_mlp_cbor_layer_shapes[2 * l + 1];
      MlpLayer layer{Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(v, out, in),
                     Eigen::Map<const Eigen::VectorXd>(v + static_cast<size_t>(out) * in, out)};
      v += static_cast<size_t>(out) * (in + 1);
      mlp.layers.push_back(std::move(layer));
    }
    return from_parts(std::move(mlp), nlohmann::json::from_cbor(embedded::action_mlp_cbor,
                                                                embedded::action_mlp_cbor + embedded::action_mlp_cbor_size));
  }();
  return detector;
}

std::array<double, kNumActions> ActionDetector::detect(const Keypoints2& kp, double min_confidence) const {
  std::array<double, kNumActions> p{};
  if (!ready()) return p;
  const Eigen::VectorXd out = mlp_.forward(action_features(kp, min_confidence));
  for (int a = 0; a < kNumActions; ++a) p[a] = out[a];
  return p;
}

std::map<std::string, double> action_map(const std::array<double, kNumActions>& probabilities,
                                         double min_probability) {
  std::map<std::string, double> out;
  for (int a = 0; a < kNumActions; ++a)
    if (probabilities[a] >= min_probability) out[std::string(action_name(a))] = probabilities[a];
  return out;
}

}  // namespace holistic
