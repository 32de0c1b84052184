// Writes a synthetic oms log in the simulator's format (docs/simulator.md "Logs") for the size/load check of the
// replay viewer: DURATION s (default 600) at 1 kHz truth, 100 Hz force and finger, 15 fps camera, a 100 Hz
// "estimate" stream, an event every 60 s and an alert every 45 s. Deterministic (no randomness).
//   node test/make_long_log.mjs OUT.jsonl [DURATION_S]
import {closeSync, openSync, writeSync} from 'node:fs';

const out = process.argv[2];
const duration = Number(process.argv[3] || 600);
if (!out || !(duration > 0)) {
  console.error('usage: node make_long_log.mjs OUT.jsonl [DURATION_S > 0]');
  process.exit(2);
}
const fd = openSync(out, 'w');
let buf = [];
let bytes = 0;
const flush = () => {
  const s = buf.join('');
  writeSync(fd, s);
  bytes += s.length;
  buf = [];
};
const line = (o) => {
  buf.push(JSON.stringify(o) + '\n');
  if (buf.length >= 20000) flush();
};
line({type: 'header', oms_version: '0.1.0', scenario: 'synthetic:long', seed: 1, truth: 'exact', object: 'ice-tea',
  dt_s: 0.001, duration_s: duration, x0_m: 0.7, y0_m: 0, yaw0_rad: 0, finger_radius_m: 0.01, finger_height_m: 0.03,
  object_lx_m: 0.06, object_ly_m: 0.095, object_lz_m: 0.2, object_mass_kg: 0.4,
  goal_x_m: 0.7, goal_y_m: 0.1, goal_yaw_rad: 0.5});
// the object circles slowly (radius 10 cm, one turn per 120 s) and turns; the finger trails it
const pose = (t) => {
  const w = (2 * Math.PI) / 120;
  return {x: 0.7 + 0.1 * Math.sin(w * t), y: 0.1 * Math.sin(2 * w * t), yaw: 0.6 * Math.sin(w * t / 2)};
};
const n = Math.round(duration * 1000);
for (let k = 1; k <= n; ++k) {
  const t = k / 1000;
  const p = pose(t);
  const fx = 1.2 + 0.3 * Math.sin(3 * t);
  const fy = 0.2 * Math.cos(2 * t);
  const px = p.x - 0.04 * Math.cos(p.yaw);
  const py = p.y - 0.04 * Math.sin(p.yaw);
  line({t, stream: 'truth', x_m: p.x, y_m: p.y, yaw_rad: p.yaw, tilt_rad: 0, lift_m: 0, contact: true,
    mode: 'sticking', fx_N: fx, fy_N: fy, fz_N: 0, finger_x_m: px, finger_y_m: py, finger_z_m: 0.03,
    cmd_vx_mps: 0.01, cmd_vy_mps: 0});
  if (k % 10 === 0) {
    line({t, stream: 'force', stamp_s: t, fx_N: fx + 0.03 * Math.sin(97 * t), fy_N: fy, fz_N: 0.02});
    line({t, stream: 'finger', stamp_s: t, x_m: px, y_m: py, z_m: 0.03, vx_mps: 0, vy_mps: 0, vz_mps: 0});
    const q = pose(t - 0.02);
    line({t, stream: 'estimate', x_m: q.x + 0.001, y_m: q.y, yaw_rad: q.yaw});
  }
  if (k % 67 === 0) {
    const stamp = t - 0.05;
    const q = pose(stamp);
    line({t, stream: 'camera', stamp_s: stamp, arrival_s: t, sequence: k / 67, x_m: q.x + 0.001 * Math.sin(k),
      y_m: q.y + 0.001 * Math.cos(k), yaw_rad: q.yaw + 0.005 * Math.sin(3 * k)});
  }
  if (k % 60000 === 0) line({t, stream: 'event', kind: 'displace', dx_m: 0, dy_m: 0.003, dyaw_rad: 0.03});
  if (k % 45000 === 0) line({t, stream: 'alert', kind: 'perturbation', error_m: 0.004, error_rad: 0.03, message: 'pose jump'});
}
flush();
closeSync(fd);
console.log(`make_long_log: wrote ${out} (${(bytes / 1e6).toFixed(1)} MB, ${duration} s)`);
