// What the build-time embedding tools (embed_json.cc, category_rows.cc) share: numbers
// written so that they read back bit for bit, and a generated source written whole or
// not at all.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

namespace embed {

// The shortest text that reads back as the same double; throws naming `where` unless
// `v` is a number.
inline std::string number(const nlohmann::json& v, const std::string& where) {
  if (!v.is_number()) throw std::runtime_error(where + ": expected a number");
  const double x = v.get<double>();
  char buf[40];
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, x);
    if (std::strtod(buf, nullptr) == x) break;
  }
  return buf;
}

// Writes `text` to `out` through a temporary renamed into place, so a failed run leaves
// no half source behind; on failure prints "<tool>: cannot write ..." and returns false.
inline bool write_whole(const std::string& out, const std::string& text, const char* tool) {
  const std::string tmp = out + ".tmp";
  {
    std::ofstream o(tmp, std::ios::binary);
    o << text;
    if (!o) {
      std::cerr << tool << ": cannot write " << tmp << "\n";
      return false;
    }
  }
  if (std::rename(tmp.c_str(), out.c_str()) != 0) {
    std::cerr << tool << ": cannot write " << out << "\n";
    return false;
  }
  return true;
}

}  // namespace embed
