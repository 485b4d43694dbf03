// Postures of the shifted world (world.h): joint angles and hand targets drawn here,
// forward kinematics for the torso and legs and two-bone inverse kinematics for the arms.
// Nothing comes from the pose library's templates, so the model's lifting and its
// 2D pose term meet bodies and postures they were not built from.
#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "energy/human_volume.h"
#include "synth/room.h"
#include "synth/world.h"

namespace holistic::synth_detail {
namespace {

// Segment lengths of a 1.75 m adult, metres (the body's usual proportions of stature:
// thigh 0.245, shin 0.25, upper arm 0.186, forearm 0.146; Drillis and Contini).
struct Segments {
  double hip_half = 0.10, thigh = 0.43, shin = 0.44;
  double lower_back = 0.24, upper_back = 0.26, neck = 0.10, head = 0.20;
  double shoulder_half = 0.18, upper_arm = 0.32, forearm = 0.255;
};

// A person's own proportions: adults of one stature differ by about 4 % per segment,
// with long or short legs (and arms) as a whole.
Segments draw_segments(Rng& rng) {
  Segments s;
  auto vary = [&](double v, double limb) { return v * limb * (1.0 + 0.04 * clipped_normal(rng)); };
  const double leg = 1.0 + 0.03 * clipped_normal(rng), arm = 1.0 + 0.03 * clipped_normal(rng);
  s.hip_half = vary(s.hip_half, 1.0);
  s.thigh = vary(s.thigh, leg);
  s.shin = vary(s.shin, leg);
  s.lower_back = vary(s.lower_back, 1.0);
  s.upper_back = vary(s.upper_back, 1.0);
  s.neck = vary(s.neck, 1.0);
  s.head = vary(s.head, 1.0);
  s.shoulder_half = vary(s.shoulder_half, 1.0);
  s.upper_arm = vary(s.upper_arm, arm);
  s.forearm = vary(s.forearm, arm);
  return s;
}

Mat3 rot(double angle, const Vec3& axis) { return Eigen::AngleAxisd(angle, axis).toRotationMatrix(); }

// A unit vector pointing down, turned forward (toward +x) by `forward` and to the left
// (toward +y) by `left`, radians.
Vec3 down(double forward, double left) {
  return Vec3(std::sin(forward) * std::cos(left), std::sin(left), -std::cos(forward) * std::cos(left));
}

struct Builder {
  Segments g;
  Joints3 j = zero_joints();
  Rng& rng;

  double n(double mean, double std) { return mean + std * clipped_normal(rng); }

  // Thigh from the hip, turned forward by `forward` and outward by `out`; shin turned
  // forward by `shin_forward` from the vertical.
  void leg(bool left, double forward, double out, double shin_forward) {
    const int hip = left ? kLeftHip : kRightHip, knee = left ? kLeftKnee : kRightKnee;
    const int ankle = left ? kLeftAnkle : kRightAnkle;
    const double side = left ? out : -out;
    j[hip] = Vec3(0, left ? g.hip_half : -g.hip_half, 0);
    j[knee] = j[hip] + g.thigh * down(forward, side);
    j[ankle] = j[knee] + g.shin * down(shin_forward, 0.5 * side);
  }

  // A sitter's leg: the thigh forward by about a right angle, the shin turned so that
  // the ankle is at `ankle_z` (local) when it can reach it; dangling when it cannot.
  void sitting_leg(bool left, double thigh_angle, double ankle_z) {
    const double out = n(0.08, 0.05);
    const double knee_z = -g.thigh * std::cos(thigh_angle) * std::cos(out);
    const double reach = g.shin * std::cos(0.5 * out);
    const double need = knee_z - ankle_z;
    double shin_forward;
    if (need >= 0.995 * reach) {
      shin_forward = n(0.15, 0.15);  // feet off the floor, as from a bar stool
    } else {
      const double b = std::acos(std::clamp(need / reach, std::cos(1.35), 1.0));
      const bool tucked = b < 0.5 && rng.uniform() < 0.25;  // feet drawn in under the seat
      shin_forward = tucked ? -b : b;
    }
    leg(left, thigh_angle, out, shin_forward);
  }

  // Two-bone inverse kinematics: the wrist at `target` (as near as the arm reaches), the
  // elbow bent toward `pole`, turned about the shoulder-wrist line by a random swivel.
  void arm(bool left, const Vec3& target, const Vec3& pole) {
    const int shoulder = left ? kLeftShoulder : kRightShoulder, elbow = left ? kLeftElbow : kRightElbow;
    const int wrist = left ? kLeftWrist : kRightWrist;
    const Vec3 s = j[shoulder];
    const double u = g.upper_arm, f = g.forearm;
    Vec3 dir = target - s;
    const double dist = std::clamp(dir.norm(), std::abs(u - f) + 0.03, 0.995 * (u + f));
    dir = dir.norm() > 1e-9 ? Vec3(dir.normalized()) : Vec3(0, 0, -1);
    Vec3 m = pole - pole.dot(dir) * dir;
    if (m.norm() < 1e-6) m = Vec3(-1, 0, 0) - dir.x() * dir;
    m = rot(n(0.0, 0.2), dir) * m.normalized();
    const double a = std::acos(std::clamp((u * u + dist * dist - f * f) / (2 * u * dist), -1.0, 1.0));
    j[elbow] = s + u * (std::cos(a) * dir + std::sin(a) * m);
    j[wrist] = s + dist * dir;
  }

  // An arm at rest: hanging, swung forward by `swing` (walking), nearly straight.
  void hanging_arm(bool left, double swing) {
    const int shoulder = left ? kLeftShoulder : kRightShoulder;
    const double side = left ? 1.0 : -1.0;
    const double reach = (g.upper_arm + g.forearm) * rng.uniform(0.93, 0.99);
    const double forward = n(0.05, 0.08) + swing, out = n(0.08, 0.04);
    arm(left, j[shoulder] + reach * down(forward, side * out), Vec3(-1, 0, 0));
  }
};

}  // namespace

Joints3 shifted_posture(Body body, Action hands, const PostureContext& context, Rng& rng) {
  Builder b{draw_segments(rng), zero_joints(), rng};
  Joints3& j = b.j;
  const bool sitting = body == Body::kSit || body == Body::kSitAt;

  // Torso: lean forward (+), side bend to the left (+), twist to the left (+), radians.
  double lean = b.n(0.03, 0.06), side = b.n(0.0, 0.04), twist = b.n(0.0, 0.12);
  if (body == Body::kWalk) lean = b.n(0.07, 0.05);
  if (body == Body::kSit) lean = b.n(-0.05, 0.10);  // into the backrest, or forward
  if (body == Body::kSitAt) lean = b.n(0.12, 0.10), twist = b.n(0.0, 0.08);
  if (body == Body::kBend) lean = rng.uniform(0.5, 1.25), side = b.n(0.0, 0.08);
  const Vec3 ex(1, 0, 0), ey(0, 1, 0), ez(0, 0, 1);
  const Mat3 lower = rot(twist, ez) * rot(lean, ey) * rot(-side, ex);
  const Mat3 upper = lower * rot(b.n(0.05, 0.05), ey);  // the upper back's curve
  j[kSpine] = lower * Vec3(0, 0, b.g.lower_back);
  j[kThorax] = j[kSpine] + upper * Vec3(0, 0, b.g.upper_back);
  j[kNeck] = j[kThorax] + upper * Vec3(0, 0, b.g.neck);
  const double head_turn = b.n(0.0, 0.25), head_nod = b.n(0.12, 0.15), head_tilt = b.n(0.0, 0.08);
  const Mat3 head = upper * rot(head_turn, ez) * rot(head_nod, ey) * rot(head_tilt, ex);
  j[kHeadTop] = j[kNeck] + head * Vec3(0, 0, b.g.head);
  j[kLeftShoulder] = j[kThorax] + upper * Vec3(-0.01, b.g.shoulder_half, -0.01);
  j[kRightShoulder] = j[kThorax] + upper * Vec3(-0.01, -b.g.shoulder_half, -0.01);

  // Legs.
  double swing_left = 0, swing_right = 0;  // walking: each arm against its leg
  if (sitting) {
    const double pelvis_m = std::isfinite(context.pelvis_above_floor_m) ? context.pelvis_above_floor_m : 0.55;
    const double ankle_z = (kAnkleHeightM - pelvis_m) / context.scale;  // the sole on the floor
    const double thigh = rng.uniform(1.30, 1.70);
    b.sitting_leg(false, thigh + b.n(0, 0.06), ankle_z);
    b.sitting_leg(true, thigh + b.n(0, 0.06), ankle_z);
  } else if (body == Body::kWalk) {
    const double stride = rng.uniform(0.5, 1.0);
    const bool right_first = rng.uniform() < 0.5;
    const double lead = b.n(0.36, 0.04) * stride, rear = b.n(-0.26, 0.04) * stride;
    const double lead_shin = lead - rng.uniform(0.0, 0.12), rear_shin = rear - rng.uniform(0.1, 0.45) * stride;
    b.leg(false, right_first ? lead : rear, b.n(0.03, 0.02), right_first ? lead_shin : rear_shin);
    b.leg(true, right_first ? rear : lead, b.n(0.03, 0.02), right_first ? rear_shin : lead_shin);
    swing_left = (right_first ? 0.35 : -0.35) * stride;
    swing_right = -swing_left;
  } else if (body == Body::kBend) {
    const double thigh = rng.uniform(0.05, 0.35);  // hips back, knees over the feet
    for (bool left : {false, true}) {
      const double f = thigh + b.n(0, 0.04), out = b.n(0.04, 0.03), knee = rng.uniform(0.0, 0.5);
      b.leg(left, f, out, f - knee);
    }
  } else {
    for (bool left : {false, true}) {
      const double f = b.n(0.0, 0.06), out = b.n(0.03, 0.03), knee = std::abs(b.n(0.0, 0.08));
      b.leg(left, f, out, f - knee);
    }
  }

  // Arms: a hand target per action, in the person frame. (Each draw is its own
  // statement: the order of a constructor's arguments is unspecified.)
  const double table_z = std::isfinite(context.table_above_pelvis_m) ? context.table_above_pelvis_m / context.scale
                                                                      : NAN;
  auto draw3 = [&](double x0, double x1, double y0, double y1, double z0, double z1) {
    const double x = rng.uniform(x0, x1);
    const double y = rng.uniform(y0, y1);
    const double z = rng.uniform(z0, z1);
    return Vec3(x, y, z);
  };
  auto rest = [&](bool left) {
    const double s = left ? 1.0 : -1.0;
    const Vec3 pole(-0.3, 0.6 * s, -1);
    if (body == Body::kBend) {  // hanging toward the floor from the bent-over shoulders
      const double reach = (b.g.upper_arm + b.g.forearm) * rng.uniform(0.85, 0.98);
      const double forward = b.n(0.03, 0.05);
      b.arm(left, j[left ? kLeftShoulder : kRightShoulder] + Vec3(forward, 0.03 * s, -reach), Vec3(-1, 0, 0));
    } else if (body == Body::kSitAt && std::isfinite(table_z) && rng.uniform() < 0.5) {  // on the table
      const Vec3 t = draw3(0.25, 0.45, 0.10, 0.25, 0.0, 0.05);
      b.arm(left, Vec3(t.x(), s * t.y(), table_z + t.z()), pole);
    } else if (sitting) {  // on the thighs
      const Vec3 t = draw3(0.15, 0.35, 0.08, 0.20, 0.02, 0.15);
      b.arm(left, Vec3(t.x(), s * t.y(), t.z()), pole);
    } else {
      b.hanging_arm(left, left ? swing_left : swing_right);
    }
  };
  switch (hands) {
    case kUseLaptop:  // hands on the keyboard, at the table top when there is one
      for (bool left : {false, true}) {
        const double s = left ? 1.0 : -1.0;
        const Vec3 t = draw3(0.30, 0.48, 0.08, 0.18, 0.0, 0.06);
        const double z = std::isfinite(table_z) ? table_z + t.z() : 0.14 + 2.7 * t.z();
        b.arm(left, Vec3(t.x(), s * t.y(), z), Vec3(-0.3, 0.7 * s, -1));
      }
      break;
    case kRead:  // a book or a phone in front of the chest, from the lap up to the face
      for (bool left : {false, true}) {
        const double s = left ? 1.0 : -1.0;
        const Vec3 t = draw3(0.22, 0.38, 0.05, 0.14, 0.05, 0.35);
        b.arm(left, j[kThorax] + Vec3(t.x(), s * t.y(), -t.z()), Vec3(-0.3, 0.7 * s, -1));
      }
      break;
    case kCall: {  // the right hand at the right ear
      const Vec3 t = draw3(0.0, 0.08, 0.07, 0.13, 0.05, 0.13);
      b.arm(false, j[kNeck] + upper * Vec3(t.x(), -t.y(), t.z()), Vec3(0.2, -1, -0.6));
      rest(true);
      break;
    }
    case kHold: {  // something in the right hand, in front
      const Vec3 t = draw3(0.22, 0.40, 0.05, 0.25, 0.10, 0.40);
      b.arm(false, j[kThorax] + Vec3(t.x(), -t.y(), -t.z()), Vec3(-0.3, -0.7, -1));
      rest(true);
      break;
    }
    default:
      rest(false);
      rest(true);
      break;
  }
  j[kPelvis] = Vec3::Zero();
  return j;
}

}  // namespace holistic::synth_detail
