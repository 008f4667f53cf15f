"""Parts of the report page (report_page.py): the scenario, the inline SVG figures of --figures, the sweep's Pareto
table and its data as JSON.

Nothing is fetched: styles and the script are inline, figures are inline SVG (links to the PNG/SVG files in
figures/ are relative). The sweep's runs and Pareto set are embedded as JSON (element id "holotrack-data", key
"sweep") for the hover/click read-out, which the page's script draws from; the same JSON is what a test compares
with pareto.csv.
"""
import html
import json
import math
import re

STYLE = """
body { font-family: system-ui, sans-serif; margin: 1.5em auto; max-width: 1100px; color: #222; padding: 0 1em; }
h1 { font-size: 1.5em; } h2 { font-size: 1.2em; margin-top: 2em; border-bottom: 1px solid #ccc; }
table { border-collapse: collapse; font-size: 0.85em; margin: 0.5em 0; }
th, td { border: 1px solid #ccc; padding: 0.2em 0.5em; text-align: right; vertical-align: top; }
th:first-child, td:first-child { text-align: left; }
dl { display: grid; grid-template-columns: max-content auto; gap: 0.2em 1em; font-size: 0.9em; }
dt { font-weight: 600; }
figure.plot { margin: 1.5em 0; } figure.plot svg { max-width: 100%; height: auto; display: block; }
figcaption { font-size: 0.85em; color: #444; }
#sweep-tooltip { position: fixed; pointer-events: none; background: #fffff0; border: 1px solid #888;
  padding: 0.3em 0.5em; font-size: 0.8em; display: none; white-space: pre; z-index: 10; }
#sweep-selection { font-size: 0.85em; white-space: pre; background: #f6f6f6; padding: 0.5em; min-height: 1em; }
[id*="-run-"], [id*="-pareto-"] { cursor: pointer; }
"""

SCRIPT = """
(function () {
  var data = JSON.parse(document.getElementById('holotrack-data').textContent);
  if (!data.sweep) return;
  var tip = document.getElementById('sweep-tooltip');
  var panel = document.getElementById('sweep-selection');
  function fmt(v) { return typeof v === 'number' ? String(Number(v.toPrecision(5))) : String(v); }
  function describe(r) {
    var lines = [r.label + ' (' + r.kind + ') ' + r.weights, 'W_b ' + fmt(r.W_b) + '   W_r ' + fmt(r.W_r)];
    var keys = ['max_abs_error_m', 'max_abs_error_without_offset_m', 'max_abs_vc_error', 'max_abs_vc_end_error',
                'ise_x', 'ise_y', 'ise_z', 'min_joint_margin_rad', 'max_velocity_ratio', 'max_abs_command_radps',
                'rms_command_change_radps'];
    keys.forEach(function (k) { if (k in r && r[k] !== null) lines.push(k + ' ' + fmt(r[k])); });
    lines.push(r.feasible === 1 ? 'feasible' : 'infeasible');
    if (r.in_pareto) lines.push('in the Pareto set of ' + r.label + (r.pareto_overall === 1 ? ', non-dominated overall' : ''));
    return lines.join('\\n');
  }
  window.holotrackDescribeRun = describe;
  function bind(el, r, i) {
    el.addEventListener('mouseenter', function (ev) { tip.textContent = describe(r); tip.style.display = 'block';
      tip.style.left = (ev.clientX + 12) + 'px'; tip.style.top = (ev.clientY + 12) + 'px'; });
    el.addEventListener('mousemove', function (ev) { tip.style.left = (ev.clientX + 12) + 'px'; tip.style.top = (ev.clientY + 12) + 'px'; });
    el.addEventListener('mouseleave', function () { tip.style.display = 'none'; });
    el.addEventListener('click', function () {
      panel.textContent = describe(r); panel.setAttribute('data-selected', r.label + ' ' + r.weights);
      if (i !== null && window.holotrackLoadRun) window.holotrackLoadRun(i);
    });
  }
  data.sweep.runs.forEach(function (r, i) {
    var el = document.getElementById('pareto_scatter-run-' + i); if (el) bind(el, r, i);
  });
  data.sweep.pareto.forEach(function (p, j) {  // its point in the scatter and its row of the table
    var known = p.run !== null && p.run !== undefined;
    ['pareto_scatter-pareto-', 'pareto_table-pareto-'].forEach(function (prefix) {
      var el = document.getElementById(prefix + j);
      if (el) bind(el, known ? data.sweep.runs[p.run] : p, known ? p.run : null);
    });
  });
})();
"""


def _clean(value):
    """JSON-safe: NaN and infinities become null."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_clean(v) for v in value]
    return value


def embed_json(value):
    return json.dumps(_clean(value), allow_nan=False, separators=(",", ":")).replace("</", "<\\/")


def inline_svg(svg_text, prefix):
    """matplotlib's SVG file as an element of the page: no XML prolog, every id prefixed so figures don't clash."""
    start = svg_text.find("<svg")
    svg = svg_text[start:]
    svg = re.sub(r'\bid="([^"]+)"', lambda m: f'id="{prefix}-{m.group(1)}"', svg)
    svg = re.sub(r"url\(#([^)]+)\)", lambda m: f"url(#{prefix}-{m.group(1)})", svg)
    svg = re.sub(r'href="#([^"]+)"', lambda m: f'href="#{prefix}-{m.group(1)}"', svg)
    svg = svg.replace("<svg", f'<svg data-figure="{prefix}"', 1)
    return svg


def fmt(value):
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        return "" if not math.isfinite(value) else f"{value:.4g}"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, list):
        return " / ".join(fmt(v) for v in value)
    if isinstance(value, dict):
        return ", ".join(f"{k} {fmt(v)}" for k, v in value.items() if not (isinstance(v, int) and v == 0 and
                                                                            k != "median"))
    if value is None:
        return ""
    return str(value)


def _e(text):
    return html.escape(str(text), quote=True)


def scenario_section(summary):
    if not summary:
        return ""
    s = summary.get("scenario", {})
    robot = summary.get("robot", {})
    items = [("scenario", s.get("name", "")), ("description", s.get("description", "")),
             ("source", s.get("source", "")), ("robot", f"{robot.get('name', '')} ({robot.get('dof', '')} joints)"),
             ("period", f"{summary.get('period_s', '')} s"), ("duration", f"{summary.get('duration_s', '')} s"),
             ("constraint rows", summary.get("constraint_rows", "")),
             ("plant", fmt({k: v for k, v in summary.get("plant", {}).items()})),
             ("holotrack", summary.get("holotrack_version", ""))]
    rows = "".join(f"<dt>{_e(k)}</dt><dd>{_e(v)}</dd>" for k, v in items if v != "")
    return f"<h2>Scenario</h2><dl>{rows}</dl>"


def figure_block(name, caption, svg_text):
    links = f'<a href="figures/{name}.png">PNG</a> · <a href="figures/{name}.svg">SVG</a>'
    return (f'<figure class="plot" id="fig-{name}" data-figure="{name}">{inline_svg(svg_text, name)}'
            f"<figcaption>{_e(caption)} ({links})</figcaption></figure>")


PARETO_COLUMNS = ("label", "weights", "W_b", "W_r", "max_abs_error_m", "max_abs_error_without_offset_m",
                  "max_abs_vc_error", "max_abs_vc_end_error", "pareto_overall")


def sweep_section(sweep, figure_html, run_html=""):
    runs = len(sweep.runs)
    feasible = sum(1 for r in sweep.runs if r.get("feasible") == 1.0)
    rows = ""
    for j, p in enumerate(sweep.pareto):
        cells = "".join(
            f"<td>{_e(p.weights_text() if c == 'weights' else fmt(p.get(c)))}</td>" for c in PARETO_COLUMNS)
        rows += f'<tr id="pareto_table-pareto-{j}">{cells}</tr>'
    head = "".join(f"<th>{_e(c)}</th>" for c in PARETO_COLUMNS)
    return (f"<h2>Sweep</h2><p>{runs} runs (sweep.csv), {feasible} feasible, {len(sweep.pareto)} in the Pareto sets "
            "(pareto.csv). Hover over a point or a row of the Pareto table for its metrics; click to keep them below "
            "and, when its log was kept (holotrack sweep --keep-logs), to draw its run's curves.</p>"
            f"{figure_html}<div id=\"sweep-selection\"></div>{run_html}"
            f'<h3>Pareto set</h3><table id="pareto-table"><tr>{head}</tr>{rows}</table>')


def sweep_data(sweep, kept_scripts=None):
    """kept_scripts: per run, the series.js of its kept log or None (report_series.kept_run_scripts); a run's
    "log" is that path, or null; absent when the sweep kept no logs."""
    runs = []
    for r in sweep.runs:
        d = dict(r.fields)
        d["weights"] = r.weights_text()
        d["in_pareto"] = r.index in sweep.in_pareto
        if kept_scripts is not None:
            d["log"] = kept_scripts[r.index]
        runs.append(d)
    by_key = {r.key(): r.index for r in sweep.runs}
    pareto = []
    for p in sweep.pareto:
        d = dict(p.fields)
        d["weights"] = p.weights_text()
        d["run"] = by_key.get(p.key())
        pareto.append(d)
    return {"runs": runs, "pareto": pareto, "pareto_columns": sweep.pareto_header}
