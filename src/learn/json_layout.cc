#include "learn/json_layout.h"

#include <cstdio>
#include <cstdlib>

namespace holistic {
namespace {

using nlohmann::ordered_json;

// One line, with ", " and ": " between members.
std::string flat(const ordered_json& v) {
  if (v.is_array()) {
    std::string s = "[";
    for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + flat(v[i]);
    return s + "]";
  }
  if (v.is_object()) {
    std::string s = "{";
    bool first = true;
    for (const auto& [k, x] : v.items()) {
      s += (first ? "" : ", ") + ordered_json(k).dump() + ": " + flat(x);
      first = false;
    }
    return s + "}";
  }
  return v.dump(-1, ' ', false, ordered_json::error_handler_t::strict);
}

std::string laid_out(const ordered_json& v, int indent, int width) {
  const std::string one = flat(v);
  if (!(v.is_array() || v.is_object()) || v.empty() || static_cast<int>(one.size()) + indent <= width) return one;
  const std::string pad(indent, ' '), inner(indent + 2, ' ');
  std::string s = v.is_array() ? "[\n" : "{\n";
  bool first = true;
  if (v.is_array()) {
    for (const auto& x : v) {
      s += (first ? "" : ",\n") + inner + laid_out(x, indent + 2, width);
      first = false;
    }
  } else {
    for (const auto& [k, x] : v.items()) {
      s += (first ? "" : ",\n") + inner + ordered_json(k).dump() + ": " + laid_out(x, indent + 2, width);
      first = false;
    }
  }
  return s + "\n" + pad + (v.is_array() ? "]" : "}");
}

}  // namespace

std::string layout_json(const ordered_json& value, int width) { return laid_out(value, 0, width) + "\n"; }

double round_to(double x, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, x);
  const double r = std::strtod(buf, nullptr);
  return r == 0.0 ? 0.0 : r;  // no "-0.0"
}

std::string fixed_text(double x, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, x);
  return buf;
}

}  // namespace holistic
