"""view.html of `holotrack view` (docs/outputs.md): the report's 3D view alone, of a scenario that has not run,
from DIR/view_frames.json (the pose drawn, its constraints, remote centre, bodies and obstacles, and the desired
path). One self-contained file, like report.html: three.js inlined, the data embedded as JSON (element id
"holotrack-data"), drawn by report_view3d.js."""
import json
import os

import report_html
import report_page

HERE = report_page.HERE
LIBRARIES = [entry for entry in report_page.LIBRARIES if entry[1] == "libjs-three"]
FRAMES = "view_frames.json"

# The one pseudo method the view draws: the pose, with the desired path as its p_d columns.
APP = """
(function () {
  'use strict';
  var view = JSON.parse(document.getElementById('holotrack-data').textContent);
  var d = view.desired, axis = function (a) { return d.pd_m.map(function (p) { return p[a]; }); };
  var method = {label: view.label, kind: 'view', color: '#1f77b4', visible: true, frames: view,
                columns: {t: d.t_s, pd_x: axis(0), pd_y: axis(1), pd_z: axis(2)}};
  function nearest(sorted, t) {
    var lo = 0, hi = sorted.length - 1;
    while (lo < hi) { var mid = (lo + hi + 1) >> 1; if (sorted[mid] <= t) lo = mid; else hi = mid - 1; }
    if (lo + 1 < sorted.length && sorted[lo + 1] - t < t - sorted[lo]) lo += 1;
    return lo;
  }
  var v = window.holotrackView([method], d.t_s, function () {}, nearest);
  window.holotrackReport = {view: v, methods: [method], times: d.t_s, setTime: function (t) { v.setTime(t, true); }};
})();
"""


class ViewInputError(Exception):
    """DIR/view_frames.json is missing or not what `holotrack view` writes."""


def read(directory):
    path = os.path.join(directory, FRAMES)
    try:
        with open(path, encoding="utf-8") as f:
            value = json.load(f)
    except FileNotFoundError:
        raise ViewInputError(f"{path}: expected the file holotrack view writes, got none")
    except json.JSONDecodeError as e:
        raise ViewInputError(f"{path}:{e.lineno}: expected JSON, got {e.msg}")
    for key in ("joints_m", "tip_m", "desired", "scenario"):
        if key not in value:
            raise ViewInputError(f"{path}: expected key '{key}', got none")
    return value


def page(view):
    scripts, missing = [], []
    for relative, package in LIBRARIES:
        text = report_page._library(relative)
        (missing if text is None else scripts).append(package if text is None else text)
    scenario = view["scenario"]
    title = f"holotrack view: {report_html._e(scenario['name'])}"
    body = [f"<h1>{title}</h1>",
            f'<p>{report_html._e(scenario["source"])}: {report_html._e(view["label"])}, the desired path over '
            f'{scenario["duration_s"]:g} s (the slider moves the desired point; the arm stays at this pose).</p>']
    code = ""
    if missing:
        body.append(f'<p class="missing">No 3D view: the page inlines {", ".join(sorted(set(missing)))}, not '
                    f'installed here (apt-get install {" ".join(sorted(set(missing)))}).</p>')
    else:
        body.append(report_page._read(os.path.join(HERE, "report_view3d.html")))
        code = "\n".join(scripts + [report_page._read(os.path.join(HERE, "report_view3d.js")), APP])
    embedded = json.dumps(view, separators=(",", ":")).replace("</", "<\\/")
    style = report_html.STYLE + report_page._read(os.path.join(HERE, "report_page.css"))
    return ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            f"<title>{title}</title><style>{style}</style></head><body>\n" + "\n".join(body)
            + f'\n<script type="application/json" id="holotrack-data">{embedded}</script>'
            + f"\n<script>{code}</script>\n</body></html>\n")
