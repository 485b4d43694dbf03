#include "learn/i3db_eval.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace holistic {

namespace {

constexpr std::array<int, 14> kCompared = {kPelvis,   kRightHip,  kRightKnee,    kRightAnkle, kLeftHip,
                                           kLeftKnee, kLeftAnkle, kThorax,       kLeftShoulder, kLeftElbow,
                                           kLeftWrist, kRightShoulder, kRightElbow, kRightWrist};

}  // namespace

I3dbPoseErrors evaluate_i3db_poses(const I3dbSequence& seq, const I3dbFloor& floor, const I3dbPoseOptions& o) {
  I3dbPoseErrors e;
  std::vector<double> per_frame;
  Camera cam;
  cam.K = seq.K;
  cam.cam_from_world = floor.cam_from_world;
  for (const I3dbFrame& f : seq.frames) {
    if (!f.has_gt || !f.has_2d || !(f.gt_2d_median_px <= o.max_disagreement_px)) continue;
    Scene s;
    s.camera = cam;
    s.image = ImageInfo{"", seq.width, seq.height};
    SceneHuman h;
    h.id = "p" + std::to_string(f.frame);
    h.keypoint_layout = KeypointLayout::kMpii16;
    h.keypoints = f.detected;
    if (o.give_actions) {
      if (const auto a = i3db_action(f.label)) h.actions[std::string(action_name(*a))] = 1.0;
    }
    s.humans.push_back(h);
    const HumanInitReport rep = init_humans(&s, floor.floor_z, o.init);
    if (!rep.posed) continue;
    const Joints3 world = s.humans[0].pose->joints_in_world();
    Joints3 est;
    for (int j = 0; j < kNumJoints; ++j) est[j] = cam.to_cam(world[j]);
    double abs_sum = 0, rel_sum = 0;
    for (int j : kCompared) {
      abs_sum += (est[j] - f.gt_cam[j]).norm();
      rel_sum += ((est[j] - est[kPelvis]) - (f.gt_cam[j] - f.gt_cam[kPelvis])).norm();
    }
    const double mpjpe = abs_sum / kCompared.size();
    per_frame.push_back(mpjpe);
    e.mpjpe_m += mpjpe;
    e.root_relative_m += rel_sum / kCompared.size();
    e.pelvis_m += (est[kPelvis] - f.gt_cam[kPelvis]).norm();
    e.depth_bias_m += est[kPelvis].norm() - f.gt_cam[kPelvis].norm();
    e.fit_residual_px += rep.people[0].fit_residual_px;
    ++e.frames;
  }
  if (e.frames) {
    for (double* v : {&e.mpjpe_m, &e.root_relative_m, &e.pelvis_m, &e.depth_bias_m, &e.fit_residual_px})
      *v /= e.frames;
    std::nth_element(per_frame.begin(), per_frame.begin() + per_frame.size() / 2, per_frame.end());
    e.median_mpjpe_m = per_frame[per_frame.size() / 2];
  }
  return e;
}

I3dbActionAccuracy evaluate_i3db_actions(const I3dbSequence& seq, const ActionDetector& det,
                                         double max_disagreement_px) {
  I3dbActionAccuracy acc;
  for (const I3dbFrame& f : seq.frames) {
    const auto a = i3db_action(f.label);
    if (!f.has_2d || !a || !(f.gt_2d_median_px <= max_disagreement_px)) continue;
    const int k = *a == kSit ? 0 : *a == kStand ? 1 : 2;
    const Posture truth = *a == kSit ? Posture::kSit : *a == kStand ? Posture::kStand : Posture::kWalk;
    const bool right = predicted_posture(det.detect(f.detected)) == truth;
    ++acc.frames[k];
    acc.correct[k] += right;
    ++acc.total;
    acc.total_correct += right;
  }
  return acc;
}

}  // namespace holistic
