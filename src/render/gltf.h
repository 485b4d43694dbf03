// scene.glb (glTF 2.0 binary) and scene.ply: the 3D scene for Blender, web viewers and
// viewer.html.
//
// glTF is y up, metres. The scene's world frame (z up, y forward) maps to it as
//   (x, y, z)_world -> (x, z, -y)_glTF,
// a rotation, so handedness is kept and the camera's heading (+y) becomes glTF's -z, the
// way a glTF camera looks. Node tree:
//   "holistic scene"
//     "layout"            floor and walls (faces turned inwards, no ceiling) + edges
//     "objects" -> one node per object with a box3d: translucent box + edges
//     "people"  -> one node per person with joints3d at the pelvis: bones mesh, and
//                  the 17 joints as nested nodes ("h1 pelvis", ...) following the
//                  kinematic tree, each a sphere
//     "camera"            a glTF perspective camera matching K and cam_from_world,
//                         with a small frustum drawn
//     "interactions"      lines from person to object (when there are any)
//     "truth"             --compare: the ground truth's boxes and bones as lines
// Nodes carry extras {"kind", "id", "label"}; three.js exposes them as userData.
#pragma once

#include <string>

#include "geometry/types.h"
#include "scene/scene.h"

namespace holistic::render {

inline Vec3 gltf_from_world(const Vec3& p) { return Vec3(p.x(), p.z(), -p.y()); }

struct GlbOptions {
  const Scene* truth = nullptr;
  std::string generator = "holistic render";
};

// What was written, for callers and tests to check a read-back against.
struct GlbSummary {
  int nodes = 0;
  int meshes = 0;
  // Bounds in the glTF frame of every mesh except the camera's frustum (metres).
  Vec3 min = Vec3::Zero(), max = Vec3::Zero();
};

// The glb's bytes. Throws std::runtime_error when tinygltf fails to serialise.
std::string scene_to_glb(const Scene& scene, const GlbOptions& options = {}, GlbSummary* summary = nullptr);

// ASCII PLY of the same solids (room, boxes, bones and joints) with per-vertex colour, in
// the world frame of the scene document (metres, z up), for MeshLab, CloudCompare, Blender.
std::string scene_to_ply(const Scene& scene);

}  // namespace holistic::render
