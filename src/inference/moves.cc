#include "inference/moves.h"

#include <algorithm>
#include <cmath>

#include "geometry/trig.h"

namespace holistic {
namespace {

Vec3 along_ray(const Vec3& p) {
  const double n = p.norm();
  return n > 1e-9 ? Vec3(p / n) : Vec3(0, 1, 0);
}

}  // namespace

double crowd_factor(const Problem& problem) {
  return std::min(1.0, 10.0 / std::max(1, problem.num_objects() + problem.num_humans()));
}

NodeId draw_node(const Problem& problem, const InferOptions& o, Rng& rng) {
  const int entities = static_cast<int>(problem.movable.size());
  const double u = rng.uniform();
  const double crowd = crowd_factor(problem);
  const double p_camera = o.camera_move_probability * crowd;
  if (u < p_camera) return kCameraNode;
  if (u < p_camera + o.layout_move_probability * crowd || entities == 0) return kLayoutNode;
  return problem.movable[rng.index(entities)];
}

Move draw_dynamic(const Problem& problem, NodeId node, const InferOptions& o, double scale, Rng& rng) {
  Move m;
  m.node = node;
  const StepSizes& s = o.steps;
  if (node == kCameraNode) {
    m.dynamic = rng.uniform() < 0.5 ? Dynamic::kPitch : Dynamic::kRoll;
    m.step = s.camera_rad;
  } else if (node == kLayoutNode) {
    if (rng.uniform() < 0.7) {
      m.dynamic = Dynamic::kWall;
      m.axis = rng.index(4);
      m.step = s.wall_m;
    } else {
      m.dynamic = Dynamic::kFloor;
      m.step = s.floor_m;
    }
  } else {
    const bool object = problem.is_object_node(node);
    // Objects: 4 translations, rotate, scale, scale one axis, slide; humans: no per-axis
    // scale.
    int k = rng.index(object ? 8 : 7);
    if (!object && k == 6) k = static_cast<int>(Dynamic::kSlide);
    m.dynamic = static_cast<Dynamic>(k);
    if (k <= 3) m.step = object ? s.object_translate_m : s.human_translate_m;
    else if (k == 4) m.step = object ? s.object_rotate_rad : s.human_rotate_rad;
    else if (m.dynamic == Dynamic::kSlide) m.step = s.slide_log;
    else m.step = object ? s.object_scale_log : s.human_scale_log;
    if (m.dynamic == Dynamic::kScaleAxis) m.axis = rng.index(3);
  }
  // A random magnitude (|normal| around the scheduled step) lets the chain take both
  // small and large steps; the magnitude is shared by both directions, so it cancels in
  // the proposal ratio.
  m.step *= scale * (0.25 + std::abs(rng.normal()));
  return m;
}

Move draw_move(const Problem& problem, const InferOptions& o, double scale, Rng& rng) {
  const NodeId node = draw_node(problem, o, rng);
  return draw_dynamic(problem, node, o, scale, rng);
}

void apply_move(const Problem& problem, const Move& m, double multiple, NodeValue* out,
                const HumanShape* shape) {
  const double d = m.step * multiple;
  if (m.node == kCameraNode) {
    CameraState& c = out->camera;
    const double pitch = c.pitch_rad + (m.dynamic == Dynamic::kPitch ? d : 0.0);
    const double roll = c.roll_rad + (m.dynamic == Dynamic::kRoll ? d : 0.0);
    c.set(c.camera.K, pitch, roll);
    return;
  }
  if (m.node == kLayoutNode) {
    YawBox& L = out->box;
    if (m.dynamic == Dynamic::kFloor) {
      // The floor moves down by d (the camera rises by d); the ceiling stays.
      L.size.z() += d;
      L.center.z() -= 0.5 * d;
      return;
    }
    const int ax = m.axis / 2;
    const double sign = (m.axis % 2 == 0) ? 1.0 : -1.0;
    L.size[ax] += d;
    double c, s;
    cached_sincos(L.yaw, &s, &c);
    const Vec3 dir = ax == 0 ? Vec3(c, s, 0) : Vec3(-s, c, 0);
    L.center += 0.5 * d * sign * dir;
    return;
  }
  if (problem.is_object_node(m.node)) {
    YawBox& b = out->box;
    switch (m.dynamic) {
      case Dynamic::kTranslateX: b.center.x() += d; break;
      case Dynamic::kTranslateY: b.center.y() += d; break;
      case Dynamic::kTranslateZ: b.center.z() += d; break;
      case Dynamic::kTranslateDepth: b.center += d * along_ray(b.center); break;
      case Dynamic::kRotate: b.yaw += d; break;
      case Dynamic::kScale: b.size *= std::exp(d); break;
      case Dynamic::kScaleAxis: b.size[m.axis] *= std::exp(d); break;
      case Dynamic::kSlide: {
        const double f = std::exp(d);
        b.center *= f;
        b.size *= f;
        break;
      }
      default: break;
    }
    return;
  }
  HumanPose& p = out->human.pose;
  switch (m.dynamic) {
    case Dynamic::kTranslateX: p.pelvis_in_world.x() += d; break;
    case Dynamic::kTranslateY: p.pelvis_in_world.y() += d; break;
    case Dynamic::kTranslateZ: p.pelvis_in_world.z() += d; break;
    case Dynamic::kTranslateDepth: p.pelvis_in_world += d * along_ray(p.pelvis_in_world); break;
    case Dynamic::kRotate: p.yaw += d; break;
    case Dynamic::kScale: p.scale *= std::exp(d); break;
    case Dynamic::kSlide: {
      const double f = std::exp(d);
      p.pelvis_in_world *= f;
      p.scale *= f;
      break;
    }
    default: break;
  }
  if (shape && shape->fits(p)) out->human.place(*shape);
  else out->human.update();
}

void load_node(const SceneState& state, const Problem& problem, NodeId node, NodeValue* out) {
  if (node == kCameraNode) out->camera = state.camera;
  else if (node == kLayoutNode) out->box = state.layout;
  else if (problem.is_object_node(node)) out->box = state.objects[problem.object_index(node)];
  else out->human = state.humans[problem.human_index(node)];
}

void store_node(const NodeValue& value, const Problem& problem, NodeId node, SceneState* state) {
  if (node == kCameraNode) state->camera = value.camera;
  else if (node == kLayoutNode) state->layout = value.box;
  else if (problem.is_object_node(node)) state->objects[problem.object_index(node)] = value.box;
  else state->humans[problem.human_index(node)] = value.human;
}

}  // namespace holistic
