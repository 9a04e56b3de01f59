"""The jump phenomenon of a gear pair with backlash: the frequency response swept up and
down (each steady state continued from the previous one, as a rig would), and the exact
branch through both folds, whose unstable middle part joins the two.

    python python/examples/hysteresis.py [figure.png]

Needs matplotlib (pip install matplotlib); writes hysteresis.png by default."""

import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import backlash  # noqa: E402

model = backlash.Model.preset("table1_b01")
response = backlash.sweep(model, 0.6, 1.1, 200)
branch = backlash.branch(model, "omega", 0.6, 1.1)

figure, axes = plt.subplots(figsize=(8, 5))
for direction, marker in (("up", "^"), ("down", "v")):
    rows = response["direction"] == direction
    axes.plot(response["omega"][rows], response["amplitude"][rows], marker, markersize=3, label=f"sweep {direction}")
stable = branch["stable"] == True  # noqa: E712 (an object column: True, False or None)
axes.plot(branch["omega"], branch["amplitude"], "-", color="grey", linewidth=0.8, label="branch")
axes.plot(branch["omega"][~stable], branch["amplitude"][~stable], ".", color="red", markersize=2, label="branch, unstable")
for event in branch.events:
    if event.kind == "fold":
        axes.annotate("fold", (event.parameter, event.orbit.amplitude), textcoords="offset points", xytext=(5, 5))
axes.set_xlabel("frequency ω (rad/s)")
axes.set_ylabel("amplitude (max - min) / 2 of d")
axes.set_title(f"{model.name}: the two sweeps jump where the branch folds ({backlash.PROGRAM})")
axes.legend()
path = sys.argv[1] if len(sys.argv) > 1 else "hysteresis.png"
figure.savefig(path, dpi=120)
print(f"wrote {path}: {len(response)} sweep points, {len(branch)} branch points, "
      f"{sum(e.kind == 'fold' for e in branch.events)} folds")
