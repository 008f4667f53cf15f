"""A self-contained HTML report of a holotrack output directory (docs/outputs.md, "report.html"), and on request
its figures.

Usage (the system python, /usr/bin/python3, where Debian's packages are importable):
    holotrack_report.py DIR [--band-mm 5] [--figures]
    holotrack_report.py DIR --view

Reads DIR/summary.json, DIR/<label>/log.csv and DIR/<label>/frames.json (holotrack run), DIR/sweep.csv and
DIR/pareto.csv (holotrack sweep) and DIR/map.csv (holotrack map), whichever are present, and writes DIR/report.html:
the headline table, then plots and a 3D view of the arm that the browser draws from the data embedded in the page
with the inlined dygraphs and three.js of Debian (libjs-dygraphs, libjs-three). With --figures (or --static) it
also draws DIR/figures/<name>.png and .svg with matplotlib and puts them in the page; a map directory always gets
its map figures. With --view it writes DIR/view.html, the 3D view alone, from DIR/view_frames.json (holotrack
view). Every file is written to a temporary name and renamed, so no reader sees a half-written one; the
output is deterministic (same inputs, same bytes).

Exit codes: 0 written; 2 the directory holds nothing to report or a file cannot be read (one line on stderr
naming it); 3 matplotlib or NumPy is missing for the figures (install python3-matplotlib python3-numpy).
"""
import argparse
import os
import sys

import report_data
import report_page
import report_series

EXIT_INPUT = 2
EXIT_MISSING_LIBRARY = 3
DEFAULT_BAND_MM = 5.0


def fail(code, message):
    print(f"holotrack_report: {message}", file=sys.stderr)
    sys.exit(code)


def read_directory(directory, keep=None):
    if not os.path.isdir(directory):
        fail(EXIT_INPUT, f"{directory}: expected a directory written by holotrack run or sweep, got none")
    try:
        data = report_data.Directory(directory, keep)
    except report_data.ReportInputError as e:
        fail(EXIT_INPUT, str(e))
    except OSError as e:
        fail(EXIT_INPUT, f"{e.filename}: {e.strerror}")
    if not data.logged_methods() and data.sweep is None and data.map is None:
        fail(EXIT_INPUT, f"{directory}: expected summary.json with <label>/log.csv, sweep.csv or map.csv, got none")
    return data


def draw_figures(directory, band_mm, run_figures):
    """The matplotlib figures (report_static.py); None when the directory has none to draw."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import numpy  # noqa: F401
    except ImportError as e:
        fail(EXIT_MISSING_LIBRARY, f"{e.name or e} is not installed for {sys.executable} "
                                   "(Debian: apt-get install python3-matplotlib python3-numpy)")
    import report_static

    return report_static.draw(read_directory(directory), band_mm, run_figures)


def write_view(directory):
    import report_view_page

    try:
        view = report_view_page.read(directory)
    except report_view_page.ViewInputError as e:
        fail(EXIT_INPUT, str(e))
    path = os.path.join(directory, "view.html")
    report_data.write_atomically(path, report_view_page.page(view).encode("utf-8"))
    print(f"wrote {path}")
    return 0


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[1])
    parser.add_argument("directory")
    parser.add_argument("--band-mm", type=float, default=DEFAULT_BAND_MM,
                        help="half-width of the band drawn around the tracking error (default 5 mm)")
    parser.add_argument("--figures", "--static", action="store_true",
                        help="also draw DIR/figures/*.png and *.svg (matplotlib) and show them in the page")
    parser.add_argument("--view", action="store_true",
                        help="write DIR/view.html from DIR/view_frames.json (holotrack view) instead")
    args = parser.parse_args(argv)
    directory = args.directory
    if args.view:
        return write_view(directory)
    data = read_directory(directory, keep=report_series.wanted)
    static = None
    if args.figures or data.map is not None:
        static = draw_figures(directory, args.band_mm, run_figures=args.figures)
    title = ((data.summary or {}).get("scenario", {}).get("name")
             or os.path.basename(os.path.abspath(directory)))
    text = report_page.page(title, data, args.band_mm, static)
    report = os.path.join(directory, "report.html")
    report_data.write_atomically(report, text.encode("utf-8"))
    if static is None:
        print(f"wrote {report}")
    else:
        print(f"wrote {report} and {static.count()} figures in {static.directory} (PNG and SVG)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
