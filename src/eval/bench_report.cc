// The benchmark's tables (bench.h), laid out like the paper's Tables 1-3.
#include <cmath>
#include <cstdio>
#include <string>

#include "eval/bench.h"

namespace holistic {
namespace {

std::string fmt(const char* format, double v) {
  if (std::isnan(v)) return "-";
  char b[32];
  std::snprintf(b, sizeof b, format, v);
  return b;
}

// Which energy comparison a scene falls in, for the diagnosis.
struct EnergySummary {
  int truth_lower = 0, truth_higher = 0;
  TermValues mean_gap{};  // mean over scenes of (truth - result), unweighted
  double mean_total_gap = 0;
};

EnergySummary energy_summary(const BenchResult& r, int v) {
  EnergySummary e;
  const int n = static_cast<int>(r.scenes.size());
  for (const SceneBench& s : r.scenes) {
    const EnergyCheck& c = s.energy[v];
    (c.truth_total < c.result_total ? e.truth_lower : e.truth_higher)++;
    for (int t = 0; t < kNumTerms; ++t) e.mean_gap[t] += (c.truth[t] - c.result[t]) / std::max(n, 1);
    e.mean_total_gap += (c.truth_total - c.result_total) / std::max(n, 1);
  }
  return e;
}

}  // namespace

std::string bench_tables(const BenchResult& r) {
  std::string out;
  char line[320];
  const EvalSums& init = r.total[kInitialState];
  const EvalSums& full = r.total[kFullModel];
  const EvalSums& no_hoi = r.total[kWithoutHoi];
  const EvalSums& no_phy = r.total[kWithoutPhysics];
  out += "Table 1. 3D scene reconstruction (" + std::to_string(init.scenes) + " scenes, " +
         std::to_string(init.truth_objects) + " truth objects; initial state vs full model)\n";
  out += "                      2D IoU (%)   3D IoU (%)   Depth (m)   matched\n";
  auto table1_row = [&](const char* name, const Mean& iou2d, const Mean& iou3d, const Mean& depth) {
    std::snprintf(line, sizeof line, "  %-18s %10s   %10s   %9s   %7ld\n", name, fmt("%.1f", 100 * iou2d.value()).c_str(),
                  fmt("%.1f", 100 * iou3d.value()).c_str(), fmt("%.3f", depth.value()).c_str(), iou3d.n);
    out += line;
  };
  // Detected objects only: the set both states hold, so the rows compare like with like.
  for (auto [name, s] : {std::pair{"initial state", &init}, {"full model", &full}}) {
    const EvalSums::ObjectMeans d = s->detected();
    table1_row(name, d.iou2d, d.iou3d, d.depth_m);
  }
  if (full.top_down_iou3d.n > 0) {
    table1_row("+ top-down found", full.top_down_iou2d, full.top_down_iou3d, full.top_down_depth_m);
    out += "  (rows 1-2: the detected objects; row 3: objects the detector missed that inference\n"
           "  sampled top-down, matched to a truth object, which the initial state does not have)\n";
  }
  std::snprintf(line, sizeof line, "\nTable 2. Global 3D pose estimation (%ld people; initial state vs full model)\n",
                init.pose3d_m.n);
  out += line;
  out += "                        2D (px)       3D (m)\n";
  for (auto [name, s] : {std::pair{"initial state", &init}, {"full model", &full}}) {
    std::snprintf(line, sizeof line, "  %-18s %10s   %10s\n", name, fmt("%.2f", s->pose2d_px.value()).c_str(),
                  fmt("%.3f", s->pose3d_m.value()).c_str());
    out += line;
  }
  out += "\nTable 3. Interactions: w/o HOI vs full model (object 3D IoU %, pose 3D error m, miss-detection rate %)\n";
  out += "  HOI type        n  |  w/o HOI: Object    Pose      MR  |  Full: Object    Pose      MR\n";
  auto row = [&](const char* name, long n, const Mean& a_iou, const Mean& a_pose, const Mean& a_miss,
                 const Mean& b_iou, const Mean& b_pose, const Mean& b_miss) {
    std::snprintf(line, sizeof line, "  %-12s %4ld  |  %15s %7s %7s  |  %12s %7s %7s\n", name, n,
                  fmt("%.1f", 100 * a_iou.value()).c_str(), fmt("%.3f", a_pose.value()).c_str(),
                  fmt("%.1f", 100 * a_miss.value()).c_str(), fmt("%.1f", 100 * b_iou.value()).c_str(),
                  fmt("%.3f", b_pose.value()).c_str(), fmt("%.1f", 100 * b_miss.value()).c_str());
    out += line;
  };
  Mean ai, ap, bi, bp;
  for (int t = 0; t < kNumInteractions; ++t) {
    if (full.type_miss[t].n == 0) continue;
    row(std::string(action_name(t)).c_str(), full.type_miss[t].n, no_hoi.type_iou3d[t], no_hoi.type_pose3d_m[t],
        no_hoi.type_miss[t], full.type_iou3d[t], full.type_pose3d_m[t], full.type_miss[t]);
    ai.merge(no_hoi.type_iou3d[t]);
    ap.merge(no_hoi.type_pose3d_m[t]);
    bi.merge(full.type_iou3d[t]);
    bp.merge(full.type_pose3d_m[t]);
  }
  row("all", full.miss.n, ai, ap, no_hoi.miss, bi, bp, full.miss);
  out += "  (Object: mean over the interacted objects found; MR: share of interacted objects not found.)\n";

  out += "\nPhysics: w/o physics vs full model\n";
  out += "                      violation (m)   collision (m3/scene)   3D IoU (%)\n";
  for (auto [name, s] : {std::pair{"initial state", &init}, {"w/o physics", &no_phy}, {"full model", &full}}) {
    std::snprintf(line, sizeof line, "  %-18s %13s   %20s   %10s\n", name, fmt("%.4f", s->violation_m.value()).c_str(),
                  fmt("%.4f", s->collision_m3.value()).c_str(), fmt("%.1f", 100 * s->iou3d.value()).c_str());
    out += line;
  }
  out += "\nLayout and camera (not in the paper's tables)\n";
  out += "                      Layout IoU (%)   Pitch error (deg)   Roll error (deg)\n";
  for (auto [name, s] : {std::pair{"initial state", &init}, {"full model", &full}}) {
    std::snprintf(line, sizeof line, "  %-18s %14s   %17s   %16s\n", name, fmt("%.1f", 100 * s->layout_iou.value()).c_str(),
                  fmt("%.2f", s->pitch_err_deg.value()).c_str(), fmt("%.2f", s->roll_err_deg.value()).c_str());
    out += line;
  }
  if (r.diagnosed) {
    out += "\nEnergy at the truth vs at the result (scenes where the truth is lower: the sampler fell short;\n"
           "higher: the model prefers the result). Mean (truth - result) per unweighted term:\n";
    for (int v = kFullModel; v < kNumVariants; ++v) {
      const EnergySummary e = energy_summary(r, v);
      std::snprintf(line, sizeof line, "  %-12s truth lower in %3d, higher in %3d scenes; total %+8.3f |", 
                    std::string(variant_name(v)).c_str(), e.truth_lower, e.truth_higher, e.mean_total_gap);
      out += line;
      for (int t = 0; t < kNumTerms; ++t) {
        std::snprintf(line, sizeof line, " %s %+.3f", std::string(term_name(t)).c_str(), e.mean_gap[t]);
        out += line;
      }
      out += "\n";
    }
  }
  const int n = init.scenes;
  std::snprintf(line, sizeof line, "\n%d scenes in %.1f s on %d thread(s): %.2f scenes/s (3 inference runs per scene)\n",
                n, r.seconds, r.threads, r.seconds > 0 ? n / r.seconds : 0.0);
  out += line;
  return out;
}

nlohmann::json bench_json(const BenchResult& r) {
  nlohmann::json out;
  nlohmann::json variants;
  for (int v = 0; v < kNumVariants; ++v) {
    nlohmann::json j = summary_json(r.total[v]);
    nlohmann::json types;
    for (int t = 0; t < kNumInteractions; ++t) {
      const EvalSums& s = r.total[v];
      if (s.type_miss[t].n == 0) continue;
      auto num = [](const Mean& m) { return std::isnan(m.value()) ? nlohmann::json() : nlohmann::json(m.value()); };
      types[std::string(action_name(t))] = {{"n", s.type_miss[t].n}, {"iou3d", num(s.type_iou3d[t])},
                                            {"pose3d_m", num(s.type_pose3d_m[t])}, {"miss_rate", num(s.type_miss[t])}};
    }
    j["per_interaction"] = types;
    variants[std::string(variant_name(v))] = j;
  }
  out["variants"] = variants;
  out["scenes"] = r.total[kInitialState].scenes;
  out["seconds"] = r.seconds;
  out["threads"] = r.threads;
  out["scenes_per_second"] = r.seconds > 0 ? r.total[kInitialState].scenes / r.seconds : 0.0;
  if (r.diagnosed) {
    nlohmann::json d;
    for (int v = kFullModel; v < kNumVariants; ++v) {
      const EnergySummary e = energy_summary(r, v);
      nlohmann::json gap;
      for (int t = 0; t < kNumTerms; ++t) gap[std::string(term_name(t))] = e.mean_gap[t];
      d[std::string(variant_name(v))] = {{"truth_lower", e.truth_lower}, {"truth_higher", e.truth_higher},
                                         {"mean_total_gap", e.mean_total_gap}, {"mean_term_gap", gap}};
    }
    out["energy_check"] = d;
  }
  return out;
}

}  // namespace holistic
