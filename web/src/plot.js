// A small canvas plot: axes with ticks, line and point series, vertical event/alert markers and a time cursor.
// The series are drawn once into an offscreen canvas; moving the cursor only copies that image and draws one line,
// so scrubbing stays smooth with tens of thousands of points.

function niceStep(span, target) {
  const raw = span / Math.max(1, target);
  const mag = Math.pow(10, Math.floor(Math.log10(raw)));
  for (const m of [1, 2, 2.5, 5, 10]) if (m * mag >= raw) return m * mag;
  return 10 * mag;
}

function extent(series, key, extra) {
  let lo = Infinity;
  let hi = -Infinity;
  for (const s of series) {
    const a = s[key];
    for (let i = 0; i < a.length; ++i) {
      const v = a[i];
      if (Number.isFinite(v)) {
        if (v < lo) lo = v;
        if (v > hi) hi = v;
      }
    }
  }
  for (const v of extra || []) {
    if (Number.isFinite(v)) {
      lo = Math.min(lo, v);
      hi = Math.max(hi, v);
    }
  }
  if (!Number.isFinite(lo)) return [0, 1];
  if (hi - lo < 1e-12) {
    const pad = Math.max(Math.abs(lo) * 0.1, 1e-3);
    return [lo - pad, hi + pad];
  }
  const pad = (hi - lo) * 0.05;
  return [lo - pad, hi + pad];
}

function fmt(v, step) {
  const digits = Math.max(0, Math.min(6, -Math.floor(Math.log10(step) + 1e-9)));
  return v.toFixed(digits);
}

export class Plot {
  // spec: {title, xlabel, ylabel, series: [{x, y, color, kind: 'line'|'points', label, width, dash}],
  //        markers: [{x, color, label}], equalAspect, note, cursor: 'vertical'|'point'}
  constructor(container, spec) {
    this.spec = spec;
    this.wrap = document.createElement('div');
    this.wrap.className = 'plot';
    this.wrap.dataset.plot = spec.id;
    const title = document.createElement('div');
    title.className = 'plot-title';
    title.textContent = spec.title;
    this.wrap.appendChild(title);
    this.canvas = document.createElement('canvas');
    this.canvas.id = 'plot-' + spec.id;
    this.wrap.appendChild(this.canvas);
    const legend = document.createElement('div');
    legend.className = 'legend';
    for (const s of spec.series.filter((s) => s.label)) {
      const item = document.createElement('span');
      item.innerHTML = `<i style="background:${s.color}"></i>`;
      item.appendChild(document.createTextNode(s.label));
      legend.appendChild(item);
    }
    for (const m of spec.legendMarkers || []) {
      const item = document.createElement('span');
      item.innerHTML = `<i style="background:${m.color};width:3px"></i>`;
      item.appendChild(document.createTextNode(m.label));
      legend.appendChild(item);
    }
    if (spec.note) {
      const note = document.createElement('span');
      note.className = 'note';
      note.textContent = spec.note;
      legend.appendChild(note);
    }
    this.wrap.appendChild(legend);
    container.appendChild(this.wrap);
    this.base = document.createElement('canvas');
    this.cursor = null;
    this.pointsDrawn = 0;
  }

  layout(width, height) {
    const dpr = window.devicePixelRatio || 1;
    this.w = width;
    this.h = height;
    for (const c of [this.canvas, this.base]) {
      c.width = Math.round(width * dpr);
      c.height = Math.round(height * dpr);
    }
    this.canvas.style.width = width + 'px';
    this.canvas.style.height = height + 'px';
    this.dpr = dpr;
    this.drawBase();
    this.drawCursor();
  }

  drawBase() {
    const s = this.spec;
    const ctx = this.base.getContext('2d');
    ctx.setTransform(this.dpr, 0, 0, this.dpr, 0, 0);
    ctx.fillStyle = '#ffffff';
    ctx.fillRect(0, 0, this.w, this.h);
    const m = {l: 58, r: 12, t: 8, b: 34};
    const pw = this.w - m.l - m.r;
    const ph = this.h - m.t - m.b;
    let [x0, x1] = s.xrange || extent(s.series, 'x', s.xextra);
    let [y0, y1] = s.yrange || extent(s.series, 'y', s.yextra);
    if (s.equalAspect) {
      // one metre is as long on both axes: widen the narrower span about its centre
      const sx = (x1 - x0) / pw;
      const sy = (y1 - y0) / ph;
      if (sx > sy) {
        const c = (y0 + y1) / 2;
        const half = (sx * ph) / 2;
        [y0, y1] = [c - half, c + half];
      } else {
        const c = (x0 + x1) / 2;
        const half = (sy * pw) / 2;
        [x0, x1] = [c - half, c + half];
      }
    }
    this.map = {
      x: (v) => m.l + ((v - x0) / (x1 - x0)) * pw,
      y: (v) => m.t + ph - ((v - y0) / (y1 - y0)) * ph,
      m, pw, ph,
    };
    // grid and ticks
    ctx.strokeStyle = '#e6e6e6';
    ctx.fillStyle = '#444';
    ctx.font = '11px sans-serif';
    ctx.lineWidth = 1;
    const xs = niceStep(x1 - x0, pw / 80);
    ctx.textAlign = 'center';
    ctx.textBaseline = 'top';
    for (let v = Math.ceil(x0 / xs) * xs; v <= x1 + 1e-12; v += xs) {
      const px = this.map.x(v);
      ctx.beginPath();
      ctx.moveTo(px, m.t);
      ctx.lineTo(px, m.t + ph);
      ctx.stroke();
      ctx.fillText(fmt(v, xs), px, m.t + ph + 3);
    }
    const ys = niceStep(y1 - y0, ph / 40);
    ctx.textAlign = 'right';
    ctx.textBaseline = 'middle';
    for (let v = Math.ceil(y0 / ys) * ys; v <= y1 + 1e-12; v += ys) {
      const py = this.map.y(v);
      ctx.beginPath();
      ctx.moveTo(m.l, py);
      ctx.lineTo(m.l + pw, py);
      ctx.stroke();
      ctx.fillText(fmt(v, ys), m.l - 4, py);
    }
    ctx.strokeStyle = '#888';
    ctx.strokeRect(m.l, m.t, pw, ph);
    ctx.textAlign = 'center';
    ctx.textBaseline = 'bottom';
    ctx.fillText(s.xlabel, m.l + pw / 2, this.h - 1);
    ctx.save();
    ctx.translate(12, m.t + ph / 2);
    ctx.rotate(-Math.PI / 2);
    ctx.textBaseline = 'middle';
    ctx.fillText(s.ylabel, 0, 0);
    ctx.restore();
    // markers (events, alerts) under the data
    ctx.save();
    ctx.beginPath();
    ctx.rect(m.l, m.t, pw, ph);
    ctx.clip();
    for (const mk of s.markers || []) {
      ctx.strokeStyle = mk.color;
      ctx.lineWidth = mk.width || 1.5;
      ctx.setLineDash(mk.dash || []);
      const px = this.map.x(mk.x);
      ctx.beginPath();
      ctx.moveTo(px, m.t);
      ctx.lineTo(px, m.t + ph);
      ctx.stroke();
    }
    ctx.setLineDash([]);
    // the series
    let drawn = 0;
    for (const se of s.series) {
      ctx.strokeStyle = se.color;
      ctx.fillStyle = se.color;
      ctx.lineWidth = se.width || 1.5;
      ctx.setLineDash(se.dash || []);
      const n = Math.min(se.x.length, se.y.length);
      if (se.kind === 'points') {
        const r = se.radius || 2;
        for (let i = 0; i < n; ++i) {
          if (!Number.isFinite(se.y[i])) continue;
          ctx.beginPath();
          ctx.arc(this.map.x(se.x[i]), this.map.y(se.y[i]), r, 0, 2 * Math.PI);
          ctx.fill();
        }
      } else if (se.kind === 'cross') {
        for (let i = 0; i < n; ++i) {
          const px = this.map.x(se.x[i]);
          const py = this.map.y(se.y[i]);
          ctx.beginPath();
          ctx.moveTo(px - 6, py - 6);
          ctx.lineTo(px + 6, py + 6);
          ctx.moveTo(px - 6, py + 6);
          ctx.lineTo(px + 6, py - 6);
          ctx.stroke();
        }
      } else {
        ctx.beginPath();
        let pen = false;
        for (let i = 0; i < n; ++i) {
          if (!Number.isFinite(se.y[i])) {
            pen = false;
            continue;
          }
          const px = this.map.x(se.x[i]);
          const py = this.map.y(se.y[i]);
          if (pen) ctx.lineTo(px, py);
          else ctx.moveTo(px, py);
          pen = true;
        }
        ctx.stroke();
      }
      drawn += n;
    }
    ctx.restore();
    this.pointsDrawn = drawn;
  }

  // cursor: {x} draws a vertical time line, {x, y} a point (the current pose on an x–y path)
  setCursor(cursor) {
    this.cursor = cursor;
    this.drawCursor();
  }

  drawCursor() {
    if (!this.map) return;
    const ctx = this.canvas.getContext('2d');
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.drawImage(this.base, 0, 0);
    const c = this.cursor;
    if (!c) return;
    ctx.setTransform(this.dpr, 0, 0, this.dpr, 0, 0);
    const {m, ph} = this.map;
    if (c.y === undefined) {
      const px = this.map.x(c.x);
      ctx.strokeStyle = '#111';
      ctx.lineWidth = 1;
      ctx.beginPath();
      ctx.moveTo(px, m.t);
      ctx.lineTo(px, m.t + ph);
      ctx.stroke();
    } else {
      ctx.strokeStyle = '#111';
      ctx.fillStyle = 'rgba(255,255,255,0.8)';
      ctx.lineWidth = 2;
      ctx.beginPath();
      ctx.arc(this.map.x(c.x), this.map.y(c.y), 5, 0, 2 * Math.PI);
      ctx.fill();
      ctx.stroke();
    }
  }
}
