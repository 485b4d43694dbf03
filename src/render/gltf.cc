#include "render/gltf.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include <Eigen/Geometry>
#include <tiny_gltf.h>

#include "render/mesh.h"
#include "render/overlay.h"
#include "render/style.h"
#include "scene/skeleton.h"

namespace holistic::render {
namespace {

constexpr double kJointRadiusM = 0.035;
constexpr double kBoneRadiusM = 0.022;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;

struct MaterialSpec {
  Rgb colour;
  double alpha = 1.0;
  bool double_sided = false;
};

tinygltf::Value extras(const std::string& kind, const std::string& id = "", const std::string& label = "") {
  tinygltf::Value::Object o;
  o["kind"] = tinygltf::Value(kind);
  if (!id.empty()) o["id"] = tinygltf::Value(id);
  if (!label.empty()) o["label"] = tinygltf::Value(label);
  return tinygltf::Value(std::move(o));
}

class Builder {
 public:
  explicit Builder(const std::string& generator) {
    model_.asset.version = "2.0";
    model_.asset.generator = generator;
    model_.buffers.emplace_back();
    model_.scenes.emplace_back();
    model_.scenes[0].name = "holistic scene";
    model_.defaultScene = 0;
  }

  int node(const std::string& name, const Vec3& translation_gltf, int parent, tinygltf::Value extra = {}) {
    tinygltf::Node n;
    n.name = name;
    if (translation_gltf.squaredNorm() > 0)
      n.translation = {translation_gltf.x(), translation_gltf.y(), translation_gltf.z()};
    n.extras = std::move(extra);
    model_.nodes.push_back(std::move(n));
    const int i = static_cast<int>(model_.nodes.size() - 1);
    if (parent >= 0) model_.nodes[parent].children.push_back(i);
    else model_.scenes[0].nodes.push_back(i);
    return i;
  }
  tinygltf::Node& at(int node) { return model_.nodes[node]; }

  // A mesh from world-frame geometry placed under a node whose glTF-frame world position
  // is `origin_gltf`: vertices are stored relative to it. Either part may be empty.
  int mesh(const std::string& name, const Vec3& origin_gltf, const TriMesh& solid, const MaterialSpec& solid_mat,
           const LineSet& lines, const MaterialSpec& line_mat, bool count_in_bounds = true) {
    tinygltf::Mesh m;
    m.name = name;
    if (!solid.empty()) {
      tinygltf::Primitive p;
      p.mode = TINYGLTF_MODE_TRIANGLES;
      p.attributes["POSITION"] = positions(solid.positions, origin_gltf, count_in_bounds);
      p.attributes["NORMAL"] = normals(solid.normals);
      p.indices = indices(solid.indices);
      p.material = material(solid_mat);
      m.primitives.push_back(std::move(p));
    }
    if (!lines.indices.empty()) {
      tinygltf::Primitive p;
      p.mode = TINYGLTF_MODE_LINE;
      p.attributes["POSITION"] = positions(lines.positions, origin_gltf, count_in_bounds);
      p.indices = indices(lines.indices);
      p.material = material(line_mat);
      m.primitives.push_back(std::move(p));
    }
    model_.meshes.push_back(std::move(m));
    return static_cast<int>(model_.meshes.size() - 1);
  }

  // One sphere for every joint of every person: vertices relative to the joint node.
  int joint_mesh() {
    if (joint_mesh_ < 0)
      joint_mesh_ = mesh("joint", Vec3::Zero(), sphere_mesh(Vec3::Zero(), kJointRadiusM), {Rgb{245, 245, 245}}, {}, {},
                         false);
    return joint_mesh_;
  }
  // Bounds of an instance of a mesh written with count_in_bounds false.
  void include_in_bounds(const Vec3& lo, const Vec3& hi) {
    grow_bounds(lo);
    grow_bounds(hi);
  }

  int add_camera(const tinygltf::Camera& c) {
    model_.cameras.push_back(c);
    return static_cast<int>(model_.cameras.size() - 1);
  }

  std::string finish(GlbSummary* summary) {
    if (summary) {
      summary->nodes = static_cast<int>(model_.nodes.size());
      summary->meshes = static_cast<int>(model_.meshes.size());
      summary->min = have_bounds_ ? min_ : Vec3::Zero();
      summary->max = have_bounds_ ? max_ : Vec3::Zero();
    }
    tinygltf::TinyGLTF writer;
    std::ostringstream out;
    if (!writer.WriteGltfSceneToStream(&model_, out, false, true))
      throw std::runtime_error("cannot serialise the glTF scene");
    return out.str();
  }

 private:
  int view(const void* data, std::size_t bytes, int target) {
    auto& buf = model_.buffers[0].data;
    // Every view starts on a 4-byte boundary, as accessors of floats require.
    buf.resize((buf.size() + 3) & ~std::size_t{3}, 0);
    const std::size_t offset = buf.size();
    buf.resize(offset + bytes);
    std::memcpy(buf.data() + offset, data, bytes);
    buf.resize((buf.size() + 3) & ~std::size_t{3}, 0);
    tinygltf::BufferView v;
    v.buffer = 0;
    v.byteOffset = offset;
    v.byteLength = bytes;
    v.target = target;
    model_.bufferViews.push_back(v);
    return static_cast<int>(model_.bufferViews.size() - 1);
  }

  int accessor(int view, int component, int type, std::size_t count) {
    tinygltf::Accessor a;
    a.bufferView = view;
    a.componentType = component;
    a.type = type;
    a.count = count;
    model_.accessors.push_back(a);
    return static_cast<int>(model_.accessors.size() - 1);
  }

  int positions(const std::vector<Vec3>& world, const Vec3& origin_gltf, bool count_in_bounds) {
    std::vector<float> f;
    f.reserve(world.size() * 3);
    std::array<float, 3> lo, hi;
    lo.fill(std::numeric_limits<float>::infinity());
    hi.fill(-std::numeric_limits<float>::infinity());
    for (const Vec3& p : world) {
      const Vec3 g = gltf_from_world(p) - origin_gltf;
      for (int k = 0; k < 3; ++k) {
        const auto v = static_cast<float>(g[k]);
        f.push_back(v);
        lo[k] = std::min(lo[k], v);
        hi[k] = std::max(hi[k], v);
      }
      if (count_in_bounds) grow_bounds(g + origin_gltf);
    }
    const int a = accessor(view(f.data(), f.size() * sizeof(float), kArrayBuffer), TINYGLTF_COMPONENT_TYPE_FLOAT,
                           TINYGLTF_TYPE_VEC3, world.size());
    // The spec requires POSITION bounds; they must be the stored floats exactly.
    model_.accessors[a].minValues = {lo[0], lo[1], lo[2]};
    model_.accessors[a].maxValues = {hi[0], hi[1], hi[2]};
    return a;
  }

  int normals(const std::vector<Vec3>& world) {
    std::vector<float> f;
    f.reserve(world.size() * 3);
    for (const Vec3& n : world) {
      const Vec3 g = gltf_from_world(n).normalized();
      for (int k = 0; k < 3; ++k) f.push_back(static_cast<float>(g[k]));
    }
    return accessor(view(f.data(), f.size() * sizeof(float), kArrayBuffer), TINYGLTF_COMPONENT_TYPE_FLOAT,
                    TINYGLTF_TYPE_VEC3, world.size());
  }

  int indices(const std::vector<std::uint32_t>& idx) {
    const std::uint32_t top = idx.empty() ? 0 : *std::max_element(idx.begin(), idx.end());
    if (top < 65535) {
      std::vector<std::uint16_t> s(idx.begin(), idx.end());
      return accessor(view(s.data(), s.size() * 2, kElementArrayBuffer), TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                      TINYGLTF_TYPE_SCALAR, s.size());
    }
    return accessor(view(idx.data(), idx.size() * 4, kElementArrayBuffer), TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT,
                    TINYGLTF_TYPE_SCALAR, idx.size());
  }

  int material(const MaterialSpec& s) {
    const auto key = std::make_tuple(s.colour.r, s.colour.g, s.colour.b, static_cast<int>(s.alpha * 1000), s.double_sided);
    auto it = materials_.find(key);
    if (it != materials_.end()) return it->second;
    tinygltf::Material m;
    const auto c = s.colour.linear();
    m.name = "rgb " + std::to_string(s.colour.r) + " " + std::to_string(s.colour.g) + " " + std::to_string(s.colour.b) +
             (s.alpha < 1 ? " translucent" : "");
    m.pbrMetallicRoughness.baseColorFactor = {c[0], c[1], c[2], s.alpha};
    m.pbrMetallicRoughness.metallicFactor = 0.0;
    m.pbrMetallicRoughness.roughnessFactor = 0.85;
    if (s.alpha < 1) m.alphaMode = "BLEND";
    m.doubleSided = s.double_sided;
    model_.materials.push_back(std::move(m));
    const int i = static_cast<int>(model_.materials.size() - 1);
    materials_.emplace(key, i);
    return i;
  }

  void grow_bounds(const Vec3& p) {
    if (!have_bounds_) min_ = max_ = p;
    min_ = min_.cwiseMin(p);
    max_ = max_.cwiseMax(p);
    have_bounds_ = true;
  }

  tinygltf::Model model_;
  std::map<std::tuple<int, int, int, int, bool>, int> materials_;
  Vec3 min_ = Vec3::Zero(), max_ = Vec3::Zero();
  bool have_bounds_ = false;
  int joint_mesh_ = -1;
};

std::string object_name(const SceneObject& o) { return o.id + " " + (o.label.empty() ? "object" : o.label); }

void add_person(Builder& b, int parent, const SceneHuman& h, const Rgb& colour) {
  const Joints3 j = h.pose->joints_in_world();
  const Vec3 pelvis = gltf_from_world(j[kPelvis]);
  const std::string acts = likely_actions(h);
  const int person = b.node(h.id, pelvis, parent, extras("person", h.id, h.id + (acts.empty() ? "" : ": " + acts)));
  TriMesh bones;
  for (const Bone& bone : skeleton_bones()) bones.append(rod_mesh(j[bone.parent], j[bone.child], kBoneRadiusM));
  b.at(person).mesh = b.mesh(h.id + " bones", pelvis, bones, {colour}, {}, {});
  // Joints nest along the kinematic tree, so a DCC tool shows the skeleton's hierarchy.
  std::array<int, kNumJoints> node{};
  for (int k = 0; k < kNumJoints; ++k) {
    const int up = kJointParent[k];
    const Vec3 at = gltf_from_world(j[k]);
    const Vec3 rel = at - (up < 0 ? pelvis : gltf_from_world(j[up]));
    node[k] = b.node(h.id + " " + std::string(joint_name(k)), rel, up < 0 ? person : node[up], extras("joint", h.id));
    b.at(node[k]).mesh = b.joint_mesh();
    b.include_in_bounds(at - Vec3::Constant(kJointRadiusM), at + Vec3::Constant(kJointRadiusM));
  }
}

void add_camera(Builder& b, int parent, const Scene& scene) {
  const Camera& cam = scene.camera;
  const cv::Size size = overlay_size(scene);
  tinygltf::Camera c;
  c.type = "perspective";
  c.name = "input camera";
  c.perspective.yfov = 2.0 * std::atan(0.5 * size.height / cam.K(1, 1));
  c.perspective.aspectRatio = static_cast<double>(size.width) / size.height;
  c.perspective.znear = Camera::kNearM;
  c.perspective.zfar = 100.0;
  const int node = b.node("camera", Vec3::Zero(), parent, extras("camera", "camera", "camera"));
  b.at(node).camera = b.add_camera(c);
  // glTF cameras look down their -z with +y up; OpenCV's look down +z with +y down.
  Mat3 to_gltf;
  to_gltf << 1, 0, 0, 0, 0, 1, 0, -1, 0;
  const Mat3 r = to_gltf * cam.cam_from_world.transpose() * Eigen::Vector3d(1, -1, -1).asDiagonal();
  Eigen::Quaterniond q(r);
  q.normalize();
  b.at(node).rotation = {q.x(), q.y(), q.z(), q.w()};
  // The frustum, 0.4 m deep, in the camera node's own frame; converted back through
  // gltf_from_world's inverse because the mesh writer takes world-frame points.
  auto world_of_local = [](const Vec3& g) { return Vec3(g.x(), -g.z(), g.y()); };
  LineSet f;
  const double d = 0.4;
  std::array<Vec3, 4> corner;
  const double us[4] = {0, 1, 1, 0}, vs[4] = {0, 0, 1, 1};
  for (int k = 0; k < 4; ++k) {
    const double x = (us[k] * size.width - cam.K(0, 2)) / cam.K(0, 0), y = (vs[k] * size.height - cam.K(1, 2)) / cam.K(1, 1);
    corner[k] = world_of_local(Vec3(x * d, -y * d, -d));
  }
  for (int k = 0; k < 4; ++k) {
    f.add(Vec3::Zero(), corner[k]);
    f.add(corner[k], corner[(k + 1) % 4]);
  }
  b.at(node).mesh = b.mesh("camera frustum", Vec3::Zero(), {}, {}, f, {Rgb{30, 30, 30}}, false);
}

}  // namespace

std::string scene_to_glb(const Scene& scene, const GlbOptions& options, GlbSummary* summary) {
  Builder b(options.generator);
  const int root = b.node("holistic scene", Vec3::Zero(), -1, extras("root"));
  if (scene.layout) {
    const YawBox& room = *scene.layout;
    const Vec3 at = gltf_from_world(room.center);
    const int n = b.node("layout", at, root, extras("layout", "layout"));
    // Faces turned inwards and single-sided: from outside, the near walls vanish and the
    // far ones stay, so the room reads like a doll's house from any side.
    b.at(n).mesh = b.mesh("layout", at, box_mesh(room, true, false), {Rgb{238, 236, 230}}, box_lines(room),
                          {Rgb{90, 90, 90}});
  }
  const int objects = b.node("objects", Vec3::Zero(), root, extras("group"));
  for (const SceneObject& o : scene.objects) {
    if (!o.box3d) continue;
    const Vec3 at = gltf_from_world(o.box3d->center);
    const Rgb c = category_colour(o.category);
    const std::string caption = object_caption(o);
    const int n = b.node(object_name(o), at, objects, extras("object", o.id, caption));
    b.at(n).mesh = b.mesh(object_name(o), at, box_mesh(*o.box3d), {c, 0.35, true}, box_lines(*o.box3d), {c.scaled(0.8)});
  }
  const int people = b.node("people", Vec3::Zero(), root, extras("group"));
  for (size_t i = 0; i < scene.humans.size(); ++i)
    if (scene.humans[i].pose) add_person(b, people, scene.humans[i], human_colour(static_cast<int>(i)));
  add_camera(b, root, scene);

  LineSet hoi;
  for (const HoiRelation& e : scene.hoi) {
    const int hi = scene.find_human(e.human), oi = scene.find_object(e.object);
    if (hi < 0 || oi < 0 || !scene.humans[hi].pose || !scene.objects[oi].box3d) continue;
    const Vec3 target = scene.objects[oi].box3d->center;
    hoi.add(interaction_anchor(scene.humans[hi], e.action, target), target);
  }
  if (!hoi.indices.empty()) {
    const int n = b.node("interactions", Vec3::Zero(), root, extras("interactions"));
    b.at(n).mesh = b.mesh("interactions", Vec3::Zero(), {}, {}, hoi, {kInteractionColour});
  }

  if (options.truth) {
    const Scene& t = *options.truth;
    const int group = b.node("truth", Vec3::Zero(), root, extras("truth"));
    for (const SceneObject& o : t.objects) {
      if (!o.box3d) continue;
      const Vec3 at = gltf_from_world(o.box3d->center);
      const int n = b.node("truth " + object_name(o), at, group, extras("truth", o.id));
      b.at(n).mesh = b.mesh("truth " + object_name(o), at, {}, {}, box_lines(*o.box3d), {kTruthColour});
    }
    for (const SceneHuman& h : t.humans) {
      if (!h.pose) continue;
      const Joints3 j = h.pose->joints_in_world();
      LineSet bones;
      for (const Bone& bone : skeleton_bones()) bones.add(j[bone.parent], j[bone.child]);
      const Vec3 at = gltf_from_world(j[kPelvis]);
      const int n = b.node("truth " + h.id, at, group, extras("truth", h.id));
      b.at(n).mesh = b.mesh("truth " + h.id, at, {}, {}, bones, {kTruthColour});
    }
  }
  return b.finish(summary);
}

std::string scene_to_ply(const Scene& scene) {
  struct Part {
    TriMesh mesh;
    Rgb colour;
  };
  std::vector<Part> parts;
  if (scene.layout) parts.push_back({box_mesh(*scene.layout, true, false), Rgb{238, 236, 230}});
  for (const SceneObject& o : scene.objects)
    if (o.box3d) parts.push_back({box_mesh(*o.box3d), category_colour(o.category)});
  for (size_t i = 0; i < scene.humans.size(); ++i) {
    if (!scene.humans[i].pose) continue;
    const Joints3 j = scene.humans[i].pose->joints_in_world();
    TriMesh body;
    for (const Bone& bone : skeleton_bones()) body.append(rod_mesh(j[bone.parent], j[bone.child], kBoneRadiusM));
    for (const Vec3& p : j) body.append(sphere_mesh(p, kJointRadiusM));
    parts.push_back({body, human_colour(static_cast<int>(i))});
  }
  std::size_t nv = 0, nf = 0;
  for (const Part& p : parts) nv += p.mesh.positions.size(), nf += p.mesh.indices.size() / 3;
  std::ostringstream out;
  out << "ply\nformat ascii 1.0\ncomment holistic render: world frame of the scene document, metres, z up\n"
      << "element vertex " << nv << "\nproperty float x\nproperty float y\nproperty float z\n"
      << "property uchar red\nproperty uchar green\nproperty uchar blue\n"
      << "element face " << nf << "\nproperty list uchar int vertex_indices\nend_header\n";
  char line[128];
  for (const Part& p : parts)
    for (const Vec3& v : p.mesh.positions) {
      std::snprintf(line, sizeof line, "%.5f %.5f %.5f %d %d %d\n", v.x(), v.y(), v.z(), p.colour.r, p.colour.g,
                    p.colour.b);
      out << line;
    }
  std::size_t base = 0;
  for (const Part& p : parts) {
    for (std::size_t k = 0; k + 2 < p.mesh.indices.size(); k += 3)
      out << "3 " << base + p.mesh.indices[k] << ' ' << base + p.mesh.indices[k + 1] << ' '
          << base + p.mesh.indices[k + 2] << '\n';
    base += p.mesh.positions.size();
  }
  return out.str();
}

}  // namespace holistic::render
