// The lesson page: polls the server's state (a few times a second; 304 when nothing changed),
// shows the newest picture, the numbers and the charts, and sends the teacher's changes as the
// same one-line commands the terminal takes ("set mu 0.8").
"use strict";

const token = new URLSearchParams(location.search).get("token");
const withToken = path => (token ? path + (path.includes("?") ? "&" : "?") + "token=" + encodeURIComponent(token) : path);
const $ = id => document.getElementById(id);
const fmt = (x, d = 3) => (x === null || x === undefined || !Number.isFinite(x) ? "–" : x.toPrecision(d));

let version = 0, etag = null, state = null, dragging = null;

async function send(line) {
  try {
    const r = await fetch(withToken("/api/command"), { method: "POST", body: line, headers: { "Content-Type": "text/plain" } });
    const j = await r.json();
    $("message").textContent = r.ok ? "" : j.error;
  } catch (e) {
    $("message").textContent = "the server does not answer (" + e + ")";
  }
}

function showNumbers(s) {
  const p = s.paused ? "paused" : "running";
  $("status").textContent = `t = ${s.t.toFixed(1)} √(d/g) · μ = ${fmt(s.mu)} · θ = ${fmt(s.theta_deg)}° · e_n = ${fmt(s.e_n)} · ${p}` +
    ` · ${Math.round(s.steps_per_s)} steps/s`;
  for (const k of ["vx", "T", "chi", "Zc"]) {
    $("now-" + k).textContent = fmt(s.now[k]);
    $("avg-" + k).textContent = fmt(s.averages[k]);
  }
  for (const [k, v] of [["mu", s.mu], ["theta", s.theta_deg], ["e_n", s.e_n]]) {
    $(k + "-out").textContent = fmt(v);
    if (dragging !== k) $(k).value = v;
  }
  $("pause").textContent = s.paused ? "resume" : "pause";
  $("color").value = s.color;
  $("paradox-status").textContent = s.paradox.status;
}

function showCharts(s) {
  const ev = s.events.filter(e => /^(set|reset)/.test(e.what));
  for (const k of ["vx", "T", "chi", "Zc"])
    Charts.time($("chart-" + k), { t: s.series.t, y: s.series[k] }, ev, k === "chi" ? [0, 1] : null);
  const here = s.paradox.points.filter(p => Math.abs(p.theta_deg - s.theta_deg) < 1e-9 && Math.abs(p.e_n - s.e_n) < 1e-9);
  Charts.errors($("paradox-vx"), here.map(p => ({ x: p.mu, y: p.vx, err: p.vx_err, current: p.current })), "grain friction μ");
  Charts.errors($("paradox-T"), here.map(p => ({ x: p.mu, y: p.T, err: p.T_err, current: p.current })), "grain friction μ");
}

function showFrame(s) {
  const img = $("frame");
  const next = new Image();
  next.onload = () => {
    img.src = next.src;
    img.dataset.version = String(s.version);
    $("caption").textContent = `t = ${s.t.toFixed(1)}: colours show ${s.color === "sliding" ? "which grains slide" :
      s.color === "velocity" ? "speed" : "contacts per grain"}; gravity points down, the flow runs to the right.`;
  };
  next.src = withToken("/api/frame.png?v=" + s.version);
}

async function poll() {
  try {
    const r = await fetch(withToken("/api/state"), { headers: etag ? { "If-None-Match": etag } : {} });
    if (r.status === 200) {
      etag = r.headers.get("ETag");
      state = await r.json();
      showNumbers(state);
      showCharts(state);
      if (state.version !== version) { version = state.version; showFrame(state); }
    } else if (r.status !== 304) {
      $("status").textContent = (await r.json()).error;
    }
  } catch (e) {
    $("status").textContent = "the server does not answer; is `chutelab serve` still running?";
  }
  setTimeout(poll, 400);
}

for (const k of ["mu", "theta", "e_n"]) {
  const el = $(k);
  el.addEventListener("input", () => { dragging = k; $(k + "-out").textContent = fmt(+el.value); });
  el.addEventListener("change", () => { dragging = null; send(`set ${k} ${el.value}`); });
}
$("pause").addEventListener("click", () => send(state && state.paused ? "resume" : "pause"));
$("snapshot").addEventListener("click", () => send("snapshot"));
$("reset").addEventListener("click", () => send("reset"));
$("color").addEventListener("change", () => send("color " + $("color").value));
window.addEventListener("resize", () => state && showCharts(state));
poll();
