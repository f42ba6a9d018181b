// What both lesson pages share: the token every request carries, the one-line commands they
// send (the terminal's own: "set mu 0.8"), the polling of the server's state (a few times a
// second; 304 when nothing changed), the control wiring and the paradox charts. index.html
// (one flow) and panels.html (`serve --panels`) differ only in what they draw of a state.
"use strict";

const token = new URLSearchParams(location.search).get("token");
const withToken = path => (token ? path + (path.includes("?") ? "&" : "?") + "token=" + encodeURIComponent(token) : path);
const $ = id => document.getElementById(id);
const fmt = (x, d = 3) => (x === null || x === undefined || !Number.isFinite(x) ? "–" : x.toPrecision(d));

const Client = (() => {
  let etag = null;
  const client = { state: null, dragging: null };

  // POSTs a command; panel > 0 sends it to that panel only. Errors land in #message.
  client.send = async (line, panel = 0) => {
    const q = panel > 0 ? "?panel=" + panel : "";
    try {
      const r = await fetch(withToken("/api/command" + q), { method: "POST", body: line, headers: { "Content-Type": "text/plain" } });
      const j = await r.json();
      $("message").textContent = r.ok ? "" : j.error;
    } catch (e) {
      $("message").textContent = "the server does not answer (" + e + ")";
    }
  };

  // Polls /api/state and calls show(state) on each new one; `command` names the server command in
  // the message shown when the server stops answering.
  client.poll = async (show, command) => {
    try {
      const r = await fetch(withToken("/api/state"), { headers: etag ? { "If-None-Match": etag } : {} });
      if (r.status === 200) {
        etag = r.headers.get("ETag");
        client.state = await r.json();
        show(client.state);
      } else if (r.status !== 304) {
        $("status").textContent = (await r.json()).error;
      }
    } catch (e) {
      $("status").textContent = `the server does not answer; is \`${command}\` still running?`;
    }
    setTimeout(() => client.poll(show, command), 400);
  };

  // The sliders and buttons: target() says which panel a change goes to (0: every one, or the
  // single flow); pause and resume always reach every panel.
  client.wireControls = (target, redraw) => {
    for (const k of ["mu", "theta", "e_n"]) {
      const el = $(k);
      el.addEventListener("input", () => { client.dragging = k; $(k + "-out").textContent = fmt(+el.value); });
      el.addEventListener("change", () => { client.dragging = null; client.send(`set ${k} ${el.value}`, target()); });
    }
    $("pause").addEventListener("click", () => client.send(client.state && client.state.paused ? "resume" : "pause"));
    $("snapshot").addEventListener("click", () => client.send("snapshot", target()));
    $("reset").addEventListener("click", () => client.send("reset", target()));
    $("color").addEventListener("change", () => client.send("color " + $("color").value, target()));
    window.addEventListener("resize", () => client.state && redraw(client.state));
  };

  // The sliders' values, except the one being dragged.
  client.showSliders = (mu, theta, e_n) => {
    for (const [k, v] of [["mu", mu], ["theta", theta], ["e_n", e_n]]) {
      $(k + "-out").textContent = fmt(v);
      if (client.dragging !== k) $(k).value = v;
    }
  };

  // ⟨V_x⟩(μ) and ⟨T⟩(μ) of the steady flows visited, with their errors.
  client.showParadox = points => {
    for (const [q, err] of [["vx", "vx_err"], ["T", "T_err"]])
      Charts.errors($("paradox-" + q), points.map(p => ({ x: p.mu, y: p[q], err: p[err], current: p.current })), "grain friction μ");
  };
  return client;
})();
