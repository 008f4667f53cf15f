#!/usr/bin/env python3
"""Opens report.html pages (or view.html pages of `holotrack view`) in one headless Chromium with the network
switched off and prints, as JSON, one object per page with what its interactive part did: console errors,
resources fetched, the headline table's cells, the pixels of the first method's colour in the tracking-error plot
with only that method shown, and with it switched off too; how many pixels of the 3D view change between two
slider positions, and where the drawn tip (magenta) is at the last frame together with the view's camera, so
tests/report/report_page_test.cpp can project the logged tip itself; the cursor after moving the slider (the
plots' selected times) and after hovering the tracking-error plot (the view's time and slider); the objects the 3D
view holds by name; on the first report with two arms, the pixels that ticking "other methods ghosted" changes. A
view page has no plots: only the console, resources, the 3D view and its objects. A sweep
page (holotrack sweep --keep-logs): a click on the scatter point of the first run with a kept log and of the first
without, each with what the page then shows (the loaded curves' values, the status line) and what it fetched.

Usage: report_interactive.py PAGE.html...
"""
import base64
import io
import json
import os
import sys

from PIL import Image
from selenium.webdriver.common.action_chains import ActionChains
from selenium.webdriver.common.actions.action_builder import ActionBuilder
from selenium.webdriver.common.by import By
from selenium.webdriver.support.ui import WebDriverWait

import chromium_session

HEADLINE = """
const rows = {};
for (const tr of document.querySelectorAll('#headline tr[data-row]')) {
  rows[tr.dataset.row] = [...tr.querySelectorAll('td')].map(td => ({
    value: td.dataset.value === undefined ? null : Number(td.dataset.value), best: td.classList.contains('best')}));
}
const methods = [...document.querySelectorAll('#headline tr:first-child th')].slice(1).map(th => th.textContent);
return {methods: methods, rows: rows};
"""

CAMERA = """
const v = window.holotrackReport.view, c = v.camera, r = v.canvas.getBoundingClientRect();
c.updateMatrixWorld();
return {projection: c.projectionMatrix.elements, inverse_world: c.matrixWorldInverse.elements,
        width: r.width, height: r.height, method: v.methods[0].label, tip: v.tipOnCanvas()};
"""

# The scene's named objects (obstacles, trocar) and, per part of the shown chain, how many meshes it has.
OBJECTS = """
const v = window.holotrackReport.view, names = [];
v.scene.traverse(o => { if (o.name) names.push(o.name); });
const c = v.methods[v.shown()].chain;
return {names: names, constraint_points: c.constraints.length,
        constraint_rows: c.constraints.map(k => k.rows.map(m => m.type)), shaft: c.shaft !== null,
        bodies: c.bodies.length, ellipsoid: c.ellipsoid !== null};
"""

# Moves the slider as a user does (its value, then an input event); returns the view's time and, per plot, the
# time of its selected row (null: none).
SLIDER = """
const s = document.getElementById('view3d-time');
s.value = arguments[0];
s.dispatchEvent(new Event('input'));
const r = window.holotrackReport, out = {time: r.view.state.time, plots: {}};
for (const id of Object.keys(r.graphs)) {
  if (id === 'plot-sweep') continue;
  const row = r.graphs[id].getSelection();
  out.plots[id] = row < 0 ? null : r.times[row];
}
return out;
"""

AFTER_HOVER = """
const r = window.holotrackReport, g = r.graphs['plot-error'], out = {plots: {}};
const row = g.getSelection();
out.hovered = row < 0 ? null : r.times[row];
out.time = r.view.state.time;
out.slider = Number(document.getElementById('view3d-time').value);
for (const id of Object.keys(r.graphs)) {
  if (id === 'plot-sweep') continue;
  const k = r.graphs[id].getSelection();
  out.plots[id] = k < 0 ? null : r.times[k];
}
return out;
"""


# Where sweep run i's point of the W_b-W_r scatter is drawn, in the viewport (CSS pixels): the canvas position of
# the point dygraphs drew for its row (graph.holotrackRunOfRow, report_app.js), from the canvas it listens on.
SWEEP_POINT = """
const g = window.holotrackReport.graphs['plot-sweep'], row = g.holotrackRunOfRow.indexOf(arguments[0]);
const p = g.layout_.points[0].find(q => q.idx === row), box = g.canvas_.getBoundingClientRect();
return [box.left + p.canvasx, box.top + p.canvasy];
"""

# What the click loaded: per plot of the point's run, its labels and every row's values as drawn.
SWEEP_RUN = """
const r = window.holotrackReport.sweepRun, out = {run: r.run, state: r.state, plots: {},
  status: document.getElementById('sweep-run-status').textContent,
  hidden: document.getElementById('sweep-run-plots').hidden};
for (const id of Object.keys(r.graphs || {})) {
  const g = r.graphs[id], labels = g.getLabels(), rows = [];
  for (let k = 0; k < g.numRows(); ++k) rows.push(labels.map((_, c) => g.getValue(k, c)));
  out.plots[id] = {labels: labels, rows: rows};
}
return out;
"""


def sweep_clicks(driver, out):
    """Clicks the point of the first run whose log was kept and of the first whose was not, then the Pareto table's
    row of a run whose log was kept."""
    logs = driver.execute_script(
        "return JSON.parse(document.getElementById('holotrack-data').textContent).sweep.runs.map(r => r.log);")
    out["logs"] = logs
    driver.execute_script("arguments[0].scrollIntoView(true);", driver.find_element(By.ID, "plot-sweep"))
    out["clicks"] = []
    for run in [next((i for i, log in enumerate(logs) if log), None),
                next((i for i, log in enumerate(logs) if not log), None)]:
        if run is None:
            continue
        x, y = driver.execute_script(SWEEP_POINT, run)
        action = ActionBuilder(driver)
        action.pointer_action.move_to_location(int(round(x)), int(round(y))).click()
        action.perform()
        WebDriverWait(driver, 20).until(lambda d: d.execute_script(
            "const r = window.holotrackReport.sweepRun; return r !== null && r.state !== 'loading';"))
        click = driver.execute_script(SWEEP_RUN)
        click["clicked"] = run
        # What the page loaded (a file:// script is not in the resource timing entries): the src of its scripts.
        click["scripts"] = driver.execute_script("return [...document.scripts].map(e => e.src).filter(Boolean);")
        out["clicks"].append(click)
    # A row of the Pareto table: the first whose run kept its log, clicked after the point without one.
    out["pareto_runs"] = driver.execute_script(
        "return JSON.parse(document.getElementById('holotrack-data').textContent).sweep.pareto.map(p => p.run);")
    row = next((j for j, run in enumerate(out["pareto_runs"]) if run is not None and logs[run]), None)
    if row is not None:
        element = driver.find_element(By.ID, "pareto_table-pareto-%d" % row)
        driver.execute_script("arguments[0].scrollIntoView(true);", element)
        element.click()
        WebDriverWait(driver, 20).until(lambda d: d.execute_script(
            "const r = window.holotrackReport.sweepRun; return r !== null && r.state !== 'loading';"))
        click = driver.execute_script(SWEEP_RUN)
        out["table_click"] = {"pareto": row, "run": click["run"], "state": click["state"],
                              "plots": sorted(click["plots"]), "selected": driver.execute_script(
                                  "return document.getElementById('sweep-selection').getAttribute('data-selected');")}


def image(element):
    return Image.open(io.BytesIO(element.screenshot_as_png)).convert("RGB")


def canvas_image(driver, canvas):
    """The WebGL canvas' own pixels (preserveDrawingBuffer), without the plots' legends that may float over it."""
    url = driver.execute_script("return arguments[0].toDataURL('image/png');", canvas)
    return Image.open(io.BytesIO(base64.b64decode(url.split(",", 1)[1]))).convert("RGB")


def near(colour, hex_colour, tolerance=40):
    target = tuple(int(hex_colour[i:i + 2], 16) for i in (1, 3, 5))
    return all(abs(a - b) <= tolerance for a, b in zip(colour, target))


def count(img, hex_colour):
    return sum(1 for p in img.getdata() if near(p, hex_colour))


def centroid(img, hex_colour):
    xs, ys = [], []
    w = img.width
    for i, p in enumerate(img.getdata()):
        if near(p, hex_colour, 30):
            xs.append(i % w)
            ys.append(i // w)
    return [sum(xs) / len(xs), sum(ys) / len(ys), len(xs)] if xs else None


def toggles(driver, out):
    """The first method alone (the others' lines would cover it), then off too; all back on after."""
    methods = driver.execute_script("return window.holotrackReport.methods.map(m => [m.label, m.color]);")
    out["methods"] = methods
    plot = driver.find_element(By.ID, "plot-error")
    driver.execute_script("arguments[0].scrollIntoView(true);", plot)
    label, colour = methods[0]
    for i in range(1, len(methods)):
        driver.find_element(By.ID, f"toggle-{i}").click()
    before = count(image(plot), colour)
    driver.find_element(By.ID, "toggle-0").click()
    after = count(image(plot), colour)
    visibility = driver.execute_script("return window.holotrackReport.graphs['plot-error'].visibility();")
    out["toggle"] = {"method": label, "colour": colour, "pixels_before": before, "pixels_after": after,
                     "visibility": visibility}
    for i in range(len(methods)):
        driver.find_element(By.ID, f"toggle-{i}").click()


def cursor(driver, out):
    """The slider at 1/4 and the plots' cursor; then the mouse over the tracking-error plot at 70 % of its width."""
    slider = driver.execute_script(SLIDER, 250)
    plot = driver.find_element(By.ID, "plot-error")
    driver.execute_script("arguments[0].scrollIntoView(true);", plot)
    width = plot.size["width"]
    ActionChains(driver).move_to_element_with_offset(plot, int(0.2 * width), 0).perform()
    out["cursor"] = {"slider": slider, "hover": driver.execute_script(AFTER_HOVER)}


def view(driver, out, second):
    """Screenshots at the first time and at `second` (an index of the times), then the tip at the last time."""
    element = driver.find_element(By.ID, "view3d")
    driver.execute_script("arguments[0].scrollIntoView(true);", element)
    times = driver.execute_script("return window.holotrackReport.times;")
    second = len(times) // 4 if second is None else second
    canvas = element.find_element(By.TAG_NAME, "canvas")
    driver.execute_script("window.holotrackReport.setTime(arguments[0]);", times[0])
    first = canvas_image(driver, canvas)
    driver.execute_script("window.holotrackReport.setTime(arguments[0]);", times[second])
    moved = canvas_image(driver, canvas)
    changed = sum(1 for a, b in zip(first.getdata(), moved.getdata()) if a != b)
    driver.execute_script("window.holotrackReport.setTime(arguments[0]);", times[-1])
    last = canvas_image(driver, canvas)
    out["view"] = {"pixels": first.width * first.height, "changed": changed,
                   "slider": driver.find_element(By.ID, "view3d-time").get_attribute("value"),
                   "tip_drawn": centroid(last, "#ff00ff"), "camera": driver.execute_script(CAMERA),
                   "objects": driver.execute_script(OBJECTS)}


def ghosts(driver, out):
    """The other methods ghosted, at the last time: the selected method (the first) switched off, so that only the
    ghosts differ between the check box off and on; the changed pixels of the canvas and the camera."""
    labels = driver.execute_script("return window.holotrackReport.view.methods.map(m => m.label);")
    if len(labels) < 2:
        return
    canvas = driver.find_element(By.ID, "view3d").find_element(By.TAG_NAME, "canvas")
    driver.execute_script("window.holotrackReport.showMethod(0, false);")
    off = canvas_image(driver, canvas)
    box = driver.find_element(By.ID, "view3d-ghosts")
    box.click()
    on = canvas_image(driver, canvas)
    w = on.width
    changed = [[i % w, i // w] for i, (a, b) in enumerate(zip(off.getdata(), on.getdata())) if a != b]
    box.click()
    driver.execute_script("window.holotrackReport.showMethod(0, true);")
    out["ghosts"] = {"methods": labels, "changed": changed, "camera": driver.execute_script(CAMERA)}


def main(paths):
    swiftshader = ["--enable-unsafe-swiftshader"]  # WebGL without a GPU
    pages = []
    with chromium_session.opened(paths[0], "1280,1000", offline=True, extra_arguments=swiftshader) as driver:
        for i, path in enumerate(paths):
            if i > 0:
                driver.get("file://" + os.path.abspath(path))
            out = {"path": path, "title": driver.title}
            out["resources"] = driver.execute_script(
                "return performance.getEntriesByType('resource').map(e => e.name);")
            is_report = driver.execute_script("return !!document.getElementById('plot-error');")
            if driver.execute_script("return !!document.getElementById('plot-sweep');") and not is_report:
                sweep_clicks(driver, out)
                out["console"] = [e for e in driver.get_log("browser") if e.get("level") in ("SEVERE", "ERROR")]
                pages.append(out)
                continue
            if is_report:
                out["headline"] = driver.execute_script(HEADLINE)
                toggles(driver, out)
            # A report's arm moves over the run; a view page's desired point, which may end where it started.
            view(driver, out, -1 if is_report else None)
            if is_report:
                if not any("ghosts" in p for p in pages):  # the first page with two arms is enough
                    ghosts(driver, out)
                cursor(driver, out)
            out["console"] = [e for e in driver.get_log("browser") if e.get("level") in ("SEVERE", "ERROR")]
            pages.append(out)
    json.dump(pages, sys.stdout)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
