# %% [markdown]
# # holistic from Python: a Total3D folder, the top-down view, a score against a truth
#
# A notebook-style script (cells marked `# %%`, for Jupyter, VS Code or plain
# `python3`). Build the package first and point Python at it:
#
#     make python
#     PYTHONPATH=build/python python3 examples/total3d_notebook.py [TOTAL3D_DIR] [--out DIR]
#
# TOTAL3D_DIR defaults to ../shared/data/total3d-demo/1 (img.jpg, cam_K.txt,
# detections.json: a real SUN RGB-D photo with real 2D detections). A Total3D folder
# has no 3D truth, so the score against a truth is shown on the bundled office scene
# (examples/demo: observations.json and truth.json). Pictures go to out/notebook/.

# %%
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")  # files, not windows; remove this line in a notebook
import matplotlib.pyplot as plt
import numpy as np

import holistic

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
parser = argparse.ArgumentParser(description=__doc__)
parser.add_argument("total3d", nargs="?", default=os.path.join(ROOT, "..", "shared", "data", "total3d-demo", "1"))
parser.add_argument("--out", default=os.path.join(ROOT, "out", "notebook"))
parser.add_argument("--seed", type=int, default=1)
args = parser.parse_args([] if "ipykernel" in sys.modules else None)
os.makedirs(args.out, exist_ok=True)

# %% [markdown]
# ## Run: init and joint inference on the Total3D folder
# `holistic.run` reads the folder as `holistic run FOLDER` does (the adapter turns
# detections.json and cam_K.txt into observations), and returns a Result: the scene as
# a dict, the report as a dict, and the document's exact text.

# %%
if not os.path.isdir(args.total3d):
    sys.exit(f"{args.total3d}: no such Total3D folder (give one, or put ../shared beside the repository)")
result = holistic.run(args.total3d, seed=args.seed, output=os.path.join(args.out, "total3d.json"))
result.write(os.path.join(args.out, "total3d.json"))  # the bytes `holistic run` writes
scene = result.scene
infer_report = result.report["infer"]
print(f"{len(scene.get('objects', []))} objects, {len(scene.get('humans', []))} people; "
      f"energy {infer_report['total_before']:.2f} -> {infer_report['total_after']:.2f} "
      f"({infer_report['proposals']} proposals)")
for w in result.warnings:
    print("warning:", w)

# %% [markdown]
# ## The top-down view
# World frame: z up, the camera at the origin looking along +y. Each box's bottom face
# (corners 0..3, counter-clockwise) is its footprint; the room is the layout's.


# %%
def plot_topdown(ax, scene, style="-", label_objects=True, color=None):
    if scene.get("layout"):
        c = holistic.corners(scene["layout"])[:4]
        ax.fill(c[:, 0], c[:, 1], facecolor="none", edgecolor="0.4", linestyle=style, linewidth=1.5)
    for o in scene.get("objects", []):
        if "box3d" not in o:
            continue
        c = holistic.corners(o)[:4]
        ring = np.vstack([c, c[:1]])
        line, = ax.plot(ring[:, 0], ring[:, 1], style, color=color, linewidth=1.5)
        if label_objects:
            ax.annotate(o["label"], c.mean(axis=0)[:2], ha="center", fontsize=8, color=line.get_color())
    for i, h in enumerate(scene.get("humans", [])):
        j = holistic.joints(scene, i)
        if j is not None:
            ax.plot(j[:, 0], j[:, 1], "o", markersize=2, color=color or "k")
    ax.plot([0], [0], "k^", markersize=8)  # the camera, looking along +y
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m), the camera's heading")


fig, ax = plt.subplots(figsize=(6, 6))
plot_topdown(ax, scene)
ax.set_title(f"{os.path.basename(os.path.normpath(args.total3d))}: top-down")
topdown = os.path.join(args.out, "total3d_topdown.png")
fig.savefig(topdown, dpi=120, bbox_inches="tight")
print("wrote", topdown)

# %% [markdown]
# ## Score against a truth
# The bundled office scene has both its 2D observations and its truth. Run from the
# observations, then `holistic.evaluate` gives the paper's metrics (`holistic eval
# --json`'s dict).

# %%
obs = holistic.load(os.path.join(ROOT, "examples", "demo", "observations.json"))
truth = holistic.load(os.path.join(ROOT, "examples", "demo", "truth.json"))
office = holistic.run(obs, seed=args.seed)
metrics = holistic.evaluate(office, truth)
init_metrics = holistic.evaluate(office.initial, truth)
for key in ("iou2d", "iou3d", "depth_m", "pose3d_m", "pose2d_px"):
    before, after = init_metrics.get(key), metrics.get(key)
    if before is not None and after is not None:
        print(f"{key:10s} init {before:7.3f}   run {after:7.3f}")

fig, ax = plt.subplots(figsize=(6, 6))
plot_topdown(ax, truth, style="--", label_objects=False, color="tab:green")
plot_topdown(ax, office.scene)
ax.set_title(f"office: run (solid) against truth (dashed green), 3D IoU {metrics['iou3d']:.2f}")
compare = os.path.join(args.out, "office_topdown.png")
fig.savefig(compare, dpi=120, bbox_inches="tight")
print("wrote", compare)

# %% [markdown]
# ## The engine's own pictures
# `holistic.render` draws what `holistic render` draws (overlay, top-down, glTF, viewer).

# %%
drawn = holistic.render(office, os.path.join(args.out, "office_render"), compare=truth)
print("rendered", len(drawn["written"]), "files into", os.path.join(args.out, "office_render"))
