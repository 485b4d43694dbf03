#include "geometry/types.h"

#include <algorithm>

namespace holistic {

double rect_iou(const Rect2& a, const Rect2& b) {
  if (!a.valid() || !b.valid()) return 0.0;
  const double iw = std::min(a.x2, b.x2) - std::max(a.x1, b.x1);
  const double ih = std::min(a.y2, b.y2) - std::max(a.y1, b.y1);
  if (iw <= 0.0 || ih <= 0.0) return 0.0;
  const double inter = iw * ih;
  const double uni = a.area() + b.area() - inter;
  return uni > 0.0 ? std::clamp(inter / uni, 0.0, 1.0) : 0.0;
}

double rect_giou(const Rect2& a, const Rect2& b) {
  if (!a.valid() || !b.valid()) return -1.0;
  const double iw = std::max(0.0, std::min(a.x2, b.x2) - std::max(a.x1, b.x1));
  const double ih = std::max(0.0, std::min(a.y2, b.y2) - std::max(a.y1, b.y1));
  const double inter = iw * ih;
  const double uni = a.area() + b.area() - inter;
  const double hull = (std::max(a.x2, b.x2) - std::min(a.x1, b.x1)) * (std::max(a.y2, b.y2) - std::min(a.y1, b.y1));
  if (!(uni > 0.0) || !(hull > 0.0)) return -1.0;
  return std::clamp(inter / uni - (hull - uni) / hull, -1.0, 1.0);
}

}  // namespace holistic
