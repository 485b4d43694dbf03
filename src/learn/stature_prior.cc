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
    int frames = 0;
    const double median_m = i3db_median_leg_and_trunk_m(r.sequence, max_disagreement_px, &frames);
    if (frames == 0) continue;
    const double ratio = median_m / kReferenceLegAndTrunkM;
    m.median_ratio[r.name] = ratio;
    m.frames[r.name] = frames;
    sum += ratio;
  }
  if (m.median_ratio.empty()) throw std::runtime_error("i3DB: no GT skeleton agrees with its detection");
  m.ratio = std::round(1000.0 * sum / m.median_ratio.size()) / 1000.0;
  return m;
}

}  // namespace holistic
