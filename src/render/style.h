// Colours and small drawing helpers shared by the pictures (overlay, top-down, trace) and
// the 3D export, so one category has one colour in every output.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include <opencv2/core.hpp>

#include "geometry/types.h"
#include "scene/scene.h"

namespace holistic::render {

// sRGB colour, 0..255 per channel. OpenCV wants BGR: use bgr().
struct Rgb {
  int r = 0, g = 0, b = 0;
  cv::Scalar bgr() const { return cv::Scalar(b, g, r); }
  // Components in [0, 1] (glTF material factors are linear; see linear()).
  std::array<double, 3> unit() const { return {r / 255.0, g / 255.0, b / 255.0}; }
  std::array<double, 3> linear() const;
  Rgb scaled(double f) const;        // darker (f < 1) or lighter towards white (f > 1)
};

// The colour of a category (an index into CategoryTable::builtin(), -1 for none).
// Hues are spread by the golden ratio so neighbouring indices differ clearly.
Rgb category_colour(int category);
// The colour of the i-th person.
Rgb human_colour(int index);
// Ground truth (--compare) in every view.
inline constexpr Rgb kTruthColour{40, 230, 90};
// Interaction lines.
inline constexpr Rgb kInteractionColour{255, 220, 60};
inline constexpr Rgb kLeftOutColour{175, 175, 175};  // detections that were not used

// The category's name for labels: the object's label, with '_' shown as a space.
std::string display_label(const SceneObject& object);
// The caption of an object in every view: "chair o3", or just the id when it already
// starts with the label ("chair1").
std::string object_caption(const SceneObject& object);
// "sit, use_laptop": the actions a person has with probability >= 0.5, likeliest first.
std::string likely_actions(const SceneHuman& human);

// Bones of the 17-joint skeleton as (parent, child) pairs, and which side each is on
// (-1 right, 0 centre, +1 left) so skeletons can show left from right.
struct Bone {
  int parent, child, side;
};
const std::array<Bone, 16>& skeleton_bones();

// Where a line showing an interaction starts on the person (world frame): the pelvis for
// sit and sit_at, else the wrist nearer the object's centre `target`. Needs h.pose.
Vec3 interaction_anchor(const SceneHuman& human, const std::string& action, const Vec3& target);

// Draws `text` with a filled background box whose top-left corner is near `at` (pixels),
// kept inside the image and, when `taken` is given, moved off the labels already placed
// there (it is appended to). Returns the rectangle it took.
cv::Rect draw_label(cv::Mat& image, const std::string& text, cv::Point at, const Rgb& background,
                    std::vector<cv::Rect>* taken = nullptr, double font_scale = 0.45);
// The size draw_label's box takes for `text`.
cv::Size label_size(const std::string& text, double font_scale = 0.45);
// Line helpers in sub-pixel coordinates (anti-aliased). Coordinates far outside the image
// are clipped here first so OpenCV's fixed-point maths never overflows.
void draw_line(cv::Mat& image, const Vec2& a, const Vec2& b, const cv::Scalar& colour, int thickness);
void draw_dashed_line(cv::Mat& image, const Vec2& a, const Vec2& b, const cv::Scalar& colour,
                      int thickness, double dash_px = 8.0);
void draw_arrow(cv::Mat& image, const Vec2& from, const Vec2& to, const cv::Scalar& colour, int thickness);
// image = (1 - alpha) * image + alpha * layer. `layer` starts as a copy of `image` and is
// drawn on; where nothing was drawn the two agree and the image is unchanged, so this
// gives translucent shapes without a mask.
void blend_over(cv::Mat& image, const cv::Mat& layer, double alpha);

// Fills the polygon (pixels) with `colour` at opacity alpha, blending only within its
// bounding box: the many translucent shapes of a picture cost their own area, not the
// picture's.
void fill_translucent(cv::Mat& image, const std::vector<cv::Point>& polygon, const cv::Scalar& colour, double alpha);


}  // namespace holistic::render
