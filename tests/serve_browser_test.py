#!/usr/bin/env python3
# Copyright 2026 The pvr authors.
# SPDX-License-Identifier: Apache-2.0
"""The viewer of `pvr --serve` in headless Chromium (Debian's chromium, chromium-driver and
python3-selenium): open the page served by `mpiexec -n 2 pvr --serve 0` on the built-in scene, drag
the volume, and check that new frames arrive with new numbers and that the image changed; toggle
the regions overlay, edit the opacity curve, take a screenshot. Exits 77 (CTest: skipped) with a
message where Chromium or Selenium is absent.

    tests/serve_browser_test.py --pvr build/apps/pvr [--mpiexec mpiexec] [--screenshot FILE.png]
"""
import argparse
import hashlib
import os
import shutil
import signal
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from serve_client import start_server  # noqa: E402

SKIP = 77


def browser():
    """A headless Chromium driven by Selenium, or None with the reason printed."""
    try:
        from selenium import webdriver
        from selenium.webdriver.chrome.service import Service
    except ImportError:
        print("SKIP: python3-selenium is not installed (scripts/setup.sh installs it)")
        return None
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    driver = shutil.which("chromedriver") or ("/usr/bin/chromedriver" if os.path.exists("/usr/bin/chromedriver") else None)
    if not chromium or not driver:
        print("SKIP: chromium and chromium-driver are not installed (scripts/setup.sh installs them)")
        return None
    options = webdriver.ChromeOptions()
    options.binary_location = chromium
    for flag in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--window-size=1100,800"):
        options.add_argument(flag)
    try:
        return webdriver.Chrome(service=Service(driver), options=options)
    except Exception as e:  # noqa: BLE001 - any failure to start the browser is the environment's
        first = (str(e).strip().splitlines() or [type(e).__name__])[0]
        print(f"SKIP: Chromium is installed but did not start here: {first}")
        return None


def wait_for(driver, script, what, timeout=60.0):
    deadline = time.time() + timeout
    while time.time() < deadline:
        value = driver.execute_script(script)
        if value:
            return value
        time.sleep(0.05)
    raise AssertionError(f"timed out waiting for {what}")


def frame_count(driver):
    return driver.execute_script("return window.pvr.frames.length")


def last_frame(driver):
    return driver.execute_script("return window.pvr.frames[window.pvr.frames.length - 1]")


def image_digest(driver, element_id):
    """A digest of the pixels an <img> shows (drawn into a canvas in the page)."""
    url = driver.execute_script(
        "const img = document.getElementById(arguments[0]);"
        "const c = document.createElement('canvas'); c.width = img.naturalWidth; c.height = img.naturalHeight;"
        "c.getContext('2d').drawImage(img, 0, 0); return c.toDataURL('image/png');", element_id)
    return hashlib.sha256(url.encode()).hexdigest()


def wait_full_frame_after(driver, count, what):
    """Waits for a full (not preview) frame after the first `count` frames; returns its record."""
    return wait_for(driver, f"const f = window.pvr.frames; for (let i = f.length - 1; i >= {count}; --i)"
                            f" if (!f[i].preview) return f[i]; return null;", what)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--pvr", required=True)
    p.add_argument("--mpiexec", default="mpiexec")
    p.add_argument("--screenshot", default=None, help="where to keep the screenshot (default: a temporary file)")
    args = p.parse_args()
    driver = browser()
    if driver is None:
        return SKIP
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.by import By

    proc, port = start_server([args.mpiexec, "-n", "2", args.pvr, "--serve", "0", "--size", "400x400"])
    try:
        driver.get(f"http://127.0.0.1:{port}/")
        wait_for(driver, "return window.pvr.connected && window.pvr.frames.length > 0", "the first frame")
        hello = driver.execute_script("return window.pvr.hello")
        assert hello["ranks"] == 2, hello
        first = last_frame(driver)
        before = image_digest(driver, "frame")

        # Drag: previews while the mouse moves, then a full frame of the new view.
        stage = driver.find_element(By.ID, "stage")
        count = frame_count(driver)
        actions = ActionChains(driver).move_to_element(stage).click_and_hold()
        for _ in range(8):
            actions.move_by_offset(12, 4).pause(0.05)
        actions.release().perform()
        full = wait_full_frame_after(driver, count, "the full frame after the drag")
        frames = driver.execute_script("return window.pvr.frames")
        numbers = [f["frame"] for f in frames]
        assert numbers == sorted(set(numbers)), f"frame numbers must increase: {numbers}"
        assert full["frame"] > first["frame"] and full["view"] != first["view"], (first["view"], full["view"])
        assert any(f["preview"] for f in frames[count:]), "no preview frame during the drag"
        assert full["width"] == 400 and full["K"] == 2, full
        after = image_digest(driver, "frame")
        assert after != before, "the image did not change with the view"
        print(f"drag: {len(frames) - count} frames ({sum(f['preview'] for f in frames[count:])} previews), "
              f"view {first['view']} -> {full['view']}, frame {first['frame']} -> {full['frame']}")

        # The region overlay.
        count = frame_count(driver)
        driver.find_element(By.ID, "toggle-regions").click()
        wait_full_frame_after(driver, count, "the frame with regions")
        wait_for(driver, "const r = document.getElementById('regions'); return !r.hidden && r.complete && r.naturalWidth == 400",
                 "the regions overlay")
        print("regions overlay shown")

        # The opacity curve: drag its last point down to half.
        count = frame_count(driver)
        canvas = driver.find_element(By.ID, "opacity")
        curve = driver.execute_script("return window.pvr.hello.opacity")
        w, h = canvas.size["width"], canvas.size["height"]
        x, y = curve[-1]
        px, py = 6 + x * (w - 12) - w / 2, h - 6 - y * (h - 12) - h / 2  # offsets from the canvas's centre
        ActionChains(driver).move_to_element_with_offset(canvas, px, py).click_and_hold() \
            .move_by_offset(0, min(40, (h - 12) * y / 2)).release().perform()
        edited = wait_full_frame_after(driver, count, "the frame after the opacity edit")
        assert image_digest(driver, "frame") != after, "the image did not change with the opacity"
        print(f"opacity edited: frame {edited['frame']}")

        errors = driver.execute_script("return window.pvr.errors")
        assert not errors, errors
        latency = driver.execute_script("return window.pvr.latency")
        assert latency["full"], "no full frame was timed"
        shot = args.screenshot or os.path.join(tempfile.mkdtemp(prefix="pvr_browser_"), "viewer.png")
        driver.save_screenshot(shot)
        with open(shot, "rb") as f:
            assert f.read(8) == b"\x89PNG\r\n\x1a\n", "the screenshot is not a PNG"
        print(f"screenshot: {shot}")
    finally:
        driver.quit()
        proc.send_signal(signal.SIGINT)
        try:
            proc.communicate(timeout=30)
        except Exception:
            proc.kill()
            raise
    assert proc.returncode == 0, f"pvr --serve ended with {proc.returncode} after SIGINT"
    print("OK")
    return 0


if __name__ == "__main__":
    sys.exit(main())
