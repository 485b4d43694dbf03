// Triangle meshes and line sets of the scene's parts (boxes, the room, joints, bones) in
// the world frame (metres, z up), shared by the glb and ply writers.
#pragma once

#include <cstdint>
#include <vector>

#include "geometry/box.h"
#include "geometry/types.h"

namespace holistic::render {

struct TriMesh {
  std::vector<Vec3> positions;
  std::vector<Vec3> normals;          // unit, one per position
  std::vector<std::uint32_t> indices;  // triangles, counter-clockwise seen from the front
  void append(const TriMesh& other);
  bool empty() const { return indices.empty(); }
};

struct LineSet {
  std::vector<Vec3> positions;
  std::vector<std::uint32_t> indices;  // pairs
  void add(const Vec3& a, const Vec3& b);
};

// The box's six faces, flat shaded (24 vertices). `inward` turns the faces to look into
// the box (a room seen from inside); `with_top` false leaves the top face out (no
// ceiling, so the room can be seen into from above).
TriMesh box_mesh(const YawBox& box, bool inward = false, bool with_top = true);
// The box's 12 edges.
LineSet box_lines(const YawBox& box);
// A smooth sphere (an icosahedron subdivided once) about `centre`.
TriMesh sphere_mesh(const Vec3& centre, double radius);
// A six-sided rod from a to b (a bone); empty when a and b coincide.
TriMesh rod_mesh(const Vec3& a, const Vec3& b, double radius);

}  // namespace holistic::render
