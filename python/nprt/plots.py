#!/usr/bin/python3
"""The benchmarks' plots, drawn by matplotlib from their JSON, as PNG and SVG beside it.

    python3 -m nprt.plots curvature docs/curvature/ --machine "AMD EPYC, 2 threads"
    python3 -m nprt.plots raster docs/bench.json

curvature: from DIR/results.json (nprt curvature-bench, which runs this itself): k1 error against
edge length on the regular and the jittered torus (log-log: the slope is the order of
convergence), against normal noise on the finest torus, and each estimator's speed.
raster: from nprt_bench_raster --curves --json FILE: ms per frame against triangle count and
against resolution. Log axes carry a labelled tick per decade (and at 2 and 5 where the range is
short), legends sit outside the data, axis ranges are fitted to it.

Needs only matplotlib (Debian's python3-matplotlib), not the compiled module: nprt curvature-bench
runs this file by its path."""

import argparse
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter  # noqa: E402

NOISE = {"noise 0.1%": 0.001, "noise 1%": 0.01, "noise 10%": 0.1}  # study: the families' noise / mean edge


def plain(v, _pos=None):
    """Tick labels as plain numbers: 0.002, 5, 20k, 1.5M (no offset, no exponent)."""
    if v >= 1e6:
        return "%gM" % (v / 1e6)
    if v >= 1e4:
        return "%gk" % (v / 1e3)
    return "%g" % v


def log_axis(axis, values):
    """Labelled ticks per decade; 1, 2, 5 per decade when the data span less than three decades."""
    lo, hi = min(values), max(values)
    short = hi / lo < 1e3
    axis.set_major_locator(LogLocator(base=10, subs=(1.0, 2.0, 5.0) if short else (1.0,)))
    axis.set_minor_locator(LogLocator(base=10, subs=tuple(range(2, 10))))
    axis.set_major_formatter(FuncFormatter(plain))
    axis.set_minor_formatter(NullFormatter())


def fit(values, margin=1.25):
    return min(values) / margin, max(values) * margin


def save(fig, base):
    for ext in ("png", "svg"):
        fig.savefig("%s.%s" % (base, ext), bbox_inches="tight")
    plt.close(fig)


def line_plot(series, title, xlabel, ylabel, base, legend_outside=True):
    """series: [(label, [(x, y), ...])]; points with y <= 0 (exact to rounding) are left out."""
    fig, ax = plt.subplots(figsize=(8.5, 4.8), dpi=110)
    markers = "os^Dv<>pPX*h"
    xs, ys = [], []
    for k, (label, pts) in enumerate(series):
        pts = sorted((x, y) for x, y in pts if x > 0 and y > 0)
        if not pts:
            continue
        ax.plot(*zip(*pts), marker=markers[k % len(markers)], markersize=4, label=label,
                color=plt.cm.tab10(k % 10))
        xs += [p[0] for p in pts]
        ys += [p[1] for p in pts]
    ax.set_xscale("log")
    ax.set_yscale("log")
    log_axis(ax.xaxis, xs)
    log_axis(ax.yaxis, ys)
    ax.set_xlim(*fit(xs))
    ax.set_ylim(*fit(ys, 1.6))
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=10)
    ax.grid(True, which="major", alpha=0.35)
    ax.grid(True, which="minor", alpha=0.1)
    if legend_outside:
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, frameon=False)
    else:
        ax.legend(loc="best", fontsize=8, framealpha=0.9)
    save(fig, base)


def curvature(folder, machine=""):
    with open(os.path.join(folder, "results.json")) as f:
        rows = json.load(f)
    estimators = list(dict.fromkeys(r["estimator"] for r in rows))
    torus = [r for r in rows if r["surface"] == "torus"]
    finest = max(r["level"] for r in torus)
    who = (" (%s)" % machine) if machine else ""
    for family, name in (("regular", "error_vs_edge"), ("jittered", "error_vs_edge_jittered")):
        series = [(e, [(r["mean_edge"], r["k1_rms"]) for r in torus if r["estimator"] == e and r["family"] == family])
                  for e in estimators]
        line_plot(series, "k1 RMS error / (1/r), %s torus (R = 3, r = 1), levels 0..%d" % (family, finest),
                  "mean edge length", "k1 RMS error (relative)", os.path.join(folder, name))
    series = [(e, [(NOISE[r["family"]], r["k1_rms"]) for r in torus
                   if r["estimator"] == e and r["family"] in NOISE and r["level"] == finest]) for e in estimators]
    line_plot(series, "k1 RMS error / (1/r), finest torus with noise along the normal",
              "noise / mean edge length", "k1 RMS error (relative)", os.path.join(folder, "error_vs_noise"))

    speed = [(r["estimator"], r["vertices_per_s_1"] / 1e6, r["vertices_per_s_all"] / 1e6) for r in rows
             if r["vertices_per_s_1"] > 0]
    fig, ax = plt.subplots(figsize=(8.5, 0.45 * len(speed) + 1.4), dpi=110)
    ys = range(len(speed))
    several = any(abs(s[2] - s[1]) > 0 for s in speed)
    h = 0.38 if several else 0.7
    ax.barh([y - (h / 2 if several else 0) for y in ys], [s[1] for s in speed], height=h, label="1 thread",
            color="tab:blue")
    if several:
        ax.barh([y + h / 2 for y in ys], [s[2] for s in speed], height=h, label="all threads", color="tab:orange")
    ax.set_yticks(list(ys), [s[0] for s in speed], fontsize=8)
    ax.invert_yaxis()
    ax.set_xscale("log")
    values = [s[1] for s in speed] + ([s[2] for s in speed] if several else [])
    log_axis(ax.xaxis, values)
    ax.set_xlim(min(values) / 2, max(values) * 2)
    ax.set_xlabel("million vertices per second (log scale)")
    ax.set_title("Estimator speed, finest regular torus%s" % who, fontsize=10)
    ax.grid(True, axis="x", which="major", alpha=0.35)
    if several:
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, frameon=False)
    save(fig, os.path.join(folder, "speed"))


RASTER_SERIES = [("flat", "nprt flat"), ("pencil", "nprt pencil"), ("llvmpipe_pencil", "llvmpipe pencil")]


def raster(path):
    with open(path) as f:
        b = json.load(f)
    base = os.path.join(os.path.dirname(path) or ".", "bench")
    who = "%s, %s cores, nprt %s path, %s" % (b["machine"]["cpu"], b["machine"]["cores"], b["simd"], b["peer"])
    for key, x, xlabel, title, name in [
        ("curve_triangles", lambda r: r["triangles"], "triangles (the horse, midpoint-subdivided)",
         "%s at %s, all threads\n%s" % (b["mesh"], b["size"], who), "_triangles"),
        ("curve_resolution", lambda r: r["width"] * r["height"] / 1e6, "megapixels (512x512 .. 3840x2160)",
         "%s (%s triangles), all threads\n%s" % (b["mesh"], b.get("triangles", "?"), who), "_resolution"),
    ]:
        if key not in b:
            continue
        rows = b[key]
        series = [(label, [(x(r), r[k]) for r in rows if r.get(k, 0) > 0]) for k, label in RASTER_SERIES]
        line_plot(series, title, xlabel, "ms per frame", base + name, legend_outside=False)


def main(argv=None):
    p = argparse.ArgumentParser(prog="python3 -m nprt.plots", description=__doc__.split("\n\n")[0])
    sub = p.add_subparsers(dest="what", required=True)
    c = sub.add_parser("curvature", help="the curvature benchmark's folder (results.json)")
    c.add_argument("folder")
    c.add_argument("--machine", default="", help="named in the titles")
    r = sub.add_parser("raster", help="nprt_bench_raster's JSON")
    r.add_argument("json")
    a = p.parse_args(argv)
    if a.what == "curvature":
        curvature(a.folder, a.machine)
    else:
        raster(a.json)
    return 0


if __name__ == "__main__":
    sys.exit(main())
