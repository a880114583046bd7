"""Meshes a STEP file, computes its frame field and plots the frames with matplotlib.

Usage: python3 examples/step_field.py [OUTDIR]   (default: step_field_out)
"""
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
from matplotlib.collections import LineCollection
import numpy as np

import skewframe

step = os.path.join(os.path.dirname(os.path.abspath(__file__)), "skew_plate.step")
out = sys.argv[1] if len(sys.argv) > 1 else "step_field_out"
f = skewframe.field(step, size="3%")  # gmsh meshes the CAD model, as `skewframe field` does
print(f"{len(f.elements)} triangles, E_s {f.initial_energy:.1f} -> {f.energy:.1f}, "
      f"{len(f.singularities['index'])} singularities")

p, c, d = f.points, f.centroids, f.directions       # (V, 3), (F, 3), (F, 2, 3)
h = 0.35 * np.linalg.norm(p[f.elements[:, 0]] - p[f.elements[:, 1]], axis=1).mean()  # half a frame line
fig, ax = plt.subplots(figsize=(9, 4))
ax.triplot(p[:, 0], p[:, 1], f.elements, color="0.85", lw=0.4)
for i, colour in enumerate(["tab:blue", "tab:red"]):    # u and v, drawn both ways (sign-free)
    ax.add_collection(LineCollection((c[:, None, :2] + [[-h], [h]] * d[:, None, i, :2]), colors=colour, lw=0.9))
s = f.singularities
ax.scatter(s["position"][:, 0], s["position"][:, 1], c=s["index"], cmap="coolwarm", s=40, zorder=3)
ax.set_aspect("equal")
ax.set_axis_off()
os.makedirs(out, exist_ok=True)
fig.savefig(os.path.join(out, "frames.png"), dpi=120, bbox_inches="tight")
f.save(out)  # and the files of `skewframe field -o OUT`: result.pvd for ParaView, field.msh for gmsh, ...
print("wrote", os.path.join(out, "frames.png"), "and", os.path.join(out, "result.pvd"))
