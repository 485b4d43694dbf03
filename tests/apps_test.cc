// The holistic tool end to end: help, exit codes, messages naming file and JSON path,
// atomic output, determinism across runs.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "process_run.h"
#include "shared_data.h"

namespace {

namespace fs = std::filesystem;

using Result = holistic::testing::ProcessResult;

Result run_in(const std::string& prefix, const std::string& args) {
  return holistic::testing::run_process(prefix, HOLISTIC_BIN, args);
}

Result run(const std::string& args) { return run_in("", args); }

Result run_with_env(const std::string& env, const std::string& args) { return run_in("env " + env + " ", args); }

std::string demo() { return (holistic::testing::source_dir() / "examples/demo/scene.json").string(); }

fs::path temp_dir() {
  fs::path d = fs::temp_directory_path() / ("holistic_apps_test_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(Cli, HelpAndVersion) {
  const Result h = run("--help");
  EXPECT_EQ(h.code, 0);
  EXPECT_NE(h.out.find("infer"), std::string::npos);
  EXPECT_NE(h.out.find("Exit codes"), std::string::npos);
  const Result v = run("--version");
  EXPECT_EQ(v.code, 0);
  EXPECT_NE(v.out.find("holistic 0."), std::string::npos);
  const Result ih = run("infer --help");
  EXPECT_EQ(ih.code, 0);
  EXPECT_NE(ih.out.find("--no-physics"), std::string::npos);
}

// Issue 4's synthetic figure: the bench started from init on the observations alone.
// Three scenes (too few for depth, which needs the 200: docs/init.md): the full model
// (what `holistic run` returns) resolves init's collisions and fits the people's
// keypoints better, and the JSON says which start it used.
TEST(Cli, BenchFromObservationsStartsAtInit) {
  const Result r = run("bench --count 3 --threads 1 --from-observations --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out.substr(r.out.find('{')));
  EXPECT_EQ(j["initial_state"], "init from obs.json");
  const auto& init = j["variants"]["initial"];
  const auto& full = j["variants"]["full"];
  EXPECT_GT(init["iou2d"].get<double>(), 0.5);  // init fits the detections
  EXPECT_LT(full["collision_m3"].get<double>(), 0.5 * init["collision_m3"].get<double>());
  EXPECT_LT(full["pose2d_px"].get<double>(), init["pose2d_px"].get<double>());
}

TEST(Cli, UsageErrorsExitTwo) {
  EXPECT_EQ(run("").code, 2);
  EXPECT_EQ(run("frobnicate").code, 2);
  EXPECT_EQ(run("infer " + demo()).code, 2);  // -o missing
}

TEST(Cli, BadInputNamesFileAndPathAndWritesNothing) {
  const fs::path dir = temp_dir();
  const fs::path bad = dir / "bad.json";
  nlohmann::json doc = nlohmann::json::parse(slurp(demo()));
  doc["objects"][0]["bbox2d"] = {1, 2, 3};  // one number short
  std::ofstream(bad) << doc.dump();
  const fs::path out = dir / "out.json";
  const Result r = run("infer " + bad.string() + " -o " + out.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("bad.json"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("/objects/0/bbox2d"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));
  // A missing file and a config with an unknown key also exit 2, naming the file.
  const Result missing = run("validate " + (dir / "nope.json").string());
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.out.find("nope.json"), std::string::npos);
  const fs::path cfg = dir / "cfg.json";
  std::ofstream(cfg) << R"({"weigths": {"hoi": 1}})";
  const Result c = run("infer " + demo() + " -o " + out.string() + " --config " + cfg.string());
  EXPECT_EQ(c.code, 2);
  EXPECT_NE(c.out.find("cfg.json"), std::string::npos) << c.out;
  EXPECT_FALSE(fs::exists(out));
  // An output folder that does not exist: exit 2, nothing written.
  const Result nowhere = run("infer " + demo() + " -o " + (dir / "no/such/dir/out.json").string());
  EXPECT_EQ(nowhere.code, 2) << nowhere.out;
  fs::remove_all(dir);
}

// Every bad option in a --config file: exit 2, the message naming the file and the
// option's JSON path; nothing written. Also for run and bench, which read configs too.
TEST(Cli, BadConfigOptionsExitTwoWithTheirJsonPath) {
  const fs::path dir = temp_dir();
  const fs::path cfg = dir / "cfg.json", out = dir / "out.json";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"({"phase1": {"iterations": 1e12}})", "/phase1/iterations"},
      {R"({"phase1": {"iterations": 10.7}})", "/phase1/iterations"},
      {R"({"phase3": {"iterations": -5}})", "/phase3/iterations"},
      {R"({"support_reselect_every": 20000000})", "/support_reselect_every"},
      {R"({"seed": 1, "seed": 2})", "/seed"},
      {R"({"seed": -3})", "/seed"},
      {R"({"weights": {"hoi": -1}})", "/weights/hoi"},
      {R"({"weights": {"hoi": "1"}})", "/weights/hoi"},
  };
  for (const auto& [text, path] : cases) {
    std::ofstream(cfg) << text;
    for (const char* command : {"infer", "run"}) {
      const Result r = run(std::string(command) + " " + demo() + " -o " + out.string() + " --config " + cfg.string());
      EXPECT_EQ(r.code, 2) << command << " " << text << "\n" << r.out;
      EXPECT_NE(r.out.find("cfg.json: " + path + ": "), std::string::npos) << command << " " << text << "\n" << r.out;
      EXPECT_FALSE(fs::exists(out));
    }
  }
  std::ofstream(cfg) << R"({"phase1": {"iterations": 10.7}})";
  const Result b = run("bench --count 1 --config " + cfg.string());
  EXPECT_EQ(b.code, 2) << b.out;
  EXPECT_NE(b.out.find("/phase1/iterations"), std::string::npos) << b.out;
  // 10.0 is a whole number.
  std::ofstream(cfg) << R"({"phase1": {"iterations": 10.0}, "phase3": {"iterations": 10}, "phase4": {"iterations": 0}})";
  const Result ok = run("infer " + demo() + " -o " + out.string() + " -q --config " + cfg.string());
  EXPECT_EQ(ok.code, 0) << ok.out;
  fs::remove_all(dir);
}

// Inputs built to exhaust the reader: refused with exit 2 (the issue measured a crash and
// a run that did not end).
TEST(Cli, DeepConfigAndHugeDocumentAreRefused) {
  const fs::path dir = temp_dir();
  const fs::path cfg = dir / "deep.json", out = dir / "out.json";
  {
    std::ofstream f(cfg);
    for (int i = 0; i < 100000; ++i) f << "{\"a\": ";
    f << "1" << std::string(100000, '}');
  }
  const Result deep = run("infer " + demo() + " -o " + out.string() + " --config " + cfg.string());
  EXPECT_EQ(deep.code, 2) << deep.out.substr(0, 500);
  EXPECT_NE(deep.out.find("deep.json"), std::string::npos);
  EXPECT_NE(deep.out.find("nested deeper than 64"), std::string::npos) << deep.out.substr(0, 500);

  // 200,000 objects (about 6 MB): written as text, as building the JSON value would cost
  // more than the refusal.
  nlohmann::json doc = nlohmann::json::parse(slurp(demo()));
  doc.erase("objects");
  doc.erase("relations");
  std::string text = doc.dump();
  text.pop_back();  // the closing brace
  text += ", \"objects\": [";
  for (int i = 0; i < 200000; ++i) text += std::string(i ? ", " : "") + "{\"id\": \"x" + std::to_string(i) + "\", \"label\": \"chair\"}";
  text += "]}";
  const fs::path big = dir / "big.json";
  std::ofstream(big) << text;
  const Result huge = run("infer " + big.string() + " -o " + out.string());
  EXPECT_EQ(huge.code, 2) << huge.out.substr(0, 500);
  EXPECT_NE(huge.out.find("big.json: /objects: "), std::string::npos) << huge.out.substr(0, 500);
  EXPECT_FALSE(fs::exists(out));
  fs::remove_all(dir);
}

// A run that fails to write leaves a trace file from before as it was (and writes no
// output): both files are written as one step.
TEST(Cli, FailedWriteKeepsAnEarlierTrace) {
  const fs::path dir = temp_dir();
  const fs::path trace = dir / "trace.csv";
  std::ofstream(trace) << "earlier trace\n";
  const fs::path nowhere = dir / "no/such/dir/out.json";
  const Result r = run("infer " + demo() + " -o " + nowhere.string() + " --trace " + trace.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_EQ(slurp(trace), "earlier trace\n");
  const Result rr = run("run " + demo() + " -o " + nowhere.string() + " --trace " + trace.string());
  EXPECT_EQ(rr.code, 2) << rr.out;
  EXPECT_EQ(slurp(trace), "earlier trace\n");
  // And a successful run replaces it.
  const Result ok = run("infer " + demo() + " -o " + (dir / "out.json").string() + " -q --trace " + trace.string());
  EXPECT_EQ(ok.code, 0) << ok.out;
  EXPECT_NE(slurp(trace), "earlier trace\n");
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(dir)) left.push_back(e.path().filename().string());
  std::sort(left.begin(), left.end());
  EXPECT_EQ(left, (std::vector<std::string>{"out.json", "trace.csv"}));
  fs::remove_all(dir);
}

TEST(Cli, InferIsDeterministicAndItsOutputValidates) {
  const fs::path dir = temp_dir();
  const fs::path a = dir / "a.json", b = dir / "b.json", trace = dir / "t.csv";
  ASSERT_EQ(run("infer " + demo() + " -o " + a.string() + " --seed 5 --trace " + trace.string()).code, 0);
  ASSERT_EQ(run("infer " + demo() + " -o " + b.string() + " --seed 5 -q").code, 0);
  EXPECT_EQ(slurp(a), slurp(b));
  EXPECT_EQ(run("validate " + a.string()).code, 0);
  const std::string t = slurp(trace);
  EXPECT_EQ(t.rfind("phase,iteration,temperature,total,support", 0), 0u);
  EXPECT_GT(std::count(t.begin(), t.end(), '\n'), 100);
  const std::string doc = slurp(a);
  for (const char* key : {"\"box3d\"", "\"joints3d\"", "\"cam_from_world\"", "\"support\"", "\"hoi\"", "\"energy\""})
    EXPECT_NE(doc.find(key), std::string::npos) << key;
  fs::remove_all(dir);
}

// The image stack (OpenCV and what it pulls in) is loaded only by what draws or reads
// pictures (issue 11): the dynamic loader's own log says which libraries a run opened.
TEST(Cli, ImageLibrariesLoadOnlyWhereUsed) {
  const fs::path dir = temp_dir();
  const std::string out = (dir / "out.json").string();
  for (const std::string& args : {std::string("--version"), "validate " + demo(), "infer " + demo() + " -o " + out + " -q"}) {
    const Result r = run_with_env("LD_DEBUG=libs", args);
    ASSERT_EQ(r.code, 0) << args << "\n" << r.out.substr(0, 2000);
    EXPECT_EQ(r.out.find("opencv"), std::string::npos) << args;
    EXPECT_EQ(r.out.find("holistic-images"), std::string::npos) << args;
  }
  const Result drawn = run_with_env("LD_DEBUG=libs", "render " + out + " --out " + (dir / "pics").string() + " -q");
  ASSERT_EQ(drawn.code, 0) << drawn.out.substr(0, 2000);
  EXPECT_NE(drawn.out.find("holistic-images.so"), std::string::npos);
  EXPECT_NE(drawn.out.find("libopencv_imgproc"), std::string::npos);
  // The photo codecs are libpng and libjpeg, not OpenCV's (whose dependencies are 120
  // libraries: GDAL, ICU, ...).
  EXPECT_EQ(drawn.out.find("libopencv_imgcodecs"), std::string::npos);
  EXPECT_EQ(drawn.out.find("libgdal"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "pics/overlay.png"));
  EXPECT_TRUE(fs::exists(dir / "pics/scene.glb"));
  // A missing module is an internal failure that says where it looked.
  const Result missing = run_with_env("HOLISTIC_IMAGES_MODULE=" + (dir / "none.so").string(),
                                      "render " + out + " --out " + (dir / "pics2").string());
  EXPECT_EQ(missing.code, 1) << missing.out;
  EXPECT_NE(missing.out.find("none.so"), std::string::npos) << missing.out;
  fs::remove_all(dir);
}

// Image sizes of formats other than JPEG and PNG come through the image module.
TEST(Cli, ImportReadsABmpSizeThroughTheImageModule) {
  const fs::path dir = temp_dir();
  const int w = 7, h = 5, row = (3 * w + 3) / 4 * 4;
  std::string bmp(54 + row * h, '\0');
  auto put32 = [&](int at, std::uint32_t v) {
    for (int k = 0; k < 4; ++k) bmp[at + k] = static_cast<char>((v >> (8 * k)) & 0xFF);
  };
  bmp[0] = 'B', bmp[1] = 'M';
  put32(2, static_cast<std::uint32_t>(bmp.size()));
  put32(10, 54);
  put32(14, 40);
  put32(18, w);
  put32(22, h);
  bmp[26] = 1;   // planes
  bmp[28] = 24;  // bits per pixel
  std::ofstream(dir / "img.bmp", std::ios::binary) << bmp;
  std::ofstream(dir / "det.json") << R"([{"bbox": [1, 1, 4, 3], "class": "chair"}])";
  const fs::path obs = dir / "obs.json";
  const Result r = run("import --detections " + (dir / "det.json").string() + " --image " + (dir / "img.bmp").string() +
                       " -o " + obs.string() + " -q");
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json doc = nlohmann::json::parse(slurp(obs));
  EXPECT_EQ(doc["image"]["width"], w);
  EXPECT_EQ(doc["image"]["height"], h);
  fs::remove_all(dir);
}

// An option of the synthetic benchmark given with --real, or one of --real's without
// it, is refused by name rather than ignored.
TEST(Cli, BenchRefusesOptionsOfTheOtherKind) {
  const Result frames = run("bench --frames 3");
  EXPECT_EQ(frames.code, 2) << frames.out;
  EXPECT_NE(frames.out.find("--frames applies with --real only"), std::string::npos) << frames.out;
  const Result modal = run("bench --real /no/such/folder --modal");
  EXPECT_EQ(modal.code, 2) << modal.out;
  EXPECT_NE(modal.out.find("--modal applies to synthetic scenes"), std::string::npos) << modal.out;
  const Result count = run("bench --real /no/such/folder -n 5");
  EXPECT_EQ(count.code, 2) << count.out;
  EXPECT_NE(count.out.find("--count"), std::string::npos) << count.out;
}

// The real benchmark's per-scene rows: one per route, scene and variant, the route first.
TEST(Cli, RealBenchWritesItsPerSceneRows) {
  HOLISTIC_REQUIRE_SHARED();
  const fs::path dir = temp_dir();
  const fs::path csv = dir / "per_scene.csv";
  const Result r = run("bench --real " + (holistic::testing::shared_dir() / "data").string() +
                       " --route perturbed --frames 2 --threads 1 --per-scene " + csv.string());
  ASSERT_EQ(r.code, 0) << r.out;
  std::istringstream lines(slurp(csv));
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line.rfind("route,scene,variant,iou2d,iou3d,", 0), 0u) << line;
  int rows = 0, full = 0;
  while (std::getline(lines, line)) {
    ++rows;
    EXPECT_EQ(line.rfind("perturbed,", 0), 0u) << line;
    full += line.find(",full,") != std::string::npos;
  }
  // 2 frames of each i3DB recording and the 4 SUN RGB-D rooms, 4 variants each.
  EXPECT_EQ(rows, 4 * (2 + 2 + 4));
  EXPECT_EQ(full, 2 + 2 + 4);
  fs::remove_all(dir);
}

// The real benchmark measures the tool as shipped: init takes the SUN RGB-D samples'
// camera from their photos' lines, as `holistic run` does, unless --no-lines. The
// samples' hand-held shots roll by 8-12 degrees, which the boxes alone miss (6.9 deg
// mean error at this seed, 1.4 with the lines).
TEST(Cli, RealBenchTakesThePhotosLinesUnlessTold) {
  HOLISTIC_REQUIRE_SHARED();
  auto sun_roll = [](const std::string& extra, bool* lines) {
    const Result r = run("bench --real " + (holistic::testing::shared_dir() / "data").string() +
                         " --route observations --frames 1 --threads 1 --json" + extra);
    EXPECT_EQ(r.code, 0) << r.out;
    const nlohmann::json j = nlohmann::json::parse(r.out.substr(r.out.find('{')));
    *lines = j.at("lines").get<bool>();
    return j.at("routes").at("observations").at("sunrgbd").at("initial").at("roll_err_deg").get<double>();
  };
  bool on = false, off = true;
  const double with_lines = sun_roll("", &on);
  const double without = sun_roll(" --no-lines", &off);
  EXPECT_TRUE(on);
  EXPECT_FALSE(off);
  EXPECT_LT(with_lines, 3.0);
  EXPECT_GT(without, 5.0);
}

// The image's lines as a camera cue: used by default where the image is, recorded in
// meta.init.camera.lines, and off on request; "on" without an image is bad input.
TEST(Cli, LinesCueFromTheImageIsRecordedAndOptional) {
  HOLISTIC_REQUIRE_SHARED();
  const fs::path dir = temp_dir();
  const std::string label = (holistic::testing::shared_dir() / "data/sunrgbd-samples/label/000001.txt").string();
  const Result on = run("init " + label + " -o " + (dir / "on.json").string() + " -q");
  ASSERT_EQ(on.code, 0) << on.out;
  const nlohmann::json cam = nlohmann::json::parse(slurp(dir / "on.json"))["meta"]["init"]["camera"];
  ASSERT_TRUE(cam.contains("lines")) << cam.dump();
  EXPECT_EQ(cam["lines"]["found"], true);
  EXPECT_EQ(cam["lines"]["source"], "lsd");
  EXPECT_GT(cam["lines"]["vertical_segments"].get<int>(), 10);
  const Result off = run("init " + label + " -o " + (dir / "off.json").string() + " -q --lines off");
  ASSERT_EQ(off.code, 0) << off.out;
  EXPECT_FALSE(nlohmann::json::parse(slurp(dir / "off.json"))["meta"]["init"]["camera"].contains("lines"));
  // The demo's observations name no image.
  const std::string obs = (holistic::testing::source_dir() / "examples/demo/observations.json").string();
  const Result none = run("init " + obs + " -o " + (dir / "none.json").string() + " -q --lines on");
  EXPECT_EQ(none.code, 2) << none.out;
  EXPECT_NE(none.out.find("--lines"), std::string::npos) << none.out;
  EXPECT_FALSE(fs::exists(dir / "none.json"));
  const Result bad = run("init " + obs + " -o " + (dir / "none.json").string() + " -q --lines maybe");
  EXPECT_EQ(bad.code, 2) << bad.out;
  // The lines' room frame squares the furniture to the room (the third Total3D photo: its
  // cabinet 32 degrees off the room's axes without the lines, square with them).
  const std::string photo3 = (holistic::testing::shared_dir() / "data/total3d-demo/3").string();
  auto worst_off_axis_deg = [&](const std::string& flags) {
    const Result r = run("init " + photo3 + " -o " + (dir / "t3d.json").string() + " -q " + flags);
    EXPECT_EQ(r.code, 0) << r.out;
    const nlohmann::json d = nlohmann::json::parse(slurp(dir / "t3d.json"));
    const double room = d["layout"]["box3d"]["yaw"].get<double>();
    double worst = 0;
    for (const auto& o : d["objects"])
      if (o["label"] == "cabinet" || o["label"] == "desk")
        worst = std::max(worst, std::asin(std::min(1.0, std::abs(std::sin(2 * (o["box3d"]["yaw"].get<double>() - room))))) * 90 / M_PI);
    return worst;
  };
  EXPECT_LT(worst_off_axis_deg(""), 3.0);
  EXPECT_GT(worst_off_axis_deg("--lines off"), 20.0);
  fs::remove_all(dir);
}

// The photo detectors: without their packages, detect and run on a photo exit 2 naming
// make photo-deps and write nothing; with them (make photo-deps), a photo alone becomes
// observations and a parse graph.
TEST(Cli, DetectAndRunOnAPhotoAlone) {
  HOLISTIC_REQUIRE_SHARED();
  const fs::path dir = temp_dir();
  const std::string photo = (holistic::testing::shared_dir() / "data/total3d-demo/2/img.jpg").string();
  const Result missing = run_with_env("HOLISTIC_PHOTO_DIR=" + (dir / "nowhere").string(),
                                      "detect " + photo + " -o " + (dir / "obs.json").string());
  EXPECT_EQ(missing.code, 2) << missing.out;
  EXPECT_NE(missing.out.find("make photo-deps"), std::string::npos) << missing.out;
  EXPECT_FALSE(fs::exists(dir / "obs.json"));
  const Result run_missing = run_with_env("HOLISTIC_PHOTO_DIR=" + (dir / "nowhere").string(),
                                          "run " + photo + " -o " + (dir / "out.json").string());
  EXPECT_EQ(run_missing.code, 2) << run_missing.out;
  EXPECT_FALSE(fs::exists(dir / "out.json"));
  const Result not_photo = run("detect " + demo() + " -o " + (dir / "obs.json").string());
  EXPECT_EQ(not_photo.code, 2) << not_photo.out;
  if (std::system((holistic::testing::source_dir() / "scripts/install-photo-deps").string().append(" --check > /dev/null 2>&1").c_str()) != 0) {
    fs::remove_all(dir);
    GTEST_SKIP() << "photo detectors not installed (run: make photo-deps); the rest is checked";
  }
  const std::string K = (holistic::testing::shared_dir() / "data/total3d-demo/2/cam_K.txt").string();
  const Result d = run("detect " + photo + " --K " + K + " -o " + (dir / "obs.json").string());
  ASSERT_EQ(d.code, 0) << d.out;
  const nlohmann::json obs = nlohmann::json::parse(slurp(dir / "obs.json"));
  ASSERT_TRUE(obs.contains("objects"));
  int chairs = 0;
  for (const auto& o : obs["objects"]) chairs += o["label"] == "chair";
  EXPECT_GE(chairs, 2);  // four chairs stand in the photo
  EXPECT_TRUE(obs["meta"]["detect"]["models"].contains("objects"));
  EXPECT_EQ(obs["image"]["width"], 730);
  // Deterministic: the same photo gives the same document.
  const Result again = run("detect " + photo + " --K " + K + " -o " + (dir / "obs2.json").string() + " -q");
  ASSERT_EQ(again.code, 0) << again.out;
  EXPECT_EQ(slurp(dir / "obs.json"), slurp(dir / "obs2.json"));
  // run on those detections: every object rests on the floor or on another object
  // within 5 cm, or has a wall as its parent (inference's contact step), and none is
  // left without a parent (the photo has no one holding anything).
  const Result ro = run("run " + (dir / "obs.json").string() + " -o " + (dir / "objects.json").string() + " -q");
  ASSERT_EQ(ro.code, 0) << ro.out;
  const nlohmann::json placed = nlohmann::json::parse(slurp(dir / "objects.json"));
  const auto& room = placed["layout"]["box3d"];
  const double floor_z = room["center"][2].get<double>() - 0.5 * room["size"][2].get<double>();
  std::map<std::string, double> top;
  for (const auto& o : placed["objects"])
    top[o["id"]] = o["box3d"]["center"][2].get<double>() + 0.5 * o["box3d"]["size"][2].get<double>();
  int resting = 0;
  for (const auto& o : placed["objects"]) {
    const double bottom = o["box3d"]["center"][2].get<double>() - 0.5 * o["box3d"]["size"][2].get<double>();
    for (const auto& r : placed["relations"]["support"]) {
      if (r["child"] != o["id"]) continue;
      const std::string parent = r["parent"];
      resting += parent == "wall" || std::abs(bottom - (parent == "floor" ? floor_z : top.at(parent))) <= 0.05;
    }
  }
  EXPECT_GE(placed["objects"].size(), 3u);
  EXPECT_EQ(resting, static_cast<int>(placed["objects"].size())) << slurp(dir / "objects.json");
  // run on the photo alone: people from the pose model on a COCO photo.
  const std::string people = (holistic::testing::shared_dir() / "data/coco-keypoints/000000196141.jpg").string();
  const Result r = run("run " + people + " -o " + (dir / "out.json").string() + " -q");
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json out = nlohmann::json::parse(slurp(dir / "out.json"));
  ASSERT_TRUE(out.contains("humans"));
  EXPECT_GE(out["humans"].size(), 2u);
  EXPECT_TRUE(out["humans"][0].contains("joints3d"));
  fs::remove_all(dir);
}

// `holistic train priors` from the repository's data/: --check agrees with the shipped
// tables, -o writes the same bytes, and a missing data folder exits 2 naming it, writing
// nothing.
TEST(Cli, TrainPriorsCheckAndWrite) {
  HOLISTIC_REQUIRE_SHARED();
  const std::string tables = (holistic::testing::source_dir() / "data").string();
  const std::string data = (holistic::testing::shared_dir() / "data").string();
  const Result c = run("train priors --check -q --tables " + tables + " --data " + data);
  EXPECT_EQ(c.code, 0) << c.out;
  const fs::path dir = temp_dir();
  const Result w = run("train priors -q --tables " + tables + " --data " + data + " -o " + dir.string());
  ASSERT_EQ(w.code, 0) << w.out;
  EXPECT_TRUE(slurp(dir / "categories.json") == slurp(fs::path(tables) / "categories.json"));
  EXPECT_TRUE(slurp(dir / "hoi_priors.json") == slurp(fs::path(tables) / "hoi_priors.json"));
  const fs::path out2 = dir / "again";
  const Result bad = run("train priors --tables " + tables + " --data " + (dir / "nowhere").string() + " -o " +
                         out2.string());
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_NE(bad.out.find("nowhere"), std::string::npos) << bad.out;
  EXPECT_FALSE(fs::exists(out2));
  fs::remove_all(dir);
}

}  // namespace
