#include "learn/prior_training.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "energy/hoi_prior.h"
#include "energy/prior.h"
#include "learn/json_layout.h"
#include "learn/sha256.h"
#include "learn/support_prior.h"
#include "scene/categories.h"
#include "scene/skeleton.h"

namespace holistic {
namespace {

namespace fs = std::filesystem;
using ojson = nlohmann::ordered_json;

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::runtime_error(p.string() + ": cannot open");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

template <class Json>
Json parse(const std::string& text, const fs::path& p) {
  try {
    return Json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(p.string() + ": not valid JSON: " + e.what());
  }
}

ojson vec_json(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

// The fields train_priors writes; everything else in a category entry is hand-written.
const std::set<std::string> kDerivedFields = {"size_mean_m",          "size_std_m",       "size_from",
                                              "seat_height_fraction", "seat_height_from", "support_prior",
                                              "support_prior_from"};

std::vector<std::string> recording_dirs(const fs::path& i3db) {
  std::vector<std::string> out;
  if (!fs::is_directory(i3db)) throw std::runtime_error(i3db.string() + ": no such folder (the i3DB recordings)");
  for (const auto& e : fs::directory_iterator(i3db))
    if (e.is_directory() && fs::exists(e.path() / "gt" / "actions.txt")) out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  if (out.empty()) throw std::runtime_error(i3db.string() + ": no recording (a folder with gt/actions.txt)");
  return out;
}

ojson sit_entry(const ojson& current, const SitMeasurement& m, const SitPriorOptions& o,
                const std::vector<std::string>& recordings) {
  // The pooled mean and spread of the measured visits and of the hand-set prior counted
  // as o.hand_visits visits (a conjugate update: the mixture's first two moments).
  Vec3 mean, var;
  const double n = m.episodes, k_hand = o.hand_visits;
  for (int k = 0; k < 3; ++k) {
    const double mu = (n * m.mean_m[k] + k_hand * o.hand_mean_m[k]) / (n + k_hand);
    const double second = (n * (std::pow(m.std_m[k], 2) + std::pow(m.mean_m[k] - mu, 2)) +
                           k_hand * (std::pow(o.hand_std_m[k], 2) + std::pow(o.hand_mean_m[k] - mu, 2))) /
                          (n + k_hand);
    mean[k] = round_to(mu, 3);
    var[k] = round_to(std::max(second, o.min_std_m * o.min_std_m), 5);
  }
  // The entry's own order, its figures replaced.
  ojson e;
  for (const auto& [k, v] : current.items()) {
    if (k == "mean_m") e[k] = vec_json(mean);
    else if (k == "cov_m2") e[k] = ojson{{var.x(), 0, 0}, {0, var.y(), 0}, {0, 0, var.z()}};
    else if (k == "anchor") e[k] = "seat_front";  // what the offsets are measured to
    else if (k != "provenance") e[k] = v;
  }
  std::map<std::string, int> frames_per_recording;
  for (const I3dbSitFrame& f : m.frames) ++frames_per_recording[f.recording];
  ojson per = ojson::object();
  for (const auto& [r, n] : frames_per_recording) per[r] = n;
  ojson prov;
  prov["method"] = "measured on i3DB's GT skeletons and furniture (holistic train priors, learn/sit_prior.h)";
  prov["recordings"] = recordings;
  prov["frames"] = m.frames.size();
  prov["frames_per_recording"] = per;
  prov["seat_visits"] = m.episodes;
  prov["selection"] = "labelled sitting " + std::to_string(m.labelled) + ", GT within " +
                      fixed_text(o.max_disagreement_px, 0) + " px of the detection " + std::to_string(m.agreeing) +
                      ", pelvis settled (height range <= " + fixed_text(o.stable_range_m, 2) + " m over +-" +
                      std::to_string(o.stable_half_window) + " frames, at least 3) and low (within " +
                      fixed_text(o.low_margin_m, 2) + " m of the lowest over +-" + std::to_string(o.low_half_window) +
                      " frames) " + std::to_string(m.settled) +
                      ", over a seat part " + std::to_string(m.frames.size());
  prov["offset"] = "anchor minus pelvis in the person frame; anchor (\"seat_front\") = the middle of the object "
                   "box's side the sitter faces (a long side on a seat of several places), at bottom + "
                   "seat_height_fraction x height, moved along the seat's long axis to under the pelvis on a seat of "
                   "several places (1.2 m long or more; up to half its length less 0.3 m: HoiPrior::anchor_for); "
                   "frames weighted 1 / frames of their seat visit; lateral mean 0 "
                   "and spread the rms of y (seats are left-right symmetric)";
  prov["measured_mean_m"] = vec_json(Vec3(round_to(m.mean_m.x(), 3), round_to(m.mean_m.y(), 3), round_to(m.mean_m.z(), 3)));
  prov["measured_std_m"] = vec_json(Vec3(round_to(m.std_m.x(), 3), round_to(m.std_m.y(), 3), round_to(m.std_m.z(), 3)));
  prov["combined_with"] = "a hand-set, anthropometric prior (learn/sit_prior.h: the hip joint about 0.3 m behind "
                          "a seat's front) " + fixed_text(o.hand_mean_m.x(), 2) + ", " +
                          fixed_text(o.hand_mean_m.y(), 2) + ", " + fixed_text(o.hand_mean_m.z(), 2) + " m, spreads " +
                          fixed_text(o.hand_std_m.x(), 3) + ", " + fixed_text(o.hand_std_m.y(), 3) + ", " +
                          fixed_text(o.hand_std_m.z(), 3) + " m, weighted as " + fixed_text(o.hand_visits, 0) +
                          " seat visits: mean and spread of the pooled visits";
  prov["cov"] = "diagonal (a handful of seat visits cannot fix correlations); each std at least " +
                fixed_text(o.min_std_m, 2) + " m";
  prov["pelvis_above_seat_part_m"] = {round_to(m.pelvis_above_seat_mean_m, 3), round_to(m.pelvis_above_seat_std_m, 3)};
  e["provenance"] = prov;
  return e;
}

}  // namespace

bool PriorTrainingOptions::validate(std::string* error) const {
  if (data_dir.empty()) *error = "the data folder is empty";
  else if (tables_dir.empty()) *error = "the tables folder is empty";
  else return sit.validate(error);
  return false;
}

PriorTrainingResult train_priors(const PriorTrainingOptions& o) {
  std::string why;
  if (!o.validate(&why)) throw std::runtime_error(why);
  const fs::path tables(o.tables_dir), data(o.data_dir);
  const fs::path cat_path = tables / "categories.json", hoi_path = tables / "hoi_priors.json";
  const fs::path pub_path = tables / "sources" / "sunrgbd_sizes.json", hand_path = tables / "sources" / "hand_priors.json";
  const fs::path counts_path = data / "priors" / "support_relation.json";
  const ojson table = parse<ojson>(read_file(cat_path), cat_path);
  const ojson hoi = parse<ojson>(read_file(hoi_path), hoi_path);
  const std::string pub_text = read_file(pub_path), hand_text = read_file(hand_path), counts_text = read_file(counts_path);
  const nlohmann::json published = parse<nlohmann::json>(pub_text, pub_path);
  const nlohmann::json hand = parse<nlohmann::json>(hand_text, hand_path);
  const nlohmann::json counts = parse<nlohmann::json>(counts_text, counts_path);
  if (!table.contains("categories") || !table["categories"].is_array())
    throw std::runtime_error(cat_path.string() + ": /categories: expected an array");
  if (!hoi.contains("actions") || !hoi["actions"].is_object())
    throw std::runtime_error(hoi_path.string() + ": /actions: expected an object");

  PriorTrainingResult out;
  std::vector<std::string> names;
  std::vector<SupportCategory> support_cats;
  for (size_t i = 0; i < table["categories"].size(); ++i) {
    const ojson& c = table["categories"][i];
    const std::string p = cat_path.string() + ": /categories/" + std::to_string(i);
    if (!c.is_object() || !c.contains("name") || !c["name"].is_string()) throw std::runtime_error(p + "/name: missing");
    SupportCategory s;
    s.name = c["name"].get<std::string>();
    if (c.contains("aliases")) s.aliases = c["aliases"].get<std::vector<std::string>>();
    s.small = c.value("small", false);
    names.push_back(s.name);
    support_cats.push_back(s);
  }

  try {
    out.sizes = derive_size_priors(published, hand, names);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(tables.string() + "/" + e.what());
  }
  const std::vector<DerivedSupport> support = derive_support_priors(support_cats, counts);

  std::vector<I3dbRecording> recordings;
  for (const std::string& dir : recording_dirs(data / "i3db")) {
    recordings.push_back(load_i3db_recording(dir));
    out.recordings.push_back(recordings.back().name);
  }
  out.sit = measure_sitting(recordings, o.sit);
  out.stature = measure_stature(recordings, o.sit.max_disagreement_px);
  if (out.sit.frames.empty()) throw std::runtime_error((data / "i3db").string() + ": no settled sitting frame over a seat");

  // Hand-set seat heights for seat categories i3DB has no furniture of.
  std::map<std::string, std::pair<double, ojson>> hand_seats;
  if (hand.contains("seat_height_fraction"))
    for (size_t i = 0; i < hand["seat_height_fraction"].size(); ++i) {
      const auto& e = hand["seat_height_fraction"][i];
      const std::string cat = e.at("category").get<std::string>(), p = hand_path.string() + ": /seat_height_fraction/" + std::to_string(i);
      if (out.sit.seat_fraction.count(cat)) throw std::runtime_error(p + ": \"" + cat + "\" is measured on i3DB");
      if (std::find(names.begin(), names.end(), cat) == names.end()) throw std::runtime_error(p + ": \"" + cat + "\" is not a category");
      ojson from;
      from["method"] = "hand";
      from["reason"] = e.value("reason", std::string());
      hand_seats[cat] = {e.at("fraction").get<double>(), from};
    }

  ojson doc;
  for (const char* k : {"format", "description"})
    if (table.contains(k)) doc[k] = table[k];
  ojson prov;
  prov["derived_by"] = "holistic train priors (src/learn/prior_training.h); docs/priors.md";
  {
    ojson s;
    std::vector<std::string> pub, hnd;
    for (const std::string& n : names) (out.sizes.by_category[n].from["method"] == "published" ? pub : hnd).push_back(n);
    s["published"] = pub;
    s["hand"] = hnd;
    s["method"] = "published SUN RGB-D classes: x, y the VoteNet medians of w, l, z the 3D Copy-Paste mean height, z std "
                  "its std; x, y std " + fixed_text(out.sizes.xy_relative_std, 3) +
                  " x mean (the mean over the " + std::to_string(out.sizes.published_classes) +
                  " published classes of height std / mean: no source gives width or depth spreads). Hand categories: "
                  "hand means, spreads widened to at least that relative spread.";
    s["sources"] = {{{"file", "data/sources/sunrgbd_sizes.json"}, {"sha256", sha256_hex(pub_text)}},
                    {{"file", "data/sources/hand_priors.json"}, {"sha256", sha256_hex(hand_text)}}};
    prov["sizes"] = s;
  }
  {
    ojson s;
    s["method"] = "i3DB furniture: the top face of each object's *seat* part above the floor fitted to the walking "
                  "ankles, over the amodal box height (that floor to the top part); per category the mean over its "
                  "objects. Categories without i3DB furniture: hand-set (data/sources/hand_priors.json) or the default 1 "
                  "(sat on the top)";
    s["recordings"] = out.recordings;
    prov["seat_height_fraction"] = s;
  }
  {
    ojson s;
    s["source"] = "../shared/data/priors/support_relation.json: SUN RGB-D support counts (object -> {supporter -> "
                  "count}, " + std::to_string(counts.size()) + " categories) from the original Holistic++ code (MIT licence)";
    s["source_sha256"] = sha256_hex(counts_text);
    s["method"] = "children and supporters mapped onto these categories by name and aliases (case, spaces, underscores, "
                  "hyphens ignored); floor and wall kept; supporters without a category dropped; add-one smoothing over "
                  "the parents that appear; categories without counts get a marked fallback (small: table 0.45, desk "
                  "0.45, floor 0.1; others: floor 0.9, wall 0.1)";
    prov["support_prior"] = s;
  }
  prov["hand_written"] = "names, aliases, container, small, interactions and notes";
  doc["provenance"] = prov;
  ojson cats = ojson::array();
  for (size_t i = 0; i < names.size(); ++i) {
    const ojson& c = table["categories"][i];
    const SizePrior& sp = out.sizes.by_category[names[i]];
    ojson e;
    e["name"] = names[i];
    e["size_mean_m"] = vec_json(sp.mean_m);
    e["size_std_m"] = vec_json(sp.std_m);
    e["size_from"] = sp.from;
    if (const auto it = out.sit.seat_fraction.find(names[i]); it != out.sit.seat_fraction.end()) {
      e["seat_height_fraction"] = it->second;
      ojson from, objs = ojson::array(), per = ojson::array();
      from["method"] = "i3db";
      for (const I3dbSeatHeight& s : out.sit.seats)
        if (s.category == names[i]) {
          objs.push_back(s.recording + "/" + s.object);
          per.push_back(round_to(s.fraction, 3));
        }
      from["objects"] = objs;
      from["fractions"] = per;
      e["seat_height_from"] = from;
    } else if (const auto h = hand_seats.find(names[i]); h != hand_seats.end()) {
      e["seat_height_fraction"] = h->second.first;
      e["seat_height_from"] = h->second.second;
    }
    for (const auto& [k, v] : c.items())
      if (!kDerivedFields.count(k) && k != "name") e[k] = v;
    ojson prior = ojson::object();
    for (const auto& [p, v] : support[i].prior) prior[p] = v;
    e["support_prior"] = prior;
    e["support_prior_from"] = support[i].from;
    cats.push_back(e);
  }
  doc["categories"] = cats;
  for (const auto& [k, v] : table.items())
    if (!doc.contains(k)) doc[k] = v;
  out.categories_text = layout_json(doc);

  ojson h;
  std::ostringstream hp;
  hp << "Offsets from the key joint to the object's anchor (sit: the seat's front, anchor \"seat_front\"; see "
        "energy/hoi_prior.h) in the person frame (+x forward, +y left, +z up, metres). sit: measured on i3DB ("
     << out.sit.frames.size() << " frames, " << out.sit.episodes << " seat visits";
  for (const std::string& r : out.recordings) hp << ", " << r;
  hp << ") by holistic train priors. sit_at (to the table top's nearest edge, anchor \"table_edge\"), read, call, "
        "hold, use_laptop: hand-set (holistic 0.1, typical furniture heights and the skeleton's reach); "
        "../shared/data has no real 3D data of them.";
  h["provenance"] = hp.str();
  {
    ojson st, prov, per = ojson::object(), frames = ojson::object();
    st["leg_and_trunk_ratio"] = out.stature.ratio;
    for (const auto& [r, v] : out.stature.median_ratio) per[r] = round_to(v, 3);
    for (const auto& [r, n] : out.stature.frames) frames[r] = n;
    prov["method"] = "measured on i3DB's GT skeletons (holistic train priors, learn/stature_prior.h): per recording "
                     "the median leg and trunk length (both hips, thighs and shins, pelvis to thorax) over the frames "
                     "whose GT agrees with the detection (within " + fixed_text(o.sit.max_disagreement_px, 0) +
                     " px), over the pose library template's (" + fixed_text(kReferenceLegAndTrunkM, 3) +
                     " m for an adult of 1.75 m); the ratio is the mean over recordings";
    prov["median_per_recording"] = per;
    prov["frames_per_recording"] = frames;
    prov["spread"] = "the stature prior's spread (energy/prior.h kHumanScaleStd, 0.07) is hand-set: two recordings "
                     "of one person each cannot measure how people vary";
    st["provenance"] = prov;
    h["stature"] = st;
  }
  ojson actions = ojson::object();
  if (!hoi["actions"].contains("sit")) throw std::runtime_error(hoi_path.string() + ": /actions/sit: missing");
  for (const auto& [name, entry] : hoi["actions"].items()) {
    if (name == "sit") {
      actions[name] = sit_entry(entry, out.sit, o.sit, out.recordings);
      continue;
    }
    ojson e = entry;
    if (!e.contains("provenance")) e["provenance"] = "hand-set: no real 3D data for this action in ../shared/data";
    actions[name] = e;
  }
  h["actions"] = actions;
  out.hoi_priors_text = layout_json(h);

  // The tables must load as the builtin ones do.
  CategoryTable::from_json_text(out.categories_text);
  HoiPriors::from_json_text(out.hoi_priors_text);
  return out;
}

std::vector<SampleSizeScore> score_sunrgbd_sizes(const std::string& label_dir, const std::string& categories_json) {
  const CategoryTable table = CategoryTable::from_json_text(categories_json);
  std::vector<fs::path> files;
  if (!fs::is_directory(label_dir)) throw std::runtime_error(label_dir + ": no such folder");
  for (const auto& e : fs::directory_iterator(label_dir))
    if (e.is_regular_file() && e.path().extension() == ".txt") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  std::vector<SampleSizeScore> out;
  for (const fs::path& f : files) {
    std::istringstream in(read_file(f));
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
      ++n;
      std::istringstream ls(line);
      SampleSizeScore s;
      double v[12];
      if (!(ls >> s.label)) continue;
      for (double& x : v)
        if (!(ls >> x)) throw std::runtime_error(f.string() + ": line " + std::to_string(n) + ": expected 12 numbers");
      s.file = f.filename().string();
      // Fields 8, 9, 10 (after the class, 0-based 7, 8, 9 here) are the half sizes w, l, h.
      s.size_m = Vec3(2 * v[7], 2 * v[8], 2 * v[9]);
      const int c = table.find(s.label);
      s.category = table[c].name;
      s.energy = PriorTerm::size_energy(s.size_m, table[c].size_mean_m, table[c].size_std_m);
      out.push_back(s);
    }
  }
  return out;
}

}  // namespace holistic
