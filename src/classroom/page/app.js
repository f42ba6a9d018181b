// The lesson page: polls the server's state (a few times a second; 304 when nothing changed),
// shows the newest picture, the numbers and the charts, and sends the teacher's changes as the
// same one-line commands the terminal takes ("set mu 0.8").
"use strict";

let version = 0;

function showNumbers(s) {
  const p = s.paused ? "paused" : "running";
  $("status").textContent = `t = ${s.t.toFixed(1)} √(d/g) · μ = ${fmt(s.mu)} · θ = ${fmt(s.theta_deg)}° · e_n = ${fmt(s.e_n)} · ${p}` +
    ` · ${Math.round(s.steps_per_s)} steps/s`;
  for (const k of ["vx", "T", "chi", "Zc"]) {
    $("now-" + k).textContent = fmt(s.now[k]);
    $("avg-" + k).textContent = fmt(s.averages[k]);
  }
  Client.showSliders(s.mu, s.theta_deg, s.e_n);
  $("pause").textContent = s.paused ? "resume" : "pause";
  $("color").value = s.color;
  $("paradox-status").textContent = s.paradox.status;
}

function showCharts(s) {
  const ev = s.events.filter(e => /^(set|reset)/.test(e.what));
  for (const k of ["vx", "T", "chi", "Zc"])
    Charts.time($("chart-" + k), { t: s.series.t, y: s.series[k] }, ev, k === "chi" ? [0, 1] : null);
  Client.showParadox(s.paradox.points.filter(p => Math.abs(p.theta_deg - s.theta_deg) < 1e-9 && Math.abs(p.e_n - s.e_n) < 1e-9));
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

function show(s) {
  showNumbers(s);
  showCharts(s);
  if (s.version !== version) { version = s.version; showFrame(s); }
}

Client.wireControls(() => 0, showCharts);
Client.poll(show, "chutelab serve");
