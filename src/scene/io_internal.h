// Internals shared by the scene reader and writer (io_json.cc, io_read.cc, io_write.cc).
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace holistic::io_detail {

// Limits on input: deeper nesting or larger files than any scene needs are refused
// before they can exhaust the stack or memory.
constexpr std::size_t kMaxDepth = 64;
constexpr std::size_t kMaxBytes = std::size_t{256} << 20;  // 256 MiB

// "/objects" + 3 -> "/objects/3"; keys are escaped as RFC 6901 JSON pointers.
std::string path_join(const std::string& path, std::string_view key);
std::string path_join(const std::string& path, std::size_t index);
inline std::string path_join(const std::string& path, int index) {
  return path_join(path, static_cast<std::size_t>(index));
}

// An array the parser refuses to grow past max_size elements, e.g. {"/objects", 500,
// "objects"}: the error names the path and says "more than 500 objects".
struct ArrayLimit {
  std::string path;
  std::size_t max_size;
  std::string what;
};

// Parses JSON text, throwing InputError with line and column for syntax errors, and
// with the JSON path for numbers too large for a double, duplicate keys, nesting
// deeper than kMaxDepth and arrays longer than their limit.
nlohmann::json parse_json_text(const std::string& text, const std::string& file,
                               const std::vector<ArrayLimit>& limits = {});
// The same from a file, parsed as it is read (an input refused early is not read to its
// end); the file's name in messages, file-level problems as read_input_file's.
nlohmann::json parse_json_file(const std::string& path, const std::vector<ArrayLimit>& limits = {});

// A number for messages: up to 10 significant digits, no trailing zeros.
std::string format_number(double value);

}  // namespace holistic::io_detail
