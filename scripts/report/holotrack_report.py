#!/usr/bin/env python3
"""Figures and a self-contained HTML report of a holotrack output directory (docs/outputs.md, "report.html").

Usage (Debian's matplotlib: the system python, /usr/bin/python3):
    holotrack_report.py DIR [--band-mm 5]

Reads DIR/summary.json and DIR/<label>/log.csv (holotrack run) and DIR/sweep.csv, DIR/pareto.csv
(holotrack sweep) and DIR/map.csv (holotrack map), whichever are present, and writes DIR/figures/<name>.png and .svg and DIR/report.html.
Every file is written to a temporary name and renamed, so no reader sees a half-written one; the output is
deterministic (same inputs, same bytes).

Exit codes: 0 written; 2 the directory holds nothing to report or a file cannot be read (one line on stderr
naming it); 3 matplotlib or NumPy is missing (install python3-matplotlib python3-numpy).
"""
import argparse
import io
import os
import sys

EXIT_INPUT = 2
EXIT_MISSING_LIBRARY = 3


def fail(code, message):
    print(f"holotrack_report: {message}", file=sys.stderr)
    sys.exit(code)


try:
    import matplotlib

    matplotlib.use("Agg")
    import numpy  # noqa: F401
except ImportError as e:
    fail(EXIT_MISSING_LIBRARY, f"{e.name or e} is not installed for {sys.executable} "
                               "(Debian: apt-get install python3-matplotlib python3-numpy)")

import matplotlib.pyplot as plt  # noqa: E402

import report_data  # noqa: E402
import report_figures  # noqa: E402
import report_html  # noqa: E402

# Same bytes for the same data: fixed SVG ids, no dates; text stays text in the SVG (editable, and the page
# can search it).
matplotlib.rcParams.update({"svg.hashsalt": "holotrack", "svg.fonttype": "none", "path.simplify": True})
SVG_METADATA = {"Date": None, "Creator": None}
PNG_METADATA = {"Software": None}
PNG_DPI = 150


def write_atomically(path, data):
    tmp = path + ".tmp"
    with open(tmp, "wb") as f:
        f.write(data)
    os.replace(tmp, path)


def render(fig, name, figures_dir):
    """Writes figures/<name>.png and .svg; returns the SVG text."""
    svg = io.BytesIO()
    fig.savefig(svg, format="svg", metadata=SVG_METADATA, bbox_inches="tight", pad_inches=0.08)
    png = io.BytesIO()
    fig.savefig(png, format="png", dpi=PNG_DPI, metadata=PNG_METADATA, bbox_inches="tight", pad_inches=0.08)
    plt.close(fig)
    write_atomically(os.path.join(figures_dir, name + ".png"), png.getvalue())
    write_atomically(os.path.join(figures_dir, name + ".svg"), svg.getvalue())
    return svg.getvalue().decode("utf-8")


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[1])
    parser.add_argument("directory")
    parser.add_argument("--band-mm", type=float, default=1e3 * report_figures.DEFAULT_BAND_M,
                        help="half-width of the band drawn around the tracking error (default 5 mm)")
    args = parser.parse_args(argv)
    directory = args.directory
    if not os.path.isdir(directory):
        fail(EXIT_INPUT, f"{directory}: expected a directory written by holotrack run or sweep, got none")
    try:
        data = report_data.Directory(directory)
    except report_data.ReportInputError as e:
        fail(EXIT_INPUT, str(e))
    except OSError as e:
        fail(EXIT_INPUT, f"{e.filename}: {e.strerror}")
    if not data.logged_methods() and data.sweep is None and data.map is None:
        fail(EXIT_INPUT, f"{directory}: expected summary.json with <label>/log.csv, sweep.csv or map.csv, got none")

    figures_dir = os.path.join(directory, "figures")
    os.makedirs(figures_dir, exist_ok=True)
    figures = []
    for name, caption, fig in report_figures.run_figures(data, 1e-3 * args.band_mm):
        figures.append((name, caption, render(fig, name, figures_dir)))
    if data.map is not None:
        for name, caption, fig in report_figures.map_figures(data.map):
            figures.append((name, caption, render(fig, name, figures_dir)))
    sweep_figure = None
    if data.sweep is not None:
        fig = report_figures.pareto_scatter(data.sweep)
        if fig is not None:
            sweep_figure = ("pareto_scatter", "W_b against W_r of every run of sweep.csv; ringed: pareto.csv, labelled "
                                              "by weight. Hover or click a point for its metrics.",
                            render(fig, "pareto_scatter", figures_dir))
    # A figure this directory no longer supports (a column or file gone) must not outlive it in figures/.
    drawn = {f[0] for f in figures} | ({sweep_figure[0]} if sweep_figure else set())
    for name in report_figures.FIGURE_NAMES:
        for ext in (".png", ".svg"):
            stale = os.path.join(figures_dir, name + ext)
            if name not in drawn and os.path.exists(stale):
                os.remove(stale)
    title = ((data.summary or {}).get("scenario", {}).get("name")
             or os.path.basename(os.path.abspath(directory)))
    text = report_html.page(title, data.summary, data.methods, figures, data.sweep, sweep_figure)
    report = os.path.join(directory, "report.html")
    write_atomically(report, text.encode("utf-8"))
    count = len(figures) + (1 if sweep_figure else 0)
    print(f"wrote {report} and {count} figures in {figures_dir} (PNG and SVG)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
