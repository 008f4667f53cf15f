#!/usr/bin/env python3
"""Markdown tables of the thesis studies, holotrack side by side with the thesis.

Reads the summary.json that `holotrack run` writes for each scenario (RUNS/<scenario>/summary.json) and the
sweep.csv/pareto.csv that `holotrack sweep` writes (SWEEPS/<name>/), and the transcribed thesis Tables 4.4,
4.7, 4.8 and 4.11 (scripts/thesis_tables.json); prints the tables docs/results.md quotes.

    python3 scripts/results_tables.py --runs out/results --sweeps out/results-sweeps > tables.md
    python3 scripts/results_tables.py --runs out/results --sweeps out/results-sweeps --update docs/results.md

With --update, the text between the lines `<!-- tables:begin -->` and `<!-- tables:end -->` of that file is
replaced (written to a temporary file, then renamed).
"""
import io
import os
import argparse
import csv
import json
import pathlib
import sys

HERE = pathlib.Path(__file__).resolve().parent
AXES = ("x", "y", "z")
INDEXES = (("ise", "ISE"), ("iae", "IAE"), ("itae", "ITAE"), ("itse", "ITSE"), ("l2", "l2"))
SCENARIOS = ("preliminary", "scleronomic_simulation", "scleronomic_experiment", "rheonomic")


def sci(v):
    return f"{v:.2e}"


def summary_rows(method, constrained):
    """The rows holotrack adds below the thesis' indexes (docs/outputs.md defines each)."""
    statuses = method["status_counts"]
    not_solved = sum(n for status, n in statuses.items() if status != "solved")
    rows = [
        ("max abs(e) (mm)", f"{1e3 * method['max_abs_error_m']:.2f}"),
        ("max abs(e + d) (mm)", f"{1e3 * method['max_abs_error_without_offset_m']:.2f}"),
        ("W_b (eq 4.13)", f"{method['W_b']:.3e}"),
        ("W_r (eq 4.14)", f"{method['W_r']:.3f}"),
    ]
    if constrained:
        rows += [
            ("max abs(vc - vd) enforced level (m/s)", sci(method["max_abs_vc_error"] if method["kind"] != "sqp"
                                                          else method["max_abs_vc_end_error"])),
            ("max abs(vc - vd) on the plant (m/s)", sci(method["max_abs_vc_plant_error"])),
        ]
    rows += [
        ("max abs(u) (rad/s) / over the limit", f"{method['max_abs_command_radps']:.3f} / {method['max_velocity_ratio']:.2f}"),
        ("RMS abs(u(k) - u(k-1)) (rad/s)", f"{method['rms_command_change_radps']:.4f}"),
        ("min joint-limit margin (rad)", f"{method['min_joint_margin_rad']:.3f}"),
        ("solve median / p99 (us)", f"{method['solve_us']['median']:.1f} / {method['solve_us']['p99']:.1f}"),
        ("steps not solved / steps", f"{not_solved} / {method['rows']}"),
    ]
    return rows


def scenario_table(summary, thesis):
    methods = {m["label"]: m for m in summary["methods"]}
    columns = [m for m in summary["methods"]]
    thesis_by_method = {c["method"]: c for c in thesis["columns"]} if thesis else {}
    head = "| index | " + " | ".join(m["label"] for m in columns) + " |"
    lines = [head, "|---" * (len(columns) + 1) + "|"]
    for key, name in INDEXES:
        for a, axis in enumerate(AXES):
            cells = []
            for m in columns:
                ours = sci(m[key][a])
                t = thesis_by_method.get(m["label"])
                cells.append(f"{ours} ({sci(t[key][a])})" if t else ours)
            lines.append(f"| {name} e_{axis} | " + " | ".join(cells) + " |")
    constrained = summary.get("constraint_rows", 0) > 0
    row_names = [name for name, _ in summary_rows(columns[0], constrained)]
    per_method = [dict(summary_rows(m, constrained)) for m in columns]
    for name in row_names:
        lines.append(f"| {name} | " + " | ".join(p.get(name, "") for p in per_method) + " |")
    missing = [c["label"] for c in (thesis["columns"] if thesis else []) if c["method"] not in methods]
    return "\n".join(lines), missing


def sweep_line(directory):
    sweep = list(csv.DictReader(open(directory / "sweep.csv")))
    pareto = list(csv.DictReader(open(directory / "pareto.csv")))
    out = []
    for label in dict.fromkeys(r["label"] for r in sweep):
        runs = [r for r in sweep if r["label"] == label]
        feasible = [r for r in runs if r["feasible"] == "1"]
        front = [r for r in pareto if r["label"] == label]
        weight = next(k for k in ("alpha", "k_b", "alpha_b") if runs[0][k] != "")
        distinct = len({(f"{float(r['W_b']):.4g}", f"{float(r['W_r']):.4g}") for r in front})
        second = {"k_b": "k_r", "alpha_b": "alpha_r"}.get(weight)
        shown = ", ".join(f"{weight}={float(r[weight]):g}" + (f"/{second}={float(r[second]):g}" if second else "")
                          for r in front[:8])
        rejected = {}
        for r in runs:
            if r["feasible"] != "1":
                rejected[r["rejected_by"]] = rejected.get(r["rejected_by"], 0) + 1
        why = ", ".join(f"{test} {n}" for test, n in sorted(rejected.items())) or "-"
        out.append(f"| {directory.name} | {label} | {len(runs)} | {len(feasible)} | {why} | {len(front)} ({distinct}) | "
                   f"{shown}{' ...' if len(front) > 8 else ''} |")
    return out


def command_statistics(log_path, startup_s=2.0):
    """max abs(u) over the start-up and after it, the share of joint samples after it below 0.1 rad/s (the thesis:
    "almost all values less than 0.1"), from a run's log.csv."""
    rows = list(csv.DictReader(open(log_path)))
    joints = sorted((k for k in rows[0] if k.startswith("u_")), key=lambda k: int(k[2:]))
    early = late = 0.0
    below = total = 0
    for r in rows:
        u = [abs(float(r[j])) for j in joints]
        if float(r["t"]) <= startup_s:
            early = max(early, max(u))
        else:
            late = max(late, max(u))
            below += sum(1 for v in u if v < 0.1)
            total += len(u)
    return early, late, below / total if total else float("nan")


SOLVER_STUDIES = (("scleronomic_simulation", ("sqp_a000", "sqp_a077"), ("ideal",)),
                  ("scleronomic_experiment", ("sqp_a089", "sqp_a090"), ("kinematic", "ideal")),
                  ("rheonomic", ("sqp_a033", "sqp_a036"), ("kinematic", "ideal")))


def solver_tables(root, thesis):
    """The thesis' SQP blocks with the tight solver (own, 1e-10) and the thesis-like one (pyopt_slsqp), on the
    scenario's plant and on the ideal plant: ROOT/<plant>_<tight|pyopt>/<scenario>/."""
    for scenario, blocks, plants in SOLVER_STUDIES:
        t = thesis.get(scenario)
        by_method = {c["method"]: c for c in t["columns"]} if t else {}
        columns, cells = [], []
        for plant in plants:
            for solver in ("tight", "pyopt"):
                summary = json.load(open(root / f"{plant}_{solver}" / scenario / "summary.json"))
                methods = {m["label"]: m for m in summary["methods"]}
                for block in blocks:
                    m = methods[block]
                    columns.append(f"{block} {solver} ({plant})")
                    early, late, share = command_statistics(root / f"{plant}_{solver}" / scenario / m["log"])
                    not_solved = sum(n for status, n in m["status_counts"].items() if status != "solved")
                    c = {
                        "W_b (eq 4.13)": f"{m['W_b']:.3e}",
                        "W_r (eq 4.14)": f"{m['W_r']:.3f}",
                        "max abs(e + d) (mm)": f"{1e3 * m['max_abs_error_without_offset_m']:.2f}",
                        "max abs(u), first 2 s (rad/s)": f"{early:.3f}",
                        "max abs(u), after 2 s (rad/s)": f"{late:.3f}",
                        "share of abs(u_i) < 0.1 rad/s after 2 s": f"{100 * share:.1f} %",
                        "RMS abs(u(k) - u(k-1)) (rad/s)": f"{m['rms_command_change_radps']:.4f}",
                        "steps not solved / steps": f"{not_solved} / {m['rows']}",
                    }
                    for a, axis in enumerate(AXES):
                        ours = sci(m["ise"][a])
                        th = by_method.get(block)
                        c[f"ISE e_{axis}"] = f"{ours} ({sci(th['ise'][a])})" if th else ours
                    cells.append(c)
        names = list(cells[0])
        title = f"#### {scenario}.yaml: tight and thesis-like solver"
        if t:
            title += f" — ISE in brackets: thesis Table {t['table']}"
        print(title + "\n")
        print("| | " + " | ".join(columns) + " |")
        print("|---" * (len(columns) + 1) + "|")
        for name in names:
            print(f"| {name} | " + " | ".join(c[name] for c in cells) + " |")
        print()


def kc_gain_lines(directory):
    """For a KC gain sweep: per k_r, W_b and W_r at the smallest and the largest k_b (Figure 4.21's trend)."""
    sweep = [r for r in csv.DictReader(open(directory / "sweep.csv")) if r["kind"] == "kc"]
    out = []
    for k_r in sorted({float(r["k_r"]) for r in sweep}):
        runs = sorted((r for r in sweep if float(r["k_r"]) == k_r), key=lambda r: float(r["k_b"]))
        lo, hi = runs[0], runs[-1]
        out.append(f"| {directory.name} | {k_r:g} | {float(lo['k_b']):g} -> {float(hi['k_b']):g} | "
                   f"{float(lo['W_b']):.3e} -> {float(hi['W_b']):.3e} | {float(lo['W_r']):.3f} -> {float(hi['W_r']):.3f} |")
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--runs", type=pathlib.Path, required=True, help="folder holding <scenario>/summary.json")
    parser.add_argument("--sweeps", type=pathlib.Path, help="folder holding <sweep>/sweep.csv and pareto.csv")
    parser.add_argument("--solvers", type=pathlib.Path,
                        help="folder holding <plant>_<tight|pyopt>/<scenario>/ runs of the thesis' SQP blocks")
    parser.add_argument("--thesis", type=pathlib.Path, default=HERE / "thesis_tables.json")
    parser.add_argument("--update", type=pathlib.Path, help="markdown file whose tables section is replaced")
    args = parser.parse_args()
    if args.update:
        out = io.StringIO()
        stdout, sys.stdout = sys.stdout, out
        try:
            status = print_tables(args)
        finally:
            sys.stdout = stdout
        if status:
            return status
        text = args.update.read_text()
        begin, end = "<!-- tables:begin -->\n", "<!-- tables:end -->"
        if begin not in text or end not in text:
            print(f"{args.update}: expected the lines {begin.strip()} and {end}", file=sys.stderr)
            return 1
        head, rest = text.split(begin, 1)
        tail = rest.split(end, 1)[1]
        tmp = args.update.with_suffix(args.update.suffix + ".tmp")
        tmp.write_text(head + begin + out.getvalue() + end + tail)
        os.replace(tmp, args.update)
        return 0
    return print_tables(args)


def print_tables(args):
    thesis = json.load(open(args.thesis))["tables"]
    for scenario in SCENARIOS:
        path = args.runs / scenario / "summary.json"
        if not path.exists():
            print(f"{path}: missing (run `holotrack run examples/thesis/{scenario}.yaml --out {path.parent}`)",
                  file=sys.stderr)
            return 1
        summary = json.load(open(path))
        t = thesis.get(scenario)
        title = f"#### {scenario}.yaml ({summary['plant']['kind']} plant, {summary['duration_s']:g} s)"
        if t:
            title += f" — in brackets: thesis Table {t['table']}"
        table, missing = scenario_table(summary, t)
        print(title + "\n\n" + table + "\n")
        if missing:
            print("Thesis columns without a holotrack block: " + ", ".join(missing) + "\n")
    if args.solvers:
        solver_tables(args.solvers, thesis)
    if args.sweeps:
        print("| sweep | block | runs | feasible | rejected by | Pareto set (distinct W_b, W_r to 4 digits) | Pareto points |\n"
              "|---|---|---|---|---|---|---|")
        for directory in sorted(p for p in args.sweeps.iterdir() if (p / "sweep.csv").exists()):
            print("\n".join(sweep_line(directory)))
        print("\n| KC sweep | k_r | k_b | W_b | W_r |\n|---|---|---|---|---|")
        for directory in sorted(p for p in args.sweeps.iterdir() if (p / "sweep.csv").exists()):
            for line in kc_gain_lines(directory):
                print(line)
    return 0


if __name__ == "__main__":
    sys.exit(main())
