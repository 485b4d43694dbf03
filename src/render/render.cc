#include "render/render.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "render/image_io.h"

#include "render/gltf.h"
#include "render/lines.h"
#include "render/overlay.h"
#include "render/style.h"
#include "render/topdown.h"
#include "render/viewer.h"
#include "scene/io.h"

namespace holistic::render {
namespace fs = std::filesystem;
namespace {

bool read_bytes(const std::string& path, std::string* out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream s;
  s << in.rdbuf();
  *out = s.str();
  return static_cast<bool>(in) || in.eof();
}

}  // namespace

std::vector<OutputFile> render_outputs(const RenderInputs& in) {
  const Scene& scene = *in.scene;
  std::vector<OutputFile> out;
  OverlayOptions ov;
  ov.truth = in.truth;
  out.push_back({"overlay.png", encode_png(render_overlay(scene, in.image, ov))});
  TopdownOptions td;
  td.truth = in.truth;
  td.title = in.title;
  out.push_back({"topdown.png", encode_png(render_topdown(scene, td).image)});
  GlbOptions go;
  go.truth = in.truth;
  out.push_back({"scene.glb", scene_to_glb(scene, go)});
  if (in.ply) out.push_back({"scene.ply", scene_to_ply(scene)});
  out.push_back({"viewer.html", viewer_html(out[2].bytes, in.title.empty() ? "scene" : in.title)});
  if (in.trace) out.push_back({"trace.png", encode_png(render_trace(*in.trace, in.trace_title))});
  if (const std::optional<cv::Mat> lines = render_lines(scene, in.image)) out.push_back({"lines.png", encode_png(*lines)});
  return out;
}

RenderReport render_to_folder(const RenderRequest& req) {
  RenderReport report;
  // Every input is read and checked before the first byte is written.
  const Scene scene = read_scene_file(req.scene_path);
  const fs::path doc_dir = fs::path(req.scene_path).parent_path();
  Scene truth;
  if (!req.truth_path.empty()) truth = read_scene_file(req.truth_path);

  std::string trace_path = req.trace_path;
  bool trace_from_meta = false;
  if (trace_path.empty() && scene.meta.is_object() && scene.meta.contains("trace") && scene.meta["trace"].is_string()) {
    trace_path = (doc_dir / scene.meta["trace"].get<std::string>()).string();
    trace_from_meta = true;
  }
  Trace trace;
  bool have_trace = false;
  if (!trace_path.empty()) {
    std::string text;
    if (read_bytes(trace_path, &text)) {
      trace = parse_trace_csv(text, trace_path);
      have_trace = true;
    } else if (trace_from_meta) {
      report.warnings.push_back(trace_path + ": cannot read the trace named in /meta/trace; no trace.png");
    } else {
      throw InputError(trace_path, "", "cannot open the trace file");
    }
  }

  cv::Mat image;
  if (scene.image && !scene.image->path.empty()) {
    const std::string path = (doc_dir / scene.image->path).string();
    image = read_image_bgr(path);
    if (image.empty())
      report.warnings.push_back(path + ": cannot read the image named in /image/path; drawing on a blank canvas");
    else if (image.cols != scene.image->width || image.rows != scene.image->height)
      report.warnings.push_back(path + ": the image is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                                " but /image says " + std::to_string(scene.image->width) + "x" +
                                std::to_string(scene.image->height) + "; scaled to fit");
  }

  RenderInputs in;
  in.scene = &scene;
  in.image = image;
  in.truth = req.truth_path.empty() ? nullptr : &truth;
  in.trace = have_trace ? &trace : nullptr;
  in.title = fs::path(req.scene_path).filename().string();
  in.trace_title = have_trace ? fs::path(trace_path).filename().string() : "";
  if (in.truth) in.title += " vs " + fs::path(req.truth_path).filename().string();
  in.ply = req.ply;
  const std::vector<OutputFile> files = render_outputs(in);

  std::string bundle;
  const std::string bundle_path = find_three_bundle();
  if (bundle_path.empty() || !read_bytes(bundle_path, &bundle))
    report.warnings.push_back(std::string(kThreeBundleName) +
                              " not found (run scripts/install-web-deps): viewer.html will say so instead of "
                              "showing the scene");

  std::error_code ec;
  fs::create_directories(req.out_dir, ec);
  if (!fs::is_directory(req.out_dir))
    throw std::runtime_error("cannot write " + req.out_dir + ": not a folder" + (ec ? ": " + ec.message() : ""));
  for (const OutputFile& f : files) {
    const std::string path = (fs::path(req.out_dir) / f.name).string();
    write_text_atomic(path, f.bytes);
    report.written.push_back(path);
  }
  if (!bundle.empty()) {
    const std::string path = (fs::path(req.out_dir) / kThreeBundleName).string();
    write_text_atomic(path, bundle);
    report.written.push_back(path);
  }
  return report;
}

}  // namespace holistic::render
