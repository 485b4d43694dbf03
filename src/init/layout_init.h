// Step 3 of `holistic init`: the room, one box whose bottom face is the floor (paper
// section 5, after Huang et al. 2018). It turns with the furniture's dominant direction
// (rooms are Manhattan: beds, desks and shelves stand square to the walls), contains the
// camera, every object and every person with a margin, contains the floor the camera sees
// at the bottom corners of the image, and is at least as large as the room-size prior
// asks. Wall-supported objects touch their wall.
//
// Frames and units: the scene format's world frame (metres, radians).
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "geometry/box.h"
#include "scene/scene.h"

namespace holistic {

struct LayoutInitOptions {
  double margin_m = 0.3;             // between the outermost content and a wall
  double min_side_m = 3.0;           // room-size prior: no side shorter than this
  double height_m = 2.8;             // prior floor-to-ceiling height
  double ceiling_clearance_m = 0.2;  // above the tallest content and the camera
  double behind_camera_m = 0.5;      // the wall behind the camera is at least this far
  double max_view_floor_m = 8.0;     // floor seen at the image's bottom corners counts
                                     // when it is nearer than this
  // Turn the room to the furniture only when their directions (modulo 90 degrees) agree
  // at least this much (resultant length in [0, 1]); else the room faces the camera.
  double min_alignment = 0.3;
  // The room direction when known (the image's Manhattan frame): used as it is. NaN: none.
  double room_yaw_rad = NAN;

  bool validate(std::string* error) const;
};

struct LayoutInitReport {
  bool given = false;       // the input had a layout; it was kept
  double yaw_rad = 0.0;
  double alignment = 0.0;   // resultant length of the furniture's directions
  int wall_objects = 0;     // objects the walls were brought to
};

// The room for a scene whose objects and people are placed, the floor at floor_z (m).
// `wall_supported` lists the indices of objects hung on a wall.
YawBox init_layout(const Scene& scene, double floor_z, const std::vector<int>& wall_supported,
                   const LayoutInitOptions& options, LayoutInitReport* report);

}  // namespace holistic
