"""The Python package `holistic` (python/): documents to and from dicts, the stages
against the tool run as a process (byte for byte), errors as the tool reports them, the
numpy helpers, the GIL released during inference. Run by ctest with PYTHONPATH at
<build>/python and HOLISTIC_BIN the tool."""

import copy
import json
import os
import shutil
import subprocess
import sys
import tempfile
import threading
import unittest

import numpy as np

import holistic

BIN = os.environ.get("HOLISTIC_BIN", "holistic")
SOURCE = os.environ.get("HOLISTIC_SOURCE_DIR", os.path.join(os.path.dirname(__file__), ".."))
SHARED = os.environ.get("HOLISTIC_SHARED") or os.environ.get("HOLISTIC_SHARED_DIR") or os.path.join(SOURCE, "../shared")
DEMO = os.path.join(SOURCE, "examples", "demo")
SCENE = os.path.join(DEMO, "scene.json")
OBS = os.path.join(DEMO, "observations.json")
TRUTH = os.path.join(DEMO, "truth.json")
# Short schedules: the comparisons are of bytes, not of quality.
QUICK = {"phase1": {"iterations": 600}, "phase3": {"iterations": 600}, "phase4": {"iterations": 200}}


def tool(*args, cwd=None):
    p = subprocess.run([BIN, *args], capture_output=True, text=True, cwd=cwd)
    return p.returncode, p.stdout, p.stderr


def slurp(path):
    with open(path, "rb") as f:
        return f.read()


class Temp(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="holistic_python_test_")

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def path(self, name):
        return os.path.join(self.dir, name)

    def write_json(self, name, doc):
        with open(self.path(name), "w") as f:
            json.dump(doc, f)
        return self.path(name)


class Documents(Temp):
    def test_dict_scene_dict_round_trip(self):
        with open(SCENE) as f:
            raw = json.load(f)
        d = holistic.load(SCENE)
        self.assertEqual(d, raw)  # the file's JSON, once the reader has accepted it
        self.assertEqual(d["format"], holistic.SCENE_FORMAT)
        back = holistic.normalize(d)  # dict -> scene (C++) -> dict
        self.assertIsInstance(back["camera"]["K"], list)  # lists, not arrays
        self.assertIsInstance(back["objects"][0]["box3d"]["center"], list)
        # Every field comes back; numbers exactly, but joints3d, which goes through the
        # pose's parametrisation: within 1e-12 m.
        joints_back = [h.pop("joints3d") for h in back["humans"]]
        joints_raw = [h.pop("joints3d") for h in raw["humans"]]
        self.assertEqual(back, raw)
        np.testing.assert_allclose(joints_back, joints_raw, rtol=0, atol=1e-12)
        # The same reader and writer for a dict as for the file.
        self.assertEqual(holistic.dumps(d), holistic.dumps(SCENE))
        self.assertEqual(holistic.dumps(holistic.dumps(SCENE)), holistic.dumps(holistic.normalize(SCENE)))

    def test_a_dict_gives_the_files_result(self):
        # The dict of a file and the file itself are the same input: infer's outputs match.
        config = self.write_json("c.json", QUICK)
        out = self.path("cli.json")
        self.assertEqual(tool("infer", SCENE, "-o", out, "--seed", "3", "--config", config)[0], 0)
        self.assertEqual(holistic.infer(holistic.load(SCENE), QUICK, seed=3).text.encode(), slurp(out))
        with open(SCENE) as f:
            self.assertEqual(holistic.infer(f.read(), QUICK, seed=3).text.encode(), slurp(out))  # JSON text
        holistic.save(holistic.load(SCENE), self.path("saved.json"))
        self.assertEqual(slurp(self.path("saved.json")).decode(), holistic.dumps(SCENE))

    def test_unknown_keys_survive(self):
        d = holistic.load(SCENE)
        d["x_lab"] = {"run": 4, "notes": ["a", "b"]}
        d["objects"][0]["x_extra"] = [1, 2.5]
        back = holistic.normalize(d)
        self.assertEqual(back["x_lab"], {"run": 4, "notes": ["a", "b"]})
        self.assertEqual(back["objects"][0]["x_extra"], [1, 2.5])

    def test_numpy_values_are_accepted(self):
        d = holistic.load(SCENE)
        d["camera"]["K"] = np.array(d["camera"]["K"])
        d["objects"][0]["score"] = np.float64(0.5)
        back = holistic.loads(holistic.dumps(d))
        self.assertEqual(back["camera"]["K"], holistic.load(SCENE)["camera"]["K"])
        self.assertEqual(back["objects"][0]["score"], 0.5)

    def test_validate_says_what_the_tool_says(self):
        code, out, _ = tool("validate", SCENE)
        self.assertEqual(code, 0)
        v = holistic.validate(SCENE)
        self.assertEqual(v["summary"] + "\n", out)
        self.assertEqual(v["objects"], len(holistic.load(SCENE)["objects"]))
        self.assertTrue(v["layout"])


class Errors(Temp):
    def bad_document(self):
        d = holistic.load(SCENE)
        box = d["objects"][1]["bbox2d"]
        d["objects"][1]["bbox2d"] = [box[2], box[1], box[0], box[3]]  # x1 > x2
        return d

    def test_bad_file_raises_the_tools_message(self):
        path = self.write_json("bad.json", self.bad_document())
        code, _, err = tool("validate", path)
        self.assertEqual(code, 2)
        for call in (lambda: holistic.validate(path), lambda: holistic.infer(path), lambda: holistic.load(path),
                     lambda: holistic.run(path)):
            with self.assertRaises(holistic.SceneError) as c:
                call()
            self.assertEqual("holistic validate: " + str(c.exception) + "\n", err)
            self.assertEqual(c.exception.file, path)
            self.assertEqual(c.exception.json_path, "/objects/1/bbox2d")
            self.assertIn("must be less than", c.exception.reason)
        self.assertTrue(issubclass(holistic.SceneError, ValueError))

    def test_bad_dict_names_the_same_json_path(self):
        path = self.write_json("bad.json", self.bad_document())
        _, _, err = tool("validate", path)
        with self.assertRaises(holistic.SceneError) as c:
            holistic.infer(self.bad_document())
        self.assertEqual(c.exception.file, "<dict>")
        self.assertEqual(c.exception.json_path, "/objects/1/bbox2d")
        self.assertEqual("holistic validate: " + str(c.exception).replace("<dict>", path, 1) + "\n", err)

    def test_non_finite_number_in_a_dict_is_reported_at_its_path(self):
        d = holistic.load(SCENE)
        d["objects"][0]["box3d"]["center"][2] = float("nan")
        with self.assertRaises(holistic.SceneError) as c:
            holistic.validate(d)
        self.assertEqual(c.exception.json_path, "/objects/0/box3d/center/2")
        self.assertIn("not finite", c.exception.reason)

    def test_not_json_text_and_missing_file(self):
        with self.assertRaises(holistic.SceneError) as c:
            holistic.loads('{"format": ')
        self.assertIn("not valid JSON at line 1, column 12", str(c.exception))
        self.assertEqual(c.exception.file, "<text>")
        missing = self.path("nothing.json")
        _, _, err = tool("validate", missing)
        with self.assertRaises(holistic.SceneError) as c:
            holistic.load(missing)
        self.assertEqual("holistic validate: " + str(c.exception) + "\n", err)

    def test_bad_options_as_for_a_config_file(self):
        config = self.write_json("c.json", {"phase1": {"iterationz": 5}})
        code, _, err = tool("infer", SCENE, "-o", self.path("o.json"), "--config", config)
        self.assertEqual(code, 2)
        with self.assertRaises(holistic.OptionsError) as c:
            holistic.infer(SCENE, phase1={"iterationz": 5})
        self.assertEqual(err, "holistic infer: " + str(c.exception).replace("options", config, 1) + "\n")
        self.assertTrue(issubclass(holistic.OptionsError, ValueError))
        with self.assertRaises(holistic.OptionsError):
            holistic.infer(SCENE, downhill_probability=2.0)  # validate()'s range
        self.assertFalse(os.path.exists(self.path("o.json")))

    def test_scene_without_3d_state(self):
        _, _, err = tool("infer", OBS, "-o", self.path("o.json"))
        with self.assertRaises(holistic.SceneError) as c:
            holistic.infer(OBS)
        self.assertEqual("holistic infer: " + str(c.exception) + "\n", err)


class Stages(Temp):
    def test_infer_equals_the_tool_byte_for_byte(self):
        config = self.write_json("c.json", QUICK)
        out = self.path("cli.json")
        self.assertEqual(tool("infer", SCENE, "-o", out, "--seed", "7", "--config", config)[0], 0)
        cli = slurp(out)
        r = holistic.infer(SCENE, QUICK, seed=7)
        r.write(self.path("py.json"))
        self.assertEqual(slurp(self.path("py.json")), cli)
        # From a dict, with the options as keyword arguments: the same bytes.
        self.assertEqual(holistic.infer(holistic.load(SCENE), seed=7, **QUICK).text.encode(), cli)
        # The seed matters, and the report is a dict.
        other = holistic.infer(SCENE, QUICK, seed=8)
        self.assertNotEqual(other.text.encode(), cli)
        self.assertLess(r.report["total_after"], r.report["total_before"])
        self.assertEqual(r.report["proposals"], sum(p["proposals"] for p in r.report["phases"]))
        self.assertEqual(set(r.report["terms_after"]), set(r.scene["energy"]["terms"]))

    def test_infer_trace_equals_the_tools(self):
        config = self.write_json("c.json", QUICK)
        self.assertEqual(tool("infer", SCENE, "-o", self.path("o.json"), "--config", config, "--trace",
                              self.path("cli.csv"))[0], 0)
        r = holistic.infer(SCENE, QUICK, trace=True)
        r.write_trace(self.path("py.csv"))
        self.assertEqual(slurp(self.path("py.csv")), slurp(self.path("cli.csv")))

    def test_run_and_init_equal_the_tool(self):
        config = self.write_json("c.json", QUICK)
        out, init_out = self.path("run.json"), self.path("init.json")
        self.assertEqual(tool("run", OBS, "-o", out, "--init-output", init_out, "--seed", "5", "--config", config)[0], 0)
        r = holistic.run(OBS, QUICK, seed=5, output=out)
        self.assertEqual(r.text.encode(), slurp(out))
        self.assertEqual(r.initial_text.encode(), slurp(init_out))
        self.assertIn("init", r.report)
        self.assertIn("infer", r.report)
        self.assertEqual(tool("init", OBS, "-o", self.path("i.json"), "--seed", "5")[0], 0)
        i = holistic.init(OBS, seed=5, output=self.path("i.json"))
        self.assertEqual(i.text.encode(), slurp(self.path("i.json")))
        self.assertIn("summary", i.report)
        # Known camera values, as --pitch --roll --height.
        self.assertEqual(tool("init", OBS, "-o", self.path("k.json"), "--pitch", "-12", "--roll", "1",
                              "--height", "1.3")[0], 0)
        k = holistic.init(OBS, output=self.path("k.json"), pitch_deg=-12, roll_deg=1, height_m=1.3)
        self.assertEqual(k.text.encode(), slurp(self.path("k.json")))
        self.assertNotEqual(k.text, holistic.init(OBS, output=self.path("k.json")).text)
        code, _, err = tool("init", OBS, "-o", self.path("k2.json"), "--pitch", "3")
        with self.assertRaises(holistic.OptionsError) as c:
            holistic.init(OBS, pitch_deg=3)
        self.assertEqual(err, "holistic init: " + str(c.exception) + "\n")

    def test_run_on_a_total3d_folder_equals_the_tool(self):
        folder = os.path.join(SHARED, "data", "total3d-demo", "1")
        if not os.path.isdir(folder):
            self.skipTest("../shared/data not found (set HOLISTIC_SHARED); skipping real-data test")
        config = self.write_json("c.json", QUICK)
        out = self.path("t3d.json")
        self.assertEqual(tool("run", folder, "-o", out, "--config", config)[0], 0)
        r = holistic.run(folder, QUICK, output=out)
        self.assertEqual(r.text.encode(), slurp(out))
        self.assertGreater(len(r.scene["objects"]), 0)

    def test_evaluate_equals_eval_json(self):
        code, out, _ = tool("eval", SCENE, TRUTH, "--json")
        self.assertEqual(code, 0)
        self.assertEqual(holistic.evaluate(SCENE, TRUTH), json.loads(out))
        self.assertEqual(holistic.evaluate(holistic.load(SCENE), holistic.load(TRUTH)), json.loads(out))
        self.assertEqual(holistic.evaluate(TRUTH, TRUTH)["iou3d"], 1.0)

    def test_render_draws_the_pictures(self):
        r = holistic.infer(SCENE, QUICK, trace=True)
        try:
            written = holistic.render(r, self.path("pics"), compare=TRUTH, trace=r)
        except RuntimeError as e:  # no image module in this build
            self.skipTest(str(e))
        names = {os.path.basename(p) for p in written["written"]}
        self.assertTrue({"overlay.png", "topdown.png", "scene.glb", "viewer.html", "trace.png"} <= names, names)
        self.assertEqual([f for f in os.listdir(os.getcwd()) if f.startswith(".holistic-")], [])
        with self.assertRaises(holistic.SceneError):
            holistic.render(self.path("none.json"), self.path("pics2"))


class Example(Temp):
    def test_the_notebook_script_runs(self):
        folder = os.path.join(SHARED, "data", "total3d-demo", "1")
        if not os.path.isdir(folder):
            self.skipTest("../shared/data not found (set HOLISTIC_SHARED); skipping the example")
        try:
            import matplotlib  # noqa: F401
        except ImportError:
            self.skipTest("matplotlib is not installed (apt-get install python3-matplotlib); skipping the example")
        p = subprocess.run([sys.executable, os.path.join(SOURCE, "examples", "total3d_notebook.py"), folder,
                            "--out", self.dir], capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        for f in ("total3d_topdown.png", "office_topdown.png", "total3d.json", "office_render/topdown.png"):
            self.assertTrue(os.path.exists(self.path(f)), f)
        self.assertIn("iou3d", p.stdout)
        # The document it wrote is `holistic run`'s.
        out = self.path("cli.json")
        self.assertEqual(tool("run", folder, "-o", out)[0], 0)
        r = holistic.run(folder, output=out)
        self.assertEqual(slurp(self.path("total3d.json")), r.text.encode())


class Arrays(unittest.TestCase):
    def test_corners_round_trip_and_order(self):
        d = holistic.load(SCENE)
        box = d["objects"][0]["box3d"]
        c = holistic.corners(d["objects"][0])
        self.assertEqual(c.shape, (8, 3))
        # Bottom face first, at centre - sz/2; top face at centre + sz/2.
        np.testing.assert_allclose(c[:4, 2], box["center"][2] - box["size"][2] / 2, atol=1e-12)
        np.testing.assert_allclose(c[4:, 2], box["center"][2] + box["size"][2] / 2, atol=1e-12)
        back = holistic.box_from_corners(c)
        np.testing.assert_allclose(back["center"], box["center"], atol=1e-12)
        np.testing.assert_allclose(back["size"], box["size"], atol=1e-12)
        self.assertAlmostEqual(np.cos(back["yaw"] - box["yaw"]), 1.0, places=12)
        with self.assertRaises(ValueError):
            holistic.box_from_corners(c[[1, 0, 2, 3, 4, 5, 6, 7]])  # not the format's order

    def test_corner_by_hand(self):
        # yaw 90 degrees: local (-sx/2, -sy/2) = (-1, -0.5) turns to world (0.5, -1).
        c = holistic.corners({"center": [0, 0, 1], "size": [2, 1, 2], "yaw": np.pi / 2})
        np.testing.assert_allclose(c[0], [0.5, -1, 0], atol=1e-12)
        np.testing.assert_allclose(c[6], [-0.5, 1, 2], atol=1e-12)

    def test_joints_and_K_both_ways(self):
        d = holistic.load(SCENE)
        j = holistic.joints(d, "h1")
        self.assertEqual(j.shape, (17, 3))
        np.testing.assert_array_equal(j, np.asarray(d["humans"][0]["joints3d"]))
        holistic.set_joints(d, 0, j + [0, 0, 0.1])
        self.assertIsInstance(d["humans"][0]["joints3d"][0], list)
        self.assertAlmostEqual(d["humans"][0]["joints3d"][0][2], j[0, 2] + 0.1)
        K = holistic.K(d)
        self.assertEqual(K[0, 0], 530.0)
        holistic.set_K(d, K * [[2], [2], [1]])
        self.assertEqual(holistic.loads(holistic.dumps(d))["camera"]["K"][0][0], 1060.0)
        with self.assertRaises(ValueError):
            holistic.set_joints(d, 0, np.zeros((16, 3)))
        pts, layout = holistic.keypoints(holistic.load(OBS), 0)
        self.assertEqual(pts.shape[1], 3)
        self.assertIsInstance(layout, str)


class Threads(unittest.TestCase):
    def test_gil_released_during_inference(self):
        # Another Python thread stamps the time every millisecond while infer runs. Had
        # the call held the GIL, no stamp could fall inside it after its first instant.
        import time
        stamps, done = [], threading.Event()

        def tick():
            while not done.is_set():
                stamps.append(time.monotonic())
                time.sleep(0.001)

        t = threading.Thread(target=tick)
        t.start()
        options = {"phase1": {"iterations": 60000}, "phase3": {"iterations": 60000}}
        t0 = time.monotonic()
        holistic.infer(SCENE, options)
        t1 = time.monotonic()
        done.set()
        t.join()
        inside = [s for s in stamps if t0 <= s <= t1]
        self.assertGreater(t1 - t0, 0.05, "the call was too short to tell")
        self.assertTrue(inside, "no other thread ran during the call")
        self.assertGreater((inside[-1] - inside[0]) / (t1 - t0), 0.5)

    def test_threads_give_the_sequential_results(self):
        seeds = [1, 2, 3, 4]
        sequential = [holistic.infer(SCENE, QUICK, seed=s).text for s in seeds]
        results = {}

        def work(s):
            results[s] = holistic.infer(SCENE, QUICK, seed=s).text

        threads = [threading.Thread(target=work, args=(s,)) for s in seeds]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        self.assertEqual([results[s] for s in seeds], sequential)


if __name__ == "__main__":
    unittest.main()
