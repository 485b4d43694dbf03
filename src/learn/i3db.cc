#include "learn/i3db.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <nlohmann/json.hpp>

namespace holistic {

namespace {

namespace fs = std::filesystem;

// The LCR-Net detections are in pixels of the frame scaled to this height (iMapper's
// INPUT_SIZE); the README's factor 1080 / 368.
constexpr double kDetectionHeightPx = 368.0;

nlohmann::json read_json(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path.string() + ": cannot open");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::runtime_error(path.string() + ": not JSON: " + e.what());
  }
}

// The one file in `dir` whose name starts with `prefix` and ends with `suffix`.
fs::path find_one(const fs::path& dir, const std::string& prefix, const std::string& suffix) {
  std::vector<fs::path> hits;
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir)) {
      const std::string n = e.path().filename().string();
      if (e.is_regular_file() && n.size() >= prefix.size() + suffix.size() && n.rfind(prefix, 0) == 0 &&
          n.compare(n.size() - suffix.size(), suffix.size(), suffix) == 0)
        hits.push_back(e.path());
    }
  std::sort(hits.begin(), hits.end());
  if (hits.empty()) throw std::runtime_error(dir.string() + ": no " + prefix + "*" + suffix);
  return hits.front();
}

std::array<Vec3, 16> joints16(const nlohmann::json& frame, const std::string& where) {
  std::array<Vec3, 16> out;
  for (int i = 0; i < 16; ++i) {
    const auto& p = frame.at(std::to_string(i));
    if (!p.is_array() || p.size() < 3) throw std::runtime_error(where + ": joint " + std::to_string(i) + " is not [x, y, z]");
    out[i] = Vec3(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
  }
  return out;
}

}  // namespace

Joints3 mpii16_to_h36m(const std::array<Vec3, 16>& m) {
  Joints3 j = zero_joints();
  // H36M joint <- MPII index, as map_keypoints(kMpii16) does for 2D.
  constexpr std::array<int, kNumJoints> kFrom = {6, 2, 1, 0, 3, 4, 5, -1, 7, 8, 9, 13, 14, 15, 12, 11, 10};
  for (int k = 0; k < kNumJoints; ++k)
    if (kFrom[k] >= 0) j[k] = m[kFrom[k]];
  j[kSpine] = 0.5 * (j[kPelvis] + j[kThorax]);
  return j;
}

std::optional<Action> i3db_action(const std::string& label) {
  if (label == "walking") return kWalk;
  if (label == "sitting") return kSit;
  if (label.rfind("standing", 0) == 0) return kStand;
  return std::nullopt;
}

I3dbSequence load_i3db(const fs::path& dir) {
  I3dbSequence seq;
  seq.name = dir.filename().string();
  if (seq.name.empty()) seq.name = dir.parent_path().filename().string();
  const nlohmann::json k = read_json(dir / "intrinsics.json");
  if (!k.is_array() || k.size() != 3) throw std::runtime_error((dir / "intrinsics.json").string() + ": not a 3x3 matrix");
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) seq.K(r, c) = k.at(r).at(c).get<double>();

  std::map<int, std::string> labels;
  {
    const fs::path p = dir / "gt" / "actions.txt";
    std::ifstream in(p);
    if (!in) throw std::runtime_error(p.string() + ": cannot open");
    std::string line;
    while (std::getline(in, line)) {
      std::istringstream ls(line);
      int frame;
      if (!(ls >> frame)) continue;
      std::string rest;
      std::getline(ls, rest);
      const auto b = rest.find_first_not_of(" \t"), e = rest.find_last_not_of(" \t\r");
      labels[frame] = b == std::string::npos ? "" : rest.substr(b, e - b + 1);
    }
  }
  std::map<int, I3dbFrame> frames;
  {
    const fs::path p = find_one(dir / "gt", "skel_", "_GT.json");
    const nlohmann::json gt = read_json(p);
    if (gt.contains("ground")) seq.ground_y = gt["ground"].at(1).at(3).get<double>();
    for (const auto& [key, v] : gt.at("3d").items()) {
      I3dbFrame& f = frames[std::stoi(key)];
      f.frame = std::stoi(key);
      f.gt_cam = mpii16_to_h36m(joints16(v, p.string() + ": 3d/" + key));
      f.has_gt = true;
    }
  }
  {
    const fs::path p = find_one(dir, "skel_", "_2d_00.json");
    const nlohmann::json det = read_json(p);
    const double factor = seq.height / kDetectionHeightPx;
    for (const auto& [key, v] : det.at("3d").items()) {
      I3dbFrame& f = frames[std::stoi(key)];
      f.frame = std::stoi(key);
      const std::array<Vec3, 16> px = joints16(v, p.string() + ": 3d/" + key);
      std::vector<Vec3> points;
      for (const Vec3& q : px) points.emplace_back(q.x() * factor, q.y() * factor, 1.0);  // no score given
      f.detected = map_keypoints(KeypointLayout::kMpii16, points);
      f.has_2d = true;
      if (f.has_gt) {
        // The README's agreement test: GT projected with K against the detection, over
        // the 16 MPII joints as given (the spine is synthesised).
        std::vector<double> dist;
        for (int j = 0; j < kNumJoints; ++j) {
          if (j == kSpine || f.gt_cam[j].z() <= 0) continue;
          const Vec3 h = seq.K * f.gt_cam[j];
          dist.push_back((h.head<2>() / h.z() - f.detected.uv[j]).norm());
        }
        if (!dist.empty()) {
          std::nth_element(dist.begin(), dist.begin() + dist.size() / 2, dist.end());
          f.gt_2d_median_px = dist[dist.size() / 2];
        }
      }
      // iMapper fills MPII's thorax and neck in evenly between the shoulders' midpoint
      // and the head, which puts both well above H36M's (thorax at shoulder height, neck
      // 0.1 m above): the thorax becomes the shoulders' midpoint (as for COCO layouts),
      // the spine follows it, the neck is left out.
      Keypoints2& d = f.detected;
      d.uv[kThorax] = 0.5 * (d.uv[kLeftShoulder] + d.uv[kRightShoulder]);
      d.uv[kSpine] = 0.5 * (d.uv[kPelvis] + d.uv[kThorax]);
      d.uv[kNeck] = Vec2::Zero();
      d.confidence[kNeck] = 0.0;
    }
  }
  for (auto& [n, f] : frames) {
    const auto it = labels.find(n);
    if (it != labels.end()) f.label = it->second;
    seq.frames.push_back(std::move(f));
  }
  return seq;
}

I3dbFloor estimate_i3db_floor(const I3dbSequence& seq, double ankle_height_m, double max_disagreement_px) {
  std::vector<Vec3> pts;
  for (const I3dbFrame& f : seq.frames) {
    const auto a = i3db_action(f.label);
    // Disagreeing frames are skipped: Scene04's hold a placeholder skeleton.
    if (!f.has_gt || !a || *a == kSit || !(f.gt_2d_median_px <= max_disagreement_px)) continue;
    // y points down in the camera frame: the lower ankle has the larger y.
    pts.push_back(f.gt_cam[kRightAnkle].y() > f.gt_cam[kLeftAnkle].y() ? f.gt_cam[kRightAnkle]
                                                                         : f.gt_cam[kLeftAnkle]);
  }
  I3dbFloor out;
  if (pts.size() < 3) throw std::runtime_error(seq.name + ": too few standing frames to fit the floor");
  std::vector<char> use(pts.size(), 1);
  Vec3 normal = Vec3::UnitY(), centroid = Vec3::Zero();
  for (int round = 0; round < 2; ++round) {
    centroid.setZero();
    int n = 0;
    for (size_t i = 0; i < pts.size(); ++i)
      if (use[i]) centroid += pts[i], ++n;
    centroid /= n;
    Mat3 cov = Mat3::Zero();
    for (size_t i = 0; i < pts.size(); ++i)
      if (use[i]) cov += (pts[i] - centroid) * (pts[i] - centroid).transpose();
    Eigen::SelfAdjointEigenSolver<Mat3> es(cov);
    normal = es.eigenvectors().col(0);  // smallest spread: the plane's normal
    if (normal.y() > 0) normal = -normal;  // up (camera y points down)
    double ss = 0;
    for (size_t i = 0; i < pts.size(); ++i)
      if (use[i]) ss += std::pow(normal.dot(pts[i] - centroid), 2);
    out.rms_m = std::sqrt(ss / n);
    out.points = n;
    for (size_t i = 0; i < pts.size(); ++i)
      use[i] = std::abs(normal.dot(pts[i] - centroid)) <= 2.5 * out.rms_m;
  }
  // World axes in camera coordinates: z up, y the optical axis levelled, x = y cross z.
  const Vec3 z = normal;
  const Vec3 y = (Vec3::UnitZ() - z * z.z()).normalized();
  const Vec3 x = y.cross(z);
  Mat3 world_from_cam;
  world_from_cam.row(0) = x.transpose();
  world_from_cam.row(1) = y.transpose();
  world_from_cam.row(2) = z.transpose();
  out.cam_from_world = world_from_cam.transpose();
  out.floor_z = normal.dot(centroid) - ankle_height_m;
  pitch_roll_from_cam_from_world(out.cam_from_world, &out.pitch_rad, &out.roll_rad);
  return out;
}

std::vector<LabelledPose> i3db_training_poses(const I3dbSequence& seq, const I3dbFloor& floor,
                                              double max_disagreement_px) {
  std::vector<LabelledPose> out;
  const Mat3 world_from_cam = floor.cam_from_world.transpose();
  for (const I3dbFrame& f : seq.frames) {
    const auto action = i3db_action(f.label);
    if (!f.has_gt || !action || !(f.gt_2d_median_px <= max_disagreement_px)) continue;
    Joints3 world;
    for (int j = 0; j < kNumJoints; ++j) world[j] = world_from_cam * f.gt_cam[j];
    const HumanPose pose = HumanPose::from_joints(world);
    LabelledPose p;
    p.local = pose.joint_local;
    p.pelvis_height_m = pose.pelvis_in_world.z() - floor.floor_z;
    p.posture = *action == kSit ? Posture::kSit : *action == kWalk ? Posture::kWalk : Posture::kStand;
    p.labels[*action] = 1.0;
    out.push_back(p);
  }
  return out;
}

}  // namespace holistic
