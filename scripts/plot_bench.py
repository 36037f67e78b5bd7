#!/usr/bin/python3
"""The raster benchmark's curves from its JSON (nprt_bench_raster --curves --json FILE):
ms per frame against triangle count and against resolution, for the CPU backend's flat and
pencil passes and llvmpipe's pencil, on log axes, as PNG and SVG beside the JSON.

    scripts/plot_bench.py docs/bench.json      # -> docs/bench_triangles.{png,svg}, docs/bench_resolution.{png,svg}

Debian's python3 and python3-matplotlib (scripts/setup installs them)."""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter  # noqa: E402

SERIES = [("flat", "nprt flat", "tab:blue", "o"), ("pencil", "nprt pencil", "tab:orange", "s"),
          ("llvmpipe_pencil", "llvmpipe pencil", "tab:gray", "^")]


def plain(v, _pos=None):
    """Tick labels as plain numbers: 0.2, 5, 1.5M (no offset, no exponent)."""
    if v >= 1e6:
        return "%gM" % (v / 1e6)
    if v >= 1e3:
        return "%gk" % (v / 1e3)
    return "%g" % v


def plot(rows, x, xlabel, title, out):
    fig, ax = plt.subplots(figsize=(7, 4.5), dpi=120)
    xs = [x(r) for r in rows]
    for key, label, colour, marker in SERIES:
        pts = [(xv, r[key]) for xv, r in zip(xs, rows) if r.get(key, 0) > 0]
        if pts:
            ax.plot(*zip(*pts), marker=marker, color=colour, label=label)
    ax.set_xscale("log")
    ax.set_yscale("log")
    for axis in (ax.xaxis, ax.yaxis):
        axis.set_major_locator(LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
        axis.set_major_formatter(FuncFormatter(plain))
        axis.set_minor_formatter(NullFormatter())
    ax.set_xlim(min(xs) / 1.3, max(xs) * 1.3)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("ms per frame")
    ax.set_title(title, fontsize=10)
    ax.grid(True, which="major", alpha=0.3)
    ax.legend(loc="best", frameon=True, framealpha=0.9)
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(f"{out}.{ext}")
    plt.close(fig)


def main(path):
    with open(path) as f:
        b = json.load(f)
    base = os.path.join(os.path.dirname(path) or ".", "bench")
    who = f"{b['machine']['cpu']}, {b['machine']['cores']} cores, nprt {b['simd']} path, {b['peer']}"
    if "curve_triangles" in b:
        plot(b["curve_triangles"], lambda r: r["triangles"], "triangles (the horse, midpoint-subdivided)",
             f"{b['mesh']} at {b['size']}, all threads\n{who}", base + "_triangles")
    if "curve_resolution" in b:
        plot(b["curve_resolution"], lambda r: r["width"] * r["height"] / 1e6, "megapixels (512x512 .. 3840x2160)",
             f"{b['mesh']} ({b['triangles']} triangles), all threads\n{who}", base + "_resolution")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "docs/bench.json")
