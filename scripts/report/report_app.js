// The report's plots (dygraphs) and the arm in 3D (three.js), drawn from the data embedded in the page
// (report_series.py); on a sweep page also the curves of a clicked point whose log was kept (holotrack sweep
// --keep-logs), from its series.js loaded with a <script> tag (a page opened from disk cannot fetch()), drawn by
// the same drawPlots. window.holotrackReport gives a test what it needs: the graphs, the view, setTime(),
// sweepRun (the loaded point).
(function () {
  'use strict';
  var data = JSON.parse(document.getElementById('holotrack-data').textContent);
  var report = window.holotrackReport = {graphs: {}, methods: [], setTime: function () {}, sweepRun: null};
  var COLORS = ['#1f77b4', '#ff7f0e', '#2ca02c', '#d62728', '#9467bd', '#8c564b', '#e377c2', '#17becf'];
  var PATTERNS = [null, [7, 3], [2, 3], [10, 3, 2, 3], [4, 4], [1, 5], [12, 6]];
  sweepPlot(data.sweep);
  var S = data.series;
  if (!S || !S.methods.length) return;
  var view = null;
  var plots = drawPlots(S, '', {onTime: function (t) { view.setTime(t, false); }, onToggle: function () {
    view.refresh();
  }});
  Object.assign(report.graphs, plots.graphs);
  report.methods = plots.methods;
  report.showMethod = plots.showMethod;
  view = window.holotrackView(plots.methods, plots.times, function (t) { plots.cursor(t, null); }, plots.nearest);
  report.view = view;
  report.setTime = function (t) { view.setTime(t, true); };
  report.times = plots.times;

  // The plots of the series S (report_series.browser_json) in the elements prefix + 'plot-error', ... and the
  // method toggles in prefix + 'method-toggles'; hooks.onTime(t) when a plot is hovered, hooks.onToggle() after
  // a method is switched. Returns the graphs (by element id), the methods, the time axis, showMethod, cursor.
  function drawPlots(S, prefix, hooks) {
    var graphs = {};
    var methods = S.methods;
    methods.forEach(function (m, i) { m.color = COLORS[i % COLORS.length]; m.visible = true; });

    // One time axis for all plots (the methods may log at different periods): the union of their t.
    var seen = {};
    methods.forEach(function (m) { m.columns.t.forEach(function (t) { seen[t] = true; }); });
    var times = Object.keys(seen).map(Number).sort(function (a, b) { return a - b; });
    var rowOfTime = {};
    times.forEach(function (t, k) { rowOfTime[t] = k; });

    function column(m, name, scale) {
      var c = m.columns[name];
      if (!c) return null;
      return scale === undefined ? c : c.map(function (v) { return v === null ? null : scale * v; });
    }
    function indexed(m, prefix) {
      var out = [];
      for (var i = 1; m.columns[prefix + i]; ++i) out.push(prefix + i);
      return out;
    }

    // series: {method (index or -1), name, values (aligned with that method's t), color, pattern}.
    function plot(id, series, options) {
      var el = document.getElementById(prefix + id);
      if (!el || !series.length) return null;
      var rows = times.map(function (t) {
        var r = [t];
        for (var j = 0; j < series.length; ++j) r.push(null);
        return r;
      });
      series.forEach(function (s, j) {
        var m = methods[Math.max(s.method, 0)];
        m.columns.t.forEach(function (t, k) { rows[rowOfTime[t]][j + 1] = s.values[k]; });
      });
      var per = {};
      series.forEach(function (s) { per[s.name] = {strokePattern: s.pattern || null}; });
      var g = new Dygraph(el, rows, Object.assign({
        labels: ['t'].concat(series.map(function (s) { return s.name; })),
        colors: series.map(function (s) { return s.color; }), series: per, connectSeparatedPoints: true,
        legend: 'follow', labelsSeparateLines: true, xlabel: 't (s)', strokeWidth: 1.2,
        highlightCallback: function (event, x) { cursor(x, g); }
      }, options || {}));
      g.holotrackSeries = series;
      g.holotrackLogscale = !!(options && options.logscale);
      graphs[prefix + id] = g;
      return g;
    }
    function perMethod(names, scale, label) {
      var out = [];
      methods.forEach(function (m, i) {
        names(m).forEach(function (name, j) {
          var v = column(m, name, scale);
          if (v) out.push({method: i, name: m.label + ' ' + label(name), values: v, color: m.color,
                           pattern: PATTERNS[j % PATTERNS.length]});
        });
      });
      return out;
    }
    function horizontalLines(levels, fill) {
      return function (ctx, area, g) {
        ctx.save();
        if (fill) {
          var top = g.toDomYCoord(levels[1]), bottom = g.toDomYCoord(levels[0]);
          ctx.fillStyle = 'rgba(0, 0, 0, 0.07)';
          ctx.fillRect(area.x, top, area.w, bottom - top);
        }
        ctx.strokeStyle = '#999';
        ctx.setLineDash([5, 4]);
        levels.forEach(function (y) {
          var py = g.toDomYCoord(y);
          ctx.beginPath(); ctx.moveTo(area.x, py); ctx.lineTo(area.x + area.w, py); ctx.stroke();
        });
        ctx.restore();
      };
    }
    var strip = function (prefix) { return function (n) { return n.replace(prefix, ''); }; };
    var band = data.band_mm;
    plot('plot-error', perMethod(function () { return ['e_x', 'e_y', 'e_z']; }, 1e3, strip('e_')),
         {ylabel: 'e (mm)', underlayCallback: horizontalLines([-band, band], true)});
    if (S.constraint_rows > 0) {
      var vc = perMethod(function (m) { return indexed(m, 'vc_'); }, undefined,
                         function (n) { return 'v_c' + n.slice(2); });
      indexed(methods[0], 'vd_').forEach(function (name) {
        vc.push({method: 0, name: 'v_d' + name.slice(2), values: column(methods[0], name), color: '#000'});
      });
      plot('plot-vc', vc, {ylabel: 'm/s'});
    } else {
      document.getElementById(prefix + 'plot-vc-block').style.display = 'none';
    }
    plot('plot-manipulability',
         perMethod(function () { return ['w_b', 'w_r']; }, undefined, function (n) { return n; }),
         {ylabel: 'w'});
    var robot = S.robot || {};
    plot('plot-theta', perMethod(function (m) { return indexed(m, 'theta_'); }, undefined, strip('theta_')),
         {ylabel: 'θ (rad)', underlayCallback: horizontalLines((robot.position_lower || []).concat(
           robot.position_upper || []), false)});
    plot('plot-u', perMethod(function (m) { return indexed(m, 'u_'); }, undefined, strip('u_')),
         {ylabel: 'u (rad/s)', underlayCallback: horizontalLines((robot.velocity_max || []).concat(
           (robot.velocity_max || []).map(function (v) { return -v; })), false)});
    plot('plot-solve', perMethod(function () { return ['solve_us']; }, undefined, function () { return 'solve'; }),
         {ylabel: 'µs', logscale: true});

    // Methods on and off, in every plot and the 3D view.
    var toggles = document.getElementById(prefix + 'method-toggles');
    toggles.textContent = '';
    methods.forEach(function (m, i) {
      var label = document.createElement('label');
      label.style.color = m.color;
      var box = document.createElement('input');
      box.type = 'checkbox'; box.checked = true; box.id = prefix + 'toggle-' + i; box.dataset.method = m.label;
      box.addEventListener('change', function () { showMethod(i, box.checked); });
      label.appendChild(box); label.appendChild(document.createTextNode(' ' + m.label + ' (' + m.kind + ')'));
      toggles.appendChild(label);
    });
    function showMethod(i, on) {
      methods[i].visible = on;
      Object.keys(graphs).forEach(function (id) {
        var g = graphs[id];
        if (!g.holotrackSeries) return;
        var visibility = g.holotrackSeries.map(function (s) { return s.method < 0 || methods[s.method].visible ||
                                                                     s.name.indexOf('v_d') === 0; });
        // A log axis with nothing to show has no range: linear until a method is back.
        var shown = {visibility: visibility};
        if (g.holotrackLogscale) shown.logscale = visibility.some(Boolean);
        g.updateOptions(shown);
      });
      hooks.onToggle();
    }

    // The cursor: hovering a plot moves it in the others and in the 3D view; the view's slider moves it everywhere.
    var syncing = false;
    function cursor(t, source) {
      if (syncing) return;
      syncing = true;
      var k = nearest(times, t);
      Object.keys(graphs).forEach(function (id) {
        var g = graphs[id];
        if (g !== source && g.holotrackSeries) g.setSelection(k);
      });
      if (source) hooks.onTime(t);
      syncing = false;
    }
    function nearest(sorted, t) {
      var lo = 0, hi = sorted.length - 1;
      while (lo < hi) { var mid = (lo + hi + 1) >> 1; if (sorted[mid] <= t) lo = mid; else hi = mid - 1; }
      if (lo + 1 < sorted.length && sorted[lo + 1] - t < t - sorted[lo]) lo += 1;
      return lo;
    }
    return {graphs: graphs, methods: methods, times: times, showMethod: showMethod, cursor: cursor, nearest: nearest};
  }

  function sweepPlot(sweep) {
    var el = document.getElementById('plot-sweep');
    if (!el || !sweep || !sweep.runs.length || typeof Dygraph === 'undefined') return;
    var rows = sweep.runs.map(function (r, i) { return [r.W_b, r.W_r, r.in_pareto ? r.W_r : null, i]; })
        .filter(function (r) { return r[0] !== null && r[1] !== null; })
        .sort(function (a, b) { return a[0] - b[0]; });
    var info = document.getElementById('sweep-selection');
    var g = new Dygraph(el, rows.map(function (r) { return r.slice(0, 3); }), {
      labels: ['W_b', 'run', 'Pareto set'], colors: ['#888', '#d62728'], drawPoints: true, strokeWidth: 0,
      pointSize: 3, highlightCircleSize: 5, xlabel: 'W_b', ylabel: 'W_r', legend: 'never', xRangePad: 12,
      yRangePad: 12,
      series: {'Pareto set': {pointSize: 6}},
      highlightCallback: function (e, x, points, row) {
        var run = sweep.runs[rows[row][3]];
        info.textContent = window.holotrackDescribeRun ? window.holotrackDescribeRun(run) : JSON.stringify(run);
      },
      pointClickCallback: function (e, point) { loadRun(rows[point.idx][3]); }
    });
    g.holotrackRunOfRow = rows.map(function (r) { return r[3]; });
    report.graphs['plot-sweep'] = g;
    var loadRun = window.holotrackLoadRun = sweepRunLoader(sweep);
  }

  // Clicking sweep point i: its run's curves under the scatter when its log was kept (run.log: its series.js,
  // loaded once, which calls holotrackKeptRun(path, series)), else a line saying there is none.
  function sweepRunLoader(sweep) {
    var status = document.getElementById('sweep-run-status'), box = document.getElementById('sweep-run-plots');
    var loaded = {}, shown = null;
    window.holotrackKeptRun = function (path, series) { loaded[path] = series; };
    function clear() {
      if (shown) Object.keys(shown.graphs).forEach(function (id) { shown.graphs[id].destroy(); });
      shown = null;
      box.hidden = true;
    }
    function draw(i, name) {
      var run = sweep.runs[i];
      clear();
      box.hidden = false;  // before drawing: dygraphs sizes a plot by its element
      shown = drawPlots(loaded[run.log], 'sweep-run-', {onTime: function () {}, onToggle: function () {}});
      status.textContent = name + ': the curves of ' + run.log.replace(/series\.js$/, 'log.csv');
      report.sweepRun = {run: i, state: 'loaded', graphs: shown.graphs, times: shown.times};
    }
    return function (i) {
      var run = sweep.runs[i], name = run.label + ' ' + run.weights;
      if (!status || !box) return;
      if (!run.log) {
        clear();
        status.textContent = name + ': no log kept for this point (holotrack sweep --keep-logs keeps every ' +
            'point\'s log)';
        report.sweepRun = {run: i, state: 'no log'};
        return;
      }
      if (loaded[run.log]) return draw(i, name);
      status.textContent = name + ': loading ' + run.log;
      report.sweepRun = {run: i, state: 'loading'};
      var script = document.createElement('script');
      script.src = run.log;
      script.onload = function () {
        if (loaded[run.log]) return draw(i, name);
        status.textContent = name + ': ' + run.log + ' holds no curves (holotrack report DIR writes it again)';
        report.sweepRun = {run: i, state: 'failed'};
      };
      script.onerror = function () {
        status.textContent = name + ': cannot read ' + run.log + ' (holotrack report DIR writes it again)';
        report.sweepRun = {run: i, state: 'failed'};
      };
      document.head.appendChild(script);
    };
  }
})();
