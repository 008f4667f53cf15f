// The arm in 3D (three.js): every method's tip path p_e, the desired path p_d with the desired point at the cursor,
// and the selected method's chain from its frames.json: cylinders between consecutive joint frames, every
// constraint in place (a plane through the point for a displacement row, an axis for a rotation row), the remote
// centre and tool shaft, the body capsules, the obstacles and, on request, the tip's manipulability ellipsoid and
// the other methods' arms ghosted (translucent) at the same time.
window.holotrackView = function (methods, times, onTime, nearest) {
  'use strict';
  var container = document.getElementById('view3d');
  var none = {setTime: function () {}, refresh: function () {}, time: 0};
  var withFrames = methods.filter(function (m) { return m.frames && m.frames.joints_m.length; });
  if (!container || typeof THREE === 'undefined' || !withFrames.length) {
    if (container) container.textContent = 'No frames.json next to the logs: run the scenario again to see the arm.';
    return none;
  }
  var renderer;
  try {
    renderer = new THREE.WebGLRenderer({antialias: true, preserveDrawingBuffer: true});
  } catch (e) {
    container.textContent = 'This browser has no WebGL: ' + e.message;
    return none;
  }
  var width = container.clientWidth, height = container.clientHeight;
  renderer.setPixelRatio(1);
  renderer.setSize(width, height);
  renderer.setClearColor(0xffffff);
  container.appendChild(renderer.domElement);
  var scene = new THREE.Scene();
  scene.add(new THREE.AmbientLight(0xffffff, 0.55));
  var sun = new THREE.DirectionalLight(0xffffff, 0.6);
  sun.position.set(1, -1, 2);
  scene.add(sun);
  // Semi-axes of the drawn ellipsoid: J_v u for |u| = ELLIPSOID_RADPS (m/s), so that it fits beside the arm.
  var ELLIPSOID_RADPS = 0.1, PLANE_SIDE_M = 0.3, AXIS_HALF_M = 0.2, GHOST_OPACITY = 0.3;
  var vec = function (a, i) { i = i || 0; return new THREE.Vector3(a[i], a[i + 1], a[i + 2]); };

  function line(points, color, dashed) {
    var geometry = new THREE.BufferGeometry().setFromPoints(points);
    var material = dashed ? new THREE.LineDashedMaterial({color: color, dashSize: 0.01, gapSize: 0.006})
                          : new THREE.LineBasicMaterial({color: color});
    var l = new THREE.Line(geometry, material);
    if (dashed) l.computeLineDistances();
    return l;
  }
  function path(m, prefix) {
    var c = m.columns, out = [];
    if (!c[prefix + 'x']) return out;
    for (var k = 0; k < c.t.length; ++k) out.push(new THREE.Vector3(c[prefix + 'x'][k], c[prefix + 'y'][k],
                                                                    c[prefix + 'z'][k]));
    return out;
  }
  function translucent(color, opacity) {
    return new THREE.MeshLambertMaterial({color: color, transparent: true, opacity: opacity, depthWrite: false,
                                          side: THREE.DoubleSide});
  }
  var up = new THREE.Vector3(0, 1, 0);
  // A unit cylinder (or capsule: with end balls) placed from a to b.
  function place(mesh, a, b) {
    var d = b.clone().sub(a), length = d.length();
    mesh.visible = length > 1e-6;
    if (!mesh.visible) return;
    mesh.position.copy(a).add(b).multiplyScalar(0.5);
    mesh.scale.set(1, length, 1);
    mesh.quaternion.setFromUnitVectors(up, d.normalize());
  }
  function capsule(radius, material) {
    var c = {body: new THREE.Mesh(new THREE.CylinderGeometry(radius, radius, 1, 20, 1, true), material),
             ends: [0, 1].map(function () {
               return new THREE.Mesh(new THREE.SphereGeometry(radius, 20, 14), material);
             })};
    c.group = new THREE.Group();
    c.group.add(c.body); c.ends.forEach(function (e) { c.group.add(e); });
    c.set = function (a, b) { place(c.body, a, b); c.ends[0].position.copy(a); c.ends[1].position.copy(b); };
    return c;
  }

  var box = new THREE.Box3();
  var desired = path(methods[0], 'pd_');
  if (desired.length) scene.add(line(desired, 0x000000, true));
  desired.forEach(function (p) { box.expandByPoint(p); });
  var desiredPoint = new THREE.Mesh(new THREE.SphereGeometry(0.01, 12, 8), new THREE.MeshBasicMaterial({color: 0}));
  desiredPoint.visible = desired.length > 0;
  scene.add(desiredPoint);
  methods.forEach(function (m) {
    var tip = path(m, 'pe_');
    m.tipLine = tip.length ? line(tip, new THREE.Color(m.color), false) : null;
    if (m.tipLine) scene.add(m.tipLine);
    if (!m.frames) return;
    m.frames.joints_m.forEach(function (f) {
      for (var i = 0; i + 2 < f.length; i += 3) box.expandByPoint(vec(f, i));
    });
    m.frames.tip_m.forEach(function (p) { box.expandByPoint(vec(p)); });
    if (m.frames.remote_centre) m.frames.remote_centre.shaft_end_m.forEach(function (p) { box.expandByPoint(vec(p)); });
  });
  var grid = new THREE.GridHelper(2, 20, 0xbbbbbb, 0xe0e0e0);
  grid.rotation.x = Math.PI / 2;
  scene.add(grid);

  // The fixed scene, the same for every method of a scenario: the obstacles and the trocar.
  var fixed = withFrames[0].frames;
  (fixed.obstacles || []).forEach(function (o) {
    var material = translucent(0x7f7f7f, 0.45), mesh;
    if (o.shape === 'sphere') {
      mesh = new THREE.Mesh(new THREE.SphereGeometry(o.radius_m, 24, 16), material);
      mesh.position.copy(vec(o.center_m));
    } else if (o.shape === 'capsule') {
      var c = capsule(o.radius_m, material);
      c.set(vec(o.a_m), vec(o.b_m));
      mesh = c.group;
    } else {  // the boundary of the half-space normal . x <= offset: a square under the middle of the scene
      var n = vec(o.normal).normalize(), middle = box.getCenter(new THREE.Vector3());
      mesh = new THREE.Mesh(new THREE.PlaneGeometry(1.2, 1.2), translucent(0x7f7f7f, 0.25));
      mesh.quaternion.setFromUnitVectors(new THREE.Vector3(0, 0, 1), n);
      mesh.position.copy(middle.sub(n.clone().multiplyScalar(n.dot(middle) - o.offset_m)));
    }
    mesh.name = 'obstacle ' + o.name;
    scene.add(mesh);
  });
  if (fixed.remote_centre) {
    // Drawn over the shaft that passes through it.
    var trocar = new THREE.Mesh(new THREE.SphereGeometry(0.016, 16, 12),
                                new THREE.MeshBasicMaterial({color: 0x006400, depthTest: false, transparent: true}));
    trocar.renderOrder = 5;
    trocar.position.copy(vec(fixed.remote_centre.trocar_m));
    trocar.name = 'trocar';
    scene.add(trocar);
  }

  // The chain of one method and what moves with it.
  function chain(m) {
    var color = new THREE.Color(m.color), f = m.frames;
    var link = new THREE.MeshLambertMaterial({color: color});
    var joint = new THREE.MeshLambertMaterial({color: 0x555555});
    var group = new THREE.Group();
    var links = [], balls = [];
    for (var i = 0; i < f.frames; ++i) {
      var ball = new THREE.Mesh(new THREE.SphereGeometry(0.035, 16, 12), joint);
      group.add(ball); balls.push(ball);
      var cyl = new THREE.Mesh(new THREE.CylinderGeometry(0.025, 0.025, 1, 16), link);  // to frame i + 1 or the tip
      group.add(cyl); links.push(cyl);
    }
    // Drawn last and over everything, so the tip shows where links, planes or bodies would cover it.
    var tip = new THREE.Mesh(new THREE.SphereGeometry(0.018, 16, 12),
                             new THREE.MeshBasicMaterial({color: 0xff00ff, depthTest: false, transparent: true}));
    tip.renderOrder = 10;
    group.add(tip);
    var constraints = (f.constraints || []).map(function (c) {
      var point = new THREE.Mesh(new THREE.SphereGeometry(0.03, 16, 12),
                                 new THREE.MeshBasicMaterial({color: 0xd62728}));
      group.add(point);
      var rows = c.rows.map(function (kind) {
        var mesh = kind === 'displacement'
          ? new THREE.Mesh(new THREE.PlaneGeometry(PLANE_SIDE_M, PLANE_SIDE_M), translucent(0xd62728, 0.22))
          : line([new THREE.Vector3(0, 0, -AXIS_HALF_M), new THREE.Vector3(0, 0, AXIS_HALF_M)], 0xd62728, false);
        group.add(mesh);
        return mesh;
      });
      return {data: c, point: point, rows: rows};
    });
    var shaft = null;
    if (f.remote_centre) {
      shaft = new THREE.Mesh(new THREE.CylinderGeometry(0.03, 0.03, 1, 16),  // around the link it is fixed to
                             new THREE.MeshLambertMaterial({color: 0x2ca02c}));
      group.add(shaft);
    }
    var bodies = (f.bodies || []).map(function (b) {
      var c = capsule(b.radius_m, translucent(0x9467bd, 0.3));
      group.add(c.group);
      return {data: b, capsule: c};
    });
    var ellipsoid = null;
    if (f.tip_ellipsoid_m) {
      ellipsoid = new THREE.Mesh(new THREE.SphereGeometry(1, 32, 20), translucent(0xff7f0e, 0.35));
      ellipsoid.matrixAutoUpdate = false;
      group.add(ellipsoid);
    }
    scene.add(group);
    var c = {group: group, links: links, balls: balls, tip: tip, constraints: constraints, shaft: shaft,
             bodies: bodies, ellipsoid: ellipsoid, ghost: false};
    // Ghosted (another method beside the selected one): its links and joints translucent, nothing else.
    c.setGhost = function (on) {
      c.ghost = on;
      [link, joint].forEach(function (material) {
        material.transparent = on; material.opacity = on ? GHOST_OPACITY : 1; material.depthWrite = !on;
        material.needsUpdate = true;
      });
      tip.visible = !on;
      constraints.forEach(function (k) { k.point.visible = !on; k.rows.forEach(function (r) { r.visible = !on; }); });
      if (shaft) shaft.visible = !on;
      bodies.forEach(function (b) { b.capsule.group.visible = !on; });
      if (ellipsoid && on) ellipsoid.visible = false;
    };
    return c;
  }
  var zAxis = new THREE.Vector3(0, 0, 1);
  function pose(m, k) {
    var c = m.chain, f = m.frames.joints_m[k];
    var p = function (i) { return vec(f, 3 * i); };
    c.balls.forEach(function (b, i) { b.position.copy(p(i)); });
    var tip = vec(m.frames.tip_m[k]);
    c.links.forEach(function (l, i) { place(l, p(i), i + 1 < c.balls.length ? p(i + 1) : tip); });
    c.tip.position.copy(tip);
    c.constraints.forEach(function (con) {
      var at = vec(con.data.point_m[k]), directions = con.data.direction[k];
      con.point.position.copy(at);
      con.rows.forEach(function (mesh, r) {  // the plane's normal, or the axis, along the row's direction
        mesh.position.copy(at);
        mesh.quaternion.setFromUnitVectors(zAxis, vec(directions, 3 * r).normalize());
      });
    });
    var rcm = m.frames.remote_centre;
    if (c.shaft) place(c.shaft, vec(rcm.shaft_start_m[k]), vec(rcm.shaft_end_m[k]));
    c.bodies.forEach(function (b) { b.capsule.set(vec(b.data.from_m[k]), vec(b.data.to_m[k])); });
    if (c.ellipsoid) {
      var a = m.frames.tip_ellipsoid_m[k], s = ELLIPSOID_RADPS;
      c.ellipsoid.matrix.set(s * a[0], s * a[3], s * a[6], tip.x, s * a[1], s * a[4], s * a[7], tip.y,
                             s * a[2], s * a[5], s * a[8], tip.z, 0, 0, 0, 1);
      c.ellipsoid.visible = showEllipsoid.checked;
    }
  }
  withFrames.forEach(function (m) { m.chain = chain(m); });

  var centre = box.getCenter(new THREE.Vector3()), radius = Math.max(box.getSize(new THREE.Vector3()).length(), 0.5);
  var camera = new THREE.PerspectiveCamera(40, width / height, radius / 100, radius * 20);
  camera.up.set(0, 0, 1);
  // 1.5 diagonals away: the bounding sphere (half a diagonal) fits the 40 degree field of view.
  camera.position.set(centre.x + 0.85 * radius, centre.y - 1.05 * radius, centre.z + 0.65 * radius);
  var controls = THREE.OrbitControls ? new THREE.OrbitControls(camera, renderer.domElement) : null;
  if (controls) { controls.target.copy(centre); controls.update(); controls.addEventListener('change', draw); }
  else camera.lookAt(centre);

  var select = document.getElementById('view3d-method');
  withFrames.forEach(function (m, i) {
    var o = document.createElement('option'); o.value = i; o.textContent = m.label; select.appendChild(o);
  });
  var shown = 0;
  select.addEventListener('change', function () { shown = Number(select.value); refresh(); });
  var showEllipsoid = document.getElementById('view3d-ellipsoid');
  showEllipsoid.addEventListener('change', function () { refresh(); });
  var showGhosts = document.getElementById('view3d-ghosts');
  if (showGhosts) {
    showGhosts.addEventListener('change', function () { refresh(); });
    if (withFrames.length < 2) showGhosts.parentNode.style.display = 'none';
  }
  var slider = document.getElementById('view3d-time'), clock = document.getElementById('view3d-clock');
  var play = document.getElementById('view3d-play'), speed = document.getElementById('view3d-speed');
  var t0 = times[0], t1 = times[times.length - 1], state = {time: t0, playing: false};
  slider.addEventListener('input', function () { setTime(t0 + (t1 - t0) * slider.value / slider.max, true); });
  play.addEventListener('click', function () {
    state.playing = !state.playing;
    play.textContent = state.playing ? 'pause' : 'play';
    if (state.playing) { if (state.time >= t1) state.time = t0; last = null; requestAnimationFrame(tick); }
  });
  var last = null;
  function tick(now) {
    if (!state.playing) return;
    if (last !== null) {
      var next = state.time + (now - last) / 1000 * Number(speed.value);
      if (next >= t1) { next = t1; state.playing = false; play.textContent = 'play'; }
      setTime(next, true);
    }
    last = now;
    if (state.playing) requestAnimationFrame(tick);
  }
  function frameAt(m, t) { return nearest(m.frames.t_s, t); }
  function refresh() {
    var ghosts = !!(showGhosts && showGhosts.checked);
    withFrames.forEach(function (m, i) {
      m.chain.group.visible = m.visible && (i === shown || ghosts);
      if (!m.chain.group.visible) return;
      pose(m, frameAt(m, state.time));
      m.chain.setGhost(i !== shown);
    });
    methods.forEach(function (m) { if (m.tipLine) m.tipLine.visible = m.visible; });
    if (desired.length) desiredPoint.position.copy(desired[nearest(methods[0].columns.t, state.time)]);
    draw();
  }
  function setTime(t, moveCursor) {
    state.time = Math.min(Math.max(t, t0), t1);
    slider.value = t1 > t0 ? Math.round(slider.max * (state.time - t0) / (t1 - t0)) : 0;
    clock.textContent = 't = ' + state.time.toFixed(2) + ' s';
    refresh();
    if (moveCursor) onTime(state.time);
  }
  function draw() { renderer.render(scene, camera); }
  // Where a point (base frame, m) is on the canvas, in CSS pixels from its top left corner.
  function onCanvas(p) {
    var q = p.clone().project(camera);
    return [(q.x + 1) / 2 * width, (1 - q.y) / 2 * height];
  }
  function tipOnCanvas() { return onCanvas(withFrames[shown].chain.tip.position); }
  setTime(t0, false);
  return {setTime: setTime, refresh: refresh, state: state, camera: camera, canvas: renderer.domElement,
          scene: scene, tipOnCanvas: tipOnCanvas, onCanvas: onCanvas, methods: withFrames,
          shown: function () { return shown; }};
};
