// The fuzz targets' readers (fuzz/targets.h) on the inputs kept in the repository: the
// seeds of fuzz/seeds/<reader>/ and every input fuzzing found that once crashed, hung or
// tripped a sanitizer (tests/data/fuzz_regressions/<reader>/). Each must come back with a
// result or an InputError; under `make sanitize` these run with ASan and UBSan.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fuzz/targets.h"
#include "shared_data.h"

namespace holistic {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> files_in(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file()) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void replay(const fuzz::Target& t, const fs::path& file) {
  const std::string bytes = slurp(file);
  SCOPED_TRACE(std::string(t.name) + " on " + file.string());
  EXPECT_NO_THROW(t.run(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()));
}

TEST(Fuzz, EveryReaderHasSeeds) {
  for (const fuzz::Target& t : fuzz::targets())
    EXPECT_FALSE(files_in(testing::source_dir() / "fuzz/seeds" / t.name).empty()) << t.name;
}

TEST(Fuzz, SeedsAndRegressionsReplayCleanly) {
  int regressions = 0;
  for (const fuzz::Target& t : fuzz::targets()) {
    for (const fs::path& f : files_in(testing::source_dir() / "fuzz/seeds" / t.name)) replay(t, f);
    for (const fs::path& f : files_in(testing::source_dir() / "tests/data/fuzz_regressions" / t.name)) {
      replay(t, f);
      ++regressions;
    }
  }
  // The folder holds what fuzzing found; docs/reliability.md lists the findings.
  EXPECT_GT(regressions, 0);
}

// Every target on an empty input and on the tail of a valid one cut short.
TEST(Fuzz, EmptyAndTruncatedInputs) {
  for (const fuzz::Target& t : fuzz::targets()) {
    EXPECT_NO_THROW(t.run(nullptr, 0)) << t.name;
    for (const fs::path& f : files_in(testing::source_dir() / "fuzz/seeds" / t.name)) {
      const std::string bytes = slurp(f);
      for (std::size_t n = 0; n < bytes.size(); n += 7)
        EXPECT_NO_THROW(t.run(reinterpret_cast<const std::uint8_t*>(bytes.data()), n)) << t.name << " " << f << " " << n;
    }
  }
}

// The real files the fuzzers start from (../shared/data), read in place.
TEST(Fuzz, SharedDataReplaysCleanly) {
  HOLISTIC_REQUIRE_SHARED();
  const fs::path data = testing::shared_dir() / "data";
  for (const fuzz::Target& t : fuzz::targets()) {
    const std::string name = t.name;
    std::vector<fs::path> files;
    if (name == "total3d_detections" || name == "matrix_text")
      for (const char* k : {"1", "2", "3"}) {
        const auto more = files_in(data / "total3d-demo" / k);
        files.insert(files.end(), more.begin(), more.end());
      }
    if (name == "coco") files = files_in(data / "coco-keypoints");
    if (name == "sunrgbd_label") files = files_in(data / "sunrgbd-samples/label");
    if (name == "sunrgbd_calib") files = files_in(data / "sunrgbd-samples/calib");
    for (const fs::path& f : files) replay(t, f);
  }
}

}  // namespace
}  // namespace holistic
