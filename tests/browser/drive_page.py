#!/usr/bin/python3
"""Drives the `chutelab serve` page in Debian's headless chromium through the DevTools
protocol (python3-websocket; no browser download, no driver): moves the μ slider and waits for
the server's μ to change and the picture to refresh, presses pause and checks that the
simulated time stops, and takes a screenshot whose picture and chart areas it checks.

With --panels N it drives the page of `chutelab serve --panels` instead: waits for N pictures,
moves the μ slider for panel 2 only and checks that only panel 2's μ changed and its picture
refreshed, pauses every panel, and checks that the screenshot shows N pictures.

usage: drive_page.py URL SCREENSHOT.png [--panels N]   (exit 0: every check passed; 1: a check failed)
"""
import base64
import json
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import time
import urllib.request
import zlib

import websocket


def fail(msg):
    print("FAIL:", msg, flush=True)
    sys.exit(1)


class Page:
    """One tab, spoken to over its DevTools websocket."""

    def __init__(self, ws_url):
        self.ws = websocket.create_connection(ws_url, timeout=60)
        self.next_id = 0

    def call(self, method, **params):
        self.next_id += 1
        self.ws.send(json.dumps({"id": self.next_id, "method": method, "params": params}))
        while True:
            msg = json.loads(self.ws.recv())
            if msg.get("id") == self.next_id:
                if "error" in msg:
                    fail(f"{method}: {msg['error']}")
                return msg.get("result", {})

    def js(self, expr):
        r = self.call("Runtime.evaluate", expression=expr, awaitPromise=True, returnByValue=True)
        if "exceptionDetails" in r:
            fail(f"script error in {expr!r}: {r['exceptionDetails']}")
        return r["result"].get("value")

    def wait(self, expr, what, timeout=90):
        t0 = time.time()
        while time.time() - t0 < timeout:
            v = self.js(expr)
            if v:
                return v
            time.sleep(0.25)
        fail(f"timed out after {timeout} s waiting for {what}")


def start_chromium(profile):
    exe = shutil.which("chromium") or shutil.which("chromium-browser")
    if not exe:
        fail("no chromium")
    proc = subprocess.Popen(
        [exe, "--headless=new", "--no-sandbox", "--disable-gpu", "--no-first-run", "--disable-extensions",
         "--remote-debugging-port=0", "--user-data-dir=" + profile, "--window-size=1600,1100", "about:blank"],
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    port_file = os.path.join(profile, "DevToolsActivePort")
    for _ in range(240):
        if os.path.exists(port_file) and open(port_file).read().strip():
            port = open(port_file).read().split()[0]
            for target in json.load(urllib.request.urlopen(f"http://127.0.0.1:{port}/json")):
                if target["type"] == "page":
                    return proc, target["webSocketDebuggerUrl"]
        time.sleep(0.25)
    proc.kill()
    fail("chromium did not open its DevTools port")


def read_png(path):
    """RGB rows of an 8-bit, non-interlaced PNG (what chromium's screenshots are)."""
    data = open(path, "rb").read()
    pos, idat, width = 8, b"", 0
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            width, height, depth, ctype = struct.unpack(">IIBB", body[:10])
            if depth != 8 or ctype not in (2, 6):
                fail(f"unexpected PNG format (depth {depth}, colour type {ctype})")
            bpp = 3 if ctype == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    raw, stride, rows, prev = zlib.decompress(idat), width * bpp, [], bytearray(width * bpp)
    for y in range(height):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b, c = prev[i], prev[i - bpp] if i >= bpp else 0
            if f == 1: line[i] = (line[i] + a) & 255
            elif f == 2: line[i] = (line[i] + b) & 255
            elif f == 3: line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(line[j] for j in range(stride) if j % bpp < 3))
        prev = line
    return width, height, rows


def region_stats(rows, rect, scale):
    """(distinct colours, share of pixels that are not near-white) inside a CSS-pixel rect."""
    x0, y0 = int(rect["x"] * scale), int(rect["y"] * scale)
    x1, y1 = int((rect["x"] + rect["width"]) * scale), int((rect["y"] + rect["height"]) * scale)
    colours, dark, total = set(), 0, 0
    for y in range(max(0, y0), min(len(rows), y1), 2):
        row = rows[y]
        for x in range(max(0, x0), min(len(row) // 3, x1), 2):
            px = row[3 * x:3 * x + 3]
            colours.add(px)
            dark += min(px) < 200
            total += 1
    return len(colours), dark / max(1, total)


def pause_and_check_clock(page, state):
    """Pause (the lesson's button): the simulated time stops."""
    page.js("document.getElementById('pause').click(), true")
    page.wait("fetch('/api/state' + location.search).then(r => r.json()).then(s => s.paused)", "the flow to pause")
    t1 = state()["t"]
    time.sleep(2.0)
    t2 = state()["t"]
    if t1 != t2:
        fail(f"time went on while paused: {t1} -> {t2}")
    if page.js("document.getElementById('pause').textContent") != "resume":
        fail("the pause button did not turn into resume")
    print(f"pause: t stays at {t2:.3f}", flush=True)
    page.wait("document.getElementById('status').textContent.includes('paused')", "the page to say paused")


def screenshot(page, shot):
    """The whole page (below the window too), in document coordinates."""
    size = page.call("Page.getLayoutMetrics")["cssContentSize"]
    clip = {"x": 0, "y": 0, "width": size["width"], "height": size["height"], "scale": 1}
    png = page.call("Page.captureScreenshot", format="png", captureBeyondViewport=True, clip=clip)["data"]
    open(shot, "wb").write(base64.b64decode(png))
    _, _, rows = read_png(shot)
    return rows, page.js("window.devicePixelRatio")


def rects_of(page, ids):
    return page.js("Object.fromEntries(" + json.dumps(ids) + ".map(id => {"
                   " const r = document.getElementById(id).getBoundingClientRect();"
                   " return [id, {x: r.x + scrollX, y: r.y + scrollY, width: r.width, height: r.height}]; }))")


def drive_panels(page, state, shot, n):
    page.wait(f"[...Array({n}).keys()].every(k => document.getElementById('frame-' + (k + 1)) &&"
              f" +document.getElementById('frame-' + (k + 1)).dataset.version >= 1)", f"{n} pictures")
    s0 = state()
    if len(s0["panels"]) != n:
        fail(f"the state lists {len(s0['panels'])} panels, not {n}")
    mus = [p["mu"] for p in s0["panels"]]
    print(f"page loaded: t = {s0['t']:.2f}, {n} panels at mu = {mus}", flush=True)
    # Panel 2 alone: choose it, move the slider as a hand would.
    v2 = int(s0["panels"][1]["version"])
    page.js("(() => { const t = document.getElementById('target'); t.value = '2'; t.dispatchEvent(new Event('change'));"
            " const s = document.getElementById('mu'); s.value = '0.8';"
            " s.dispatchEvent(new Event('input')); s.dispatchEvent(new Event('change')); return true; })()")
    page.wait("fetch('/api/state' + location.search).then(r => r.json()).then(s => Math.abs(s.panels[1].mu - 0.8) < 1e-9)",
              "panel 2's mu to become 0.8")
    s1 = state()
    if [p["mu"] for i, p in enumerate(s1["panels"]) if i != 1] != [m for i, m in enumerate(mus) if i != 1]:
        fail(f"other panels' mu changed: {mus} -> {[p['mu'] for p in s1['panels']]}")
    page.wait(f"+document.getElementById('frame-2').dataset.version > {v2}", "a new picture in panel 2")
    ts = [p["t"] for p in s1["panels"]]
    if max(ts) - min(ts) > 0.05:
        fail(f"the panels' clocks differ: {ts}")
    print(f"slider: panel 2's mu is 0.8, the others kept {mus[0]}…; clocks {ts}", flush=True)
    pause_and_check_clock(page, state)
    rows, scale = screenshot(page, shot)
    ids = [f"frame-{k + 1}" for k in range(n)] + [f"chart-vx-{k + 1}" for k in range(n)]
    rects = rects_of(page, ids)
    for k in range(n):
        colours, dark = region_stats(rows, rects[f"frame-{k + 1}"], scale)
        if colours < 200 or dark < 0.05:
            fail(f"picture {k + 1} of the screenshot looks empty ({colours} colours, {dark:.1%} not white)")
        _, ink = region_stats(rows, rects[f"chart-vx-{k + 1}"], scale)
        if ink < 0.01:
            fail(f"panel {k + 1}'s chart looks empty ({ink:.2%} ink)")
        print(f"screenshot: picture {k + 1} has {colours} colours, {dark:.0%} not white; its chart {ink:.1%} ink", flush=True)


def main():
    url, shot = sys.argv[1], sys.argv[2]
    panels = int(sys.argv[4]) if len(sys.argv) > 4 and sys.argv[3] == "--panels" else 0
    base = url.split("?")[0].rstrip("/")
    profile = tempfile.mkdtemp(prefix="chutelab-chromium-")
    proc, ws = start_chromium(profile)
    try:
        page = Page(ws)
        page.call("Page.enable")
        page.call("Page.navigate", url=url)
        state = lambda: page.js("fetch('/api/state' + location.search).then(r => r.json())")
        if panels:
            drive_panels(page, state, shot, panels)
            page.js("document.getElementById('pause').click(), true")
            print("PASS", flush=True)
            return
        page.wait("document.getElementById('frame') && +document.getElementById('frame').dataset.version >= 1",
                  "the first picture")
        s0 = state()
        shown = page.js("document.getElementById('frame').dataset.version")
        print(f"page loaded: t = {s0['t']:.2f}, mu = {s0['mu']}, picture version {shown}", flush=True)
        # Move the μ slider as a hand would (input while dragging, change on release).
        page.js("(() => { const s = document.getElementById('mu'); s.value = '0.8';"
                " s.dispatchEvent(new Event('input')); s.dispatchEvent(new Event('change')); return true; })()")
        page.wait("fetch('/api/state' + location.search).then(r => r.json()).then(s => Math.abs(s.mu - 0.8) < 1e-9)",
                  "the server's mu to become 0.8")
        v_mu = int(state()["version"])
        page.wait(f"+document.getElementById('frame').dataset.version > {v_mu}", "a new picture after the change")
        print("slider: the server's mu is 0.8 and the picture refreshed", flush=True)
        # Pause: the simulated time stops (and so do the pictures).
        pause_and_check_clock(page, state)
        # Screenshot, and what it must show: the picture and four drawn time charts.
        rows, scale = screenshot(page, shot)
        rects = rects_of(page, ['frame', 'chart-vx', 'chart-T', 'chart-chi', 'chart-Zc'])
        n, dark = region_stats(rows, rects["frame"], scale)
        if n < 200 or dark < 0.05:
            fail(f"the picture area of the screenshot looks empty ({n} colours, {dark:.1%} not white)")
        print(f"screenshot: picture area has {n} colours, {dark:.0%} not white", flush=True)
        for cid in ["chart-vx", "chart-T", "chart-chi", "chart-Zc"]:
            n, dark = region_stats(rows, rects[cid], scale)
            if dark < 0.01:
                fail(f"chart {cid} looks empty in the screenshot ({dark:.2%} ink)")
            print(f"screenshot: {cid} has {dark:.1%} ink", flush=True)
        page.js("document.getElementById('pause').click(), true")  # resume, as a class would
        # The click posts asynchronously: wait until the server runs again, or the driver's end
        # (and the test's quit) can overtake the resume and leave it out of commands.log.
        page.wait("fetch('/api/state' + location.search).then(r => r.json()).then(s => !s.paused)", "the flow to resume")
        print("PASS", flush=True)
    finally:
        proc.terminate()
        proc.wait(timeout=20)
        shutil.rmtree(profile, ignore_errors=True)


if __name__ == "__main__":
    main()
