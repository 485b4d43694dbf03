// The sit interaction prior and the seat heights of data/hoi_priors.json and
// data/categories.json, measured on the i3DB recordings' real skeletons and furniture
// (learn/i3db.h, learn/i3db_scene.h), in the world frame of estimate_i3db_floor (z up,
// metres, the floor fitted to the walking frames' ankles).
//
// Seat heights: for every object with a part named "*seat*", the height of that part's
// top face above the ankle floor over the amodal box's height (the box runs from that
// floor to the top of its highest part); per category the mean over its objects.
//
// Sit offsets: the frames labelled "sitting" whose GT skeleton agrees with the LCR-Net
// detection, kept when the pelvis is settled and low (sitting down and getting up are
// left out: its height varies by at most `stable_range_m` over the agreeing sitting
// frames within `stable_half_window` frames, at least three of them, and is within
// `low_margin_m` of the lowest among those within `low_half_window`) and above a seat
// part (inside its footprint grown by `seat_margin_m`, the part's top below the pelvis). Measured per frame: the
// pelvis's height above the seat part's top, and the sit prior's offset, anchor minus
// pelvis in the person frame (+x forward, +y left, +z up), the anchor being the one the
// energy uses (energy/hoi_prior.h, anchor "seat": the object box's centre at bottom +
// category seat_height_fraction x height). A seat visit (an episode: consecutive kept
// frames on one object) counts once: frames are weighted 1 / frames in their episode.
// Seats are left-right symmetric, so the lateral (y) mean is 0 and its spread the root
// mean square of the measured y: one sits at either end of a sofa.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "geometry/types.h"
#include "learn/i3db.h"
#include "learn/i3db_scene.h"

namespace holistic {

struct SitPriorOptions {
  double max_disagreement_px = 60.0;
  int stable_half_window = 2;
  double stable_range_m = 0.03;
  int low_half_window = 10;
  double low_margin_m = 0.05;
  double seat_margin_m = 0.05;
  // The smallest standard deviation written per axis (metres): a handful of seat visits
  // can show almost no spread along an axis that real sitters do vary along.
  double min_std_m = 0.03;
  // The measurement is combined with a hand-set prior as that prior's weight in seat
  // visits: a handful of visits (four in ../shared/data, two of them on one long couch)
  // cannot fix where on a seat people sit, nor how far that varies. The hand-set prior is
  // anthropometric, about the seat's front (HoiPrior::Anchor::kSeatFront): an adult's
  // buttock-to-knee-back length is about 0.49 m (0.43-0.55 m, 5th-95th percentile), the
  // hip joint some 0.12 m ahead of the buttock, and a seat's front a few centimetres
  // short of the knee's back, so the pelvis sits about 0.30 m behind the front, give or
  // take 0.10 m of sitting forward or back; the pelvis 0.10 m above the seat (holistic
  // 0.1's figure; spreads 0.10 and 0.077 m as there).
  Vec3 hand_mean_m = Vec3(0.30, 0.0, -0.10);
  Vec3 hand_std_m = Vec3(0.10, 0.10, 0.077);
  double hand_visits = 4.0;
  bool validate(std::string* error) const;
};

struct I3dbRecording {
  std::string name;  // Scene04, ...
  I3dbSequence sequence;
  I3dbFloor floor;
  std::vector<I3dbObject> objects;
};

struct I3dbSeatHeight {
  std::string recording, object, category;
  double seat_top_above_floor_m = 0, box_height_m = 0, fraction = 0;
};

struct I3dbSitFrame {
  std::string recording, object, category;
  int frame = 0, episode = 0;
  double weight = 1;                 // 1 / frames of its episode
  double pelvis_above_seat_m = 0;    // above the seat part's top face
  Vec3 offset_in_person_m = Vec3::Zero();
};

struct SitMeasurement {
  std::vector<I3dbSeatHeight> seats;
  std::map<std::string, double> seat_fraction;  // category -> mean fraction (3 decimals)
  std::map<std::string, int> seat_objects;      // category -> objects measured
  std::vector<I3dbSitFrame> frames;
  int labelled = 0, agreeing = 0, settled = 0, episodes = 0;
  // Episode-weighted statistics of the kept frames.
  Vec3 mean_m = Vec3::Zero();
  Vec3 std_m = Vec3::Zero();        // measured, before min_std_m
  double pelvis_above_seat_mean_m = 0, pelvis_above_seat_std_m = 0;
};

// Loads <dir> (an i3DB recording folder) with its floor and furniture.
I3dbRecording load_i3db_recording(const std::string& dir);

SitMeasurement measure_sitting(const std::vector<I3dbRecording>& recordings, const SitPriorOptions& options);

}  // namespace holistic
