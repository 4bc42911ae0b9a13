#!/usr/bin/env python3
# Copyright 2026 The pvr authors.
# SPDX-License-Identifier: Apache-2.0
"""How quickly the viewer of `pvr --serve` answers a drag, measured from the page: headless Chromium
(Debian's chromium, chromium-driver, python3-selenium) drags the volume in steps and the page
records, for every request it sent, the time from the mouse event to the answering frame on screen
(window.pvr.latency). Prints the medians and 90th percentiles for previews (while the mouse moves)
and full frames (after it stops), the server's own frame times beside them, and the targets.

    /usr/bin/python3 bench/serve_latency.py [--pvr build/apps/pvr] [--ranks 2] [--size 400x400]
        [--drags 6] [--steps 15] [--pause-ms 80] [-- extra pvr flags, e.g. --mesh FILE]
"""
import argparse
import os
import signal
import statistics
import subprocess
import sys
import time

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(REPO, "tests"))
from serve_browser_test import browser, wait_for  # noqa: E402
from serve_client import start_server  # noqa: E402


def percentile(values, q):
    values = sorted(values)
    return values[min(len(values) - 1, int(q * (len(values) - 1) + 0.5))]


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--pvr", default=os.path.join(REPO, "build", "apps", "pvr"))
    p.add_argument("--mpiexec", default="mpiexec")
    p.add_argument("--ranks", type=int, default=2)
    p.add_argument("--size", default="400x400")
    p.add_argument("--drags", type=int, default=6)
    p.add_argument("--steps", type=int, default=15, help="mouse moves per drag")
    p.add_argument("--pause-ms", type=float, default=80.0, help="between mouse moves")
    p.add_argument("extra", nargs="*", help="more pvr flags (after --)")
    args = p.parse_args()
    driver = browser()
    if driver is None:
        return 1
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.by import By

    command = [args.mpiexec, "-n", str(args.ranks), args.pvr, "--serve", "0", "--size", args.size] + args.extra
    proc, port = start_server(command)
    try:
        driver.get(f"http://127.0.0.1:{port}/")
        wait_for(driver, "return window.pvr.connected && window.pvr.frames.length > 0", "the first frame", timeout=300)
        stage = driver.find_element(By.ID, "stage")
        for drag in range(args.drags):
            count = driver.execute_script("return window.pvr.frames.length")
            actions = ActionChains(driver).move_to_element(stage).click_and_hold()
            dx = 8 if drag % 2 == 0 else -8
            for _ in range(args.steps):
                actions.move_by_offset(dx, 2 if drag % 4 < 2 else -2).pause(args.pause_ms / 1000.0)
            actions.release().perform()
            wait_for(driver, f"const f = window.pvr.frames; return f.length > {count} && !f[f.length - 1].preview",
                     "the full frame after a drag", timeout=120)
            time.sleep(0.3)
        latency = driver.execute_script("return window.pvr.latency")
        frames = driver.execute_script("return window.pvr.frames")
        hello = driver.execute_script("return window.pvr.hello")
    finally:
        driver.quit()
        proc.send_signal(signal.SIGINT)
        try:
            proc.communicate(timeout=60)
        except subprocess.TimeoutExpired:
            proc.kill()
    previews = [f for f in frames if f["preview"]]
    fulls = [f for f in frames[1:] if not f["preview"]]
    print(f"pvr --serve: {hello['mesh']}, {hello['ranks']} rank(s), {args.size} (previews at half size per axis), "
          f"{args.drags} drags of {args.steps} moves {args.pause_ms:g} ms apart, {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}")
    print(f"{'':>10} {'answered':>9} {'median ms':>10} {'p90 ms':>8} {'server t_frame median ms':>25}")
    for name, values, records in (("preview", latency["preview"], previews), ("full", latency["full"], fulls)):
        if not values:
            print(f"{name:>10} {0:>9}")
            continue
        server = statistics.median(1e3 * r["t_frame"] for r in records) if records else float("nan")
        print(f"{name:>10} {len(values):>9} {statistics.median(values):>10.1f} {percentile(values, 0.9):>8.1f} {server:>25.1f}")
    requests = args.drags * args.steps
    print(f"{len(previews)} preview frames rendered for about {requests} mouse moves (the rest merged into later requests)")
    targets = (("preview", 150.0), ("full", 600.0))
    for name, bound in targets:
        values = latency[name]
        if values:
            met = statistics.median(values) <= bound
            print(f"  [{'met' if met else 'NOT MET'}] {name} frame shown within {bound:g} ms of the event (median): "
                  f"{statistics.median(values):.1f} ms")
    return 0


if __name__ == "__main__":
    sys.exit(main())
