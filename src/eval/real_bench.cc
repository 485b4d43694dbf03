#include "eval/real_bench.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "energy/object_2d.h"
#include "init/adapters.h"
#include "init/object_init.h"

namespace holistic {

namespace {

namespace fs = std::filesystem;

// Running mean over scenes of per-scene means.
struct SceneMean {
  double sum = 0;
  int n = 0;
  void add(const Mean& m) {
    if (m.n > 0 && std::isfinite(m.value())) sum += m.value(), ++n;
  }
  double value() const { return n > 0 ? sum / n : NAN; }
};

void summarise_route(RealRoute* route);

RealRoute run_route(const std::string& name, const std::vector<RealCase>& cases,
                    const std::function<Scene(const RealCase&, int)>& start, const InferOptions& infer,
                    const RealBenchOptions& options,
                    const std::function<void(const std::string&, int, int)>& progress) {
  RealRoute route;
  route.name = name;
  for (const RealCase& c : cases) {
    route.case_group.push_back(c.group);
    if (std::find(route.groups.begin(), route.groups.end(), c.group) == route.groups.end())
      route.groups.push_back(c.group);
  }
  BenchOptions b;
  b.infer = infer;
  b.threads = options.threads;
  b.diagnose = options.diagnose;
  b.keep_scenes = options.keep_scenes;
  route.bench = run_bench(
      static_cast<int>(cases.size()),
      [&](int k) { return BenchCase{cases[k].name, start(cases[k], k), cases[k].truth}; }, b,
      [&](int done, int total) {
        if (progress) progress(name, done, total);
      });
  summarise_route(&route);
  return route;
}

// Appends `more` (the same route at another noise seed) to `route`; summarise again after.
void append_route(RealRoute* route, RealRoute&& more) {
  for (const std::string& g : more.groups)
    if (std::find(route->groups.begin(), route->groups.end(), g) == route->groups.end()) route->groups.push_back(g);
  route->case_group.insert(route->case_group.end(), more.case_group.begin(), more.case_group.end());
  for (int v = 0; v < kNumVariants; ++v) route->bench.total[v].merge(more.bench.total[v]);
  for (SceneBench& sb : more.bench.scenes) route->bench.scenes.push_back(std::move(sb));
  route->bench.seconds += more.bench.seconds;
}

// A route's metrics (per group, then all) and energy gaps from its scenes.
void summarise_route(RealRoute* route_ptr) {
  RealRoute& route = *route_ptr;
  const size_t num_cases = route.case_group.size();
  route.metrics.clear();
  route.energy_gap.clear();
  for (size_t g = 0; g <= route.groups.size(); ++g) {
    std::array<RealMetrics, kNumVariants> m;
    for (int v = 0; v < kNumVariants; ++v) {
      std::vector<const EvalSums*> scenes;
      for (size_t k = 0; k < num_cases; ++k)
        if (g == route.groups.size() || route.case_group[k] == route.groups[g])
          scenes.push_back(&route.bench.scenes[k].sums[v]);
      m[v] = real_metrics(scenes);
    }
    route.metrics.push_back(m);
    if (!route.bench.diagnosed) continue;
    std::array<double, kNumTerms + 1> gap{};
    int n = 0;
    for (size_t k = 0; k < num_cases; ++k) {
      if (g != route.groups.size() && route.case_group[k] != route.groups[g]) continue;
      const EnergyCheck& e = route.bench.scenes[k].energy[kFullModel];
      for (int t = 0; t < kNumTerms; ++t) gap[t] += e.truth[t] - e.result[t];
      gap[kNumTerms] += e.truth_total - e.result_total;
      ++n;
    }
    for (double& x : gap) x /= std::max(n, 1);
    route.energy_gap.push_back(gap);
  }
}

// The photo's line cue for init, when the bench has a detector and the case a photo.
ImageCues image_cues(const RealBenchOptions& options, const std::string& image_path) {
  ImageCues cues;
  if (options.line_segments && !image_path.empty()) {
    cues.line_segments = options.line_segments(image_path);
    cues.line_source = "lsd";
  }
  return cues;
}

Total3dCheck check_total3d(const fs::path& dir, const RealBenchOptions& options) {
  ImportOptions o;
  o.total3d_dir = dir.string();
  const Scene obs = import_observations(o, "", nullptr);
  const ImageCues cues = image_cues(options, fs::exists(dir / "img.jpg") ? (dir / "img.jpg").string() : "");
  const RunResult r = init_and_infer(obs, options.init, options.infer, cues);
  Total3dCheck c;
  c.name = dir.filename().string();
  auto mean_iou = [](const Scene& s) {
    double sum = 0;
    int n = 0;
    for (const SceneObject& obj : s.objects) {
      if (!obj.box3d || !obj.bbox2d) continue;
      // Cut by the image as the detector's box is.
      Rect2 rect;
      if (projected_rect(*obj.box3d, s.camera, s.image->width, s.image->height, &rect))
        sum += rect_iou(rect, *obj.bbox2d);
      ++n;
    }
    return n ? sum / n : NAN;
  };
  c.iou2d_init = mean_iou(r.initial);
  c.iou2d_run = mean_iou(r.scene);
  const Scene& s = r.scene;
  const YawBox room = s.layout ? *s.layout : YawBox{};
  const CategoryTable& cats = CategoryTable::builtin();
  for (const SceneObject& obj : s.objects) {
    if (!obj.box3d) continue;
    ++c.objects;
    c.unknown_category += (obj.category >= 0 ? obj.category : cats.find(obj.label)) == cats.unknown_index();
    if (s.layout) c.outside_m3 += volume_outside(*obj.box3d, room);
    for (const SupportRelation& rel : s.support) {
      if (rel.child != obj.id) continue;
      double gap = 0;
      if (rel.parent == "wall") {
        // Distance of the box's farthest reach to the nearest wall plane.
        gap = nearest_wall(*obj.box3d, room).gap_m();
      } else {
        double under = room.bottom_z();
        if (rel.parent != "floor") under = s.objects[s.find_object(rel.parent)].box3d->top_z();
        gap = std::abs(obj.box3d->bottom_z() - under);
        c.worst_gap_m = std::max(c.worst_gap_m, gap);
      }
      c.resting += gap <= 0.05;
    }
  }
  return c;
}

std::string fmt(double v, const char* f) {
  if (!std::isfinite(v)) return "-";
  char b[32];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

nlohmann::json metrics_json(const RealMetrics& m) {
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  return {{"scenes", m.scenes},
          {"iou2d", num(m.iou2d)},
          {"iou3d", num(m.iou3d)},
          {"depth_m", num(m.depth_m)},
          {"depth_bias_m", num(m.depth_bias_m)},
          {"pose2d_px", num(m.pose2d_px)},
          {"pose3d_m", num(m.pose3d_m)},
          {"root_err_m", num(m.root_err_m)},
          {"root_depth_bias_m", num(m.root_depth_bias_m)},
          {"pitch_err_deg", num(m.pitch_err_deg)},
          {"roll_err_deg", num(m.roll_err_deg)},
          {"camera_height_err_m", num(m.camera_height_err_m)},
          {"camera_height_bias_m", num(m.camera_height_bias_m)},
          {"violation_m", num(m.violation_m)},
          {"collision_m3", num(m.collision_m3)},
          {"by_interaction", [&] {
             nlohmann::json j = nlohmann::json::object();
             for (int t = 0; t < kNumInteractions; ++t)
               if (m.type_count[t] > 0)
                 j[std::string(action_name(t))] = {
                     {"n", m.type_count[t]}, {"iou3d", num(m.type_iou3d[t])}, {"pose3d_m", num(m.type_pose3d_m[t])}};
             return j;
           }()}};
}

}  // namespace

bool RealBenchOptions::validate(std::string* error) const {
  if (data_dir.empty()) *error = "the data folder is not set";
  else if (threads < 1) *error = "threads must be at least 1";
  else if (noise_seeds < 1 || noise_seeds > 100) *error = "noise_seeds must be in [1, 100]";
  else if (!i3db.validate(error) || !noise.validate(error) || !infer.validate(error) || !init.validate(error))
    return false;
  else return true;
  return false;
}

InferOptions run_infer_options(const InferOptions& infer, const SceneInitOptions& init) {
  InferOptions o = infer;
  const InferOptions defaults;
  if (o.layout_wall_std_m == defaults.layout_wall_std_m) o.layout_wall_std_m = init.run_layout_wall_std_m;
  if (o.yaw_init_std_rad == defaults.yaw_init_std_rad) o.yaw_init_std_rad = init.run_yaw_init_std_rad;
  return o;
}

Scene initial_from_observations(const Scene& observations, const SceneInitOptions& options, const ImageCues& cues) {
  Scene s = init_scene(observations, options, cues).scene;
  std::erase_if(s.objects, [](const SceneObject& o) { return !o.box3d; });
  std::erase_if(s.humans, [](const SceneHuman& h) { return !h.pose; });
  std::erase_if(s.support, [&](const SupportRelation& r) {
    return (s.find_object(r.child) < 0 && s.find_human(r.child) < 0) ||
           (r.parent != "floor" && r.parent != "wall" && s.find_object(r.parent) < 0);
  });
  std::erase_if(s.hoi, [&](const HoiRelation& r) { return s.find_human(r.human) < 0 || s.find_object(r.object) < 0; });
  return s;
}

RealMetrics real_metrics(const std::vector<const EvalSums*>& scenes) {
  SceneMean iou2d, iou3d, depth, depth_bias, pose2d, pose3d, root, root_bias, pitch, roll, height, height_bias,
      violation, collision;
  std::array<Mean, kNumInteractions> type_iou, type_pose, type_seen;
  for (const EvalSums* s : scenes) {
    for (int t = 0; t < kNumInteractions; ++t) {
      type_iou[t].merge(s->type_iou3d[t]);
      type_pose[t].merge(s->type_pose3d_m[t]);
      type_seen[t].merge(s->type_miss[t]);  // one entry per truth interaction
    }
    const EvalSums::ObjectMeans d = s->detected();
    iou2d.add(d.iou2d);
    iou3d.add(d.iou3d);
    depth.add(d.depth_m);
    depth_bias.add(s->depth_bias_m);
    pose2d.add(s->pose2d_px);
    pose3d.add(s->pose3d_m);
    root.add(s->root_err_m);
    root_bias.add(s->root_depth_bias_m);
    pitch.add(s->pitch_err_deg);
    roll.add(s->roll_err_deg);
    height.add(s->camera_height_err_m);
    height_bias.add(s->camera_height_bias_m);
    violation.add(s->violation_m);
    collision.add(s->collision_m3);
  }
  RealMetrics m;
  m.scenes = static_cast<int>(scenes.size());
  m.iou2d = iou2d.value();
  m.iou3d = iou3d.value();
  m.depth_m = depth.value();
  m.depth_bias_m = depth_bias.value();
  m.pose2d_px = pose2d.value();
  m.pose3d_m = pose3d.value();
  m.root_err_m = root.value();
  m.root_depth_bias_m = root_bias.value();
  m.pitch_err_deg = pitch.value();
  m.roll_err_deg = roll.value();
  m.camera_height_err_m = height.value();
  m.camera_height_bias_m = height_bias.value();
  m.violation_m = violation.value();
  m.collision_m3 = collision.value();
  for (int t = 0; t < kNumInteractions; ++t) {
    m.type_count[t] = type_seen[t].n;
    if (type_iou[t].n > 0) m.type_iou3d[t] = type_iou[t].value();
    if (type_pose[t].n > 0) m.type_pose3d_m[t] = type_pose[t].value();
  }
  return m;
}

namespace {

// The routes at one noise seed; with `tag`, each case's name gains "@<seed>".
std::vector<RealRoute> seed_routes(const RealBenchOptions& options, std::uint64_t seed, bool tag,
                                   const std::function<void(const std::string&, int, int)>& progress) {
  const fs::path i3db_dir = options.data_dir / "i3db", sun_dir = options.data_dir / "sunrgbd-samples";
  auto tagged = [&](std::vector<RealCase> v) {
    if (tag)
      for (RealCase& c : v) c.name += "@" + std::to_string(seed);
    return v;
  };
  std::vector<RealCase> cases;
  if (fs::is_directory(i3db_dir))
    cases = i3db_cases(i3db_dir, options.i3db, options.noise, KeypointSource::kTruthProjected, seed);
  if (fs::is_directory(sun_dir / "label")) {
    std::vector<RealCase> sun = sunrgbd_cases(sun_dir);
    cases.insert(cases.end(), sun.begin(), sun.end());
  }
  if (cases.empty()) throw std::runtime_error(options.data_dir.string() + ": no i3db/ or sunrgbd-samples/ folder");
  cases = tagged(std::move(cases));
  std::vector<RealRoute> routes;
  const RealNoise& noise = options.noise;
  if (options.perturbed)
    routes.push_back(run_route(
        "perturbed", cases,
        [&](const RealCase& c, int k) {
          // Its own stream: the observations used seed + k.
          return perturbed_start(c.truth, c.observations, noise, seed + 1000003 + k);
        },
        options.infer, options, progress));
  if (options.observations) {
    const InferOptions run = run_infer_options(options.infer, options.init);
    auto start = [&](const RealCase& c, int) {
      const ImageCues cues = image_cues(options, c.image_path);
      if (options.camera_given) {
        Scene o = c.observations;
        o.camera.cam_from_world = c.truth.camera.cam_from_world;
        o.has_rotation = true;
        SceneInitOptions io = options.init;
        if (c.truth.layout) io.camera.known_height_m = -c.truth.layout->bottom_z();
        return initial_from_observations(o, io, cues);
      }
      return initial_from_observations(c.observations, options.init, cues);
    };
    routes.push_back(run_route("observations", cases, start, run, options, progress));
    if (fs::is_directory(i3db_dir)) {
      const std::vector<RealCase> lcr = tagged(i3db_cases(i3db_dir, options.i3db, noise, KeypointSource::kDetected, seed));
      routes.push_back(run_route("observations_lcrnet", lcr, start, run, options, progress));
    }
  }
  return routes;
}

}  // namespace

RealBenchResult run_real_bench(const RealBenchOptions& options,
                               const std::function<void(const std::string&, int, int)>& progress) {
  std::string why;
  if (!options.validate(&why)) throw std::invalid_argument(why);
  const auto t0 = std::chrono::steady_clock::now();
  RealBenchResult result;
  for (int s = 0; s < options.noise_seeds; ++s) {
    const std::uint64_t seed = options.seed + 100 * static_cast<std::uint64_t>(s);
    std::vector<RealRoute> routes = seed_routes(options, seed, options.noise_seeds > 1, progress);
    if (s == 0) {
      result.routes = std::move(routes);
      continue;
    }
    for (size_t r = 0; r < routes.size(); ++r) append_route(&result.routes[r], std::move(routes[r]));
  }
  if (options.noise_seeds > 1)
    for (RealRoute& r : result.routes) summarise_route(&r);
  const fs::path t3d = options.data_dir / "total3d-demo";
  if (options.total3d && fs::is_directory(t3d)) {
    std::vector<fs::path> dirs;
    for (const auto& e : fs::directory_iterator(t3d))
      if (e.is_directory() && fs::exists(e.path() / "detections.json")) dirs.push_back(e.path());
    std::sort(dirs.begin(), dirs.end());
    for (const fs::path& d : dirs) result.total3d.push_back(check_total3d(d, options));
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

std::string real_bench_tables(const RealBenchResult& r) {
  std::string out;
  char line[512];
  const char* names[kNumVariants] = {"start", "full model", "w/o HOI", "w/o physics"};
  for (const RealRoute& route : r.routes) {
    const bool obs = route.name != "perturbed";
    std::snprintf(line, sizeof line, "Route %s: %s\n", route.name.c_str(),
                  obs ? (route.name == "observations_lcrnet"
                             ? "init on the 2D observations (real LCR-Net keypoints), then run's inference"
                             : "init on the 2D observations (keypoints projected), then run's inference")
                      : "inference from the perturbed truth (a 3D detector's start)");
    out += line;
    out += "  group            variant      n  3D IoU  2D IoU  depth  d.bias  pose3D  pose2D  pelvis p.bias  "
           "pitch  roll  height h.bias\n";
    for (size_t g = 0; g < route.metrics.size(); ++g) {
      const std::string group = g < route.groups.size() ? route.groups[g] : "all (mean over scenes)";
      for (int v = 0; v < kNumVariants; ++v) {
        const RealMetrics& m = route.metrics[g][v];
        const char* vname = obs && v == kInitialState ? "init" : obs && v == kFullModel ? "run" : names[v];
        std::snprintf(line, sizeof line,
                      "  %-16s %-11s %3d  %6s  %6s  %5s  %6s  %6s  %6s  %6s %6s  %5s %5s  %5s %6s\n",
                      v == 0 ? group.substr(0, 16).c_str() : "", vname, m.scenes, fmt(m.iou3d, "%.3f").c_str(),
                      fmt(m.iou2d, "%.3f").c_str(), fmt(m.depth_m, "%.3f").c_str(),
                      fmt(m.depth_bias_m, "%+.3f").c_str(), fmt(m.pose3d_m, "%.3f").c_str(),
                      fmt(m.pose2d_px, "%.1f").c_str(), fmt(m.root_err_m, "%.3f").c_str(),
                      fmt(m.root_depth_bias_m, "%+.3f").c_str(), fmt(m.pitch_err_deg, "%.2f").c_str(),
                      fmt(m.roll_err_deg, "%.2f").c_str(), fmt(m.camera_height_err_m, "%.3f").c_str(),
                      fmt(m.camera_height_bias_m, "%+.3f").c_str());
        out += line;
      }
    }
    // The paper's Table 3 on these frames, over all groups.
    const auto& all = route.metrics.back();
    bool header = false;
    for (int t = 0; t < kNumInteractions; ++t) {
      if (all[kFullModel].type_count[t] == 0) continue;
      if (!header) {
        out += "  by interaction (Table 3; over the truth interactions): interacted object 3D IoU and pose 3D (m),\n"
               "  w/o HOI -> ";
        out += obs ? "run\n" : "full model\n";
        header = true;
      }
      std::snprintf(line, sizeof line, "  %-28s %3d  %6s -> %s  %6s -> %s\n", std::string(action_name(t)).c_str(),
                    all[kFullModel].type_count[t], fmt(all[kWithoutHoi].type_iou3d[t], "%.3f").c_str(),
                    fmt(all[kFullModel].type_iou3d[t], "%.3f").c_str(), fmt(all[kWithoutHoi].type_pose3d_m[t], "%.3f").c_str(),
                    fmt(all[kFullModel].type_pose3d_m[t], "%.3f").c_str());
      out += line;
    }
    if (!route.energy_gap.empty()) {
      out += "  energy at the truth minus at the result (full model; unweighted terms, weighted total):\n";
      for (size_t g = 0; g < route.energy_gap.size(); ++g) {
        std::snprintf(line, sizeof line, "  %-16s total %+8.2f |", g < route.groups.size() ? route.groups[g].c_str() : "all",
                      route.energy_gap[g][kNumTerms]);
        out += line;
        for (int t = 0; t < kNumTerms; ++t) {
          std::snprintf(line, sizeof line, " %s %+.2f", std::string(term_name(t)).c_str(), route.energy_gap[g][t]);
          out += line;
        }
        out += "\n";
      }
    }
    out += "\n";
  }
  if (!r.total3d.empty()) {
    out += "Total3D demo photos (real detections, no 3D truth), after run:\n"
           "  photo  objects  unknown  resting<=5cm  2D IoU init  2D IoU run  worst gap (m)  outside (m3)\n";
    for (const Total3dCheck& c : r.total3d) {
      std::snprintf(line, sizeof line, "  %-6s %7d  %7d  %12d  %11.3f  %10.3f  %13.3f  %12.4f\n", c.name.c_str(),
                    c.objects, c.unknown_category, c.resting, c.iou2d_init, c.iou2d_run, c.worst_gap_m, c.outside_m3);
      out += line;
    }
    out += "\n";
  }
  std::snprintf(line, sizeof line,
                "Columns: 3D/2D IoU of the detected objects; depth = |distance error| and d.bias its signed mean (m,\n"
                "positive: too far); pose 3D (m) and 2D (px); pelvis error and p.bias its signed depth error (m);\n"
                "camera pitch and roll errors (deg); camera height error and bias (m, from the floor). Means over\n"
                "scenes. %.1f s in all.\n",
                r.seconds);
  out += line;
  return out;
}

nlohmann::json real_bench_json(const RealBenchResult& r) {
  nlohmann::json j = nlohmann::json::object();
  for (const RealRoute& route : r.routes) {
    nlohmann::json groups = nlohmann::json::object();
    for (size_t g = 0; g < route.metrics.size(); ++g) {
      nlohmann::json vs = nlohmann::json::object();
      for (int v = 0; v < kNumVariants; ++v) vs[std::string(variant_name(v))] = metrics_json(route.metrics[g][v]);
      groups[g < route.groups.size() ? route.groups[g] : "all"] = vs;
    }
    j["routes"][route.name] = groups;
  }
  nlohmann::json t = nlohmann::json::array();
  for (const Total3dCheck& c : r.total3d)
    t.push_back({{"photo", c.name}, {"objects", c.objects}, {"unknown_category", c.unknown_category},
                 {"resting_within_5cm", c.resting}, {"iou2d_init", c.iou2d_init}, {"iou2d_run", c.iou2d_run},
                 {"worst_gap_m", c.worst_gap_m}, {"outside_m3", c.outside_m3}});
  j["total3d"] = t;
  j["seconds"] = r.seconds;
  return j;
}

}  // namespace holistic
