"""holistic.dask against `holistic batch`: a 2-worker LocalCluster over 20 synthetic
scenes writes the same files byte for byte, resumes the same way, and the command
(`python3 -m holistic.dask`) reports bad inputs as the batch does. Skips with a message
when dask.distributed is not installed."""

import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import holistic
import holistic.dask as hdask

BIN = os.environ.get("HOLISTIC_BIN", "holistic")

try:
    import distributed
except ImportError:
    distributed = None


def results_of(folder):
    """Every file of a result folder but summary.json (it holds timings), by name."""
    out = {}
    for root, _, files in os.walk(folder):
        for f in files:
            p = os.path.join(root, f)
            if f != "summary.json":
                with open(p, "rb") as fh:
                    out[os.path.relpath(p, folder)] = fh.read()
    return out


def summary_of(folder):
    with open(os.path.join(folder, "summary.json")) as f:
        s = json.load(f)
    for r in s["results"]:
        r.pop("ms", None)
        r["output"] = os.path.relpath(r["output"], folder) if "output" in r else None
    return s


@unittest.skipIf(distributed is None, "dask.distributed is not installed (apt-get install python3-distributed); "
                                      "skipping the Dask runner's tests")
class DaskRunner(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="holistic_dask_test_")
        synth = os.path.join(cls.dir, "scenes")
        subprocess.run([BIN, "synth", "--count", "20", "--seed", "11", "--out", synth], check=True,
                       capture_output=True)
        cls.scenes = sorted(os.path.join(synth, d) for d in os.listdir(synth)
                            if os.path.isdir(os.path.join(synth, d)))
        assert len(cls.scenes) == 20, cls.scenes
        # A list file, as `holistic batch` takes it: the starting states of the 20 scenes.
        cls.listing = os.path.join(cls.dir, "inits.lst")
        with open(cls.listing, "w") as f:
            f.write("# the synthetic scenes' init.json\n")
            for s in cls.scenes:
                f.write(os.path.relpath(os.path.join(s, "init.json"), cls.dir) + "\n")
        cls.cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                               dashboard_address=None)
        cls.client = distributed.Client(cls.cluster)

    @classmethod
    def tearDownClass(cls):
        cls.client.close()
        cls.cluster.close()
        shutil.rmtree(cls.dir, ignore_errors=True)

    def cli_batch(self, out, *args):
        return subprocess.run([BIN, "batch", *args, "-o", out, "-q"], capture_output=True, text=True)

    def test_two_workers_equal_the_batch_and_resume_as_it_does(self):
        cli, dask = os.path.join(self.dir, "cli"), os.path.join(self.dir, "dask")
        self.assertEqual(self.cli_batch(cli, self.listing, "-j", "2").returncode, 0)
        s = hdask.run_dask([self.listing], dask, client=self.client)
        self.assertEqual(s["counts"], {"inputs": 20, "done": 20, "skipped": 0, "failed": 0})
        self.assertEqual(s["threads"], 2)
        self.assertFalse(s["internal_failure"])
        expected = results_of(cli)
        self.assertEqual(len(expected), 20)
        self.assertEqual(results_of(dask), expected)  # byte for byte, names included
        cli_summary, dask_summary = summary_of(cli), summary_of(dask)
        for key in ("format", "route", "counts", "failures", "results"):
            self.assertEqual(dask_summary[key], cli_summary[key], key)

        # Resume: three results gone and a killed write's temporary left behind.
        gone = sorted(expected)[:3]
        for name in gone:
            os.remove(os.path.join(dask, name))
        stale = os.path.join(dask, gone[0] + ".tmp.12345")
        with open(stale, "w") as f:
            f.write("half")
        s = hdask.run_dask([self.listing], dask, client=self.client)
        self.assertEqual(s["counts"], {"inputs": 20, "done": 3, "skipped": 17, "failed": 0})
        self.assertFalse(os.path.exists(stale))
        self.assertEqual(results_of(dask), expected)
        ran = sorted(r["name"] + ".json" for r in s["results"] if r["status"] == "done")
        self.assertEqual(ran, gone)
        # --force redoes everything, to the same bytes.
        s = hdask.run_dask([self.listing], dask, client=self.client, force=True)
        self.assertEqual(s["counts"]["done"], 20)
        self.assertEqual(results_of(dask), expected)

    def test_seed_and_options_as_the_batch_takes_them(self):
        config = os.path.join(self.dir, "quick.json")
        with open(config, "w") as f:
            json.dump({"phase1": {"iterations": 500}, "phase3": {"iterations": 500}}, f)
        inputs = [os.path.join(s, "init.json") for s in self.scenes[:4]]
        cli, dask = os.path.join(self.dir, "cli_seed"), os.path.join(self.dir, "dask_seed")
        self.assertEqual(self.cli_batch(cli, *inputs, "--seed", "9", "--config", config).returncode, 0)
        hdask.run_dask(inputs, dask, client=self.client, seed=9, config=config)
        self.assertEqual(results_of(dask), results_of(cli))
        with self.assertRaises(holistic.OptionsError):
            hdask.run_dask(inputs, dask, client=self.client, options={"phase1": {"iterationz": 1}})

    def test_command_run_route_with_a_bad_input(self):
        bad = os.path.join(self.dir, "broken", "obs.json")
        os.makedirs(os.path.dirname(bad), exist_ok=True)
        with open(bad, "w") as f:
            f.write('{"format": "holistic-scene/1", "camera": {"K": [[1, 0, 0], [0, 1, 0]]}}')
        inputs = [os.path.join(s, "obs.json") for s in self.scenes[:3]] + [bad]
        cli, dask = os.path.join(self.dir, "cli_run"), os.path.join(self.dir, "dask_run")
        self.assertEqual(self.cli_batch(cli, *inputs, "--route", "run").returncode, 2)
        p = subprocess.run([sys.executable, "-m", "holistic.dask", *inputs, "-o", dask, "--route", "run",
                            "--local", "1", "--threads", "2", "-q"], capture_output=True, text=True)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertEqual(results_of(dask), results_of(cli))
        self.assertEqual(len(results_of(dask)), 3)
        self.assertEqual(summary_of(dask)["failures"], summary_of(cli)["failures"])
        self.assertIn("/camera/K", summary_of(dask)["failures"][0]["message"])
        self.assertIn(summary_of(dask)["failures"][0]["message"], p.stderr)

    def test_command_with_a_running_scheduler(self):
        inputs = [os.path.join(s, "init.json") for s in self.scenes[:3]]
        cli, dask = os.path.join(self.dir, "cli_sched"), os.path.join(self.dir, "dask_sched")
        self.assertEqual(self.cli_batch(cli, *inputs, "--seed", "4").returncode, 0)
        p = subprocess.run([sys.executable, "-m", "holistic.dask", *inputs, "-o", dask, "--seed", "4",
                            "--scheduler", self.cluster.scheduler_address], capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(results_of(dask), results_of(cli))
        self.assertIn("3 inputs", p.stdout)  # the summary table
        self.assertEqual(summary_of(dask)["threads"], 2)  # the cluster's two worker threads

    def test_command_help_and_usage(self):
        p = subprocess.run([sys.executable, "-m", "holistic.dask", "--help"], capture_output=True, text=True)
        self.assertEqual(p.returncode, 0)
        self.assertIn("holistic batch", p.stdout)
        p = subprocess.run([sys.executable, "-m", "holistic.dask", "x.json"], capture_output=True, text=True)
        self.assertEqual(p.returncode, 2)  # no -o
        p = subprocess.run([sys.executable, "-m", "holistic.dask", "x.json", "-o", os.path.join(self.dir, "u"),
                            "--route", "run", "--local", "1", "-q"], capture_output=True, text=True)
        self.assertEqual(p.returncode, 2)  # a missing input is a problem of the batch
        self.assertIn("x.json", p.stderr)


if __name__ == "__main__":
    unittest.main()
