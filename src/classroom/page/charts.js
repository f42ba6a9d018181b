// Two kinds of chart on a <canvas>, drawn by hand (no library: the page must work offline):
// a quantity against time with each change of the flow marked, and steady averages against
// μ with error bars. Both are sized to the canvas's box and the screen's pixel ratio.
"use strict";

const Charts = (() => {
  const INK = "#111", GRID = "#ddd", LINE = "#0072b2", MARK = "#d55e00", CURRENT = "#d55e00";

  function setup(canvas) {
    const r = window.devicePixelRatio || 1;
    const w = canvas.clientWidth, h = canvas.clientHeight;
    if (canvas.width !== Math.round(w * r) || canvas.height !== Math.round(h * r)) {
      canvas.width = Math.round(w * r);
      canvas.height = Math.round(h * r);
    }
    const g = canvas.getContext("2d");
    g.setTransform(r, 0, 0, r, 0, 0);
    g.clearRect(0, 0, w, h);
    g.fillStyle = "#fff";
    g.fillRect(0, 0, w, h);
    return { g, w, h, box: { l: 62, r: w - 12, t: 30, b: h - 34 } };
  }

  // Round tick steps (1, 2, 5 × 10^k) covering [lo, hi].
  function ticks(lo, hi, n) {
    const span = hi - lo || 1, raw = span / n, p = Math.pow(10, Math.floor(Math.log10(raw)));
    const step = [1, 2, 5, 10].map(m => m * p).find(s => s >= raw);
    const out = [];
    for (let v = Math.ceil(lo / step) * step; v <= hi + 1e-9 * span; v += step) out.push(+v.toPrecision(10));
    return out;
  }

  function range(values, clamp) {
    let lo = Infinity, hi = -Infinity;
    for (const v of values) if (Number.isFinite(v)) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
    if (!Number.isFinite(lo)) { lo = 0; hi = 1; }
    const pad = (hi - lo) * 0.08 || Math.abs(hi) * 0.1 || 0.1;
    lo -= pad; hi += pad;
    if (clamp) { lo = Math.max(clamp[0], lo); hi = Math.min(clamp[1], hi); }
    return [lo, hi];
  }

  function axes(c, xr, yr, xlabel, ylabel) {
    const { g, box } = c;
    g.font = "14px DejaVu Sans, sans-serif";
    g.strokeStyle = GRID; g.fillStyle = INK; g.lineWidth = 1;
    const X = x => box.l + (x - xr[0]) / (xr[1] - xr[0]) * (box.r - box.l);
    const Y = y => box.b - (y - yr[0]) / (yr[1] - yr[0]) * (box.b - box.t);
    g.textAlign = "right"; g.textBaseline = "middle";
    for (const v of ticks(yr[0], yr[1], 4)) {
      g.beginPath(); g.moveTo(box.l, Y(v)); g.lineTo(box.r, Y(v)); g.stroke();
      g.fillText(String(+v.toPrecision(3)), box.l - 5, Y(v));
    }
    g.textAlign = "center"; g.textBaseline = "top";
    for (const v of ticks(xr[0], xr[1], 5)) g.fillText(String(+v.toPrecision(4)), X(v), box.b + 4);
    g.strokeStyle = INK;
    g.strokeRect(box.l, box.t, box.r - box.l, box.b - box.t);
    g.font = "bold 15px DejaVu Sans, sans-serif";
    g.textAlign = "left"; g.textBaseline = "top";
    g.fillText(ylabel, box.l, 6);
    g.textAlign = "right"; g.textBaseline = "bottom";
    g.font = "14px DejaVu Sans, sans-serif";
    g.fillText(xlabel, box.r, c.h - 1);
    return { X, Y };
  }

  // series: {t: [...], y: [...]}; events: [{t, what}]; clamp: [lo, hi] or null.
  function time(canvas, series, events, clamp) {
    const c = setup(canvas);
    const t = series.t, y = series.y;
    if (!t.length) return;
    const xr = [t[0], Math.max(t[t.length - 1], t[0] + 1)];
    const { X, Y } = axes(c, xr, range(y, clamp), "time t / √(d/g)", canvas.dataset.label);
    const g = c.g;
    g.save();
    g.beginPath(); g.rect(c.box.l, c.box.t, c.box.r - c.box.l, c.box.b - c.box.t); g.clip();
    g.strokeStyle = MARK; g.setLineDash([5, 4]); g.lineWidth = 1.5;
    g.fillStyle = MARK; g.font = "13px DejaVu Sans, sans-serif"; g.textAlign = "left"; g.textBaseline = "top";
    for (const e of events) {
      if (e.t < xr[0] || e.t > xr[1]) continue;
      g.beginPath(); g.moveTo(X(e.t), c.box.t); g.lineTo(X(e.t), c.box.b); g.stroke();
      g.fillText(e.what.replace(/^set /, ""), X(e.t) + 3, c.box.t + 2);
    }
    g.setLineDash([]);
    g.strokeStyle = LINE; g.lineWidth = 2;
    g.beginPath();
    let pen = false;
    for (let k = 0; k < t.length; ++k) {
      if (!Number.isFinite(y[k])) { pen = false; continue; }
      if (pen) g.lineTo(X(t[k]), Y(y[k])); else g.moveTo(X(t[k]), Y(y[k]));
      pen = true;
    }
    g.stroke();
    g.restore();
  }

  // points: [{x, y, err, current}]: markers with ±err bars (drawn wider than the marker).
  function errors(canvas, points, xlabel, clamp) {
    const c = setup(canvas);
    const ok = points.filter(p => Number.isFinite(p.y));
    const xs = ok.map(p => p.x), ys = [];
    for (const p of ok) { ys.push(p.y - (p.err || 0), p.y + (p.err || 0)); }
    const xr = range(xs.length ? xs.concat([0]) : [0, 1]);
    const { X, Y } = axes(c, xr, range(ys, clamp), xlabel, canvas.dataset.label);
    const g = c.g;
    if (!ok.length) {
      g.fillStyle = "#555"; g.font = "15px DejaVu Sans, sans-serif"; g.textAlign = "center"; g.textBaseline = "middle";
      g.fillText("a point appears once the flow is steady", (c.box.l + c.box.r) / 2, (c.box.t + c.box.b) / 2);
      return;
    }
    ok.sort((a, b) => a.x - b.x);
    g.strokeStyle = "#888"; g.lineWidth = 1; g.beginPath();
    ok.forEach((p, k) => (k ? g.lineTo(X(p.x), Y(p.y)) : g.moveTo(X(p.x), Y(p.y))));
    g.stroke();
    for (const p of ok) {
      const colour = p.current ? CURRENT : LINE, e = Number.isFinite(p.err) ? p.err : 0;
      g.strokeStyle = colour; g.lineWidth = 2.5;
      g.beginPath();
      g.moveTo(X(p.x), Y(p.y - e)); g.lineTo(X(p.x), Y(p.y + e));
      g.moveTo(X(p.x) - 9, Y(p.y - e)); g.lineTo(X(p.x) + 9, Y(p.y - e));
      g.moveTo(X(p.x) - 9, Y(p.y + e)); g.lineTo(X(p.x) + 9, Y(p.y + e));
      g.stroke();
      g.fillStyle = colour;
      g.beginPath(); g.arc(X(p.x), Y(p.y), 4.5, 0, 2 * Math.PI); g.fill();
    }
  }

  return { time, errors };
})();
