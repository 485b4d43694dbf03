"""holistic: single-view 3D holistic++ scene understanding (Chen, Huang et al., ICCV 2019).

The engine's C++ code, from Python. Scenes are dicts exactly as the scene format
(docs/scene-format.md) defines them, with lists, never arrays; the numpy helpers
(joints, keypoints, corners, K) convert where arrays help. Every function that takes a
scene takes a dict, a JSON string (text starting with '{'), a path (str or
os.PathLike: read as the tool reads files, so messages name the file) or a Result.

    import holistic
    r = holistic.run("../shared/data/total3d-demo/1", seed=7)   # init + infer
    r.scene["objects"][0]["box3d"]      # the parse graph, a dict
    r.report["infer"]["total_after"]    # reports are dicts
    r.write("out.json")                 # byte for byte `holistic run ... -o out.json --seed 7`

Bad input raises holistic.SceneError (a ValueError) whose message is the tool's exit-2
message, "<file>: <JSON path>: <reason>"; e.file, e.json_path and e.reason hold the
parts. Bad options raise holistic.OptionsError (a ValueError). Inference releases the
GIL, so threads run scenes in parallel. docs/python.md has the whole API.
"""

import json as _json
import math as _math
import os as _os
from collections.abc import Mapping as _Mapping


def _find_image_module():
    # The tool finds holistic-images.so beside its binary; the package finds it beside
    # itself: <build>/python/holistic -> <build>/lib, and installed
    # <prefix>/lib/python3/dist-packages/holistic -> <prefix>/lib.
    if _os.environ.get("HOLISTIC_IMAGES_MODULE"):
        return
    here = _os.path.dirname(_os.path.abspath(__file__))
    for rel in ("../../lib", "../../.."):
        candidate = _os.path.normpath(_os.path.join(here, rel, "holistic-images.so"))
        if _os.path.exists(candidate):
            _os.environ["HOLISTIC_IMAGES_MODULE"] = candidate
            return


_find_image_module()

from . import _holistic  # noqa: E402
from ._holistic import OptionsError, SceneError  # noqa: E402,F401

__version__ = _holistic.TOOL.split()[-1]
SCENE_FORMAT = _holistic.SCENE_FORMAT

__all__ = [
    "SceneError", "OptionsError", "Result", "load", "loads", "dumps", "normalize", "save", "validate",
    "init", "infer", "run", "evaluate", "render", "joints", "set_joints", "keypoints",
    "corners", "box_from_corners", "K", "set_K", "SCENE_FORMAT",
]

# ---------------------------------------------------------------------------- documents


def _to_plain(value):
    """A copy with numpy arrays and scalars as lists and numbers, and each non-finite
    float as a marker string that _document_text turns into the literal 1e400 (JSON has
    no NaN; the reader reports 1e400 at its JSON path, as it would in a file)."""
    if isinstance(value, _Mapping):
        return {k: _to_plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_to_plain(v) for v in value]
    if hasattr(value, "tolist") and not isinstance(value, (str, bytes)):  # numpy
        return _to_plain(value.tolist())
    if isinstance(value, float) and not _math.isfinite(value):
        return _MARK + ("-1e400" if value < 0 else "1e400")
    return value


_MARK = "\u0000holistic-non-finite:"


def _document_text(scene):
    try:
        return _json.dumps(scene, allow_nan=False, default=_default)
    except ValueError:  # a NaN or infinity somewhere
        import re
        text = _json.dumps(_to_plain(scene))
        return re.sub(r'"\\u0000holistic-non-finite:(-?1e400)"', r"\1", text)


def _default(value):
    if hasattr(value, "tolist"):
        return value.tolist()
    raise TypeError(f"{type(value).__name__} is not a JSON value of a scene document")


def _source(scene, name="<dict>"):
    if isinstance(scene, Result):
        return _holistic.Source(False, scene.text, "<result>")
    if isinstance(scene, _Mapping):
        return _holistic.Source(False, _document_text(scene), name)
    if isinstance(scene, str) and scene.lstrip().startswith("{"):
        return _holistic.Source(False, scene, "<text>")
    if isinstance(scene, (str, _os.PathLike)):
        return _holistic.Source(True, _os.fspath(scene))
    raise TypeError("a scene is a dict, a JSON string, a path or a holistic.Result, not "
                    + type(scene).__name__)


def _options(options, kwargs, name="options"):
    merged = {}
    if options is not None:
        if not isinstance(options, _Mapping):
            raise TypeError(f"{name} is a dict (the keys of a --config file, docs/inference.md)")
        merged.update(options)
    merged.update(kwargs)
    return _json.dumps(_to_plain(merged)) if (options is not None or kwargs) else ""


def load(path):
    """The document at `path` as a dict: checked by the C++ reader as the tool reads it
    (SceneError otherwise), then the file's JSON as it is."""
    path = _os.fspath(path)
    _holistic.validate(_holistic.Source(True, path))
    with open(path, encoding="utf-8") as f:
        return _json.load(f)


def loads(text):
    """A document from its JSON text: checked by the C++ reader, then the text's JSON as
    it is."""
    _holistic.validate(_holistic.Source(False, text, "<text>"))
    return _json.loads(text)


def dumps(scene):
    """The document as the tool writes it (two-space indentation, arrays of numbers on
    one line, pitch and roll beside cam_from_world); raises SceneError if it is bad."""
    return _holistic.normalize(_source(scene))


def normalize(scene):
    """The document as the scene layer reads and writes it back, as a dict: every key
    kept, pitch and roll beside cam_from_world. joints3d goes through the pose's
    parametrisation (scale, pelvis, yaw, local offsets), so its numbers may move in the
    last digit (about 1e-16 m)."""
    return _json.loads(dumps(scene))


def save(scene, path):
    """Writes dumps(scene) to `path` atomically."""
    _holistic.write_text_atomic(_os.fspath(path), dumps(scene))


def validate(scene):
    """Checks a document; returns what it holds (counts, and 'summary': the line
    `holistic validate` prints). Raises SceneError at the first problem."""
    return _holistic.validate(_source(scene))


# ----------------------------------------------------------------------------- results


class Result:
    """What init, infer and run return.

    text     the output document, exactly as the tool writes it
    scene    the same as a dict (parsed on first use)
    report   the run's report (dict)
    initial  run only: the scene as init left it (dict); initial_text its text
    warnings the import adapters' warnings (list of str)
    trace    the annealing trace as CSV text when trace=True was asked, else None
    """

    def __init__(self, text, report, warnings=(), trace=None, initial_text=None):
        self.text = text
        self.report = report
        self.warnings = list(warnings)
        self.trace = trace or None
        self.initial_text = initial_text
        self._scene = None
        self._initial = None

    @property
    def scene(self):
        if self._scene is None:
            self._scene = _json.loads(self.text)
        return self._scene

    @property
    def initial(self):
        if self._initial is None and self.initial_text is not None:
            self._initial = _json.loads(self.initial_text)
        return self._initial

    def write(self, path):
        """Writes the output document atomically, the bytes `holistic infer/run -o` writes."""
        _holistic.write_text_atomic(_os.fspath(path), self.text)

    def write_initial(self, path):
        if self.initial_text is None:
            raise ValueError("only run() keeps init's scene")
        _holistic.write_text_atomic(_os.fspath(path), self.initial_text)

    def write_trace(self, path):
        if self.trace is None:
            raise ValueError("no trace: call with trace=True")
        _holistic.write_text_atomic(_os.fspath(path), self.trace)

    def __repr__(self):
        s = self.scene
        return (f"<holistic.Result: {len(s.get('objects', []))} objects, "
                f"{len(s.get('humans', []))} humans>")


# ------------------------------------------------------------------------------ stages


def infer(scene, options=None, *, seed=None, trace=False, **kwargs):
    """Joint inference (`holistic infer`) on a document with 2D observations and a
    rough 3D state. Options as a dict, keyword arguments or both (the keys of a --config
    file: seed, use_hoi, use_physics, phase1={'iterations': ...}, weights={...}, ...;
    docs/inference.md); seed= as --seed. Returns a Result; the GIL is released while it
    runs."""
    text, report, csv = _holistic.infer(_source(scene), _options(options, kwargs), seed, bool(trace))
    return Result(text, _json.loads(report), trace=csv)


def init(observations, *, seed=None, output=None, import_options=None, pitch_deg=None, roll_deg=None,
         height_m=None, refine_camera=True):
    """`holistic init`: camera, layout, objects, poses and actions from the 2D
    observations. `observations` is a scene or any input `holistic run` takes (a
    Total3D folder, a detections / OpenPose / COCO / SUN RGB-D label file) given by path;
    import_options as the flags of `holistic import` without dashes ({'K': path,
    'fov': 60, 'size': '640x480', 'min_score': 0.3, ...}). `output`: where the result
    will be written, so that image.path is relative to its folder (default: the current
    folder). Known camera values as `holistic init`'s --pitch and --roll (degrees,
    together), --height (metres above the floor) and --no-refine-camera
    (refine_camera=False). Returns a Result."""
    text, report, warnings = _holistic.init(
        _source(observations), _os.fspath(output or "result.json"),
        _options(import_options, {}, "import_options"), seed, pitch_deg, roll_deg, height_m, bool(refine_camera))
    return Result(text, _json.loads(report), warnings)


def run(observations, options=None, *, seed=None, output=None, import_options=None, trace=False, **kwargs):
    """`holistic run`: init then infer. Arguments as init's, options as infer's (a given
    seed also seeds init, as --seed does). Returns a Result with .initial (init's scene)
    and .report {'init': ..., 'infer': ...}."""
    text, initial, report, warnings, csv = _holistic.run(
        _source(observations), _os.fspath(output or "result.json"), _options(options, kwargs),
        seed, _options(import_options, {}, "import_options"), bool(trace))
    return Result(text, _json.loads(report), warnings, csv, initial)


def evaluate(pred, truth, *, match_radius_m=None, human_match_m=None):
    """The paper's metrics of a prediction against its truth (`holistic eval --json`):
    a dict with iou2d, iou3d, depth_m, pose3d_m, pose2d_px, miss_rate, ..."""
    opts = {k: v for k, v in (("match_radius_m", match_radius_m), ("human_match_m", human_match_m))
            if v is not None}
    return _json.loads(_holistic.evaluate(_source(pred, "<pred>"), _source(truth, "<truth>"),
                                          _json.dumps(opts) if opts else ""))


def render(scene, out_dir, *, compare=None, trace=None, ply=True):
    """`holistic render`: overlay.png, topdown.png, scene.glb, scene.ply, viewer.html
    (and trace.png with a trace) in out_dir. A scene given as a dict or Result is
    written to a temporary file in the current folder first (image.path is relative to
    it) and removed after. Returns {'written': [...], 'warnings': [...]}."""
    out_dir = _os.fspath(out_dir)
    temporaries = []

    def as_path(x, what):
        if x is None:
            return ""
        if isinstance(x, (str, _os.PathLike)) and not (isinstance(x, str) and x.lstrip().startswith("{")):
            return _os.fspath(x)
        import tempfile
        fd, path = tempfile.mkstemp(prefix=f".holistic-{what}-", suffix=".json", dir=_os.getcwd())
        with _os.fdopen(fd, "w") as f:
            f.write(dumps(x))
        temporaries.append(path)
        return path

    try:
        trace_path = ""
        if trace is not None:
            if isinstance(trace, Result):
                if trace.trace is None:
                    raise ValueError("the result has no trace: call with trace=True")
                import tempfile
                fd, trace_path = tempfile.mkstemp(prefix=".holistic-trace-", suffix=".csv", dir=_os.getcwd())
                with _os.fdopen(fd, "w") as f:
                    f.write(trace.trace)
                temporaries.append(trace_path)
            else:
                trace_path = _os.fspath(trace)
        return _holistic.render(as_path(scene, "scene"), out_dir, as_path(compare, "truth"), trace_path, bool(ply))
    finally:
        for p in temporaries:
            _os.remove(p)


from ._arrays import K, box_from_corners, corners, joints, keypoints, set_joints, set_K  # noqa: E402,F401
