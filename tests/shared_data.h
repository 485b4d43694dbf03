// Locating ../shared/data for real-data tests; tests call HOLISTIC_REQUIRE_SHARED() to
// skip with a message when it is absent.
#pragma once

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

namespace holistic::testing {

inline std::filesystem::path shared_dir() {
  if (const char* env = std::getenv("HOLISTIC_SHARED")) return env;
  return HOLISTIC_SHARED_DIR;
}
inline std::filesystem::path source_dir() { return HOLISTIC_SOURCE_DIR; }
inline bool have_shared() { return std::filesystem::exists(shared_dir() / "data" / "README.md"); }

}  // namespace holistic::testing

#define HOLISTIC_REQUIRE_SHARED()                                                    \
  do {                                                                               \
    if (!::holistic::testing::have_shared())                                         \
      GTEST_SKIP() << "../shared/data not found (set HOLISTIC_SHARED); skipping real-data test"; \
  } while (0)
