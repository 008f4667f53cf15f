"""The data the page's plots and 3D view draw, as one JSON value: per method the log columns they need (rounded
to 6 significant digits, which no plot can tell from the %.17g of log.csv) and its frames.json, and the robot's
limits. Embedded once in report.html (element id "holotrack-data", key "series"). For a sweep's kept runs
(holotrack sweep --keep-logs) the same value per run, in DIR/runs/<label>/<weights>/series.js, which the sweep page
loads with a <script> tag when its point is clicked (a page opened from disk cannot fetch() a file)."""
import json
import math
import os
import re

import report_data

# Log columns the browser draws; indexed ones (vc_1.., theta_1..) by their prefix; status as "unsolved" (0/1).
COLUMNS = ("t", "pd_x", "pd_y", "pd_z", "pe_x", "pe_y", "pe_z", "e_x", "e_y", "e_z", "w_b", "w_r", "solve_us")
PREFIXES = ("vc_", "vc_end_", "vd_", "theta_", "u_")


def _number(text):
    """A CSV field as JSON text, to 6 significant digits; null when it is not a finite number."""
    try:
        v = float(text)
    except ValueError:
        return "null"
    return "%.6g" % v if math.isfinite(v) else "null"


def _numbers(texts):
    """A column as the items of a JSON array: one format per field, the slow path only for fields not numbers."""
    try:
        text = ",".join(["%.6g" % float(t) for t in texts])
    except ValueError:
        return ",".join(_number(t) for t in texts)
    return re.sub(r"-?(nan|inf)", "null", text) if "n" in text else text


def wanted(name):
    """The log columns the page reads."""
    if name in COLUMNS or name == "status":
        return True
    return any(name.startswith(p) and name[len(p):].isdigit() for p in PREFIXES)


# What the plots alone draw (report_app.js drawPlots): a kept sweep run has no 3D view, so no pd_, pe_ (its paths).
PLOTTED_COLUMNS = ("t", "e_x", "e_y", "e_z", "w_b", "w_r", "solve_us")
PLOTTED_PREFIXES = ("vc_", "vd_", "theta_", "u_")


def plotted(name):
    """The log columns the plots draw."""
    return name in PLOTTED_COLUMNS or any(name.startswith(p) and name[len(p):].isdigit() for p in PLOTTED_PREFIXES)


def _method_json(method):
    texts = method.log.texts
    columns = [f'"{name}":[{_numbers(values)}]' for name, values in texts.items()
               if name != "status"]
    if "status" in texts:
        columns.append(f'"unsolved":[{",".join("0" if s == "solved" else "1" for s in texts["status"])}]')
    frames = "null"
    frames_path = os.path.join(os.path.dirname(method.log.path), "frames.json")
    if os.path.isfile(frames_path):
        with open(frames_path) as f:
            frames = f.read().strip()
    return (f'{{"label":{json.dumps(method.label)},"kind":{json.dumps(method.kind)},'
            f'"columns":{{{",".join(columns)}}},"frames":{frames}}}')


def browser_json(data):
    """The series as JSON text (written here rather than by json.dumps: it is most of the page, and this is the
    fast way); the Directory must have been read with keep=wanted."""
    robot = data.robot()
    rest = {"robot": {k: robot.get(k) for k in ("name", "joints", "position_lower", "position_upper", "velocity_max")},
            "constraint_rows": (data.summary or {}).get("constraint_rows", 0)}
    methods = ",".join(_method_json(m) for m in data.logged_methods())
    return f'{{"methods":[{methods}],{json.dumps(rest, separators=(",", ":"))[1:]}'


# The first line of a kept run's series.js: a file written by another version of this code is written again.
KEPT_FORMAT = "// holotrack kept-run series 1\n"


def _mtime_ns(path):
    return os.stat(path).st_mtime_ns


def kept_run_script(directory, folder):
    """DIR/<folder>/series.js, written when it is missing, of another format or older than the run's log.csv or
    summary.json (the same inputs give the same bytes, so an up-to-date file is left as it is); its path relative
    to DIR. It calls holotrackKeptRun(<that path>, <browser_json of the kept run directory>)."""
    where = os.path.join(directory, folder)
    script = os.path.join(where, "series.js")
    relative = folder.rstrip("/") + "/series.js"
    if os.path.isfile(script):
        newest = max(_mtime_ns(os.path.join(where, n)) for n in ("log.csv", "summary.json"))
        with open(script) as f:
            current = f.readline() == KEPT_FORMAT
        if current and _mtime_ns(script) >= newest:
            return relative
    run = report_data.Directory(where, keep=plotted)
    text = (KEPT_FORMAT + f"holotrackKeptRun({json.dumps(relative)},"
            + browser_json(run) + ");\n")
    report_data.write_atomically(script, text.encode("utf-8"))
    return relative


def kept_run_scripts(data):
    """Per sweep run, the series.js of its kept log (kept_run_script) or None; None when the sweep kept none."""
    sweep = data.sweep
    if sweep is None or sweep.kept is None:
        return None
    return [kept_run_script(data.directory, f) if f else None for f in sweep.kept]
