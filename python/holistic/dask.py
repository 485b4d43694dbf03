"""`holistic batch` over a Dask cluster.

    python3 -m holistic.dask INPUTS... -o OUTDIR [--route infer|run] [--scheduler ADDR | --local N]

INPUTS are taken as `holistic batch` takes them (scene documents, folders of them,
Total3D folders, list files), with the batch layer's own planning: the same names, the
same OUTDIR/<name>.json, byte for byte the single command's result, the same resume
(outputs already in OUTDIR are skipped unless --force; a killed run's temporaries are
removed) and OUTDIR/summary.json in the batch's format. Each input is one Dask task
that computes and writes its document atomically, so the workers must see the inputs
and OUTDIR at the same paths (one machine, or a shared file system). Progress comes
from dask.distributed's progress bar; the scheduler's dashboard shows it too.
"""

import argparse
import os
import sys
import time

from . import _holistic

_ROUTES = ("infer", "run")


def _task(item, out_dir, route, options_text, options_name, seed):
    # Runs on a worker: the batch command's job for one input (the GIL released).
    from holistic import _holistic as h
    entry = h.batch_job(item, out_dir, route, options_text, options_name, seed)
    entry["input"] = item
    return entry


def _read_config(path):
    if not path:
        return "", "options"
    try:
        with open(path, encoding="utf-8") as f:
            return f.read(), path
    except OSError:
        raise _holistic.OptionsError(path + ": cannot open the config file") from None


def run_dask(inputs, out_dir, *, route="infer", client=None, seed=None, config=None, options=None,
             force=False, progress=False):
    """Maps `route` over INPUTS on `client` (a distributed.Client) and writes OUTDIR as
    `holistic batch` does. config: a JSON file of inference options (as --config);
    options: the same as a dict (not both). Returns the summary (dict), also written to
    OUTDIR/summary.json, plus 'internal_failure' (a task failed by a defect or a lost
    worker rather than by bad input)."""
    import json

    from distributed import progress as dask_progress, wait

    if route not in _ROUTES:
        raise _holistic.OptionsError("route must be infer or run")
    if config and options:
        raise _holistic.OptionsError("give config or options, not both")
    options_text, options_name = _read_config(config)
    if options:
        options_text = json.dumps(options)
    # The same checks the command makes before it starts: bad options stop everything.
    _holistic.check_infer_options(options_text, options_name, seed, route == "run")
    out_dir = os.fspath(out_dir)
    plan = _holistic.plan_batch([os.fspath(p) for p in inputs])
    _holistic.batch_prepare(out_dir, plan["inputs"])

    start = time.monotonic()
    entries = [None] * len(plan["inputs"])
    todo = []
    for i, item in enumerate(plan["inputs"]):
        if not force and _holistic.batch_finished(out_dir, item["name"]):
            entries[i] = {"input": item, "status": "skipped"}
        else:
            todo.append(i)
    futures = client.map(_task, [plan["inputs"][i] for i in todo], out_dir=out_dir, route=route,
                         options_text=options_text, options_name=options_name, seed=seed, pure=False)
    if progress and futures:
        dask_progress(futures)
    wait(futures)
    for i, future in zip(todo, futures):
        if future.status == "finished":
            entries[i] = future.result()
        else:  # the task itself failed (a worker lost, a defect): an internal failure
            entries[i] = {"input": plan["inputs"][i], "status": "failed", "internal": True,
                          "message": f"{plan['inputs'][i]['path']}: internal error: {future.exception()!r}"}
    wall = time.monotonic() - start
    # summary.json's "threads": the cluster's worker threads (the batch's -j).
    workers = sum(w.get("nthreads", 1) for w in client.scheduler_info().get("workers", {}).values()) or 1
    summary = json.loads(_holistic.batch_summary(out_dir, route, workers, wall, entries, plan["problems"]))
    summary["internal_failure"] = any(e.get("internal") for e in entries)  # not in summary.json
    return summary


def _print_table(summary, out_dir):
    c, t = summary["counts"], summary["timings"]
    print(f"dask: {c['inputs']} inputs -> {out_dir} (route {summary['route']}, {summary['threads']} worker threads)")
    print(f"  {'done':<9} {c['done']:7d}\n  {'skipped':<9} {c['skipped']:7d}   (outputs already there)\n"
          f"  {'failed':<9} {c['failed']:7d}")
    p = t["per_scene_ms"]
    print(f"  {'wall':<9} {t['wall_s']:7.2f} s   {t['scenes_per_s']:.1f} scenes/s   per scene: mean "
          f"{p['mean']:.1f} ms, median {p['median']:.1f} ms, max {p['max']:.1f} ms")
    if summary["failures"]:
        print("failures:")
        for f in summary["failures"]:
            print(f"  {f['message'] if 'name' in f else f['input'] + ': ' + f['message']}")
    print(f"summary in {os.path.join(out_dir, 'summary.json')}")


def main(argv=None):
    parser = argparse.ArgumentParser(
        prog="python3 -m holistic.dask",
        description="Run infer or run on many scenes on a Dask cluster, writing what `holistic batch` writes.",
        epilog="INPUTS, names, resume and summary.json are `holistic batch`'s (holistic batch --help). "
               "Every input runs with the same seed, so OUTDIR/<name>.json is byte for byte "
               "`holistic infer IN -o OUTDIR/<name>.json` (or run). The workers must see INPUTS and OUTDIR "
               "at the same paths. Exit codes: 0 all done, 2 some input bad (or bad usage), 1 internal "
               "failure. Example: python3 -m holistic.dask scenes/ -o results --local 2")
    parser.add_argument("inputs", nargs="+", help="scene documents, folders of them, Total3D folders, list files")
    parser.add_argument("-o", "--out", required=True, help="folder for OUTDIR/<name>.json and summary.json")
    parser.add_argument("--route", choices=_ROUTES, default="infer",
                        help="infer (default): documents with a rough 3D state; run: 2D observations, Total3D folders")
    where = parser.add_mutually_exclusive_group()
    where.add_argument("--scheduler", help="address of a running scheduler (tcp://host:8786)")
    where.add_argument("--local", type=int, metavar="N",
                       help="a LocalCluster of N worker processes (default: one per core)")
    parser.add_argument("--threads", type=int, default=1, metavar="T",
                        help="threads per LocalCluster worker (default 1; inference releases the GIL, so a second "
                             "thread computes while the first waits for its file to reach the disk)")
    parser.add_argument("--seed", type=int, help="random seed of every input (default 1, as infer and run)")
    parser.add_argument("--config", help="JSON file of inference options, as for `holistic infer`")
    parser.add_argument("--force", action="store_true", help="redo inputs whose results are already in OUTDIR")
    parser.add_argument("-q", "--quiet", action="store_true", help="no progress bar and no summary table")
    try:
        args = parser.parse_args(argv)
    except SystemExit as e:
        return 0 if e.code == 0 else 2
    if args.local is not None and args.local < 1:
        print("holistic.dask: --local needs at least one worker", file=sys.stderr)
        return 2
    if args.threads < 1 or (args.threads != 1 and args.scheduler):
        print("holistic.dask: --threads is a positive number, for a LocalCluster", file=sys.stderr)
        return 2
    if args.seed is not None and args.seed < 0:
        print("holistic.dask: --seed must be a non-negative integer", file=sys.stderr)
        return 2
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        print("holistic.dask: dask.distributed is not installed (Debian: apt-get install python3-distributed)",
              file=sys.stderr)
        return 1
    cluster = None
    try:
        if args.scheduler:
            client = Client(args.scheduler)
        else:
            cluster = LocalCluster(n_workers=args.local or os.cpu_count() or 1, threads_per_worker=args.threads,
                                   processes=True, dashboard_address=None)
            client = Client(cluster)
        try:
            summary = run_dask(args.inputs, args.out, route=args.route, client=client, seed=args.seed,
                               config=args.config, force=args.force, progress=not args.quiet)
        finally:
            client.close()
    except (_holistic.SceneError, _holistic.OptionsError) as e:
        print(f"holistic.dask: {e}", file=sys.stderr)
        return 2
    except RuntimeError as e:  # OUTDIR cannot be made, summary.json cannot be written
        print(f"holistic.dask: {e}", file=sys.stderr)
        return 2
    finally:
        if cluster is not None:
            cluster.close()
    for f in summary["failures"]:
        print(f"holistic.dask: {f['message'] if 'name' in f else f['input'] + ': ' + f['message']}", file=sys.stderr)
    if not args.quiet:
        _print_table(summary, args.out)
    if summary["internal_failure"]:
        return 1
    return 2 if summary["counts"]["failed"] else 0


if __name__ == "__main__":
    sys.exit(main())
