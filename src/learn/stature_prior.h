// The stature prior of data/hoi_priors.json ("stature"), measured on the i3DB
// recordings' real skeletons: per recording (one person each) the median leg and trunk
// length (scene/skeleton.h) of its GT skeletons over the frames whose GT agrees with the
// detection, over the pose library template's (kReferenceLegAndTrunkM); the table's
// ratio is the mean over recordings, so that each person counts once.
//
// Why measured rather than an adult's 1.75 m: the energy and init compare a person's
// bones with the template's, and real 3D skeletons (motion capture, iMapper's fits)
// place hips and pelvis by their own conventions; i3DB's people measure 0.91-0.94 of the
// template. A size prior that disagrees with them sets where people stand, since the
// 2D likelihood cannot (scaling a person about the camera leaves the keypoints in place).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "learn/sit_prior.h"

namespace holistic {

struct StatureMeasurement {
  std::map<std::string, double> median_ratio;  // recording -> median length / template's
  std::map<std::string, int> frames;           // recording -> frames measured
  double ratio = 1.0;                          // mean of the medians, 3 decimals
};

// Throws std::runtime_error when no recording has a frame to measure.
StatureMeasurement measure_stature(const std::vector<I3dbRecording>& recordings,
                                   double max_disagreement_px = 60.0);

}  // namespace holistic
