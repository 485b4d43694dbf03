// Pieces of the camera estimator shared by its two passes (camera_init.cc,
// camera_init_refine.cc). Not a public interface.
#pragma once

#include <vector>

#include "init/camera_init.h"

namespace holistic::camera_detail {

// The implied height of an item's top above its contact plane for a camera 1 m above
// that plane (heights scale with the camera height); NaN when the contact is not seen.
double unit_height(const HeightEvidence& e, const Mat3& K, const Mat3& cam_from_world);

// Cauchy loss with scale c: c^2/2 log(1 + e^2/c^2).
double cauchy(double e, double c);

// An item's log-height residual in spreads at camera height h, given its unit height z
// (NaN when z is); one-sided for items cut by the image top.
double height_residual(const HeightEvidence& e, double z, double h);

// Divides each weight by 1 + (n - 1) rho, n the number of items of its category (one
// entry of `category` per weight; negative: not an object, left as is), so that n items
// of one category weigh n / (1 + (n - 1) rho): what n measurements with errors of
// correlation rho are worth.
void share_category_weights(const std::vector<int>& category, double rho, std::vector<double*>* weights);

}  // namespace holistic::camera_detail
