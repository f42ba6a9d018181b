// The page of `chutelab serve --panels`: one card per panel (its picture, numbers and charts)
// and the shared paradox charts, from one polled state; the controls send the terminal's
// one-line commands to every panel or, with ?panel=K, to the panel chosen.
"use strict";

const QUANTITIES = [["vx", "⟨V_x⟩ / √(gd)"], ["T", "⟨T⟩ / gd"], ["chi", "⟨χ⟩ sliding"], ["Zc", "⟨Z_c⟩ per grain"]];
const shown = [];  // picture version shown in each card

function card(k) {
  const c = document.createElement("section");
  c.className = "panel";
  c.id = "panel-" + k;
  c.innerHTML = `<h2 id="title-${k}">panel ${k}</h2>
    <img id="frame-${k}" class="frame" alt="panel ${k}: the flowing grains, seen from the side" data-version="0">
    <table><thead><tr><th></th><th>now</th><th>last frames</th></tr></thead><tbody>` +
    QUANTITIES.map(([q, label]) => `<tr><td>${label}</td><td id="now-${q}-${k}"></td><td id="avg-${q}-${k}"></td></tr>`).join("") +
    `</tbody></table><div class="charts small">` +
    QUANTITIES.map(([q, label]) => `<canvas id="chart-${q}-${k}" class="chart" data-label="${label}"></canvas>`).join("") +
    `</div>`;
  return c;
}

function layout(s) {
  const root = $("panels");
  if (root.children.length === s.panels.length) return;
  root.innerHTML = "";
  const target = $("target");
  while (target.options.length > 1) target.remove(1);
  s.panels.forEach((p, i) => {
    root.appendChild(card(i + 1));
    shown[i] = 0;
    const o = document.createElement("option");
    o.value = String(i + 1);
    o.textContent = `panel ${i + 1} (μ = ${fmt(p.mu, 2)})`;
    target.appendChild(o);
  });
}

function showPanel(p, k) {
  $("title-" + k).textContent = `panel ${k}: μ = ${fmt(p.mu, 3)}, θ = ${fmt(p.theta_deg)}°, e_n = ${fmt(p.e_n)}`;
  for (const [q] of QUANTITIES) {
    $(`now-${q}-${k}`).textContent = fmt(p.now[q]);
    $(`avg-${q}-${k}`).textContent = fmt(p.averages[q]);
  }
  const ev = p.events.filter(e => /^(set|reset)/.test(e.what));
  for (const [q] of QUANTITIES)
    Charts.time($(`chart-${q}-${k}`), { t: p.series.t, y: p.series[q] }, ev, q === "chi" ? [0, 1] : null);
  if (p.version !== shown[k - 1]) {
    const v = p.version, img = $("frame-" + k), next = new Image();
    next.onload = () => { img.src = next.src; img.dataset.version = String(v); };
    next.src = withToken(`/api/frame.png?panel=${k}&v=${v}`);
    shown[k - 1] = v;
  }
}

function showControls(s) {
  s.panels.forEach((p, i) => { $("target").options[i + 1].textContent = `panel ${i + 1} (μ = ${fmt(p.mu, 2)})`; });
  const k = +$("target").value, p = s.panels[Math.max(1, k) - 1];
  Client.showSliders(p.mu, p.theta_deg, p.e_n);
  $("pause").textContent = s.paused ? "resume" : "pause";
  $("color").value = p.color;
  const rate = s.panels.reduce((a, q) => a + q.steps_per_s, 0);
  $("status").textContent = `t = ${s.t.toFixed(1)} √(d/g) in every panel · ${s.panels.length} panels · ` +
    `${s.paused ? "paused" : "running"} · ${Math.round(rate)} steps/s in all`;
}

function show(s) {
  layout(s);
  s.panels.forEach((p, i) => showPanel(p, i + 1));
  showControls(s);
  Client.showParadox(s.paradox.points);
}

function showState(s) {
  if (!s.panels) $("status").textContent = "this server runs one flow: open / without panels.html";
  else show(s);
}

Client.wireControls(() => +$("target").value, show);
$("target").addEventListener("change", () => Client.state && showControls(Client.state));
Client.poll(showState, "chutelab serve --panels");
