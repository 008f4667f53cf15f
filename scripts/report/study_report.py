"""DIR/report.html of a robustness study (docs/study.md): the W_b-W_r means with their 95 % intervals, W_b and W_r
against alpha with interval bars, the feasibility probability and the Pareto stability per weight, and the summary
table; drawn in the browser with Debian's dygraphs inlined (report_page's libraries), the data embedded once as JSON
(element id "study-data"). `holotrack study` writes it when it finishes (--no-report not to).

Usage (the system python, /usr/bin/python3):
    study_report.py DIR

Exit codes: 0 written; 2 DIR holds no study (summary.csv and runs.csv with its JSON header line).
"""
import csv
import json
import math
import os
import sys

import report_data
import report_html
import report_page

SCRIPT = r"""
(function () {
  const data = JSON.parse(document.getElementById("study-data").textContent);
  const variants = [...new Set(data.points.map(p => p.variant))];
  const bars = (p, m) => [p["lo95_" + m], p["mean_" + m], p["hi95_" + m]];
  function byAlpha(value) {
    const alphas = [...new Set(data.points.map(p => p.alpha))].sort((a, b) => a - b);
    return alphas.map(a => [a].concat(variants.map(v => {
      const p = data.points.find(q => q.alpha === a && q.variant === v);
      return p ? value(p) : null;
    })));
  }
  const common = {drawPoints: true, pointSize: 3, legend: "always", labelsSeparateLines: true,
    axes: {y: {axisLabelWidth: 80}}};
  // A scatter with vertical interval bars: a dot at the mean and a whisker from lo95 to hi95 for every point.
  function whiskers(e) {
    const ctx = e.drawingContext, area = e.plotArea;
    ctx.strokeStyle = e.color;
    ctx.fillStyle = e.color;
    for (const p of e.points) {
      if (p.yval === null || isNaN(p.canvasy)) continue;
      const top = area.h * p.y_top + area.y, bottom = area.h * p.y_bottom + area.y;
      ctx.beginPath();
      ctx.moveTo(p.canvasx, top);
      ctx.lineTo(p.canvasx, bottom);
      ctx.moveTo(p.canvasx - 4, top);
      ctx.lineTo(p.canvasx + 4, top);
      ctx.moveTo(p.canvasx - 4, bottom);
      ctx.lineTo(p.canvasx + 4, bottom);
      ctx.stroke();
      ctx.beginPath();
      ctx.arc(p.canvasx, p.canvasy, String(e.setName || "").endsWith("Pareto") ? 5 : 3, 0, 2 * Math.PI);
      ctx.fill();
    }
  }
  new Dygraph(document.getElementById("plot-front"),
    data.points.slice().sort((a, b) => a.mean_W_b - b.mean_W_b).map(p =>
      [p.mean_W_b].concat(variants.flatMap(v => v === p.variant
        ? [bars(p, "W_r"), p.pareto_of_means ? bars(p, "W_r") : null] : [null, null]))),
    Object.assign({}, common, {customBars: true, plotter: whiskers, xlabel: "mean W_b",
      ylabel: "mean W_r (95 % interval)", labels: ["W_b"].concat(variants.flatMap(v => [v, v + " Pareto"]))}));
  for (const m of ["W_b", "W_r"])
    new Dygraph(document.getElementById("plot-" + m), byAlpha(p => bars(p, m)),
      Object.assign({}, common, {customBars: true, xlabel: "alpha", ylabel: "mean " + m + " (95 % interval)",
        labels: ["alpha"].concat(variants)}));
  new Dygraph(document.getElementById("plot-feasible"),
    byAlpha(p => p.p_feasible_strict).map((row, i) => row.concat(byAlpha(p => p.p_feasible_thesis)[i].slice(1),
      byAlpha(p => p.pareto_stability)[i].slice(1))),
    Object.assign({}, common, {xlabel: "alpha", ylabel: "probability", valueRange: [-0.02, 1.02],
      labels: ["alpha"].concat(variants.map(v => v + " P(feasible, strict)"),
        variants.map(v => v + " P(feasible, thesis rule)"), variants.map(v => v + " Pareto stability"))}));
})();
"""


def read_study(directory):
    """(header dict of runs.csv, [summary rows as dicts of numbers]); raises report_data.ReportInputError."""
    runs, summary = os.path.join(directory, "runs.csv"), os.path.join(directory, "summary.csv")
    if not (os.path.isfile(runs) and os.path.isfile(summary)):
        raise report_data.ReportInputError(f"{directory}: expected runs.csv and summary.csv of holotrack study")
    with open(runs, encoding="utf-8") as f:
        first = f.readline()
    if not first.startswith("# {"):
        raise report_data.ReportInputError(f"{runs}:1: expected the study's JSON header line, got {first[:40]!r}")
    header = json.loads(first[2:])
    points = []
    with open(summary, encoding="utf-8") as f:
        for row in csv.DictReader(f):
            points.append({k: (v if k == "variant" else float(v)) for k, v in row.items()})
    return header, points


def page(header, points):
    scripts, styles, missing = report_page._libraries()
    title = f"holotrack study: {header.get('study', '')} ({header.get('method', '')})"
    if missing or not any("Dygraph" in s for s in scripts):
        plots = (f'<p class="missing">No plots: the page inlines libjs-dygraphs, not installed here '
                 f'(apt-get install libjs-dygraphs), then redraw.</p>')
    else:
        plots = "".join(f'<h2>{h}</h2><div class="plot" id="plot-{i}"></div>' for i, h in (
            ("front", "Mean W_b and W_r per grid point (Pareto set of the means marked)"),
            ("W_b", "W_b against alpha"), ("W_r", "W_r against alpha"),
            ("feasible", "Feasibility probability and Pareto stability per weight")))
    columns = ["variant", "alpha", "runs", "mean_W_b", "lo95_W_b", "hi95_W_b", "mean_W_r", "lo95_W_r", "hi95_W_r",
               "mean_max_error_without_offset_mm", "p_feasible_strict", "p_feasible_thesis", "pareto_of_means",
               "pareto_stability"]
    table = "<table><tr>" + "".join(f"<th>{report_html._e(c)}</th>" for c in columns) + "</tr>"
    for p in points:
        cells = (p[c] if isinstance(p[c], str) else f"{p[c]:.6g}" for c in columns)
        table += "<tr>" + "".join(f"<td>{report_html._e(c)}</td>" for c in cells) + "</tr>"
    table += "</table>"
    finite = [{k: (None if isinstance(v, float) and not math.isfinite(v) else v) for k, v in p.items()} for p in points]
    data = json.dumps({"header": header, "points": finite}, sort_keys=True).replace("</", "<\\/")
    style = "".join(f"<style>{s}</style>" for s in styles)
    style += "<style>.plot{width:100%;height:320px;margin-bottom:2em}table{border-collapse:collapse}" \
             "td,th{border:1px solid #ccc;padding:2px 6px;font-size:90%}</style>"
    library = "".join(f"<script>{s}</script>" for s in scripts if "Dygraph" in s)
    return (f"<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>{report_html._e(title)}</title>{style}"
            f"</head><body><h1>{report_html._e(title)}</h1>"
            f"<p>{int(header.get('points', 0))} grid points x {int(header.get('seeds', 0))} seeds = "
            f"{int(header.get('runs', 0))} runs; scenario {report_html._e(header.get('scenario', ''))}.</p>"
            f"{plots}<h2>Summary</h2>{table}"
            f"<details><summary>study</summary><pre>{report_html._e(json.dumps(header, indent=2))}</pre></details>"
            f'<script type="application/json" id="study-data">{data}</script>{library}'
            f"<script>{'' if missing else SCRIPT}</script></body></html>\n")


def main(argv):
    if len(argv) != 1:
        print("usage: study_report.py DIR", file=sys.stderr)
        return 2
    directory = argv[0]
    try:
        header, points = read_study(directory)
    except (report_data.ReportInputError, OSError, ValueError) as e:
        print(f"holotrack_report: {e}", file=sys.stderr)
        return 2
    path = os.path.join(directory, "report.html")
    report_data.write_atomically(path, page(header, points).encode("utf-8"))
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
