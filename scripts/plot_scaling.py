#!/usr/bin/env python3
"""Plot the scaling study of bench/scaling_bench.cpp and fit time ~ n^p per method and constraint count.

Usage (Debian's matplotlib: run with the system python, /usr/bin/python3):
    scaling_bench --benchmark_format=json --benchmark_out=scaling.json
    /usr/bin/python3 scripts/plot_scaling.py scaling.json [--out docs/figures/scaling]

Writes <out>.png and <out>.svg (median step time against n, log-log, one panel per m) and prints a
Markdown table of median / p99 per (method, n, m) and the fitted exponents p (least squares on
log t = log a + p log n over the n that ran).
"""
import argparse
import json
import math
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402,F401

NAME = re.compile(r"^scaling/(?P<method>[a-z_]+)/n:(?P<n>\d+)/m:(?P<m>\d+)")
LABELS = {"kc": "KC", "qp": "QP (exact derivatives)", "sqp": "SQP (own)", "sqp_nlopt": "SQP (NLopt SLSQP)"}
ORDER = ["kc", "qp", "sqp", "sqp_nlopt"]


def load(path):
    with open(path) as f:
        data = json.load(f)
    rows = {}
    for b in data["benchmarks"]:
        match = NAME.match(b["name"])
        if not match or b.get("error_occurred") or "median_us" not in b:
            continue
        key = (match["method"], int(match["n"]), int(match["m"]))
        rows[key] = {"median": b["median_us"], "p99": b["p99_us"], "iterations": b.get("iterations", 0.0),
                     "solved": b.get("solved_fraction", 1.0),
                     "steady_median": b.get("steady_median_us", b["median_us"]),
                     "steady_p99": b.get("steady_p99_us", b["p99_us"])}
    return data.get("context", {}), rows


def fit_exponent(points):
    """Least-squares slope of log t against log n; None with fewer than two points."""
    if len(points) < 2:
        return None
    xs = [math.log(n) for n, _ in points]
    ys = [math.log(t) for _, t in points]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    sxx = sum((x - mx) ** 2 for x in xs)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("json", help="Google Benchmark JSON output of scaling_bench")
    parser.add_argument("--out", default="docs/figures/scaling", help="output path without extension")
    args = parser.parse_args()
    context, rows = load(args.json)
    if not rows:
        sys.exit("no scaling/<method>/n:<n>/m:<m> results in " + args.json)
    methods = [m for m in ORDER if any(k[0] == m for k in rows)]
    ms = sorted({k[2] for k in rows})

    fig, axes = plt.subplots(1, len(ms), figsize=(4.6 * len(ms), 4.2), sharey=True)
    if len(ms) == 1:
        axes = [axes]
    exponents = {}
    for ax, m in zip(axes, ms):
        for method in methods:
            points = sorted((n, r["median"]) for (me, n, mm), r in rows.items() if me == method and mm == m)
            if not points:
                continue
            p = fit_exponent(points)
            exponents[(method, m)] = p
            label = LABELS.get(method, method) + (f", p = {p:.2f}" if p is not None else "")
            ax.loglog([n for n, _ in points], [t for _, t in points], marker="o", label=label)
        ax.set_title(f"m = {m} constraint row{'s' if m > 1 else ''}")
        ax.set_xlabel("joints n")
        ax.set_xticks([7, 14, 28, 56])
        ax.get_xaxis().set_major_formatter(matplotlib.ticker.ScalarFormatter())
        ax.get_xaxis().set_minor_formatter(matplotlib.ticker.NullFormatter())
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    axes[0].set_ylabel("median step time (us)")
    fig.suptitle("One control step against chain length (median of per-step times; fit t ~ n^p)", fontsize=10)
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(f"{args.out}.{ext}", dpi=120)

    print(f"machine: {context.get('host_name', '?')}, {context.get('num_cpus', '?')} CPUs, "
          f"load average {context.get('load_avg', '?')}")
    print("\n| method | m | " + " | ".join(f"n = {n} median / p99 (us)" for n in (7, 14, 28, 56)) + " | exponent p |")
    print("|---|---|" + "---|" * 5)
    for method in methods:
        for m in ms:
            cells = []
            for n in (7, 14, 28, 56):
                r = rows.get((method, n, m))
                cells.append(f"{r['median']:.1f} / {r['p99']:.1f}" if r else "-")
            p = exponents.get((method, m))
            print(f"| {LABELS.get(method, method)} | {m} | " + " | ".join(cells) + f" | {p:.2f} |" if p is not None
                  else f"| {LABELS.get(method, method)} | {m} | " + " | ".join(cells) + " | - |")
    print("\nsteps 10.. of each pass (past the cold start): median / p99 (us), iterations per step over all steps")
    print("\n| method | m | " + " | ".join(f"n = {n}" for n in (7, 14, 28, 56)) + " |")
    print("|---|---|" + "---|" * 4)
    for method in methods:
        for m in ms:
            cells = []
            for n in (7, 14, 28, 56):
                r = rows.get((method, n, m))
                cells.append(f"{r['steady_median']:.1f} / {r['steady_p99']:.1f} ({r['iterations']:.1f} it, "
                             f"{100 * r['solved']:.0f} % solved)" if r else "-")
            print(f"| {LABELS.get(method, method)} | {m} | " + " | ".join(cells) + " |")
    print("\nratio NLopt / own SQP (medians):")
    for m in ms:
        ratios = []
        for n in (7, 14, 28, 56):
            a, b = rows.get(("sqp_nlopt", n, m)), rows.get(("sqp", n, m))
            ratios.append(f"n = {n}: {a['median'] / b['median']:.1f}x" if a and b else f"n = {n}: -")
        print(f"  m = {m}: " + ", ".join(ratios))


if __name__ == "__main__":
    main()
