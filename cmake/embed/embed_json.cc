// Build-time tool: compiles a shipped JSON table into the library as CBOR, so a process
// reads the table without lexing its text (the category table's 37 kB of text took
// 0.5 ms of every start; binary numbers need no strtod).
//
//   embed_json IN OUT SYMBOL [--drop-top a,b] [--items ARRAY --drop-item x,y] [--mlp-layers KEY]
//
// writes OUT, a C++ source defining
//   holistic::embedded::SYMBOL       (const unsigned char[], the CBOR bytes)
//   holistic::embedded::SYMBOL_size  (std::size_t)
// --drop-top removes top-level members and --drop-item members of every element of the
// top-level array ARRAY first: the documentation a table carries for its readers
// (sources, notes), which no code reads. --mlp-layers takes the top-level member KEY (a
// network's layers: [{"in", "out", "activation", "bias", "weights"}, ...], hidden layers
// relu, the last sigmoid) out of the document and writes it as plain arrays,
//   holistic::embedded::SYMBOL_layer_count   (int)
//   holistic::embedded::SYMBOL_layer_shapes  (const int[]: in, out of each layer)
//   holistic::embedded::SYMBOL_layer_values  (const double[]: each layer's weights, row
//                                             by row (out x in), then its bias)
// which a process copies without decoding (the action weights' 8,000 numbers took 0.5
// ms to decode as a document). Exits 1 with a message on any error.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "embed_common.h"

namespace {

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string part; std::getline(in, part, ',');)
    if (!part.empty()) out.push_back(part);
  return out;
}

// The definitions of SYMBOL_layer_* for the layers in `layers` (see the header).
std::string mlp_arrays(const nlohmann::json& layers, const std::string& key, const std::string& symbol) {
  if (!layers.is_array()) throw std::runtime_error("/" + key + ": expected an array of layers");
  std::ostringstream shapes, values;
  int previous_out = -1;
  for (size_t l = 0; l < layers.size(); ++l) {
    const std::string where = "/" + key + "/" + std::to_string(l);
    const nlohmann::json& j = layers[l];
    if (!j.is_object() || !j.contains("in") || !j.contains("out") || !j["in"].is_number_integer() ||
        !j["out"].is_number_integer())
      throw std::runtime_error(where + ": needs whole numbers in and out");
    const int in = j["in"].get<int>(), out = j["out"].get<int>();
    if (in <= 0 || out <= 0) throw std::runtime_error(where + ": sizes must be positive");
    if (previous_out >= 0 && in != previous_out)
      throw std::runtime_error(where + "/in: does not match the previous layer's out");
    const char* activation = l + 1 == layers.size() ? "sigmoid" : "relu";
    if (j.value("activation", std::string()) != activation)
      throw std::runtime_error(where + "/activation: must be " + activation);
    const nlohmann::json w = j.value("weights", nlohmann::json()), b = j.value("bias", nlohmann::json());
    if (!w.is_array() || static_cast<int>(w.size()) != out || !b.is_array() || static_cast<int>(b.size()) != out)
      throw std::runtime_error(where + ": weights must be out x in and bias out long");
    shapes << (l ? ", " : "") << in << ", " << out;
    for (int r = 0; r < out; ++r) {
      if (!w[r].is_array() || static_cast<int>(w[r].size()) != in)
        throw std::runtime_error(where + "/weights/" + std::to_string(r) + ": must have in entries");
      values << "\n";
      for (int c = 0; c < in; ++c) values << embed::number(w[r][c], where + "/weights") << ",";
    }
    values << "\n";
    for (int r = 0; r < out; ++r) values << embed::number(b[r], where + "/bias") << ",";
    previous_out = out;
  }
  std::ostringstream o;
  o << "extern const int " << symbol << "_layer_count;\n"
    << "extern const int " << symbol << "_layer_shapes[];\n"
    << "extern const double " << symbol << "_layer_values[];\n"
    << "const int " << symbol << "_layer_count = " << layers.size() << ";\n"
    << "const int " << symbol << "_layer_shapes[] = {" << shapes.str() << (layers.empty() ? "0" : "") << "};\n"
    << "const double " << symbol << "_layer_values[] = {" << values.str() << (layers.empty() ? "0" : "")
    << "\n};\n";
  return o.str();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::cerr << "usage: embed_json IN OUT SYMBOL [--drop-top a,b] [--items ARRAY --drop-item x,y] [--mlp-layers KEY]\n";
    return 1;
  }
  const std::string in = argv[1], out = argv[2], symbol = argv[3];
  std::vector<std::string> drop_top, drop_item;
  std::string items, mlp_key;
  if ((argc - 4) % 2 != 0) {
    std::cerr << "embed_json: " << argv[argc - 1] << " needs a value\n";
    return 1;
  }
  for (int i = 4; i + 1 < argc; i += 2) {
    const std::string flag = argv[i], value = argv[i + 1];
    if (flag == "--drop-top") drop_top = split(value);
    else if (flag == "--drop-item") drop_item = split(value);
    else if (flag == "--items") items = value;
    else if (flag == "--mlp-layers") mlp_key = value;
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
  std::string arrays;
  if (!mlp_key.empty()) {
    try {
      arrays = mlp_arrays(doc.contains(mlp_key) ? doc[mlp_key] : nlohmann::json::array(), mlp_key, symbol);
    } catch (const std::exception& e) {
      std::cerr << "embed_json: " << in << ": " << e.what() << "\n";
      return 1;
    }
    doc.erase(mlp_key);
  }
  const std::vector<std::uint8_t> bytes = nlohmann::json::to_cbor(doc);
  std::ostringstream o;
  o << "// Generated from " << in << " by cmake/embed/embed_json.cc; do not edit.\n"
    << "#include <cstddef>\nnamespace holistic::embedded {\n"
    << "extern const unsigned char " << symbol << "[];\n"
    << "extern const std::size_t " << symbol << "_size;\n"
    << "const unsigned char " << symbol << "[] = {";
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    if (i % 24 == 0) o << "\n";
    o << static_cast<unsigned>(bytes[i]) << ",";
  }
  o << "\n};\nconst std::size_t " << symbol << "_size = " << bytes.size() << ";\n" << arrays << "}\n";
  if (!embed::write_whole(out, o.str(), "embed_json")) return 1;
  return 0;
}
