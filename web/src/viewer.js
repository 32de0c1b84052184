// The oms replay viewer (docs/viewer.md). The HTML file that `oms replay --html` writes holds this bundle and the
// run's data as JSON in <script id="oms-data" type="application/json">; nothing is fetched when it opens.
// Frames: W is the table/world frame (x forward, y left, z up), as in docs/notation.md; three.js is set z-up.
import * as THREE from 'three';
import {OrbitControls} from 'three/examples/jsm/controls/OrbitControls.js';
import {Plot} from './plot.js';

const COLORS = {
  truth: '#1f5fbf',
  camera: '#e07b00',
  estimate: '#169c3c',
  goal: '#c0189b',
  finger: '#444444',
  force: '#d62728',
  alert: '#e4002b',
  event: '#888888',
};
const DEG = 180 / Math.PI;

const CSS = `
body{margin:0;font-family:sans-serif;font-size:13px;color:#222;background:#f4f4f4}
header{padding:6px 12px;background:#2b3440;color:#fff;display:flex;gap:16px;align-items:baseline;flex-wrap:wrap}
header h1{font-size:15px;margin:0}
header .meta{opacity:.8;font-size:12px}
#main{display:flex;gap:8px;padding:8px;align-items:flex-start;flex-wrap:wrap}
#scene-col{flex:1 1 560px;min-width:420px}
#scene{width:100%;height:480px;background:#dfe5ea;position:relative}
#scene canvas{display:block}
#scene .key{position:absolute;left:6px;top:6px;background:rgba(255,255,255,.85);padding:4px 6px;font-size:12px}
#scene .key i,.legend i{display:inline-block;width:12px;height:10px;margin:0 4px 0 8px;vertical-align:middle}
#controls{display:flex;gap:8px;align-items:center;padding:6px 0}
#slider{flex:1}
#time{font-variant-numeric:tabular-nums;min-width:150px}
#plots{flex:1 1 520px;display:grid;grid-template-columns:1fr 1fr;gap:8px;min-width:480px}
.plot{background:#fff;padding:4px;border:1px solid #d0d0d0}
.plot-title{font-weight:bold;font-size:12px;margin:2px 4px}
.legend{font-size:11px;margin:2px 0 0 0}
.legend .note{margin-left:8px;color:#777;font-style:italic}
#events{font-size:12px;max-height:160px;overflow:auto;background:#fff;border:1px solid #d0d0d0;padding:4px;margin-top:6px}
#events .alert{color:${COLORS.alert};font-weight:bold}
`;

function readData() {
  const el = document.getElementById('oms-data');
  if (!el) throw new Error('oms viewer: no <script id="oms-data"> in the page');
  return JSON.parse(el.textContent);
}

// the index of the last sample with t[i] <= t (binary search), or -1 before the first sample
function lastAtOrBefore(ts, t) {
  let lo = 0;
  let hi = ts.length - 1;
  if (hi < 0 || ts[0] > t) return -1;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (ts[mid] <= t) lo = mid;
    else hi = mid - 1;
  }
  return lo;
}

// a pose stream's pose at t: linear interpolation between samples, yaw along the shorter arc
function poseAt(s, t) {
  const i = lastAtOrBefore(s.t, t);
  if (i < 0) return null;
  if (i === s.t.length - 1 || !s.interpolate) return {x: s.x[i], y: s.y[i], yaw: s.yaw[i], i};
  const a = (t - s.t[i]) / (s.t[i + 1] - s.t[i]);
  let dyaw = s.yaw[i + 1] - s.yaw[i];
  dyaw = Math.atan2(Math.sin(dyaw), Math.cos(dyaw));
  return {
    x: s.x[i] + a * (s.x[i + 1] - s.x[i]),
    y: s.y[i] + a * (s.y[i + 1] - s.y[i]),
    yaw: s.yaw[i] + a * dyaw,
    i,
  };
}

function has(s) {
  return s && s.t && s.t.length > 0;
}

function buildScene(container, data) {
  const h = data.header;
  const lx = h.object_lx_m;
  const ly = h.object_ly_m;
  const lz = h.object_lz_m;
  const renderer = new THREE.WebGLRenderer({antialias: true, preserveDrawingBuffer: true});
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  container.appendChild(renderer.domElement);
  renderer.domElement.id = 'scene-canvas';
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xdfe5ea);
  const camera = new THREE.PerspectiveCamera(40, 1, 0.005, 50);
  camera.up.set(0, 0, 1);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x667788, 1.6));
  scene.add(new THREE.AmbientLight(0xffffff, 0.8));
  const sun = new THREE.DirectionalLight(0xffffff, 1.4);
  sun.position.set(-0.6, -0.9, 1.5);  // from behind the default camera: the faces it sees are lit
  scene.add(sun);

  // the region the run covers, to size the table and place the camera
  const xs = [];
  const ys = [];
  for (const s of [data.truth, data.camera, data.estimate, data.finger]) {
    if (!has(s)) continue;
    for (let i = 0; i < s.x.length; i += Math.max(1, Math.floor(s.x.length / 200))) {
      xs.push(s.x[i]);
      ys.push(s.y[i]);
    }
  }
  if (h.goal_x_m !== undefined) {
    xs.push(h.goal_x_m);
    ys.push(h.goal_y_m);
  }
  if (xs.length === 0) {
    xs.push(h.x0_m || 0);
    ys.push(h.y0_m || 0);
  }
  const cx = (Math.min(...xs) + Math.max(...xs)) / 2;
  const cy = (Math.min(...ys) + Math.max(...ys)) / 2;
  const span = Math.max(Math.max(...xs) - Math.min(...xs), Math.max(...ys) - Math.min(...ys), 3 * Math.max(lx, ly), 0.2);

  // table: a slab whose top is the plane z = 0, with a 5 cm grid
  const tableSize = span * 2.2;
  const table = new THREE.Mesh(new THREE.BoxGeometry(tableSize, tableSize, 0.02),
      new THREE.MeshLambertMaterial({color: 0xc8b89a}));
  table.position.set(cx, cy, -0.01);
  scene.add(table);
  const gridDivisions = Math.max(2, Math.round(tableSize / 0.05));
  const grid = new THREE.GridHelper(gridDivisions * 0.05, gridDivisions, 0x9a8b70, 0xb3a488);
  grid.rotation.x = Math.PI / 2;  // GridHelper lies in x–z; the table is x–y
  grid.position.set(cx, cy, 0.0005);
  scene.add(grid);
  const axes = new THREE.AxesHelper(0.05);
  axes.position.set(cx - tableSize / 2 + 0.02, cy - tableSize / 2 + 0.02, 0.001);
  scene.add(axes);

  const outline = data.header.object_outline_m;  // optional polygon in O (recorded data): extruded instead of a box
  function objectGeometry() {
    if (Array.isArray(outline) && outline.length >= 3) {
      const shape = new THREE.Shape(outline.map((p) => new THREE.Vector2(p[0], p[1])));
      return new THREE.ExtrudeGeometry(shape, {depth: lz, bevelEnabled: false});
    }
    const g = new THREE.BoxGeometry(lx, ly, lz);
    g.translate(0, 0, lz / 2);
    return g;
  }
  const geom = objectGeometry();
  const edges = new THREE.EdgesGeometry(geom);

  // true pose: solid; camera: orange wireframe; estimate: green translucent; goal: magenta outline on the table
  const truthObj = new THREE.Group();
  truthObj.add(new THREE.Mesh(geom, new THREE.MeshLambertMaterial({color: 0x3a78d8})));
  truthObj.add(new THREE.LineSegments(edges, new THREE.LineBasicMaterial({color: 0x0d2a5c})));
  truthObj.name = 'truth';
  const cameraObj = new THREE.LineSegments(edges, new THREE.LineBasicMaterial({color: 0xe07b00}));
  cameraObj.name = 'camera';
  const estimateObj = new THREE.Group();
  estimateObj.add(new THREE.Mesh(geom, new THREE.MeshLambertMaterial({color: 0x1fbf4c, transparent: true, opacity: 0.35, depthWrite: false})));
  estimateObj.add(new THREE.LineSegments(edges, new THREE.LineBasicMaterial({color: 0x0b6b25})));
  estimateObj.name = 'estimate';
  for (const o of [truthObj, cameraObj, estimateObj]) {
    o.visible = false;
    scene.add(o);
  }
  if (h.goal_x_m !== undefined) {
    const flat = Array.isArray(outline) && outline.length >= 3 ?
      new THREE.EdgesGeometry(new THREE.ShapeGeometry(new THREE.Shape(outline.map((p) => new THREE.Vector2(p[0], p[1]))))) :
      new THREE.EdgesGeometry(new THREE.PlaneGeometry(lx, ly));
    const goal = new THREE.LineSegments(flat, new THREE.LineBasicMaterial({color: 0xc0189b}));
    goal.position.set(h.goal_x_m, h.goal_y_m, 0.001);
    goal.rotation.z = h.goal_yaw_rad || 0;
    goal.name = 'goal';
    scene.add(goal);
  }
  for (const ob of h.obstacles || []) {
    const g = new THREE.BoxGeometry(ob.lx_m, ob.ly_m, ob.lz_m);
    g.translate(0, 0, ob.lz_m / 2);
    const mesh = new THREE.Mesh(g, new THREE.MeshLambertMaterial({color: 0x777777}));
    mesh.position.set(ob.x_m, ob.y_m, 0);
    mesh.rotation.z = ob.yaw_rad || 0;
    scene.add(mesh);
  }
  // paths on the table: the true path and the camera samples
  function pathLine(s, color, z) {
    const pts = [];
    for (let i = 0; i < s.x.length; ++i) pts.push(new THREE.Vector3(s.x[i], s.y[i], z));
    return new THREE.Line(new THREE.BufferGeometry().setFromPoints(pts), new THREE.LineBasicMaterial({color}));
  }
  if (has(data.truth)) scene.add(pathLine(data.truth, 0x1f5fbf, 0.0008));
  if (has(data.estimate)) scene.add(pathLine(data.estimate, 0x169c3c, 0.0009));
  if (has(data.camera)) {
    const pos = new Float32Array(data.camera.x.length * 3);
    for (let i = 0; i < data.camera.x.length; ++i) pos.set([data.camera.x[i], data.camera.y[i], 0.001], 3 * i);
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(pos, 3));
    scene.add(new THREE.Points(g, new THREE.PointsMaterial({color: 0xe07b00, size: 3, sizeAttenuation: false})));
  }

  // fingertip: a sphere of the finger's radius; its force as an arrow (0.04 m per N)
  const fingerR = h.finger_radius_m || 0.01;
  const finger = new THREE.Mesh(new THREE.SphereGeometry(fingerR, 24, 16), new THREE.MeshLambertMaterial({color: 0x333333}));
  finger.visible = false;
  finger.name = 'finger';
  scene.add(finger);
  const arrow = new THREE.ArrowHelper(new THREE.Vector3(1, 0, 0), new THREE.Vector3(), 0.05, 0xd62728, 0.012, 0.008);
  arrow.visible = false;
  for (const part of [arrow.line, arrow.cone]) {
    part.material.depthTest = false;  // drawn over the object, which it touches
    part.renderOrder = 10;
  }
  scene.add(arrow);
  // the arm: a chain of links through the logged joint origins
  const armMat = new THREE.MeshLambertMaterial({color: 0x8896a8});
  const arm = new THREE.Group();
  scene.add(arm);

  // the camera looks from the side the finger works on (so the fingertip and its force arrow are in front of the
  // object), a little to the right of it and from above, far enough to see the whole path and the object's height
  let dx = -1;
  let dy = -0.6;
  if (has(data.truth) && data.truth.px) {
    let sx = 0;
    let sy = 0;
    for (let i = 0; i < data.truth.t.length; ++i) {
      if (!data.truth.contact || data.truth.contact[i]) {
        sx += data.truth.px[i] - data.truth.x[i];
        sy += data.truth.py[i] - data.truth.y[i];
      }
    }
    const n = Math.hypot(sx, sy);
    if (n > 0) {
      dx = sx / n - 0.5 * sy / n;
      dy = sy / n + 0.5 * sx / n;
    }
  }
  const reach = Math.max(span, 2.5 * lz) * 1.15;
  const dn = Math.hypot(dx, dy);
  camera.position.set(cx + (reach * dx) / dn, cy + (reach * dy) / dn, reach * 0.9);
  const controls = new OrbitControls(camera, renderer.domElement);
  controls.target.set(cx, cy, 0);
  controls.update();

  function setPose(obj, p) {
    obj.visible = !!p;
    if (!p) return;
    obj.position.set(p.x, p.y, p.z || 0);
    obj.rotation.set(0, 0, p.yaw);
  }

  function drawArm(points) {
    while (arm.children.length) {
      const c = arm.children.pop();
      c.geometry.dispose();
    }
    if (!points) return;
    for (let k = 0; k + 1 < points.length; ++k) {
      const a = new THREE.Vector3(...points[k]);
      const b = new THREE.Vector3(...points[k + 1]);
      const len = a.distanceTo(b);
      if (len < 1e-6) continue;
      const link = new THREE.Mesh(new THREE.CylinderGeometry(0.012, 0.012, len, 12), armMat);
      link.position.copy(a).add(b).multiplyScalar(0.5);
      link.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), b.clone().sub(a).normalize());
      arm.add(link);
    }
  }

  let lastArm = -2;
  function update(t) {
    let tp = null;
    if (has(data.truth)) {
      tp = poseAt(data.truth, t);
      if (tp) tp.z = data.truth.lift ? data.truth.lift[tp.i] : 0;
    }
    setPose(truthObj, tp);
    const cp = has(data.camera) ? lastAtOrBefore(data.camera.t, t) : -1;
    setPose(cameraObj, cp >= 0 ? {x: data.camera.x[cp], y: data.camera.y[cp], yaw: data.camera.yaw[cp]} : null);
    setPose(estimateObj, has(data.estimate) ? poseAt(data.estimate, t) : null);
    // fingertip: the true position when logged, else the finger sensor
    let fp = null;
    if (has(data.truth) && data.truth.px && tp) {
      const i = tp.i;
      fp = [data.truth.px[i], data.truth.py[i], data.truth.pz[i]];
    } else if (has(data.finger)) {
      const i = lastAtOrBefore(data.finger.t, t);
      if (i >= 0) fp = [data.finger.x[i], data.finger.y[i], data.finger.z ? data.finger.z[i] : h.finger_height_m || 0.02];
    }
    finger.visible = !!fp;
    if (fp) finger.position.set(...fp);
    arrow.visible = false;
    if (fp && has(data.force)) {
      const i = lastAtOrBefore(data.force.t, t);
      if (i >= 0) {
        const f = new THREE.Vector3(data.force.fx[i], data.force.fy[i], data.force.fz[i]);
        const n = f.length();
        if (n > 0.05) {
          // the force the finger applies, drawn ending at the fingertip (it would point into the object)
          const dir = f.clone().divideScalar(n);
          const len = Math.max(0.04 * n, 0.02);
          arrow.position.set(fp[0] - len * dir.x, fp[1] - len * dir.y, fp[2] - len * dir.z);
          arrow.setDirection(dir);
          arrow.setLength(len, 0.012, 0.008);
          arrow.visible = true;
        }
      }
    }
    if (has(data.arm)) {
      const i = lastAtOrBefore(data.arm.t, t);
      if (i !== lastArm) {
        drawArm(i >= 0 ? data.arm.points[i] : null);
        lastArm = i;
      }
    }
  }

  function resize() {
    const w = container.clientWidth;
    const hh = container.clientHeight;
    renderer.setSize(w, hh);
    camera.aspect = w / hh;
    camera.updateProjectionMatrix();
  }
  return {renderer, scene, camera, controls, update, resize, truthObj, estimateObj, cameraObj};
}

function markerLists(data) {
  const markers = [];
  for (const e of data.events) markers.push({x: e.t, color: COLORS.event, dash: [3, 3], width: 1});
  for (const a of data.alerts) markers.push({x: a.t, color: COLORS.alert, width: 2});
  return markers;
}

function buildPlots(container, data) {
  const plots = [];
  const h = data.header;
  const markers = markerLists(data);
  const legendMarkers = [];
  if (data.events.length) legendMarkers.push({color: COLORS.event, label: `events (${data.events.length})`});
  if (data.alerts.length) legendMarkers.push({color: COLORS.alert, label: `alerts (${data.alerts.length})`});
  const recorded = !has(data.truth);  // recorded data: the camera is the measurement, the estimate the prediction

  // x–y path (fig. 4.18, 5.8): truth, camera samples, estimate, goal
  const xy = [];  // drawn in order: the camera samples under the paths
  if (has(data.camera)) xy.push({x: data.camera.x, y: data.camera.y, color: COLORS.camera, kind: 'points', label: recorded ? 'measured (camera)' : 'camera samples'});
  if (has(data.truth)) xy.push({x: data.truth.x, y: data.truth.y, color: COLORS.truth, label: 'true path'});
  if (has(data.estimate)) xy.push({x: data.estimate.x, y: data.estimate.y, color: COLORS.estimate, label: recorded ? 'predicted path' : 'estimate (fused)', width: 2});
  if (has(data.finger)) xy.push({x: data.finger.x, y: data.finger.y, color: '#999999', label: 'fingertip', width: 1, dash: [2, 2]});
  if (h.goal_x_m !== undefined) xy.push({x: [h.goal_x_m], y: [h.goal_y_m], color: COLORS.goal, kind: 'cross', label: 'goal'});
  plots.push(new Plot(container, {
    id: 'xy', title: recorded ? 'x–y path: predicted vs measured' : 'x–y path of the object',
    xlabel: 'x [m]', ylabel: 'y [m]', series: xy, equalAspect: true,
  }));

  // orientation vs time
  const deg = (a) => Array.from(a, (v) => v * DEG);
  const yawSeries = [];
  if (has(data.camera)) yawSeries.push({x: data.camera.stamp || data.camera.t, y: deg(data.camera.yaw), color: COLORS.camera, kind: 'points', label: 'camera'});
  if (has(data.truth)) yawSeries.push({x: data.truth.t, y: deg(data.truth.yaw), color: COLORS.truth, label: 'true yaw'});
  if (has(data.estimate)) yawSeries.push({x: data.estimate.t, y: deg(data.estimate.yaw), color: COLORS.estimate, label: recorded ? 'predicted' : 'estimate', width: 2});
  if (h.goal_yaw_rad !== undefined && yawSeries.length) {
    yawSeries.push({x: [data.t0, data.t1], y: [h.goal_yaw_rad * DEG, h.goal_yaw_rad * DEG], color: COLORS.goal, dash: [5, 4], label: 'goal yaw'});
  }
  plots.push(new Plot(container, {id: 'yaw', title: 'orientation vs time', xlabel: 't [s]', ylabel: 'yaw [°]',
    series: yawSeries, markers, legendMarkers, xrange: [data.t0, data.t1], note: yawSeries.length ? '' : 'no pose in this log'}));

  // finger force vs time (the force sensor; the truth's contact force faint)
  const fSeries = [];
  if (has(data.force)) {
    const f = data.force;
    const mag = Array.from(f.fx, (v, i) => Math.hypot(v, f.fy[i], f.fz[i]));
    fSeries.push({x: f.t, y: f.fx, color: '#ff9896', label: 'fx', width: 1});
    fSeries.push({x: f.t, y: f.fy, color: '#9edae5', label: 'fy', width: 1});
    fSeries.push({x: f.t, y: mag, color: COLORS.force, label: '|f| sensor', width: 1.5});
  }
  if (has(data.truth) && data.truth.fx) {
    const s = data.truth;
    fSeries.push({x: s.t, y: Array.from(s.fx, (v, i) => Math.hypot(v, s.fy[i], s.fz[i])), color: '#555555', label: '|f| true', width: 1, dash: [4, 3]});
  }
  plots.push(new Plot(container, {id: 'force', title: 'finger force vs time', xlabel: 't [s]', ylabel: 'force [N]',
    series: fSeries, markers, legendMarkers, xrange: [data.t0, data.t1], note: fSeries.length ? '' : 'no force stream in this log'}));

  // prediction error vs time with alert markers (fig. 5.13)
  const eSeries = [];
  let note = '';
  if (has(data.error)) {
    eSeries.push({x: data.error.t, y: Array.from(data.error.xy_m, (v) => v * 1e3), color: COLORS.estimate, label: (recorded ? 'predicted − measured' : 'estimate − camera') + ' [mm]', width: 1.5});
    eSeries.push({x: data.error.t, y: Array.from(data.error.yaw_rad, (v) => Math.abs(v) * DEG), color: '#7b4fb5', label: '|yaw error| [°]', width: 1, dash: [4, 3]});
  } else if (has(data.camera_error)) {
    eSeries.push({x: data.camera_error.t, y: Array.from(data.camera_error.xy_m, (v) => v * 1e3), color: COLORS.camera, label: 'camera − truth [mm]', width: 1});
    note = 'no estimate stream in this log: camera error shown';
  } else {
    note = 'no estimate stream in this log';
  }
  plots.push(new Plot(container, {id: 'error', title: 'prediction error vs time', xlabel: 't [s]', ylabel: 'error [mm] / [°]',
    series: eSeries, markers, legendMarkers, xrange: [data.t0, data.t1], note}));
  return plots;
}

function fillEvents(el, data) {
  const rows = [];
  const all = data.events.map((e) => ({...e, alert: false})).concat(data.alerts.map((a) => ({...a, alert: true})));
  all.sort((a, b) => a.t - b.t);
  for (const e of all) {
    const {t, alert, ...rest} = e;
    const text = Object.entries(rest).map(([k, v]) => `${k}=${typeof v === 'number' ? +v.toPrecision(4) : v}`).join(' ');
    rows.push(`<div class="${alert ? 'alert' : 'event'}">t=${t.toFixed(3)} s ${alert ? 'ALERT ' : ''}${text.replace(/</g, '&lt;')}</div>`);
  }
  el.innerHTML = rows.length ? rows.join('') : '<i>no events or alerts in this log</i>';
}

function main() {
  const marks = {start: performance.now()};
  const data = readData();
  marks.parsed = performance.now();
  const h = data.header;
  const style = document.createElement('style');
  style.textContent = CSS;
  document.head.appendChild(style);
  document.body.innerHTML = `
    <header><h1>oms replay — ${String(h.object ?? 'object').replace(/</g, '&lt;')}</h1>
      <span class="meta" id="meta"></span></header>
    <div id="main">
      <div id="scene-col">
        <div id="scene"><div class="key">
          <i style="background:#3a78d8"></i>true pose<i style="background:#e07b00"></i>camera
          <i style="background:#1fbf4c"></i>estimate<i style="background:#c0189b"></i>goal
          <i style="background:#333"></i>fingertip<i style="background:#d62728"></i>force</div></div>
        <div id="controls">
          <button id="play">▶ play</button>
          <input id="slider" type="range" min="0" max="10000" step="1" value="0">
          <select id="speed">${[0.1, 0.25, 0.5, 1, 2, 5, 10, 30, 60].map((s) => `<option value="${s}"${s === 1 ? ' selected' : ''}>${s}×</option>`).join('')}</select>
          <span id="time"></span>
        </div>
        <div id="events"></div>
      </div>
      <div id="plots"></div>
    </div>`;
  const meta = [];
  for (const k of ['scenario', 'truth', 'seed', 'source']) if (h[k] !== undefined) meta.push(`${k}: ${h[k]}`);
  meta.push(`${(data.t1 - data.t0).toFixed(2)} s`);
  const kept = Object.entries(data.counts).map(([k, n]) => `${k} ${data.kept[k]}/${n}`).join(', ');
  meta.push(`samples shown/logged: ${kept}`);
  document.getElementById('meta').textContent = meta.join(' · ');

  const sceneEl = document.getElementById('scene');
  const view = buildScene(sceneEl, data);
  marks.scene = performance.now();
  const plotsEl = document.getElementById('plots');
  const plots = buildPlots(plotsEl, data);
  fillEvents(document.getElementById('events'), data);

  const slider = document.getElementById('slider');
  const timeEl = document.getElementById('time');
  const playBtn = document.getElementById('play');
  const speedEl = document.getElementById('speed');
  let t = data.t0;
  let playing = false;
  let lastFrame = null;

  function setTime(tNew, fromSlider) {
    t = Math.min(Math.max(tNew, data.t0), data.t1);
    if (!fromSlider) slider.value = String(Math.round(((t - data.t0) / Math.max(data.t1 - data.t0, 1e-9)) * 10000));
    timeEl.textContent = `t = ${t.toFixed(3)} s / ${data.t1.toFixed(3)} s`;
    view.update(t);
    const p = view.truthObj.visible ? view.truthObj.position : view.estimateObj.visible ? view.estimateObj.position : null;
    for (const plot of plots) {
      if (plot.spec.id === 'xy') plot.setCursor(p ? {x: p.x, y: p.y} : null);
      else plot.setCursor({x: t});
    }
  }
  slider.addEventListener('input', () => setTime(data.t0 + (Number(slider.value) / 10000) * (data.t1 - data.t0), true));
  playBtn.addEventListener('click', () => {
    playing = !playing;
    if (playing && t >= data.t1) setTime(data.t0);
    playBtn.textContent = playing ? '❚❚ pause' : '▶ play';
    lastFrame = null;
  });

  function layout() {
    view.resize();
    const w = Math.max(220, Math.floor((plotsEl.clientWidth - 8) / 2) - 10);
    for (const p of plots) p.layout(w, 220);
    setTime(t);
  }
  window.addEventListener('resize', layout);
  layout();
  marks.plots = performance.now();
  view.renderer.render(view.scene, view.camera);
  marks.rendered = performance.now();

  function frame(now) {
    if (playing) {
      if (lastFrame !== null) setTime(t + ((now - lastFrame) / 1000) * Number(speedEl.value));
      lastFrame = now;
      if (t >= data.t1) {
        playing = false;
        playBtn.textContent = '▶ play';
      }
    }
    view.controls.update();
    view.renderer.render(view.scene, view.camera);
    requestAnimationFrame(frame);
  }
  requestAnimationFrame(frame);

  // for tests and the console: the state a check can read
  window.omsViewer = {
    data,
    plots: plots.map((p) => ({id: p.spec.id, points: p.pointsDrawn})),
    setTime: (x) => {
      setTime(x);
      view.renderer.render(view.scene, view.camera);
    },
    time: () => t,
    objectPosition: () => {
      const o = view.truthObj.visible ? view.truthObj : view.estimateObj;
      return {x: o.position.x, y: o.position.y, yaw: o.rotation.z, visible: o.visible};
    },
    ready: true,
    readyMs: performance.now(),
    // ms since navigation start: script start, data parsed, scene built, plots drawn, first frame rendered
    timings: marks,
  };
  document.body.dataset.ready = '1';
}

try {
  main();
} catch (e) {
  document.body.insertAdjacentHTML('afterbegin', `<pre style="color:#b00">oms viewer failed: ${String(e && e.stack || e).replace(/</g, '&lt;')}</pre>`);
  throw e;
}
