#include "learn/sit_prior.h"

#include <algorithm>
#include <cmath>

#include "energy/hoi_prior.h"
#include "learn/json_layout.h"
#include "scene/skeleton.h"

namespace holistic {
namespace {

struct SeatPart {
  const I3dbObject* object = nullptr;
  Vec3 center_in_world = Vec3::Zero();
  Mat3 axes_in_world = Mat3::Identity();  // columns
  Vec3 size_m = Vec3::Ones();
  double top_z = 0;  // the top face's centre
  int vertical = 2;  // the axis nearest world z
};

bool is_seat_part(const I3dbObject& o, const I3dbPart& p) {
  const std::string rest = p.name.size() > o.group.size() ? p.name.substr(o.group.size()) : "";
  return rest.find("seat") != std::string::npos;
}

SeatPart seat_part(const I3dbObject& o, const I3dbPart& p, const I3dbFloor& floor) {
  const Mat3 world_from_cam = floor.cam_from_world.transpose();
  SeatPart s;
  s.object = &o;
  s.center_in_world = world_from_cam * p.center_in_cam;
  s.axes_in_world = world_from_cam * p.axes_in_cam;
  s.size_m = p.size_m;
  s.vertical = 0;
  for (int k = 1; k < 3; ++k)
    if (std::abs(s.axes_in_world(2, k)) > std::abs(s.axes_in_world(2, s.vertical))) s.vertical = k;
  const Vec3 up = s.axes_in_world.col(s.vertical) * (s.axes_in_world(2, s.vertical) >= 0 ? 1.0 : -1.0);
  s.top_z = (s.center_in_world + 0.5 * s.size_m[s.vertical] * up).z();
  return s;
}

// The pelvis is over the part: inside its two horizontal extents, grown by `margin`.
bool over(const SeatPart& s, const Vec3& p, double margin) {
  const Vec3 local = s.axes_in_world.transpose() * (p - s.center_in_world);
  for (int k = 0; k < 3; ++k)
    if (k != s.vertical && std::abs(local[k]) > 0.5 * s.size_m[k] + margin) return false;
  return p.z() > s.top_z;
}

Vec3 to_person(const Vec3& d, double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return Vec3(c * d.x() + s * d.y(), -s * d.x() + c * d.y(), d.z());
}

}  // namespace

bool SitPriorOptions::validate(std::string* error) const {
  if (!(max_disagreement_px > 0)) *error = "max_disagreement_px must be > 0";
  else if (stable_half_window < 1) *error = "stable_half_window must be >= 1";
  else if (!(stable_range_m > 0)) *error = "stable_range_m must be > 0";
  else if (low_half_window < stable_half_window) *error = "low_half_window must be >= stable_half_window";
  else if (!(low_margin_m > 0)) *error = "low_margin_m must be > 0";
  else if (!(seat_margin_m >= 0)) *error = "seat_margin_m must be >= 0";
  else if (!(min_std_m > 0)) *error = "min_std_m must be > 0";
  else if (!(hand_visits >= 0) || !(hand_std_m.minCoeff() > 0)) *error = "the hand prior needs visits >= 0 and spreads > 0";
  else return true;
  return false;
}

I3dbRecording load_i3db_recording(const std::string& dir) {
  I3dbRecording r;
  r.sequence = load_i3db(dir);
  r.name = r.sequence.name;
  r.floor = estimate_i3db_floor(r.sequence);
  r.objects = i3db_objects(load_i3db_parts(dir), r.floor);
  return r;
}

SitMeasurement measure_sitting(const std::vector<I3dbRecording>& recordings, const SitPriorOptions& o) {
  SitMeasurement m;
  // Seat heights per object, then per category.
  std::map<std::string, std::vector<double>> fractions;
  for (const I3dbRecording& r : recordings)
    for (const I3dbObject& obj : r.objects) {
      double top = -1e9;
      for (const I3dbPart& p : obj.parts)
        if (is_seat_part(obj, p)) top = std::max(top, seat_part(obj, p, r.floor).top_z);
      if (top < -1e8) continue;
      I3dbSeatHeight s;
      s.recording = r.name;
      s.object = obj.group;
      s.category = obj.label;
      s.seat_top_above_floor_m = top - r.floor.floor_z;
      s.box_height_m = obj.box_in_world.size.z();
      // The fraction is the furniture's own shape, measured from its parts' lowest point:
      // the parts reach 0.1-0.2 m below the ankle floor the amodal box stands on (see
      // i3db_scene.h), and a fraction of the cut box would put real seats too low.
      const double bottom = std::min(obj.parts_bottom_above_floor_m, 0.0);
      s.fraction = (s.seat_top_above_floor_m - bottom) / (s.box_height_m - bottom);
      m.seats.push_back(s);
      fractions[s.category].push_back(s.fraction);
    }
  for (const auto& [cat, f] : fractions) {
    double sum = 0;
    for (double x : f) sum += x;
    m.seat_fraction[cat] = round_to(sum / static_cast<double>(f.size()), 3);
    m.seat_objects[cat] = static_cast<int>(f.size());
  }

  // Sitting frames.
  struct Candidate {
    int frame;
    Joints3 joints;
  };
  for (const I3dbRecording& r : recordings) {
    const Mat3 world_from_cam = r.floor.cam_from_world.transpose();
    std::vector<SeatPart> seats;
    for (const I3dbObject& obj : r.objects)
      for (const I3dbPart& p : obj.parts)
        if (is_seat_part(obj, p)) seats.push_back(seat_part(obj, p, r.floor));
    std::vector<Candidate> sitting;
    for (const I3dbFrame& f : r.sequence.frames) {
      if (f.label != "sitting" || !f.has_gt) continue;
      ++m.labelled;
      if (!(f.gt_2d_median_px <= o.max_disagreement_px)) continue;
      ++m.agreeing;
      Candidate c{f.frame, {}};
      for (int j = 0; j < kNumJoints; ++j) c.joints[j] = world_from_cam * f.gt_cam[j];
      sitting.push_back(c);
    }
    int last_frame = -1000;
    std::string last_object;
    for (const Candidate& c : sitting) {
      double lo = 1e9, hi = -1e9, lowest = 1e9;
      int near = 0;
      for (const Candidate& d : sitting) {
        const int gap = std::abs(d.frame - c.frame);
        if (gap <= o.low_half_window) lowest = std::min(lowest, d.joints[kPelvis].z());
        if (gap > o.stable_half_window) continue;
        lo = std::min(lo, d.joints[kPelvis].z());
        hi = std::max(hi, d.joints[kPelvis].z());
        ++near;
      }
      if (near < 3 || hi - lo > o.stable_range_m || c.joints[kPelvis].z() > lowest + o.low_margin_m) continue;
      ++m.settled;
      const Vec3 pelvis = c.joints[kPelvis];
      const SeatPart* seat = nullptr;
      double best = 1e9;
      for (const SeatPart& s : seats) {
        if (!over(s, pelvis, o.seat_margin_m)) continue;
        const double d = (s.center_in_world - pelvis).head<2>().norm();
        if (d < best) best = d, seat = &s;
      }
      if (!seat) continue;
      const I3dbObject& obj = *seat->object;
      const auto fit = m.seat_fraction.find(obj.label);
      const double fraction = fit == m.seat_fraction.end() ? 1.0 : fit->second;
      // The anchor on the furniture's own box (from its parts' lowest point, as the
      // fraction is): where the category's seat is for furniture standing on its floor.
      const YawBox& box = obj.box_in_world;
      const double bottom = box.bottom_z() + std::min(obj.parts_bottom_above_floor_m, 0.0);
      const Vec3 middle(box.center.x(), box.center.y(), bottom + fraction * (box.top_z() - bottom));
      // The seat's front, the side the sitter faces (HoiPrior::seat_front), and on a seat
      // of several places the place the person sits on: moved along the seat's long axis
      // under the pelvis, as far as the seat reaches (the energy's HoiPrior::anchor_for; a
      // sofa's end sitter is not an offset from its middle).
      const HumanPose pose = HumanPose::from_joints(c.joints);
      const Vec3 anchor = HoiPrior::seat_place_toward(box, HoiPrior::seat_front(box, middle, pose.yaw), pelvis);
      I3dbSitFrame s;
      s.recording = r.name;
      s.object = obj.group;
      s.category = obj.label;
      s.frame = c.frame;
      s.pelvis_above_seat_m = pelvis.z() - seat->top_z;
      s.offset_in_person_m = to_person(anchor - pelvis, pose.yaw);
      // A new visit: another object, or a gap in the kept frames of more than the window.
      if (obj.group != last_object || c.frame - last_frame > 2 * o.stable_half_window + 1) ++m.episodes;
      s.episode = m.episodes;
      last_frame = c.frame;
      last_object = obj.group;
      m.frames.push_back(s);
    }
    last_object.clear();
  }
  if (m.frames.empty()) return m;

  std::map<int, int> per_episode;
  for (const I3dbSitFrame& f : m.frames) ++per_episode[f.episode];
  double wsum = 0;
  for (I3dbSitFrame& f : m.frames) {
    f.weight = 1.0 / per_episode[f.episode];
    wsum += f.weight;
  }
  for (const I3dbSitFrame& f : m.frames) {
    m.mean_m += f.weight * f.offset_in_person_m / wsum;
    m.pelvis_above_seat_mean_m += f.weight * f.pelvis_above_seat_m / wsum;
  }
  // Episodes are the independent draws: Bessel's correction over them.
  const double e = static_cast<double>(m.episodes);
  const double bessel = e > 1 ? e / (e - 1) : 1.0;
  m.mean_m.y() = 0;  // mirrored: see the header
  Vec3 var = Vec3::Zero();
  double var_p = 0;
  for (const I3dbSitFrame& f : m.frames) {
    var += f.weight * (f.offset_in_person_m - m.mean_m).cwiseAbs2() / wsum;
    var_p += f.weight * std::pow(f.pelvis_above_seat_m - m.pelvis_above_seat_mean_m, 2) / wsum;
  }
  // The lateral mean is known (0), not estimated: no correction for it.
  m.std_m = Vec3(std::sqrt(var.x() * bessel), std::sqrt(var.y()), std::sqrt(var.z() * bessel));
  m.pelvis_above_seat_std_m = std::sqrt(var_p * bessel);
  return m;
}

}  // namespace holistic
