"""report.html: one self-contained file that opens from disk with no network. The headline table (report_headline),
the full summary.json in a collapsed block, then plots and the arm in 3D that the browser draws from the data
embedded once as JSON (element id "holotrack-data", report_series) with Debian's dygraphs and three.js inlined
(libjs-dygraphs, libjs-three; $HOLOTRACK_JS_DIR instead of /usr/share/javascript). The sweep's Pareto table, and
with --figures the static figures (report_static), follow."""
import json
import os
import re

import report_headline
import report_html
import report_series

HERE = os.path.dirname(os.path.abspath(__file__))
LIBRARIES = (("dygraphs/dygraph.min.js", "libjs-dygraphs"), ("three/three.min.js", "libjs-three"),
             ("three/examples/js/controls/OrbitControls.js", "libjs-three"))
STYLES = ("dygraphs/dygraph.min.css",)
SOURCE_MAP = re.compile(r"//# sourceMappingURL=\S*|/\*# sourceMappingURL=[^*]*\*/")


def _javascript_dir():
    return os.environ.get("HOLOTRACK_JS_DIR") or "/usr/share/javascript"


def _read(path):
    with open(path, encoding="utf-8") as f:
        return f.read()


def _library(relative):
    """A library's text without its source-map comment (the page fetches nothing), or None when not installed."""
    path = os.path.join(_javascript_dir(), relative)
    if not os.path.isfile(path):
        return None
    return SOURCE_MAP.sub("", _read(path))


def _libraries():
    scripts, missing = [], []
    for relative, package in LIBRARIES:
        text = _library(relative)
        if text is None:
            missing.append(package)
        else:
            scripts.append(text)
    styles = [s for s in (_library(r) for r in STYLES) if s is not None]
    return scripts, styles, sorted(set(missing))


def _summary_block(summary):
    if not summary:
        return ""
    text = report_html._e(json.dumps(summary, indent=2))
    return f'<details id="summary-json"><summary>summary.json</summary><pre>{text}</pre></details>'


def _interactive(data, missing):
    if missing:
        return (f'<p class="missing">No plots: the page inlines {", ".join(missing)}, not installed here '
                f'(apt-get install {" ".join(missing)}), then holotrack report DIR.</p>')
    if not data.logged_methods():
        return ""
    return PLOTS_HEAD + _plots_html("") + _read(os.path.join(HERE, "report_view3d.html"))


PLOTS_HEAD = """<h2>Plots</h2>
<p class="hint">Drag to zoom, shift-drag to pan, double-click to reset; hover for values. The cursor is shared by the
plots and the 3D view.</p>
"""


def _plots_html(prefix):
    """The plots' elements (report_page.html) with every id prefixed: "" for the run's, "sweep-run-" for the curves
    of a sweep point the page loads (report_app.js draws both with the same code)."""
    return _read(os.path.join(HERE, "report_page.html")).replace('id="', f'id="{prefix}')


def _sweep_run_block(scripts):
    """Where a clicked sweep point's curves go; scripts: the kept runs' series.js (None: the sweep kept none)."""
    hint = ("Click a point to draw its run's curves." if scripts and any(scripts) else
            "Click a point: the curves of its run need its log (holotrack sweep --keep-logs).")
    return (f'<div id="sweep-run"><p id="sweep-run-status" class="hint">{hint}</p>'
            f'<div id="sweep-run-plots" hidden>{_plots_html("sweep-run-")}</div></div>')


def page(title, data, band_mm, static):
    """static: report_static.Figures, or None without --figures."""
    scripts, styles, missing = _libraries()
    figures = static.figures if static else []
    kept_scripts = None
    sweep_figure = static.sweep_figure if static else None
    parts = [f"<h1>holotrack report: {report_html._e(title)}</h1>", report_headline.table(data.summary),
             _summary_block(data.summary), _interactive(data, missing)]
    if data.sweep is not None:
        scatter = "" if missing else '<div class="plot" id="plot-sweep"></div>'
        if sweep_figure:
            scatter += report_html.figure_block(*sweep_figure)
        kept_scripts = report_series.kept_run_scripts(data)
        run_block = "" if missing else _sweep_run_block(kept_scripts)
        parts.append(report_html.sweep_section(data.sweep, scatter, run_block))
    parts.append(report_html.scenario_section(data.summary))
    if figures:
        parts.append("<h2>Figures</h2>")
        parts.extend(report_html.figure_block(*f) for f in figures)
    embedded = {"figures": static.names() if static else [], "methods": [m.label for m in data.methods],
                "band_mm": band_mm,
                "sweep": report_html.sweep_data(data.sweep, kept_scripts) if data.sweep is not None else None}
    series = report_series.browser_json(data).replace("</", "<\\/")
    embedded_json = '{"series":' + series + "," + report_html.embed_json(embedded)[1:]
    code = report_html.SCRIPT
    if not missing:
        own = [_read(os.path.join(HERE, name)) for name in ("report_view3d.js", "report_app.js")]
        code = "\n".join(scripts + [code] + own)
    style = "\n".join(styles + [report_html.STYLE, _read(os.path.join(HERE, "report_page.css"))])
    return ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            f"<title>holotrack report: {report_html._e(title)}</title><style>{style}</style></head><body>\n"
            + "\n".join(p for p in parts if p)
            + '\n<div id="sweep-tooltip"></div>'
            + f'\n<script type="application/json" id="holotrack-data">{embedded_json}</script>'
            + f"\n<script>{code}</script>\n</body></html>\n")
