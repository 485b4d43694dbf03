// The camera's pitch and roll and the room's yaw from straight lines in the image: the
// room's edges, door frames, furniture legs and table tops run along three orthogonal
// directions (the Manhattan frame), one of them gravity. Each image segment and the
// camera centre span a plane (its interpretation plane); a segment belongs to a
// direction when that direction lies in its plane, so the vanishing point of the
// direction lies on the segment's line.
//
// Search: the vertical direction over a grid of pitch and roll, scored by the
// near-vertical segments alone (within `vertical_image_angle` of the image's vertical,
// which keeps the many horizontal edges from posing as verticals when the camera looks
// steeply down); from the best few peaks, the room yaw that the other segments agree on
// as an orthogonal pair; then all three together by a shrinking pattern search with a
// tightening tolerance. No line detector here: segments come from the image module
// (OpenCV's LSD, apps/holistic/image_module.h) or from the user.
//
// Frames and units: pixels for segments; the scene format's world frame (z up, the
// camera at the origin heading along +y); pitch positive looks up and roll as
// geometry/camera.h defines them; yaw of the room's first axis about world z; radians.
#pragma once

#include <string>
#include <vector>

#include "geometry/types.h"

namespace holistic {

struct LineSegment {
  Vec2 a_px = Vec2::Zero(), b_px = Vec2::Zero();
};

struct ManhattanOptions {
  // Segments shorter than this fraction of the image diagonal are left out (short ones
  // are mostly texture), and at most max_segments of the longest are used.
  double min_length_fraction = 0.03;
  int max_segments = 2000;
  // A segment votes for the vertical only when its image direction is within this of
  // the image's vertical, and for the horizontal directions only otherwise.
  double vertical_image_angle_rad = 35.0 * M_PI / 180.0;
  // Search range of the vertical (the camera's pitch and roll) and its grid step.
  double pitch_min_rad = -50.0 * M_PI / 180.0;
  double pitch_max_rad = 30.0 * M_PI / 180.0;
  double roll_max_rad = 25.0 * M_PI / 180.0;
  double grid_step_rad = 0.5 * M_PI / 180.0;
  int peaks = 6;  // vertical hypotheses carried to the yaw search
  // Angular tolerance (the direction's angle to a segment's plane) of the search, and
  // of the final, tighter refinement.
  double tolerance_rad = 1.5 * M_PI / 180.0;
  double final_tolerance_rad = 0.6 * M_PI / 180.0;
  // Found only with at least this many segments on the vertical and on the horizontal
  // directions together.
  int min_vertical_inliers = 3;
  int min_horizontal_inliers = 4;
  // Spread of the estimate as evidence (init's camera priors): measured on the SUN
  // RGB-D samples against their gravity (docs/photo.md) and rounded up.
  double angle_std_rad = 2.0 * M_PI / 180.0;

  bool validate(std::string* error) const;
};

struct ManhattanFrame {
  bool found = false;
  std::string why;  // when not found
  double pitch_rad = 0.0, roll_rad = 0.0;
  double room_yaw_rad = 0.0;  // in [-pi/4, pi/4): the room's axes are this and +pi/2
  int segments_used = 0;
  int vertical_inliers = 0;
  int horizontal_inliers[2] = {0, 0};  // along room_yaw and room_yaw + pi/2
  // Per input segment: -1 none (or left out), 0 vertical, 1 and 2 the horizontal axes.
  std::vector<int> assignment;
};

// Deterministic. K in pixels; image size for the length threshold.
ManhattanFrame estimate_manhattan_frame(const std::vector<LineSegment>& segments, const Mat3& K,
                                        int image_width, int image_height,
                                        const ManhattanOptions& options = {});

}  // namespace holistic
