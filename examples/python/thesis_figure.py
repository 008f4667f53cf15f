#!/usr/bin/env python3
"""Thesis Figure 4.22: trajectory error of the scleronomic experiment (4.5), one panel per solution of Table 4.8
(KC k_b=5 k_r=10, KC k_b=500 k_r=5, SQP alpha=0.89, SQP alpha=0.90), e = p_d - p_e per axis in mm.

    PYTHONPATH=build/python python3 examples/python/thesis_figure.py [--plant kinematic|mujoco] [--out fig.png]

The scenario's plant by default: the kinematic arm with a +-5 mm accuracy offset, the Baxter's published accuracy
that the thesis' errors show too. KC stays within it; the SQP's early spike is its one-step law meeting the plant's
10 ms latency (docs/results.md). Notebook style: each cell below is a step a reader may change and rerun.
"""
import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")  # files, no display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import holotrack  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]

# %% Arguments
parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--scenario", default=str(ROOT / "examples/thesis/scleronomic_experiment.yaml"))
parser.add_argument("--plant", choices=["ideal", "kinematic", "mujoco"], help="override plant.type")
parser.add_argument("--out", default="out/thesis_figure_4_22.png")
args = parser.parse_args()

# %% Run every method block of the scenario: {label: dict of numpy arrays}
logs = holotrack.run(args.scenario, plant=args.plant)
titles = {
    "kc_kb5_kr10": "KC, $k_b=5$, $k_r=10$",
    "kc_kb500_kr5": "KC, $k_b=500$, $k_r=5$",
    "sqp_a089": r"SQP, $\alpha=0.89$",
    "sqp_a090": r"SQP, $\alpha=0.90$",
}

# %% One panel per solution, the three axes of e in mm
fig, axes = plt.subplots(2, 2, figsize=(11, 7), sharex=True, sharey=True)
for ax, (label, log) in zip(axes.flat, logs.items()):
    e_mm = 1000.0 * log["e_m"]
    for i, axis in enumerate("xyz"):
        ax.plot(log["t_s"], e_mm[:, i], lw=0.9, label=f"$e_{axis}$")
    ax.axhline(5, color="0.6", lw=0.6, ls="--")
    ax.axhline(-5, color="0.6", lw=0.6, ls="--")
    m = log["metrics"]
    ax.set_title(f"{titles.get(label, label)}   max|e| {1000 * m['max_abs_error_m']:.2f} mm", fontsize=10)
    ax.grid(alpha=0.3)
for ax in axes[-1]:
    ax.set_xlabel("t (s)")
for ax in axes[:, 0]:
    ax.set_ylabel("e (mm)")
axes.flat[0].legend(loc="upper right", fontsize=8)
plant = next(iter(logs.values()))["plant"]
fig.suptitle(f"Trajectory error, scleronomic constraint (thesis Fig. 4.22), {plant} plant", fontsize=11)
fig.tight_layout()

# %% Save
out = pathlib.Path(args.out)
out.parent.mkdir(parents=True, exist_ok=True)
fig.savefig(out, dpi=120)
print(f"wrote {out}")
for label, log in logs.items():
    ise = log["metrics"]["ise"]
    print(f"{label:14s} ISE x {ise[0]:.3g}  y {ise[1]:.3g}  z {ise[2]:.3g} m^2 s")
