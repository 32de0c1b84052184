// Opens oms replay reports in headless Chromium (Debian's /usr/bin/chromium, driven by playwright-core) and checks
// that the 3D scene and every plot rendered, that scrubbing the time slider moves the object, and that the page
// logged no console error. Saves a screenshot. Prints one line per check and "N passed, N failed".
//
//   node test/browser_check.mjs --report R.html [--report R2.html ...] [--screenshot OUT.png] [--max-mb 20]
// Exit status: 0 all passed, 1 a check failed, 77 skipped (no chromium).
import {existsSync, statSync} from 'node:fs';
import {resolve} from 'node:path';
import {pathToFileURL} from 'node:url';
import {chromium} from 'playwright-core';

const args = process.argv.slice(2);
const reports = [];
let screenshot = null;
let maxMb = 20;
for (let i = 0; i < args.length; ++i) {
  if (args[i] === '--report') reports.push(resolve(args[++i]));
  else if (args[i] === '--screenshot') screenshot = resolve(args[++i]);
  else if (args[i] === '--max-mb') maxMb = Number(args[++i]);
  else {
    console.error(`browser_check: unknown argument '${args[i]}'`);
    process.exit(2);
  }
}
const executablePath = process.env.OMS_CHROMIUM || '/usr/bin/chromium';
if (!existsSync(executablePath)) {
  console.log(`browser_check: SKIP: no ${executablePath} (run scripts/install-web.sh)`);
  process.exit(77);
}
if (reports.length === 0) {
  console.error('browser_check: give at least one --report FILE');
  process.exit(2);
}

let passed = 0;
let failed = 0;
function check(name, ok, detail = '') {
  if (ok) ++passed;
  else ++failed;
  console.log(`${ok ? 'PASS' : 'FAIL'} ${name}${detail ? ': ' + detail : ''}`);
}

const browser = await chromium.launch({
  executablePath,
  headless: true,
  // software WebGL (SwiftShader): CI machines have no GPU
  args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist'],
});
try {
  for (const [index, report] of reports.entries()) {
    const name = report.split('/').pop();
    const mb = statSync(report).size / 1e6;
    check(`${name} size < ${maxMb} MB`, mb < maxMb, `${mb.toFixed(2)} MB`);
    const page = await browser.newPage({viewport: {width: 1600, height: 1000}});
    const errors = [];
    page.on('console', (m) => {
      if (m.type() === 'error') errors.push(m.text());
    });
    page.on('pageerror', (e) => errors.push(String(e)));
    // nothing may be fetched: every request other than the file itself is an error
    const requests = [];
    page.on('request', (r) => {
      if (r.url() !== pathToFileURL(report).href && !r.url().startsWith('data:')) requests.push(r.url());
    });
    const start = Date.now();
    await page.goto(pathToFileURL(report).href, {waitUntil: 'load', timeout: 60000});
    try {
      await page.waitForFunction(() => document.body.dataset.ready === '1', null, {timeout: 90000});
    } catch (e) {
      check(`${name} page ready`, false, `${e.message.split('\n')[0]}; page errors: ${errors.join(' | ')}`);
      await page.close();
      continue;
    }
    const loadMs = Date.now() - start;
    const tm = await page.evaluate(() => window.omsViewer.timings);
    const ms = (a, b) => (tm[b] - tm[a]).toFixed(0);
    console.log(`load time ${name}: ${loadMs} ms from navigation to ready; page clock: script starts at ` +
        `${tm.start.toFixed(0)} ms, data parse ${ms('start', 'parsed')} ms, scene ${ms('parsed', 'scene')} ms, ` +
        `plots ${ms('scene', 'plots')} ms, first frame ${ms('plots', 'rendered')} ms (${mb.toFixed(2)} MB)`);

    for (const id of ['scene-canvas', 'plot-xy', 'plot-yaw', 'plot-force', 'plot-error', 'slider', 'play', 'speed']) {
      check(`${name} has #${id}`, (await page.locator('#' + id).count()) === 1);
    }
    // the scene: the WebGL canvas (preserveDrawingBuffer) copied into a 2D canvas; count distinct colours
    const scene = await page.evaluate(() => {
      const src = document.getElementById('scene-canvas');
      const c = document.createElement('canvas');
      c.width = src.width;
      c.height = src.height;
      const ctx = c.getContext('2d');
      ctx.drawImage(src, 0, 0);
      const d = ctx.getImageData(0, 0, c.width, c.height).data;
      const colours = new Set();
      for (let i = 0; i < d.length; i += 4 * 7) colours.add((d[i] << 16) | (d[i + 1] << 8) | d[i + 2]);
      return {w: c.width, h: c.height, colours: colours.size};
    });
    check(`${name} scene rendered`, scene.w > 100 && scene.h > 100 && scene.colours > 20,
        `${scene.w}x${scene.h}, ${scene.colours} colours`);
    // every plot: a canvas with drawn (non-white) pixels and data points
    const plots = await page.evaluate(() => Array.from(document.querySelectorAll('.plot canvas'), (c) => {
      const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
      let ink = 0;
      for (let i = 0; i < d.length; i += 4) if (d[i] < 200 || d[i + 1] < 200 || d[i + 2] < 200) ++ink;
      return {id: c.id, w: c.width, h: c.height, ink};
    }));
    const points = await page.evaluate(() => window.omsViewer.plots);
    check(`${name} four plots`, plots.length === 4, plots.map((p) => p.id).join(' '));
    for (const p of plots) {
      const n = points.find((q) => 'plot-' + q.id === p.id);
      check(`${name} ${p.id} rendered`, p.w > 100 && p.ink > 500 && n && n.points > 0,
          `${p.ink} ink pixels, ${n ? n.points : 0} points`);
    }
    // scrub the slider from start to end: the object must move, and the picture with it
    const sceneHash = () => page.evaluate(() => {
      const src = document.getElementById('scene-canvas');
      const c = document.createElement('canvas');
      c.width = src.width;
      c.height = src.height;
      const ctx = c.getContext('2d');
      ctx.drawImage(src, 0, 0);
      const d = ctx.getImageData(0, 0, c.width, c.height).data;
      let h = 0;
      for (let i = 0; i < d.length; i += 4 * 3) h = (h * 31 + d[i] + 7 * d[i + 1] + 13 * d[i + 2]) >>> 0;
      return h;
    });
    const scrub = async (value) => {
      await page.locator('#slider').fill(String(value));
      await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
      return page.evaluate(() => ({...window.omsViewer.objectPosition(), t: window.omsViewer.time()}));
    };
    const a = await scrub(0);
    const hashA = await sceneHash();
    let moved = 0;
    for (const v of [2500, 5000, 7500]) {
      const p = await scrub(v);
      moved = Math.max(moved, Math.hypot(p.x - a.x, p.y - a.y));
    }
    const b = await scrub(10000);
    const hashB = await sceneHash();
    moved = Math.max(moved, Math.hypot(b.x - a.x, b.y - a.y));
    check(`${name} slider scrubs time`, b.t > a.t, `t ${a.t.toFixed(3)} → ${b.t.toFixed(3)} s`);
    check(`${name} object moved`, moved > 0.005 && a.visible && b.visible, `${(moved * 1e3).toFixed(1)} mm`);
    check(`${name} scene changed`, hashA !== hashB);
    // play for a moment: time advances
    await scrub(5000);
    const t0 = await page.evaluate(() => window.omsViewer.time());
    await page.click('#play');
    await page.waitForTimeout(400);
    await page.click('#play');
    const t1 = await page.evaluate(() => window.omsViewer.time());
    check(`${name} play advances time`, t1 > t0, `${t0.toFixed(3)} → ${t1.toFixed(3)} s`);
    check(`${name} no console errors`, errors.length === 0, errors.slice(0, 3).join(' | '));
    check(`${name} nothing fetched`, requests.length === 0, requests.slice(0, 3).join(' '));
    if (index === 0 && screenshot) {
      await scrub(6500);
      const bottom = await page.evaluate(() => Math.ceil(document.getElementById('main').getBoundingClientRect().bottom));
      await page.screenshot({path: screenshot, clip: {x: 0, y: 0, width: 1600, height: Math.min(1000, bottom + 4)}});
      console.log(`screenshot: ${screenshot}`);
    }
    await page.close();
  }
} finally {
  await browser.close();
}
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed === 0 ? 0 : 1);
