#include "energy/hoi_prior.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <Eigen/Dense>

#include "geometry/trig.h"
#include <nlohmann/json.hpp>

namespace holistic {
namespace embedded {
extern const unsigned char hoi_priors_cbor[];
extern const std::size_t hoi_priors_cbor_size;
}

namespace {

Vec3 to_person(const Vec3& d_world, double yaw) {
  double s, c;
  cached_sincos(yaw, &s, &c);
  return Vec3(c * d_world.x() + s * d_world.y(), -s * d_world.x() + c * d_world.y(), d_world.z());
}
Vec3 to_world(const Vec3& d_person, double yaw) {
  double s, c;
  cached_sincos(yaw, &s, &c);
  return Vec3(c * d_person.x() - s * d_person.y(), s * d_person.x() + c * d_person.y(), d_person.z());
}

Vec3 mean_key(const HoiPrior& p, const Joints3& joints) {
  Vec3 k = Vec3::Zero();
  for (int j : p.key_joints) k += joints[j];
  return k / static_cast<double>(p.key_joints.size());
}

}  // namespace

void HoiPrior::finalize() {
  information = cov_m2.inverse();
  log_normalizer = 0.5 * (3.0 * std::log(2.0 * std::numbers::pi) + std::log(cov_m2.determinant()));
}

double HoiPrior::energy(const Vec3& offset) const {
  const Vec3 d = offset - mean_m;
  return 0.5 * d.dot(information * d) + log_normalizer;
}

double HoiPrior::energy(const Joints3& joints, double yaw, const Vec3& center) const {
  if (!nearest) return energy(to_person(center - mean_key(*this, joints), yaw));
  double best = INFINITY;
  for (int j : key_joints) best = std::min(best, energy(to_person(center - joints[j], yaw)));
  return best;
}

double HoiPrior::seat_reach(const YawBox& box, Vec3* axis) {
  double s, c;
  cached_sincos(box.yaw, &s, &c);
  const bool along_x = std::abs(box.size.x()) >= std::abs(box.size.y());
  *axis = along_x ? Vec3(c, s, 0) : Vec3(-s, c, 0);
  const double half = 0.5 * std::abs(along_x ? box.size.x() : box.size.y());
  // A seat of one place (an armchair, however wide) seats its sitter in its middle.
  if (half < 2 * kSeatHalfWidthM) return 0.0;
  return half - kSeatHalfWidthM;
}

Vec3 HoiPrior::seat_place_toward(const YawBox& box, const Vec3& middle, const Vec3& point) {
  Vec3 axis;
  const double reach = seat_reach(box, &axis);
  return middle + std::clamp(axis.dot(point - middle), -reach, reach) * axis;
}

namespace {

// A side of a box: its outward normal (world, horizontal unit), half the box's extent
// along that normal, the side's own direction and half its length.
struct BoxSide {
  Vec3 normal, along;
  double half_depth, half_length;
};

// Of the box's four sides (of its two long sides when `long_sides`), the one whose
// outward normal is nearest the horizontal unit `direction`.
BoxSide side_toward(const YawBox& box, const Vec3& direction, bool long_sides) {
  double s, c;
  cached_sincos(box.yaw, &s, &c);
  const Vec3 ex(c, s, 0), ey(-s, c, 0);
  const double sx = 0.5 * std::abs(box.size.x()), sy = 0.5 * std::abs(box.size.y());
  // A long side runs along the longer axis, so its normal is the other one.
  const bool x_side = long_sides ? sx < sy : std::abs(ex.dot(direction)) >= std::abs(ey.dot(direction));
  BoxSide side{x_side ? ex : ey, x_side ? ey : ex, x_side ? sx : sy, x_side ? sy : sx};
  if (side.normal.dot(direction) < 0) side.normal = -side.normal;
  return side;
}

Vec3 facing_of(double person_yaw) {
  double s, c;
  cached_sincos(person_yaw, &s, &c);
  return Vec3(c, s, 0);
}

}  // namespace

Vec3 HoiPrior::seat_front(const YawBox& box, const Vec3& middle, double person_yaw) {
  Vec3 axis;
  const BoxSide side = side_toward(box, facing_of(person_yaw), seat_reach(box, &axis) > 0);
  return middle + side.half_depth * side.normal;
}

Vec3 HoiPrior::table_edge(const YawBox& box, double person_yaw, Vec3* along, double* reach) {
  // The person faces the table, so its near side faces back toward them.
  const BoxSide side = side_toward(box, -facing_of(person_yaw), false);
  *along = side.along;
  *reach = std::max(side.half_length - kSeatHalfWidthM, 0.0);
  return Vec3(box.center.x(), box.center.y(), box.top_z()) + side.half_depth * side.normal;
}

YawBox HoiPrior::placed_at_anchor(YawBox box, const Vec3& anchor_point, double seat_height_fraction,
                                  const Joints3& joints, double yaw) const {
  // anchor_for moves with the box but for the slide along a long seat, which the shift can
  // change; a second pass settles it (within the seat's reach it is exact after one).
  for (int pass = 0; pass < 2; ++pass)
    box.center += anchor_point - anchor_for(box, seat_height_fraction, joints, yaw);
  return box;
}

Vec3 HoiPrior::anchor_for(const YawBox& box, double seat_height_fraction, const Joints3& joints,
                          double yaw) const {
  if (anchor == Anchor::kCenter) return box.center;
  Vec3 middle, axis;
  double reach;
  if (anchor == Anchor::kTableEdge) {
    middle = table_edge(box, yaw, &axis, &reach);
  } else {
    const Vec3 seat = anchor_of(box, seat_height_fraction);
    middle = anchor == Anchor::kSeatFront ? seat_front(box, seat, yaw) : seat;
    reach = seat_reach(box, &axis);
  }
  if (!(reach > 0)) return middle;
  // The offset is o0 + t u in the person frame; its energy, a quadratic in t, is least at
  // t = -u' I (o0 - mean) / (u' I u), clamped to the seat.
  const Vec3 o0 = to_person(middle - mean_key(*this, joints), yaw);
  const Vec3 u = to_person(axis, yaw);
  const Vec3 Iu = information * u;
  const double curvature = u.dot(Iu);
  if (!(curvature > 0)) return middle;
  const double t = std::clamp(-Iu.dot(o0 - mean_m) / curvature, -reach, reach);
  return middle + t * axis;
}

Vec3 HoiPrior::best_anchor(const Joints3& joints, double yaw) const {
  // With several nearest-joint candidates any of them is a minimiser; take the first.
  const Vec3 key = nearest ? joints[key_joints.front()] : mean_key(*this, joints);
  return key + to_world(mean_m, yaw);
}

HoiPriors HoiPriors::from_json_text(std::string_view text) {
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::runtime_error(std::string("hoi priors: not JSON: ") + e.what());
  }
  return from_json(doc);
}

HoiPriors HoiPriors::from_json(const nlohmann::json& doc) {
  HoiPriors out;
  auto fail = [](const std::string& path, const std::string& why) {
    throw std::runtime_error("hoi priors: " + path + ": " + why);
  };
  if (doc.contains("provenance") && doc["provenance"].is_string())
    out.provenance = doc["provenance"].get<std::string>();
  if (!doc.contains("actions") || !doc["actions"].is_object()) fail("/actions", "missing object");
  if (doc.contains("stature")) {
    const nlohmann::json& st = doc["stature"];
    if (!st.is_object() || !st.contains("leg_and_trunk_ratio") || !st["leg_and_trunk_ratio"].is_number())
      fail("/stature/leg_and_trunk_ratio", "missing number");
    out.stature_ratio = st["leg_and_trunk_ratio"].get<double>();
    // Wider than any adult population: outside it the table is wrong, not the people.
    if (!(out.stature_ratio >= 0.5 && out.stature_ratio <= 1.5))
      fail("/stature/leg_and_trunk_ratio", "must lie in [0.5, 1.5]");
  }
  for (auto& [name, entry] : doc["actions"].items()) {
    const std::string path = "/actions/" + name;
    const auto action = parse_action(name);
    if (!action || !is_interaction(*action)) fail(path, "not an interaction label");
    HoiPrior& p = out.mutable_prior(*action);
    p.action = *action;
    try {
      for (const auto& j : entry.at("key_joints")) {
        const int idx = j.get<int>();
        if (idx < 0 || idx >= kNumJoints) fail(path + "/key_joints", "joint index out of range");
        p.key_joints.push_back(idx);
      }
      if (p.key_joints.empty()) fail(path + "/key_joints", "empty");
      p.nearest = entry.value("combine", std::string("mean")) == "nearest";
      const std::string anchor = entry.value("anchor", std::string("center"));
      if (anchor != "center" && anchor != "seat" && anchor != "seat_front" && anchor != "table_edge")
        fail(path + "/anchor", "must be \"center\", \"seat\", \"seat_front\" or \"table_edge\"");
      p.anchor = anchor == "seat"         ? HoiPrior::Anchor::kSeat
                 : anchor == "seat_front" ? HoiPrior::Anchor::kSeatFront
                 : anchor == "table_edge" ? HoiPrior::Anchor::kTableEdge
                                          : HoiPrior::Anchor::kCenter;
      const auto mean = entry.at("mean_m").get<std::vector<double>>();
      const auto cov = entry.at("cov_m2").get<std::vector<std::vector<double>>>();
      if (mean.size() != 3) fail(path + "/mean_m", "needs 3 numbers");
      if (cov.size() != 3) fail(path + "/cov_m2", "needs 3x3 numbers");
      p.mean_m = Vec3(mean[0], mean[1], mean[2]);
      for (int r = 0; r < 3; ++r) {
        if (cov[r].size() != 3) fail(path + "/cov_m2", "needs 3x3 numbers");
        for (int c = 0; c < 3; ++c) p.cov_m2(r, c) = cov[r][c];
      }
      Eigen::SelfAdjointEigenSolver<Mat3> eig(p.cov_m2);
      if ((p.cov_m2 - p.cov_m2.transpose()).cwiseAbs().maxCoeff() > 1e-9 ||
          eig.eigenvalues().minCoeff() <= 0)
        fail(path + "/cov_m2", "must be symmetric positive definite");
      p.categories = entry.value("categories", std::vector<std::string>{});
    } catch (const nlohmann::json::exception& e) {
      fail(path, e.what());
    }
    p.finalize();
  }
  return out;
}

std::string HoiPriors::to_json_text() const {
  nlohmann::json doc;
  doc["provenance"] = provenance;
  if (stature_ratio != 1.0) doc["stature"] = {{"leg_and_trunk_ratio", stature_ratio}};
  nlohmann::json actions = nlohmann::json::object();
  for (int a = 0; a < kNumInteractions; ++a) {
    if (!present_[a]) continue;
    const HoiPrior& p = priors_[a];
    nlohmann::json e;
    e["key_joints"] = p.key_joints;
    e["combine"] = p.nearest ? "nearest" : "mean";
    e["anchor"] = p.anchor == HoiPrior::Anchor::kSeat        ? "seat"
                  : p.anchor == HoiPrior::Anchor::kSeatFront ? "seat_front"
                  : p.anchor == HoiPrior::Anchor::kTableEdge ? "table_edge"
                                                             : "center";
    e["mean_m"] = {p.mean_m.x(), p.mean_m.y(), p.mean_m.z()};
    nlohmann::json cov = nlohmann::json::array();
    for (int r = 0; r < 3; ++r) cov.push_back({p.cov_m2(r, 0), p.cov_m2(r, 1), p.cov_m2(r, 2)});
    e["cov_m2"] = cov;
    e["categories"] = p.categories;
    actions[std::string(action_name(a))] = e;
  }
  doc["actions"] = actions;
  return doc.dump(2) + "\n";
}

const HoiPriors& HoiPriors::builtin() {
  static const HoiPriors priors = from_json(nlohmann::json::from_cbor(
      embedded::hoi_priors_cbor, embedded::hoi_priors_cbor + embedded::hoi_priors_cbor_size));
  return priors;
}

}  // namespace holistic
