#!/usr/bin/python3
"""The step rate of `chutelab serve` unwatched and watched by a class: starts the server twice on
the same scene for the same simulated time, once with no client and once with N clients on the
loopback that each poll the state every 0.4 s (as the page does, with If-None-Match) and fetch
each new picture, and prints both step rates (the server's own count of steps per wall second
of running, pictures included) and their ratio. Not a test: its numbers depend on the machine.

usage: scripts/serve_load.py [--binary build/chutelab] [--scene scenes/demo/live.toml]
                             [--clients 30] [--duration 60] [--threads 1]
"""
import argparse
import re
import subprocess
import sys
import tempfile
import threading
import time
import urllib.error
import urllib.request


def client(base, stop, counts):
    etag, version = None, None
    while not stop.is_set():
        req = urllib.request.Request(base + "/api/state", headers={"If-None-Match": etag} if etag else {})
        try:
            with urllib.request.urlopen(req, timeout=10) as r:
                etag = r.headers.get("ETag")
                counts["state"] += 1
                if etag != version:
                    version = etag
                    with urllib.request.urlopen(base + "/api/frame.png", timeout=10) as p:
                        p.read()
                        counts["png"] += 1
        except urllib.error.HTTPError as e:
            key = "304" if e.code == 304 else f"http {e.code}"
            counts[key] = counts.get(key, 0) + 1
        except OSError:
            counts["error"] += 1
        stop.wait(0.4)


def run(args, clients):
    out = tempfile.mkdtemp(prefix="chutelab-load-")
    cmd = [args.binary, "serve", args.scene, "--port", "0", "-j", str(args.threads), "--duration", str(args.duration),
           "--out", out + "/lesson"]
    proc = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    base, lines, stop, counts, threads = None, [], threading.Event(), {"state": 0, "png": 0, "304": 0, "error": 0}, []
    for line in proc.stdout:
        lines.append(line)
        m = re.search(r"open (http://\S+)/", line)
        if m:
            base = m.group(1)
            for _ in range(clients):
                t = threading.Thread(target=client, args=(base, stop, counts), daemon=True)
                t.start()
                threads.append(t)
        if "steps/s" in line:
            break
    stop.set()
    proc.wait()
    rate = re.search(r"\((\d+) steps/s", "".join(lines))
    if not rate:
        sys.exit("no step rate in the server's output:\n" + "".join(lines))
    return float(rate.group(1)), counts


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--binary", default="build/chutelab")
    p.add_argument("--scene", default="scenes/demo/live.toml")
    p.add_argument("--clients", type=int, default=30)
    p.add_argument("--duration", type=float, default=60)
    p.add_argument("--threads", type=int, default=1)
    args = p.parse_args()
    alone, _ = run(args, 0)
    watched, counts = run(args, args.clients)
    print(f"unwatched: {alone:.0f} steps/s")
    other = ", ".join(f"{n} {k}" for k, n in counts.items() if k not in ("state", "304", "png"))
    print(f"watched by {args.clients} clients: {watched:.0f} steps/s ({counts['state']} state replies, "
          f"{counts['304']} not modified, {counts['png']} pictures; refused or failed: {other})")
    print(f"watched / unwatched = {watched / alone:.3f}")


if __name__ == "__main__":
    main()
