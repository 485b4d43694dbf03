#include "learn/stature_prior.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "scene/skeleton.h"

namespace holistic {

StatureMeasurement measure_stature(const std::vector<I3dbRecording>& recordings, double max_disagreement_px) {
  StatureMeasurement m;
  double sum = 0;
  for (const I3dbRecording& r : recordings) {
    std::vector<double> ratios;
    for (const I3dbFrame& f : r.sequence.frames)
      if (f.has_gt && f.gt_2d_median_px <= max_disagreement_px)
        ratios.push_back(leg_and_trunk_length_m(f.gt_cam) / kReferenceLegAndTrunkM);
    if (ratios.empty()) continue;
    const size_t mid = ratios.size() / 2;
    std::nth_element(ratios.begin(), ratios.begin() + mid, ratios.end());
    m.median_ratio[r.name] = ratios[mid];
    m.frames[r.name] = static_cast<int>(ratios.size());
    sum += ratios[mid];
  }
  if (m.median_ratio.empty()) throw std::runtime_error("i3DB: no GT skeleton agrees with its detection");
  m.ratio = std::round(1000.0 * sum / m.median_ratio.size()) / 1000.0;
  return m;
}

}  // namespace holistic
