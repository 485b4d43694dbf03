// `holistic render`: every picture and 3D file of a scene, written into one folder.
//   overlay.png   the estimate projected onto the input image     (render/overlay.h)
//   topdown.png   the floor plan, to scale                         (render/topdown.h)
//   scene.glb     glTF 2.0 binary, y up, metres                    (render/gltf.h)
//   scene.ply     the same solids as a coloured mesh, z up         (render/gltf.h)
//   viewer.html   scene.glb in 3D in a browser, + holistic-three.js (render/viewer.h)
//   trace.png     the annealing trace, when one is given           (render/trace_plot.h)
//   lines.png     the image's lines init took the camera from,     (render/lines.h)
//                 when it found a frame in them
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "render/trace_plot.h"
#include "scene/scene.h"

namespace holistic::render {

struct RenderInputs {
  const Scene* scene = nullptr;
  cv::Mat image;                  // the input photo (8-bit BGR), or empty for a canvas
  const Scene* truth = nullptr;   // --compare
  const Trace* trace = nullptr;
  std::string title;              // names the scene in headers, e.g. its file name
  std::string trace_title;        // names the trace in trace.png's header
  bool ply = true;
};

struct OutputFile {
  std::string name;   // file name inside the output folder
  std::string bytes;
};

// Everything in memory, in the order above (viewer.html without its bundle). No I/O.
std::vector<OutputFile> render_outputs(const RenderInputs& inputs);

struct RenderRequest {
  std::string scene_path;
  std::string out_dir;
  std::string truth_path;  // empty: no comparison
  std::string trace_path;  // empty: the document's meta.trace (a path relative to it), if any
  bool ply = true;
};

struct RenderReport {
  std::vector<std::string> written;   // paths, in order
  std::vector<std::string> warnings;  // things missing that did not stop the render
};

// Reads the inputs, renders, and writes each file atomically into out_dir (created when
// missing). Throws InputError for bad input (scene, truth or trace file; all are read
// before anything is written) and std::runtime_error naming the path when writing fails.
// A photo that cannot be read, or a missing three.js bundle, are warnings.
RenderReport render_to_folder(const RenderRequest& request);

}  // namespace holistic::render
