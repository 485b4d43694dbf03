// The readers the fuzz targets drive, one function per reader, callable from a libFuzzer
// entry point (fuzz_<name>.cc) and from the regression test (tests/fuzz_test.cc) that
// replays the inputs fuzzing found. Each takes untrusted bytes; an InputError (bad input,
// reported to the user) is the expected outcome for most of them. Anything else escaping,
// a crash, a hang or a sanitizer report is a bug.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace holistic::fuzz {

using Reader = void (*)(const std::uint8_t* data, std::size_t size);

struct Target {
  const char* name;  // fuzz_<name> is the libFuzzer binary; tests/data/fuzz_regressions/<name>/
  Reader run;
};

// Scene document: parse and validate; a document that reads must write and read back.
void scene_document(const std::uint8_t* data, std::size_t size);
// The inference --config file, then validate().
void infer_config(const std::uint8_t* data, std::size_t size);
// Total3D detections.json, OpenPose JSON, COCO (results or ground truth), SUN RGB-D
// label and calib files, and the 3x3 matrix text of cam_K.txt / --intrinsics.
void total3d_detections(const std::uint8_t* data, std::size_t size);
void openpose(const std::uint8_t* data, std::size_t size);
void coco(const std::uint8_t* data, std::size_t size);
void sunrgbd_label(const std::uint8_t* data, std::size_t size);
void sunrgbd_calib(const std::uint8_t* data, std::size_t size);
void matrix_text(const std::uint8_t* data, std::size_t size);

const std::vector<Target>& targets();

}  // namespace holistic::fuzz
