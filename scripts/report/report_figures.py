"""The report's figures, drawn with matplotlib from report_data values.

Each function takes the directory's data and returns a matplotlib Figure, or None when the columns it needs
are absent (a figure is skipped, never drawn empty). Every artist that carries data gets a gid "data-..." so
that the SVG names it (the report's browser test counts them); method blocks are overlaid in one colour each.
"""
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.lines  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from mpl_toolkits.mplot3d import Axes3D  # noqa: E402,F401  (registers the 3d projection)

# Baxter's position accuracy (thesis 4.2), the band the thesis draws around the tracking error.
DEFAULT_BAND_M = 0.005
AXES = ("x", "y", "z")


def method_colors(methods):
    cycle = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    return {m.label: cycle[i % len(cycle)] for i, m in enumerate(methods)}


def _gid(*parts):
    return "data-" + "-".join(str(p).replace(" ", "_") for p in parts)


def _legend(fig, axes_list, extra=()):
    """One legend for the figure, below the axes (savefig's tight bounding box takes it in)."""
    fig.tight_layout()
    handles, labels = [], []
    for ax in axes_list:
        for h, label in zip(*ax.get_legend_handles_labels()):
            if label not in labels:
                handles.append(h)
                labels.append(label)
    for h in extra:
        handles.append(h)
        labels.append(h.get_label())
    if handles:
        fig.legend(handles, labels, loc="upper center", bbox_to_anchor=(0.5, 0.0), ncol=min(len(labels), 4),
                   frameon=False, fontsize="small")


def _grid(n, width=9.0, row_height=1.9, columns=2):
    rows = math.ceil(n / columns)
    fig, axes = plt.subplots(rows, columns, figsize=(width, 0.9 + row_height * rows), sharex=True, squeeze=False)
    flat = list(axes.flat)
    for ax in flat[n:]:
        ax.set_visible(False)
    return fig, flat[:n]


def path_3d(methods, colors):
    ms = [m for m in methods if m.log.has("pe_x", "pe_y", "pe_z")]
    if not ms:
        return None
    fig = plt.figure(figsize=(7.0, 6.0))
    ax = fig.add_subplot(projection="3d")
    desired = next((m for m in ms if m.log.has("pd_x", "pd_y", "pd_z")), None)
    if desired is not None:
        log = desired.log
        (line,) = ax.plot(1e3 * log["pd_x"], 1e3 * log["pd_y"], 1e3 * log["pd_z"], "k--", lw=1.2, label="desired $p_d$")
        line.set_gid(_gid("desired"))
    for m in ms:
        log = m.log
        (line,) = ax.plot(1e3 * log["pe_x"], 1e3 * log["pe_y"], 1e3 * log["pe_z"], color=colors[m.label], lw=1.0,
                          label=f"{m.label}: actual $p_e$")
        line.set_gid(_gid(m.label, "pe"))
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_zlabel("z (mm)")
    ax.set_title("Desired and actual tip path (base frame)")
    ax.set_box_aspect(None, zoom=0.88)  # room for the z label inside the figure
    ax.legend(loc="upper left", fontsize="small")
    return fig


def tracking_error(methods, colors, band_m=DEFAULT_BAND_M):
    ms = [m for m in methods if m.log.has("t") and (m.log.has("e_x", "e_y", "e_z") or
                                                     m.log.has("pd_x", "pd_y", "pd_z", "pe_x", "pe_y", "pe_z"))]
    if not ms:
        return None
    fig, axes = plt.subplots(3, 1, figsize=(9.0, 6.5), sharex=True)
    for k, (ax, a) in enumerate(zip(axes, AXES)):
        ax.axhspan(-1e3 * band_m, 1e3 * band_m, color="0.88", zorder=0,
                   label=f"$\\pm${1e3 * band_m:g} mm" if k == 0 else None)
        for m in ms:
            log = m.log
            e = log[f"e_{a}"] if log.has(f"e_{a}") else log[f"pd_{a}"] - log[f"pe_{a}"]
            (line,) = ax.plot(log["t"], 1e3 * e, color=colors[m.label], lw=0.9, label=m.label)
            line.set_gid(_gid(m.label, "e", a))
        ax.set_ylabel(f"$e_{a}$ (mm)")
        ax.grid(True, lw=0.3)
    axes[-1].set_xlabel("t (s)")
    fig.suptitle("Tracking error per axis, $e = p_d - p_e$")
    _legend(fig, axes)
    return fig


def enforced_vc_prefix(method):
    """The level a method imposes the constraint at (docs/outputs.md): sqp at theta + u T, kc and qp at u."""
    return "vc_end_" if method.kind == "sqp" else "vc_"


def constraint_velocity(methods, colors):
    ms = [m for m in methods if m.log.has("t") and m.log.indexed("vd_")]
    if not ms:
        return None
    rows = max(len(m.log.indexed("vd_")) for m in ms)
    fig, axes = plt.subplots(rows, 1, figsize=(9.0, 1.2 + 2.4 * rows), sharex=True, squeeze=False)
    axes = axes[:, 0]
    for i, ax in enumerate(axes, start=1):
        reference = next((m for m in ms if m.log.has(f"vd_{i}")), None)
        for m in ms:
            log = m.log
            prefix = enforced_vc_prefix(m)
            if not log.has(f"{prefix}{i}"):
                prefix = "vc_"
            if log.has(f"{prefix}{i}"):
                level = "at $\\theta + uT$" if prefix == "vc_end_" else "at $\\theta$"
                (line,) = ax.plot(log["t"], log[f"{prefix}{i}"], color=colors[m.label], lw=1.0,
                                  label=f"{m.label} (commanded {level})")
                line.set_gid(_gid(m.label, prefix.rstrip("_"), i))
            if log.has(f"vc_plant_{i}"):
                (line,) = ax.plot(log["t"], log[f"vc_plant_{i}"], color=colors[m.label], lw=0.7, ls=":")
                line.set_gid(_gid(m.label, "vc_plant", i))
        if reference is not None:
            (line,) = ax.plot(reference.log["t"], reference.log[f"vd_{i}"], "k--", lw=1.2, label="$v_d$")
            line.set_gid(_gid("vd", i))
        ax.set_ylabel(f"row {i} (m/s)")
        ax.grid(True, lw=0.3)
    axes[-1].set_xlabel("t (s)")
    fig.suptitle("Velocity at the constraint $v_c = A u$ against $v_d$")
    arm = matplotlib.lines.Line2D([], [], color="0.3", lw=0.7, ls=":", label="dotted: $v_c$ the arm achieved")
    _legend(fig, axes, extra=[arm] if any(m.log.has("vc_plant_1") for m in ms) else [])
    return fig


def manipulability(methods, colors):
    names = [n for n in ("w_b", "w_r") if any(m.log.has("t", n) for m in methods)]
    if not names:
        return None
    fig, axes = plt.subplots(len(names), 1, figsize=(9.0, 1.2 + 2.4 * len(names)), sharex=True, squeeze=False)
    axes = axes[:, 0]
    for ax, name in zip(axes, names):
        for m in methods:
            if m.log.has("t", name):
                (line,) = ax.plot(m.log["t"], m.log[name], color=colors[m.label], lw=1.0, label=m.label)
                line.set_gid(_gid(m.label, name))
        ax.set_ylabel(f"${name}$")
        ax.grid(True, lw=0.3)
    axes[-1].set_xlabel("t (s)")
    fig.suptitle("Constrained manipulability indexes $w_b$, $w_r$ (eqs 2.68-2.69)")
    _legend(fig, axes)
    return fig


def _joint_names(robot, n):
    joints = robot.get("joints") or []
    return [joints[i] if i < len(joints) else f"joint {i + 1}" for i in range(n)]


def joint_angles(methods, colors, robot):
    ms = [m for m in methods if m.log.has("t") and m.log.indexed("theta_")]
    if not ms:
        return None
    n = max(len(m.log.indexed("theta_")) for m in ms)
    lower, upper = robot.get("position_lower") or [], robot.get("position_upper") or []
    fig, axes = _grid(n)
    for i, (ax, name) in enumerate(zip(axes, _joint_names(robot, n))):
        for m in ms:
            if m.log.has(f"theta_{i + 1}"):
                (line,) = ax.plot(m.log["t"], m.log[f"theta_{i + 1}"], color=colors[m.label], lw=1.0, label=m.label)
                line.set_gid(_gid(m.label, "theta", i + 1))
        if i < len(lower) and i < len(upper):
            for value in (lower[i], upper[i]):
                ax.axhline(value, color="0.35", ls="--", lw=0.9, label="position limits")
        ax.set_title(f"$\\theta_{i + 1}$ {name} (rad)", fontsize="small")
        ax.grid(True, lw=0.3)
    for ax in axes[-2:]:
        ax.set_xlabel("t (s)")
        ax.tick_params(labelbottom=True)
    fig.suptitle("Joint angles and their limits")
    _legend(fig, axes)
    return fig


def joint_commands(methods, colors, robot):
    ms = [m for m in methods if m.log.has("t") and m.log.indexed("u_")]
    if not ms:
        return None
    n = max(len(m.log.indexed("u_")) for m in ms)
    vmax = robot.get("velocity_max") or []
    fig, axes = _grid(n)
    for i, (ax, name) in enumerate(zip(axes, _joint_names(robot, n))):
        peak = 0.0
        for m in ms:
            if m.log.has(f"u_{i + 1}"):
                u = m.log[f"u_{i + 1}"]
                peak = max(peak, float(np.max(np.abs(u))))
                (line,) = ax.plot(m.log["t"], u, color=colors[m.label], lw=0.9, label=m.label)
                line.set_gid(_gid(m.label, "u", i + 1))
        title = f"$u_{i + 1}$ {name} (rad/s)"
        if i < len(vmax) and vmax[i] > 0:
            for value in (-vmax[i], vmax[i]):
                ax.axhline(value, color="0.35", ls="--", lw=0.9, label="velocity limits")
            title += f", max|u|/limit {peak / vmax[i]:.2f}"
        ax.set_title(title, fontsize="small")
        ax.grid(True, lw=0.3)
    for ax in axes[-2:]:
        ax.set_xlabel("t (s)")
        ax.tick_params(labelbottom=True)
    fig.suptitle("Joint velocity commands and their limits")
    _legend(fig, axes)
    return fig


def solve_time(methods, colors):
    ms = [m for m in methods if m.log.has("t", "solve_us")]
    if not ms:
        return None
    fig, ax = plt.subplots(figsize=(9.0, 3.8))
    for m in ms:
        log = m.log
        us = np.maximum(log["solve_us"], 1e-3)  # a log axis: clamp zeros to 1 ns
        median = float(np.median(log["solve_us"]))
        (line,) = ax.plot(log["t"], us, color=colors[m.label], lw=0.7, label=f"{m.label} (median {median:.3g} us)")
        line.set_gid(_gid(m.label, "solve_us"))
        status = log.columns.get("status")
        if isinstance(status, list):
            bad = np.array([s != "solved" for s in status])
            if bad.any():
                (marks,) = ax.plot(log["t"][bad], us[bad], "x", color=colors[m.label], ms=5,
                                   label=f"{m.label}: step not 'solved' ({int(bad.sum())})")
                marks.set_gid(_gid(m.label, "unsolved"))
    ax.set_yscale("log")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("solve time per step (us)")
    ax.set_title("Controller time per control step")
    ax.grid(True, which="both", lw=0.3)
    ax.legend(fontsize="small", loc="upper right")
    fig.tight_layout()
    return fig


EXTRA_SUFFIXES = ("_error_m", "_distance_m")


def extra_columns(methods, colors):
    """One panel per log column named *_error_m or *_distance_m (columns other versions of the log may add)."""
    names = []
    for m in methods:
        for n in m.log.suffixed(EXTRA_SUFFIXES):
            if n not in names:
                names.append(n)
    ms = [m for m in methods if m.log.has("t")]
    if not names or not ms:
        return None
    fig, axes = plt.subplots(len(names), 1, figsize=(9.0, 1.2 + 2.2 * len(names)), sharex=True, squeeze=False)
    axes = axes[:, 0]
    for ax, name in zip(axes, names):
        for m in ms:
            if m.log.has(name):
                (line,) = ax.plot(m.log["t"], 1e3 * m.log[name], color=colors[m.label], lw=1.0, label=m.label)
                line.set_gid(_gid(m.label, name))
        ax.set_ylabel(name.replace("_m", " (mm)").replace("_", " "), fontsize="small")
        ax.grid(True, lw=0.3)
    axes[-1].set_xlabel("t (s)")
    fig.suptitle("Further logged errors and distances")
    _legend(fig, axes)
    return fig


def pareto_scatter(sweep):
    """W_b against W_r of every run: feasible dots, infeasible crosses, the Pareto set ringed and labelled.

    Every run is its own artist with gid "run-<i>" (i = its row of sweep.csv), Pareto members also "pareto-<j>"
    (j = its row of pareto.csv), so that the page's script can attach the run's metrics to it.
    """
    runs = [r for r in sweep.runs if isinstance(r.get("W_b"), float) and isinstance(r.get("W_r"), float)]
    if not runs:
        return None
    labels = []
    for r in sweep.runs:
        if r.label not in labels:
            labels.append(r.label)
    cycle = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    color = {label: cycle[i % len(cycle)] for i, label in enumerate(labels)}
    fig, ax = plt.subplots(figsize=(8.0, 6.0))
    shown = set()
    for r in runs:
        feasible = r.get("feasible") == 1.0
        name = f"{r.label}: feasible" if feasible else f"{r.label}: infeasible"
        (line,) = ax.plot([r.get("W_b")], [r.get("W_r")], "o" if feasible else "x", ms=4 if feasible else 4.5,
                          color=color[r.label], alpha=0.55 if feasible else 0.4,
                          label=None if name in shown else name)
        shown.add(name)
        line.set_gid(f"run-{r.index}")
    annotated = {}
    for j, p in enumerate(sweep.pareto):
        wb, wr = p.get("W_b"), p.get("W_r")
        if not isinstance(wb, float) or not isinstance(wr, float):
            continue
        name = f"{p.label}: Pareto set"
        (line,) = ax.plot([wb], [wr], "o", ms=8, mfc=color.get(p.label, "k"), mec="k", mew=1.0,
                          label=None if name in shown else name)
        shown.add(name)
        line.set_gid(f"pareto-{j}")
        annotated.setdefault((wb, wr), []).append(p)
    for (wb, wr), members in annotated.items():  # equal points (e.g. gains that change nothing) share one label
        label = members[0].label
        text = members[0].weights_text()
        if len(members) > 1:
            text += f" (+{len(members) - 1} equal)"
        note = ax.annotate(text.replace("alpha=", "α="), (wb, wr), xytext=(5, 4), textcoords="offset points",
                           fontsize=7, color=color.get(label, "k"))
        note.set_gid(_gid("label", len(ax.texts)))
    ax.set_xlabel("$W_b = \\int w_b\\,dt$ (eq 4.13)")
    ax.set_ylabel("$W_r = \\int w_r\\,dt$ (eq 4.14)")
    ax.set_title("Sweep: $W_b$ against $W_r$, Pareto set (eqs 3.72-3.74) ringed")
    ax.grid(True, lw=0.3)
    _legend(fig, [ax])
    return fig


# Every figure name the report can draw (run figures in report order, then the sweep's).
MAP_INDEXES = ("w", "w_b", "w_r")
FIGURE_NAMES = ("path_3d", "tracking_error", "constraint_velocity", "manipulability", "joint_angles",
                "joint_commands", "solve_time", "extra_columns", "pareto_scatter") + tuple("map_" + i for i in MAP_INDEXES)


def map_figures(manipulability_map):
    """(name, caption, figure) per index of map.csv: the thesis' Figures 4.10-4.11 (dark: near a singularity)."""
    out = []
    m = manipulability_map
    label = {"w": "w of the tip (eq 2.49)", "w_b": "w_b (eq 2.68)", "w_r": "w_r (eq 2.69)"}
    for name in m.indexes:
        if name not in MAP_INDEXES:
            continue
        fig, ax = plt.subplots(figsize=(7.0, 5.6))
        mesh = ax.pcolormesh(np.array(m.x), np.array(m.y), np.array(m.grid[name]), shading="nearest", cmap="viridis")
        fig.colorbar(mesh, ax=ax, label=label[name])
        ax.set_xlabel(m.x_name.replace("_rad", " (rad)"))
        ax.set_ylabel(m.y_name.replace("_rad", " (rad)"))
        ax.set_title(f"{label[name]} over {m.x_name[:-4]} and {m.y_name[:-4]}")
        out.append(("map_" + name, f"{label[name]} over the grid of map.csv, the other joints fixed (thesis 4.3).", fig))
    return out


def run_figures(directory, band_m=DEFAULT_BAND_M):
    """(name, caption, figure) of every figure a run directory supports, in report order."""
    methods = directory.logged_methods()
    colors = method_colors(methods)
    robot = directory.robot()
    if not methods:
        return []
    candidates = [
        ("path_3d", "Desired (dashed) and actual tip path in 3D.", lambda: path_3d(methods, colors)),
        ("tracking_error", f"Tracking error per axis; the grey band is ±{1e3 * band_m:g} mm (Baxter's accuracy, "
                           "thesis 4.2).", lambda: tracking_error(methods, colors, band_m)),
        ("constraint_velocity", "Constraint velocity commanded (solid, at the level each method enforces: kc and qp "
                                "at θ, sqp at θ + uT), achieved by the arm (dotted), and v_d (dashed).",
         lambda: constraint_velocity(methods, colors)),
        ("manipulability", "The constrained manipulability indexes over time.", lambda: manipulability(methods, colors)),
        ("joint_angles", "True joint angles; dashed: position limits.", lambda: joint_angles(methods, colors, robot)),
        ("joint_commands", "Joint velocity commands u; dashed: velocity limits.",
         lambda: joint_commands(methods, colors, robot)),
        ("solve_time", "Wall-clock controller time per step (log scale); crosses mark steps not 'solved'.",
         lambda: solve_time(methods, colors)),
        ("extra_columns", "Logged *_error_m and *_distance_m columns.", lambda: extra_columns(methods, colors)),
    ]
    out = []
    for name, caption, draw in candidates:
        fig = draw()
        if fig is not None:
            out.append((name, caption, fig))
    return out
