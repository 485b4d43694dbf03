#include "energy/state.h"

namespace holistic {

bool Problem::interacts(int human, int object) const {
  for (const HoiEdge& e : hoi)
    if (e.human == human && e.object == object) return true;
  return false;
}

void Problem::reset_movable() {
  movable.clear();
  for (NodeId n = kFirstObjectNode; n < num_nodes(); ++n) movable.push_back(n);
}

void CameraState::set(const Mat3& K, double pitch, double roll) {
  pitch_rad = pitch;
  roll_rad = roll;
  camera.K = K;
  camera.cam_from_world = cam_from_world_from_pitch_roll(pitch, roll);
}

}  // namespace holistic
