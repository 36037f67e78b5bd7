#!/usr/bin/python3
"""nprt compare's report.html in headless Chromium, as a person would look at it.

A three-tone horse with lines (1024x768, view 225,0) has line pixels where the backends disagree
(two on llvmpipe). The page is loaded with #click=0, which clicks the table's first row through
the DOM (the row's own click handler), and with #pixel=X,Y&flip=gl. From the page's DOM (its
#state element: zoom, centre, every panel's rectangle and label) and from a screenshot (PIL reads
its pixels) the test checks that:
  - the five panels are labelled, three side by side within a laptop's window (1440 x 900), each
    the image scaled to fit (the page's fit x W by fit x H, fit < 1 here), and do not overlap;
  - the click zoomed every panel to 16x on that row's pixel, put it in the address, and the pixel
    at each panel's centre in the screenshot is that image's pixel: cpu.png's in the cpu panel,
    gl.png's in the gl panel (the two differ there), red in the overlay;
  - the flip panel shows cpu, and with flip=gl shows gl's pixel;
  - overlay.png is red at every listed mismatch and the faded cpu colour where the two agree;
  - every class is defined on the page, and each row carries its --debug-pixel command.
Usage: compare_report_chromium.py NPRT [WORKDIR]
"""
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

from PIL import Image

W, H = 1024, 768
WINDOW = (1440, 900)


def chromium():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    sys.exit("compare_report_chromium: no chromium on PATH (scripts/setup installs Debian's chromium)")


def browse(browser, profile, url, *args):
    """Headless Chromium on url: --dump-dom's output, or a screenshot with --screenshot=FILE."""
    cmd = [browser, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
           "--force-device-scale-factor=1", "--window-size=%d,%d" % WINDOW,
           "--user-data-dir=" + profile, *args, url]
    return subprocess.run(cmd, check=True, capture_output=True, text=True, timeout=120).stdout


def state(dom):
    m = re.search(r'<pre id="state"[^>]*>([^<]*)</pre>', dom)
    assert m, "no #state element in the page's DOM"
    return json.loads(m.group(1).replace("&quot;", '"').replace("&amp;", "&"))


def centre_pixel(shot, panel):
    return shot.getpixel((int(panel["x"] + panel["width"] / 2), int(panel["y"] + panel["height"] / 2)))[:3]


def main():
    nprt = sys.argv[1]
    work = tempfile.mkdtemp(prefix="nprt_report_", dir=sys.argv[2] if len(sys.argv) > 2 else None)
    out = os.path.join(work, "cmp")
    subprocess.run([nprt, "compare", "--mesh", "horse", "--style", "three-tone", "--width", str(W), "--height",
                    str(H), "--view", "225,0", "--out", out], check=True, capture_output=True, timeout=300)
    report = json.load(open(os.path.join(out, "report.json")))
    mismatches = report["mismatches"]
    assert mismatches, "this view has line-pixel mismatches on llvmpipe; none here, so nothing to click"
    cpu = Image.open(os.path.join(out, "cpu.png")).convert("RGB")
    gl = Image.open(os.path.join(out, "gl.png")).convert("RGB")
    overlay = Image.open(os.path.join(out, "overlay.png")).convert("RGB")

    # overlay.png: red at every mismatch; elsewhere, where the two agree, cpu faded towards white.
    for m in mismatches:
        assert overlay.getpixel((m["x"], m["y"])) == (241, 0, 30), m
    checked = 0
    for y in range(0, H, 37):
        for x in range(0, W, 41):
            if cpu.getpixel((x, y)) == gl.getpixel((x, y)):
                want = tuple(int((c + 2 * 255) / 3 + 0.5) for c in cpu.getpixel((x, y)))
                assert overlay.getpixel((x, y)) == want, (x, y, overlay.getpixel((x, y)), want)
                checked += 1
    assert checked > 400

    browser = chromium()
    profile = os.path.join(work, "profile")
    page = "file://" + os.path.join(out, "report.html")
    first = mismatches[0]
    px, py = first["x"], first["y"]
    assert cpu.getpixel((px, py)) != gl.getpixel((px, py)), "the clicked pixel's colours differ (a line pixel)"

    # Clicking the first row.
    dom = browse(browser, profile, page + "#click=0", "--dump-dom")
    s = state(dom)
    assert s["zoom"] == 16 and s["pixel"] == [px, py] and s["selected"] == 0, s
    assert s["hash"] == "#pixel=%d,%d" % (px, py), s["hash"]
    names = [p["name"] for p in s["panels"]]
    assert names == ["cpu", "gl", "flip", "overlay", "diff"], names
    labels = {p["name"]: p["label"] for p in s["panels"]}
    assert labels["cpu"].startswith("cpu: nprt") and labels["gl"].startswith("gl: llvmpipe"), labels
    assert labels["flip"].startswith("flip: showing cpu"), labels["flip"]
    fit = s["fit"]
    assert 0 < fit < 1 and fit == (WINDOW[0] - 62) / (3 * W), fit
    for p in s["panels"]:
        assert (p["width"], p["height"]) == (int(W * fit), int(H * fit)), p
    first = s["panels"][:3]
    assert len({p["y"] for p in first}) == 1, ("the first three panels are not side by side", first)
    assert max(p["x"] + p["width"] for p in s["panels"]) <= WINDOW[0], ("a panel wider than the window", s["panels"])
    for i, a in enumerate(s["panels"]):
        for b in s["panels"][i + 1:]:
            apart = (a["x"] + a["width"] <= b["x"] or b["x"] + b["width"] <= a["x"] or
                     a["y"] + a["height"] <= b["y"] or b["y"] + b["height"] <= a["y"])
            assert apart, ("panels overlap", a, b)
    for c in ("edge", "depth-tie", "line", "unexplained"):
        assert "<th>%s</th>" % c in dom, c
    command = "--debug-pixel %d,%d --backend gl" % (px, py)
    assert command in dom, command

    shot_path = os.path.join(work, "click.png")
    browse(browser, profile, page + "#click=0", "--screenshot=" + shot_path)
    shot = Image.open(shot_path).convert("RGB")
    assert shot.size == WINDOW, shot.size
    panels = {p["name"]: p for p in s["panels"]}
    for name in ("cpu", "gl", "flip", "overlay"):
        p = panels[name]
        assert p["y"] + p["height"] <= WINDOW[1], ("panel below the screenshot", p)
    assert centre_pixel(shot, panels["cpu"]) == cpu.getpixel((px, py))
    assert centre_pixel(shot, panels["gl"]) == gl.getpixel((px, py))
    assert centre_pixel(shot, panels["flip"]) == cpu.getpixel((px, py))
    assert centre_pixel(shot, panels["overlay"]) == (241, 0, 30)

    # The flip: the same pixel, flipped to gl from the address.
    url = page + "#pixel=%d,%d&flip=gl" % (px, py)
    s = state(browse(browser, profile, url, "--dump-dom"))
    assert s["flip"] and s["zoom"] == 16, s
    browse(browser, profile, url, "--screenshot=" + shot_path)
    shot = Image.open(shot_path).convert("RGB")
    panels = {p["name"]: p for p in s["panels"]}
    assert centre_pixel(shot, panels["flip"]) == gl.getpixel((px, py))
    assert centre_pixel(shot, panels["cpu"]) == cpu.getpixel((px, py))
    shutil.rmtree(work)
    print("compare_report_chromium: ok (%d mismatches, row 0 at %d,%d)" % (len(mismatches), px, py))


if __name__ == "__main__":
    main()
