// plan_batch: arguments to inputs, and the names their results are written under.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>

#include "batch/batch.h"
#include "init/adapters.h"
#include "scene/io.h"

namespace holistic {
namespace fs = std::filesystem;
namespace {

constexpr const char* kReservedName = "summary";  // OUTDIR/summary.json

struct Candidate {
  BatchInput input;
  std::vector<std::string> parts;  // absolute path's components, the last one the stem
  std::string identity;            // canonical path: the same input given twice
  int depth = 1;                   // how many trailing parts make the name
};

bool is_list_file(const fs::path& p) {
  const std::string ext = p.extension().string();
  return ext == ".txt" || ext == ".lst";
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

class Expander {
 public:
  explicit Expander(BatchPlan* plan) : plan_(plan) {}

  void argument(const std::string& arg, bool lists_allowed) {
    std::error_code ec;
    const fs::path p(arg);
    if (!fs::exists(p, ec)) return problem(arg, "no such file or folder");
    if (fs::is_directory(p, ec)) {
      if (fs::exists(p / "detections.json", ec)) return add(arg, true);
      std::vector<std::string> docs;
      for (const fs::directory_entry& e : fs::directory_iterator(p, ec))
        if (e.path().extension() == ".json" && e.is_regular_file(ec)) docs.push_back(e.path().string());
      if (ec) return problem(arg, "cannot list the folder: " + ec.message());
      // A folder of photos (and no documents): each photo is an input for `run`. Where
      // documents are, photos beside them are their images, not inputs.
      if (docs.empty())
        for (const fs::directory_entry& e : fs::directory_iterator(p, ec))
          if (e.is_regular_file(ec) && detect_input_kind(e.path().string()) == InputKind::kImage)
            docs.push_back(e.path().string());
      if (docs.empty())
        return problem(arg, "no *.json, no photo (*.jpg, *.jpeg, *.png) directly inside, and no detections.json "
                            "(not a Total3D folder)");
      std::sort(docs.begin(), docs.end());
      for (const std::string& d : docs) add(d, false);
      return;
    }
    if (is_list_file(p)) {
      if (!lists_allowed) return problem(arg, "a list file inside a list file (lists do not nest)");
      std::ifstream in(p);
      if (!in) return problem(arg, "cannot open the list file");
      const fs::path base = p.parent_path();
      std::string line;
      int n = 0;
      while (std::getline(in, line)) {
        const std::string entry = trim(line);
        if (entry.empty() || entry[0] == '#') continue;
        ++n;
        argument(fs::path(entry).is_absolute() ? entry : (base / entry).string(), false);
      }
      if (n == 0) problem(arg, "the list file names no input");
      return;
    }
    add(arg, false);
  }

  std::vector<Candidate> candidates;

 private:
  void problem(const std::string& path, const std::string& message) { plan_->problems.push_back({path, message}); }

  void add(const std::string& path, bool total3d) {
    Candidate c;
    c.input.path = path;
    c.input.total3d = total3d;
    std::error_code ec;
    const fs::path abs = fs::absolute(fs::path(path), ec).lexically_normal();
    fs::path named = abs;
    if (!total3d) named.replace_extension();
    for (const fs::path& part : named)
      if (!part.empty() && part != "/" && part != ".") c.parts.push_back(part.string());
    if (c.parts.empty()) c.parts.push_back("root");
    const fs::path canonical = fs::weakly_canonical(abs, ec);
    c.identity = ec ? abs.string() : canonical.string();
    candidates.push_back(std::move(c));
  }

  BatchPlan* plan_;
};

std::string name_of(const Candidate& c) {
  std::string name;
  const int n = static_cast<int>(c.parts.size());
  for (int k = n - c.depth; k < n; ++k) name += (name.empty() ? "" : "__") + c.parts[k];
  return name;
}

// Lengthens colliding names until none collide. Each round depends only on the set of
// names, so the result does not depend on the order of the arguments.
void assign_names(std::vector<Candidate>* cs) {
  for (;;) {
    std::map<std::string, std::vector<int>> groups;
    for (int i = 0; i < static_cast<int>(cs->size()); ++i) groups[name_of((*cs)[i])].push_back(i);
    bool changed = false;
    for (const auto& [name, members] : groups) {
      if (members.size() < 2 && name != kReservedName) continue;
      for (int i : members) {
        Candidate& c = (*cs)[i];
        if (c.depth < static_cast<int>(c.parts.size())) {
          ++c.depth;
          changed = true;
        }
      }
    }
    if (!changed) break;  // what still collides is one path given twice: refused before
  }
  for (Candidate& c : *cs) c.input.name = name_of(c);
}

}  // namespace

BatchPlan plan_batch(const std::vector<std::string>& arguments) {
  BatchPlan plan;
  Expander ex(&plan);
  for (const std::string& a : arguments) ex.argument(a, true);
  std::map<std::string, std::string> seen;  // identity -> path as given
  for (const Candidate& c : ex.candidates) {
    const auto [it, fresh] = seen.emplace(c.identity, c.input.path);
    if (!fresh)
      throw InputError(c.input.path, "", "given twice (also as " + it->second + "); each input may appear once");
  }
  assign_names(&ex.candidates);
  for (const Candidate& c : ex.candidates)
    if (c.input.name == kReservedName)
      throw InputError(c.input.path, "", "would be written over summary.json; rename it or move it into a folder");
  for (Candidate& c : ex.candidates) plan.inputs.push_back(std::move(c.input));
  return plan;
}

}  // namespace holistic
