"""numpy views of a scene dict's arrays, and back. The dict stays exactly as the scene
format (lists); these helpers read and write its fields. Frames and units are the
format's: world frame z up, metres, pixels (docs/scene-format.md)."""

import math

from . import _holistic


class _LazyNumpy:
    # numpy is imported on first use, so that `import holistic` works in an interpreter
    # without it (only these helpers need it).
    def __getattr__(self, name):
        import numpy
        return getattr(numpy, name)


np = _LazyNumpy()

JOINTS = 17  # the Human3.6M order of joints3d (docs/scene-format.md)


def _find(items, key, what):
    """An entry of a scene list by index or by id."""
    if isinstance(key, int):
        return items[key]
    for item in items:
        if item.get("id") == key:
            return item
    raise KeyError(f"no {what} with id {key!r}")


def _human(scene, human):
    return _find(scene.get("humans", []), human, "human")


def _object(scene, obj):
    return _find(scene.get("objects", []), obj, "object")


def joints(scene, human):
    """A person's joints3d as a (17, 3) float array (world frame, metres; Human3.6M
    order). `human`: its id or index. None when the person has no joints3d."""
    h = _human(scene, human)
    if h.get("joints3d") is None:
        return None
    return np.asarray(h["joints3d"], dtype=float).reshape(JOINTS, 3)


def set_joints(scene, human, array):
    """Sets a person's joints3d from a (17, 3) array (as lists)."""
    a = np.asarray(array, dtype=float)
    if a.shape != (JOINTS, 3):
        raise ValueError(f"joints3d is a (17, 3) array, not {a.shape}")
    _human(scene, human)["joints3d"] = a.tolist()


def keypoints(scene, human):
    """A person's keypoints2d points as an (N, 3) array of [u, v, score] (pixels) in the
    order of its layout (returned too): (array, layout). None when it has none."""
    h = _human(scene, human)
    kp = h.get("keypoints2d")
    if kp is None:
        return None
    return np.asarray(kp["points"], dtype=float).reshape(-1, 3), kp["layout"]


def corners(box):
    """The 8 corners (8, 3) of a box3d (world frame, metres) in the format's order:
    bottom face counter-clockwise from local (-sx/2, -sy/2), then the top face.
    `box`: a box3d dict, an object dict with box3d, or a layout dict."""
    if "box3d" in box:
        box = box["box3d"]
    return np.asarray(_holistic.box_corners(box["center"], box["size"], float(box["yaw"])), dtype=float)


def box_from_corners(array, tolerance_m=1e-6):
    """The box3d dict {'center', 'size', 'yaw'} whose corners() are `array` (8, 3), in
    the format's order. Raises ValueError when the corners are not a gravity-aligned box
    in that order (to within tolerance_m)."""
    c = np.asarray(array, dtype=float)
    if c.shape != (8, 3):
        raise ValueError(f"corners are an (8, 3) array, not {c.shape}")
    center = c.mean(axis=0)
    ex = c[1] - c[0]  # the box's +x edge on the bottom face
    ey = c[3] - c[0]  # its +y edge
    size = [float(np.hypot(ex[0], ex[1])), float(np.hypot(ey[0], ey[1])), float(c[4, 2] - c[0, 2])]
    yaw = math.atan2(ex[1], ex[0])
    box = {"center": center.tolist(), "size": size, "yaw": yaw}
    err = float(np.abs(corners(box) - c).max())
    if not err <= tolerance_m:
        raise ValueError(f"the corners are not a gravity-aligned box in the format's order "
                         f"(off by {err:.3g} m)")
    return box


def K(scene):
    """The camera intrinsics as a (3, 3) array (pixels)."""
    return np.asarray(scene["camera"]["K"], dtype=float).reshape(3, 3)


def set_K(scene, array):
    """Sets camera.K from a (3, 3) array (as lists)."""
    a = np.asarray(array, dtype=float)
    if a.shape != (3, 3):
        raise ValueError(f"K is a (3, 3) array, not {a.shape}")
    scene.setdefault("camera", {})["K"] = a.tolist()
