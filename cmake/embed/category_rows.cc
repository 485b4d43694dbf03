// Build-time tool: writes the category table (data/categories.json) as C++ rows
// (src/scene/category_rows.h), so a process builds CategoryTable::builtin() from plain
// data: decoding it as a JSON document (CBOR) took 0.5 ms of every start.
//
//   category_rows IN OUT
//
// Only the types are checked here, each error naming the JSON path; the values are
// checked at run time by the same code as CategoryTable::from_json (and
// tests/scene_test.cc compares the two tables field by field). Exits 1 with a message
// on any error; OUT is written whole or not at all.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "embed_common.h"

namespace {

using nlohmann::json;

struct Failure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

[[noreturn]] void fail(const std::string& path, const std::string& why) { throw Failure(path + ": " + why); }

std::string literal(const std::string& s) {
  std::string out = "\"";
  for (const unsigned char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += static_cast<char>(c);
    } else if (c < 0x20 || c >= 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\%03o", c);
      out += buf;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out + "\"";
}

std::string strings(const json& e, const std::string& path, const char* key, const std::string& symbol,
                    std::ostream& defs, int* count) {
  *count = 0;
  auto it = e.find(key);
  if (it == e.end()) return "nullptr";
  if (!it->is_array()) fail(path + "/" + key, "expected an array of strings");
  if (it->empty()) return "nullptr";
  defs << "const char* const " << symbol << "[] = {";
  for (size_t i = 0; i < it->size(); ++i) {
    const json& s = (*it)[i];
    if (!s.is_string()) fail(path + "/" + key + "/" + std::to_string(i), "expected a string");
    defs << (i ? ", " : "") << literal(s.get<std::string>());
  }
  defs << "};\n";
  *count = static_cast<int>(it->size());
  return symbol;
}

std::string size3(const json& e, const std::string& path, const char* key) {
  auto it = e.find(key);
  if (it == e.end()) fail(path + "/" + key, "missing required field");
  if (!it->is_array() || it->size() != 3) fail(path + "/" + key, "expected an array of 3 numbers");
  std::string out = "{";
  for (int i = 0; i < 3; ++i)
    out += (i ? ", " : "") + embed::number((*it)[i], path + "/" + key + "/" + std::to_string(i));
  return out + "}";
}

bool flag(const json& e, const std::string& path, const char* key) {
  auto it = e.find(key);
  if (it == e.end()) return false;
  if (!it->is_boolean()) fail(path + "/" + key, "expected true or false");
  return it->get<bool>();
}

std::string source(const json& doc, const std::string& in) {
  if (!doc.is_object()) fail("", "expected a JSON object");
  auto list = doc.find("categories");
  if (list == doc.end()) fail("/categories", "missing required field");
  if (!list->is_array() || list->empty()) fail("/categories", "expected a non-empty array");
  std::ostringstream defs, rows;
  for (size_t i = 0; i < list->size(); ++i) {
    const std::string path = "/categories/" + std::to_string(i), tag = std::to_string(i);
    const json& e = (*list)[i];
    if (!e.is_object()) fail(path, "expected an object");
    auto name = e.find("name");
    if (name == e.end()) fail(path + "/name", "missing required field");
    if (!name->is_string()) fail(path + "/name", "expected a string");
    int n_interactions = 0, n_aliases = 0, n_support = 0;
    const std::string interactions = strings(e, path, "interactions", "kInteractions" + tag, defs, &n_interactions);
    const std::string aliases = strings(e, path, "aliases", "kAliases" + tag, defs, &n_aliases);
    std::string support = "nullptr";
    if (auto it = e.find("support_prior"); it != e.end()) {
      if (!it->is_object()) fail(path + "/support_prior", "expected an object of parent -> probability");
      if (!it->empty()) {
        support = "kSupport" + tag;
        defs << "const SupportRow " << support << "[] = {";
        for (const auto& [parent, p] : it->items()) {
          defs << (n_support ? ", " : "") << "{" << literal(parent) << ", "
               << embed::number(p, path + "/support_prior/" + parent) << "}";
          ++n_support;
        }
        defs << "};\n";
      }
    }
    std::string seat = "1";
    if (auto it = e.find("seat_height_fraction"); it != e.end()) seat = embed::number(*it, path + "/seat_height_fraction");
    rows << "    {" << literal(name->get<std::string>()) << ", " << size3(e, path, "size_mean_m") << ", "
         << size3(e, path, "size_std_m") << ", " << (flag(e, path, "container") ? "true" : "false") << ", "
         << (flag(e, path, "small") ? "true" : "false") << ", " << seat << ", " << interactions << ", "
         << n_interactions << ", " << aliases << ", " << n_aliases << ", " << support << ", " << n_support
         << "},\n";
  }
  std::ostringstream out;
  out << "// Generated from " << in << " by cmake/embed/category_rows.cc; do not edit.\n"
      << "#include \"scene/category_rows.h\"\n\nnamespace holistic::embedded {\nnamespace {\n"
      << defs.str() << "}  // namespace\n\nconst CategoryRow kCategoryRows[] = {\n"
      << rows.str() << "};\nconst int kCategoryRowCount = " << list->size() << ";\n\n}  // namespace holistic::embedded\n";
  return out.str();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: category_rows IN OUT\n";
    return 1;
  }
  const std::string in = argv[1], out = argv[2];
  std::string text;
  try {
    std::ifstream f(in, std::ios::binary);
    if (!f) throw std::runtime_error("cannot open");
    text = source(json::parse(f), in);
  } catch (const std::exception& e) {
    std::cerr << "category_rows: " << in << ": " << e.what() << "\n";
    return 1;
  }
  if (!embed::write_whole(out, text, "category_rows")) return 1;
  return 0;
}
