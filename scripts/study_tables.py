#!/usr/bin/python3
"""Markdown tables of a robustness study's outputs (docs/results.md, "Robustness of the 4.5 Pareto claims").

    /usr/bin/python3 scripts/study_tables.py DIR [--pair 0.5 0.9]

DIR holds runs.csv and summary.csv of `holotrack study` (docs/study.md). Prints the per-weight table (means with
their 95 % intervals, feasibility probabilities, Pareto membership and stability) and, for --pair A B, the paired
differences B - A over the seeds (meaningful with common_plants: seed s is the same plant at both weights) with
their Student-t 95 % intervals.
"""
import argparse
import csv
import math
import pathlib
import statistics



def t975(df):
    """Student's t 0.975 quantile by bisection on the CDF, integrated with Simpson's rule (error < 1e-9)."""
    c = math.exp(math.lgamma(0.5 * (df + 1)) - math.lgamma(0.5 * df)) / math.sqrt(df * math.pi)

    def cdf(t, panels=4000):
        h = t / panels
        s = c + c * (1 + t * t / df) ** (-0.5 * (df + 1))
        for i in range(1, panels):
            s += (4 if i % 2 else 2) * c * (1 + (i * h) ** 2 / df) ** (-0.5 * (df + 1))
        return 0.5 + s * h / 3

    lo, hi = 0.0, 50.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if cdf(mid) < 0.975 else (lo, mid)
    return 0.5 * (lo + hi)


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("dir", type=pathlib.Path)
    parser.add_argument("--pair", nargs=2, type=float, action="append", default=[])
    args = parser.parse_args()
    summary = rows(args.dir / "summary.csv")
    print("| alpha | W_b (mean, 95 %) | W_r (mean, 95 %) | max abs(e + d) mm | P(feasible) strict | thesis rule "
          "| Pareto of means | stability |")
    print("|---|---|---|---|---|---|---|---|")
    for s in summary:
        f = {k: float(v) for k, v in s.items() if k not in ("variant",)}
        print(f"| {s['alpha']} | {f['mean_W_b']:.5f} [{f['lo95_W_b']:.5f}, {f['hi95_W_b']:.5f}] "
              f"| {f['mean_W_r']:.3f} [{f['lo95_W_r']:.3f}, {f['hi95_W_r']:.3f}] "
              f"| {f['mean_max_error_without_offset_mm']:.2f} +- {f['std_max_error_without_offset_mm']:.2f} "
              f"| {f['p_feasible_strict']:.2f} | {f['p_feasible_thesis']:.2f} "
              f"| {'yes' if s['pareto_of_means'] == '1' else ''} | {f['pareto_stability']:.3f} |")
    runs = rows(args.dir / "runs.csv")
    for a, b in args.pair:
        first = {r["seed"]: r for r in runs if float(r["alpha"]) == a}
        second = {r["seed"]: r for r in runs if float(r["alpha"]) == b}
        seeds = sorted(set(first) & set(second), key=int)
        print(f"\nPaired over {len(seeds)} seeds, alpha = {b:g} minus alpha = {a:g}:\n")
        print(f"| metric | mean difference | 95 % interval | seeds where alpha = {b:g} is higher |")
        print("|---|---|---|---|")
        for key in ("W_b", "W_r", "max_error_without_offset_mm"):
            d = [float(second[s][key]) - float(first[s][key]) for s in seeds]
            m, sd = statistics.mean(d), statistics.stdev(d)
            h = t975(len(d) - 1) * sd / math.sqrt(len(d))
            print(f"| {key} | {m:.4g} | [{m - h:.4g}, {m + h:.4g}] | {sum(x > 0 for x in d)} of {len(d)} |")


if __name__ == "__main__":
    main()
