// Build-time tool: compiles a shipped JSON table into the library as CBOR, so a process
// reads the table without lexing its text (the category table's 37 kB of text took
// 0.5 ms of every start; binary numbers need no strtod).
//
//   embed_json IN OUT SYMBOL [--drop-top a,b] [--items ARRAY --drop-item x,y]
//
// writes OUT, a C++ source defining
//   holistic::embedded::SYMBOL       (const unsigned char[], the CBOR bytes)
//   holistic::embedded::SYMBOL_size  (std::size_t)
// --drop-top removes top-level members and --drop-item members of every element of the
// top-level array ARRAY first: the documentation a table carries for its readers
// (sources, notes), which no code reads. Exits 1 with a message on any error.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace {

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string part; std::getline(in, part, ',');)
    if (!part.empty()) out.push_back(part);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::cerr << "usage: embed_json IN OUT SYMBOL [--drop-top a,b] [--items ARRAY --drop-item x,y]\n";
    return 1;
  }
  const std::string in = argv[1], out = argv[2], symbol = argv[3];
  std::vector<std::string> drop_top, drop_item;
  std::string items;
  if ((argc - 4) % 2 != 0) {
    std::cerr << "embed_json: " << argv[argc - 1] << " needs a value\n";
    return 1;
  }
  for (int i = 4; i + 1 < argc; i += 2) {
    const std::string flag = argv[i], value = argv[i + 1];
    if (flag == "--drop-top") drop_top = split(value);
    else if (flag == "--drop-item") drop_item = split(value);
    else if (flag == "--items") items = value;
    else {
      std::cerr << "embed_json: unknown option " << flag << "\n";
      return 1;
    }
  }
  nlohmann::json doc;
  try {
    std::ifstream f(in, std::ios::binary);
    if (!f) throw std::runtime_error("cannot open");
    doc = nlohmann::json::parse(f);
  } catch (const std::exception& e) {
    std::cerr << "embed_json: " << in << ": " << e.what() << "\n";
    return 1;
  }
  if (!doc.is_object()) {
    std::cerr << "embed_json: " << in << ": expected a JSON object\n";
    return 1;
  }
  for (const std::string& k : drop_top) doc.erase(k);
  if (!items.empty() && doc.contains(items) && doc[items].is_array())
    for (auto& e : doc[items])
      if (e.is_object())
        for (const std::string& k : drop_item) e.erase(k);
  const std::vector<std::uint8_t> bytes = nlohmann::json::to_cbor(doc);
  // Written whole to a temporary first, so a failed run leaves no half source behind.
  const std::string tmp = out + ".tmp";
  {
    std::ofstream o(tmp, std::ios::binary);
    o << "// Generated from " << in << " by cmake/embed/embed_json.cc; do not edit.\n"
      << "#include <cstddef>\nnamespace holistic::embedded {\n"
      << "extern const unsigned char " << symbol << "[];\n"
      << "extern const std::size_t " << symbol << "_size;\n"
      << "const unsigned char " << symbol << "[] = {";
    for (std::size_t i = 0; i < bytes.size(); ++i) {
      if (i % 24 == 0) o << "\n";
      o << static_cast<unsigned>(bytes[i]) << ",";
    }
    o << "\n};\nconst std::size_t " << symbol << "_size = " << bytes.size() << ";\n}\n";
    if (!o) {
      std::cerr << "embed_json: cannot write " << tmp << "\n";
      return 1;
    }
  }
  if (std::rename(tmp.c_str(), out.c_str()) != 0) {
    std::cerr << "embed_json: cannot write " << out << "\n";
    return 1;
  }
  return 0;
}
