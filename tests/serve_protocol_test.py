#!/usr/bin/env python3
# Copyright 2026 The pvr authors.
# SPDX-License-Identifier: Apache-2.0
"""`mpiexec -n 2 pvr --serve 0` without a browser (tests/serve_client.py speaks the WebSocket):
  - only the page is served: every other path, traversal included, is a 404;
  - the frames of a sequence of views carry the same figures as the --json records of
    `mpiexec -n 2 pvr --view "V0;V1;V2" --json` and the same PNG bytes as its --out images;
  - malformed, oversized, binary and lying messages are ignored (or end that connection only),
    a second viewer is refused with a message, a flood of requests is merged instead of queued,
    a viewer that disconnects leaves the ranks serving the next one;
  - SIGINT ends every rank with exit code 0.

    tests/serve_protocol_test.py --pvr build/apps/pvr [--mpiexec mpiexec]
"""
import argparse
import glob
import json
import os
import signal
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.request

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from serve_client import OP_BINARY, OP_TEXT, Closed, ViewerClient, start_server  # noqa: E402

SIZE = "200x200"
VIEWS = [[0, 0, 1], [40, 10, 1], [80, 25, 1.3]]
# Figures that depend on timing (which rank drew the shared pixels) or on where the frame went.
TIMING = ("heap_mb_max", "rank_samples", "rank_segments", "helped_px", "redrawn_px", "shared_px", "speeds", "image", "region_map", "type", "seq", "preview")


def check(condition, message):
    if not condition:
        raise AssertionError(message)


def http_status(port, path):
    try:
        with urllib.request.urlopen(f"http://127.0.0.1:{port}{path}", timeout=20) as r:
            return r.status, r.headers.get("Content-Type", ""), r.read()
    except urllib.error.HTTPError as e:
        return e.code, "", b""


def deterministic(record):
    return {k: v for k, v in record.items() if not k.startswith("t_") and not k.startswith("rank_t_") and k not in TIMING}


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--pvr", required=True)
    p.add_argument("--mpiexec", default="mpiexec")
    args = p.parse_args()
    work = tempfile.mkdtemp(prefix="pvr_serve_")

    # Flags that do not go with --serve, and bad ports and addresses: exit 2 with one line naming the flag.
    for flags, named in ((["--serve", "70000"], "--serve"), (["--serve", "x"], "--serve"), (["--bind", "127.0.0.1"], "--bind"),
                         (["--serve", "0", "--bind", "localhost"], "--bind"), (["--serve", "0", "--bind", "::1"], "--bind"),
                         (["--serve", "0", "--out", "x.png"], "--out"), (["--serve", "0", "--frames", "3"], "--frames"),
                         (["--serve", "0", "--simulate", "4"], "--simulate"), (["--serve", "0", "--view", "0,0;10,0"], "--view")):
        run = subprocess.run([args.pvr] + flags, capture_output=True, text=True, timeout=60)
        first = run.stderr.splitlines()[0] if run.stderr else ""
        check(run.returncode == 2 and named in first, f"pvr {' '.join(flags)}: exit {run.returncode}, {first!r}")
    print("usage errors: exit 2 naming the flag")

    proc, port = start_server([args.mpiexec, "-n", "2", args.pvr, "--serve", "0", "--size", SIZE])
    served = []
    try:
        status, kind, page = http_status(port, "/")
        check(status == 200 and kind.startswith("text/html") and b"WebSocket" in page, f"GET / gave {status} {kind}")
        for path in ("/etc/passwd", "/../../etc/passwd", "/%2e%2e/%2e%2e/etc/passwd", "/viewer.html", "/index.html",
                     "/apps/viewer.html", "/ws"):
            status = http_status(port, path)[0]
            check(status == 404, f"GET {path} gave {status}, not 404")
        print("http: only / is served")

        with ViewerClient(port) as a:
            hello = a.text()
            check(hello["type"] == "hello" and hello["ranks"] == 2 and hello["size"] == [200, 200], hello)
            record, png, regions = a.frame()
            check(record["frame"] == 0 and record["seq"] == 0 and record["K"] == 2, record)
            served.append((record, png))
            for seq, view in enumerate(VIEWS[1:], start=1):
                a.send({"seq": seq, "view": view})
                record, png, regions = a.frame()
                check(record["seq"] == seq and record["view"] == view and not record["preview"], record)
                check(regions == b"", "regions were not asked for")
                served.append((record, png))

            a.send("{not json")
            check(a.text()["type"] == "error", "a malformed message is answered with an error")
            a.send({"seq": 10, "view": [1, 2], "zoom": 2})
            error = a.text()
            check(error["type"] == "error" and "zoom" in error["message"], error)
            a.send_raw(OP_TEXT, b" " * 100000)  # over the size limit: ignored without an answer
            a.send_raw(OP_BINARY, b"\x00\x01\x02")  # not text: ignored
            a.send({"seq": 11, "view": [10, 10], "preview": True, "regions": True})
            record, png, regions = a.frame()
            check(record["seq"] == 11 and record["preview"] and record["width"] == 100, record)
            check(regions[:4] == b"\x89PNG", "the regions come as a PNG when asked for")
            print("bad messages ignored; preview at half size; regions sent")

            try:
                with ViewerClient(port) as b:
                    refused = b.text()
                    check(refused["type"] == "error" and "one viewer" in refused["message"], refused)
                    b.message()
                    raise AssertionError("a second viewer was not closed")
            except Closed:
                pass
            print("second viewer refused")

            start = time.time()
            for i in range(300):
                a.send({"seq": 100 + i, "view": [i, 5], "preview": True})
            a.send({"seq": 1000, "view": [300, 5]})
            frames = 0
            while True:
                record, _, _ = a.frame()
                frames += 1
                if record["seq"] == 1000:
                    break
            check(frames < 50, f"a flood of 301 requests made {frames} frames: requests were queued, not merged")
            check(not record["preview"], "the last request was a full frame")
            print(f"flood: 301 requests, {frames} frames, {time.time() - start:.2f} s")

            a.send_raw(OP_TEXT, b"abc", declared=1 << 40)  # a length no message has: the connection ends
            try:
                a.send({"seq": 1001, "view": [0, 0]})
                a.frame()
                raise AssertionError("a frame that declares 1 TB was not refused")
            except (Closed, OSError):
                pass
        time.sleep(0.5)
        with ViewerClient(port) as c:
            check(c.text()["type"] == "hello", "a new viewer is greeted")
            record, _, _ = c.frame()
            check(record["seq"] == 1000, "a new viewer gets the current state's frame")
        print("a viewer that went away leaves the ranks serving the next one")

        # A port already taken: a one-line error naming the address, exit 1.
        run = subprocess.run([args.pvr, "--serve", str(port)], capture_output=True, text=True, timeout=60)
        check(run.returncode == 1 and f"127.0.0.1:{port}" in run.stderr and "internal" not in run.stderr
              and len(run.stderr.strip().splitlines()) == 1,
              f"a taken port: exit {run.returncode}, {run.stderr!r}")
        print("a taken port: exit 1 naming the address")
    finally:
        proc.send_signal(signal.SIGINT)
        try:
            out, err = proc.communicate(timeout=60)
        except subprocess.TimeoutExpired:
            proc.kill()
            raise AssertionError("pvr --serve did not end after SIGINT")
    check(proc.returncode == 0, f"pvr --serve ended with {proc.returncode} after SIGINT: {err}")
    check("stopped serving" in out, out)
    print("SIGINT: every rank ended, exit code 0")

    # The same views as a frame sequence: the same figures and the same image bytes.
    views = ";".join(",".join(str(x) for x in v) for v in VIEWS)
    run = subprocess.run([args.mpiexec, "-n", "2", args.pvr, "--size", SIZE, "--view", views, "--json",
                          "--out", os.path.join(work, "f_%d.png")], capture_output=True, text=True, timeout=300)
    check(run.returncode == 0, run.stderr)
    records = [json.loads(line) for line in run.stdout.splitlines() if line.startswith("{")]
    check(len(records) == len(VIEWS), run.stdout)
    for (served_record, png), record in zip(served, records):
        a, b = deterministic(served_record), deterministic(record)
        check(a == b, f"frame {record['frame']}: the viewer's figures differ from --json's: "
                      f"{ {k: (a.get(k), b.get(k)) for k in set(a) | set(b) if a.get(k) != b.get(k)} }")
        with open(record["image"], "rb") as f:
            check(f.read() == png, f"frame {record['frame']}: the viewer's PNG differs from --out's")
    print(f"figures and images of {len(records)} frames equal those of --json and --out "
          f"({len(deterministic(records[0]))} fields compared)")
    for name in glob.glob(os.path.join(work, "*")):
        os.remove(name)
    os.rmdir(work)
    print("OK")
    return 0


if __name__ == "__main__":
    sys.exit(main())
