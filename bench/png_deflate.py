#!/usr/bin/python3
"""Which deflate setting the PNG writer uses: size and speed of zlib's matchers on every style.

    bench/png_deflate.py [--build build] [--repeats 5] [--out docs]

Renders the horse in each style (and the report's pencil) at 1920x1080, filters every row Up as
imageio/src/png.cpp does, and deflates the rows with zlib (the library nprt links) at level 4,
level 1 and the run-length matcher (Z_RLE), on one thread, best of `--repeats`. Writes
OUT/png-deflate.md with the bytes and milliseconds per style and the totals.
"""

import argparse
import os
import subprocess
import sys
import tempfile
import time
import zlib

import numpy as np
from PIL import Image

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from machine import machine  # noqa: E402

SETTINGS = (("level 4", 4, zlib.Z_DEFAULT_STRATEGY), ("level 1", 1, zlib.Z_DEFAULT_STRATEGY),
            ("run-length", 1, zlib.Z_RLE))
STYLES = (("normals", []), ("depth", []), ("primid", []), ("flat", []), ("three-tone", []), ("pencil", []),
          ("pencil (report)", ["--hatching", "report"]), ("gooch", []), ("curvature", []), ("diffuse", []))


def filtered_rows(path):
    a = np.asarray(Image.open(path)).astype(np.uint8)
    a = a.reshape(a.shape[0], a.shape[1], -1)
    up = a.copy()
    up[1:] = a[1:] - a[:-1]
    return np.concatenate([np.full((a.shape[0], 1), 2, np.uint8), up.reshape(a.shape[0], -1)], 1).tobytes()


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--build", default="build")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--out", default="docs")
    a = ap.parse_args(argv)
    rows, totals = [], {name: [0, 0.0] for name, _, _ in SETTINGS}
    with tempfile.TemporaryDirectory() as d:
        for style, extra in STYLES:
            png = os.path.join(d, "s.png")
            subprocess.run([os.path.join(a.build, "bin", "nprt"), "render", "--mesh", "horse", "--view", "90,10",
                            "--width", "1920", "--height", "1080", "--style", style.split()[0], *extra, "--out", png],
                           check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            data = filtered_rows(png)
            cells = [style]
            for name, level, strategy in SETTINGS:
                best, size = float("inf"), 0
                for _ in range(a.repeats):
                    t = time.perf_counter()
                    c = zlib.compressobj(level, zlib.DEFLATED, -15, 8, strategy)
                    size = len(c.compress(data) + c.flush())
                    best = min(best, time.perf_counter() - t)
                totals[name][0] += size
                totals[name][1] += best
                cells.append(f"{size // 1024} KiB, {1000 * best:.1f} ms")
            rows.append(cells)
    rows.append(["all"] + [f"{s // 1024} KiB, {1000 * t:.1f} ms" for s, t in totals.values()])
    base = totals["level 4"]
    lines = [f"# PNG deflate settings: size and speed\n",
             f"Measured by `bench/png_deflate.py` on {machine()}: the horse at 1920x1080 in every style, rows "
             f"filtered Up, zlib {zlib.ZLIB_RUNTIME_VERSION} on one thread, best of {a.repeats}.\n",
             "| style | " + " | ".join(name for name, _, _ in SETTINGS) + " |",
             "|---" * (len(SETTINGS) + 1) + "|"]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    lines.append("\nAgainst level 4, all styles: " + ", ".join(
        f"{name} {totals[name][0] / base[0]:.2f}x the bytes at {base[1] / totals[name][1]:.2f}x the speed"
        for name, _, _ in SETTINGS[1:]) + ".")
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "png-deflate.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
