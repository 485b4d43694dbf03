#include "render/mesh.h"

#include <array>
#include <cmath>
#include <map>
#include <utility>

#include <Eigen/Geometry>

namespace holistic::render {

void TriMesh::append(const TriMesh& other) {
  const auto base = static_cast<std::uint32_t>(positions.size());
  positions.insert(positions.end(), other.positions.begin(), other.positions.end());
  normals.insert(normals.end(), other.normals.begin(), other.normals.end());
  for (std::uint32_t i : other.indices) indices.push_back(base + i);
}

void LineSet::add(const Vec3& a, const Vec3& b) {
  const auto base = static_cast<std::uint32_t>(positions.size());
  positions.push_back(a);
  positions.push_back(b);
  indices.push_back(base);
  indices.push_back(base + 1);
}

TriMesh box_mesh(const YawBox& box, bool inward, bool with_top) {
  const auto c = box.corners();
  // Each face counter-clockwise seen from outside: bottom, top, then the four sides.
  std::array<std::array<int, 4>, 6> faces = {{{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                                               {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}}};
  TriMesh m;
  for (int f = 0; f < 6; ++f) {
    if (f == 1 && !with_top) continue;
    std::array<int, 4> q = faces[f];
    if (inward) std::swap(q[1], q[3]);
    Vec3 n = (c[q[1]] - c[q[0]]).cross(c[q[2]] - c[q[0]]);
    // A flat box (zero extent) still gets a valid unit normal.
    n = n.norm() > 1e-12 ? n.normalized() : Vec3(0, 0, 1);
    const auto base = static_cast<std::uint32_t>(m.positions.size());
    for (int k : q) {
      m.positions.push_back(c[k]);
      m.normals.push_back(n);
    }
    for (std::uint32_t k : {0u, 1u, 2u, 0u, 2u, 3u}) m.indices.push_back(base + k);
  }
  return m;
}

LineSet box_lines(const YawBox& box) {
  const auto c = box.corners();
  LineSet l;
  l.positions.assign(c.begin(), c.end());
  for (int i = 0; i < 4; ++i) {
    const auto a = static_cast<std::uint32_t>(i), b = static_cast<std::uint32_t>((i + 1) % 4);
    for (std::uint32_t k : {a, b, a + 4, b + 4, a, a + 4}) l.indices.push_back(k);
  }
  return l;
}

TriMesh sphere_mesh(const Vec3& centre, double radius) {
  // The unit icosahedron, then each triangle split in four with midpoints pushed out.
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Vec3> v = {{-1, t, 0}, {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                         {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  for (Vec3& p : v) p.normalize();
  const std::vector<std::array<std::uint32_t, 3>> ico = {
      {0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
      {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
      {3, 8, 9},  {4, 9, 5},  {2, 4, 11},  {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
  auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
    const auto key = std::minmax(a, b);
    auto it = mid.find(key);
    if (it != mid.end()) return it->second;
    v.push_back((v[a] + v[b]).normalized());
    const auto i = static_cast<std::uint32_t>(v.size() - 1);
    mid.emplace(key, i);
    return i;
  };
  TriMesh m;
  for (const auto& f : ico) {
    const std::uint32_t a = midpoint(f[0], f[1]), b = midpoint(f[1], f[2]), c = midpoint(f[2], f[0]);
    for (std::uint32_t k : {f[0], a, c, f[1], b, a, f[2], c, b, a, b, c}) m.indices.push_back(k);
  }
  for (const Vec3& p : v) {
    m.positions.push_back(centre + radius * p);
    m.normals.push_back(p);
  }
  return m;
}

TriMesh rod_mesh(const Vec3& a, const Vec3& b, double radius) {
  TriMesh m;
  const Vec3 axis = b - a;
  if (axis.norm() < 1e-9) return m;
  const Vec3 d = axis.normalized();
  // Any vector not along the rod gives the ring's plane.
  const Vec3 helper = std::fabs(d.z()) < 0.9 ? Vec3(0, 0, 1) : Vec3(1, 0, 0);
  const Vec3 u = d.cross(helper).normalized(), w = d.cross(u);
  constexpr int kSides = 6;
  for (int end = 0; end < 2; ++end)
    for (int k = 0; k < kSides; ++k) {
      const double ang = 2 * M_PI * k / kSides;
      const Vec3 n = std::cos(ang) * u + std::sin(ang) * w;
      m.positions.push_back((end ? b : a) + radius * n);
      m.normals.push_back(n);
    }
  for (int k = 0; k < kSides; ++k) {
    const auto i0 = static_cast<std::uint32_t>(k), i1 = static_cast<std::uint32_t>((k + 1) % kSides);
    const std::uint32_t j0 = i0 + kSides, j1 = i1 + kSides;
    for (std::uint32_t idx : {i0, i1, j1, i0, j1, j0}) m.indices.push_back(idx);
  }
  return m;
}

}  // namespace holistic::render
