#!/usr/bin/python3
"""Hatching quality, the report's method against tonal art maps (issue 12), measured on renders.

    bench/hatch_metrics.py [--meshes horse,camel] [--out docs] [--quick]

For each mesh, method (--hatching report | tam) and distance (1.2 close, 3.66 the default view,
14.6 far; 800x600, side view 90,10, light 70,20, no lines, CPU backend) it renders the pencil
style, the `diffuse` debug style (p = max(n.l, 0) per pixel) and primitive ids, and measures:

- flicker: an orbit step that moves a point 0.5 units from the axis by half a pixel
  (delta = distance / focal length in pixels); the residual r = image - tone(p) (the hatching
  with the tone's own change removed) compared between the two frames at the same surface
  points (each pixel's motion from the depth buffer and both cameras; r_A read at centre - v/2,
  r_B at centre + v/2, bilinearly: strokes that stay on the surface compare equal), mean
  |r_A - r_B| divided by the same with r_B randomly permuted; "pixel change" is the same without
  motion compensation, mean |r_A - r_B| at the same pixel over
  the pixels inside the object in both (2 px in from its outline and from any occluding contour,
  a window-depth jump over 10 times the median jump), divided by the same with r_B
  randomly permuted over those pixels: 0 is a still drawing, 1 re-drawn at random.
- tone fidelity: image and tone(p) blurred (Gaussian, sigma 4 px, within the object); the least
  squares line blurred image = gain * blurred tone + bias over the pixels 6 px inside, averaged
  over seeds 1-8 (a far object's few pixels make one seed's line noisy: the range of the eight
  gains is kept too); and the mean intensity of the object for seeds 1 and 2 (their difference).
- seams: |r(p) - r(q)| over horizontally and vertically neighbouring pixel pairs of one surface
  (window depths within 1e-4), the mean over pairs of two triangles divided by the mean over
  pairs inside one triangle.
- coherence: the structure tensor of the image (central differences), summed over 17x17 pixel
  windows; (l1 - l2) / (l1 + l2) averaged over window centres 8 px inside the object where the
  TAM is single hatching (tones 0.5 .. 3 of 6 of its tone curve: p in 0.375 .. 0.6875).
- one direction: the share of those window centres whose (l1 - l2) / (l1 + l2) >= 0.5 (one
  direction three times as strong as the other).
- stroke width and core, over the same single-hatching pixels: the full width at half depth
  across the strokes at every local minimum across them (strokes(): median and 90th percentile,
  px), and the median intensity at those minima (a doubled, blurred stroke has a grey core).
- banding: the image and tone(p), both blurred (sigma 4 px, within the object), RMS apart over
  the pixels 6 px inside: wide bands and clumps of strokes.
- bare paper: the share of object pixels whose 3x3 neighbourhood holds no mark (all >= 0.97),
  over the lit pixels (p >= 0.8) and over the object, and over the object at nprt's default light
  (-30,30; the other figures use 70,20); and the object's mean intensity minus its
  mean p (how much lighter than the diffuse render the drawing is).
- speed: nprt_bench_raster's pencil and pencil-tam frame times (horse, 1920x1080, 2 threads).

tone(p), the tone the shading asks for: for tam 1 - span clamp((0.75 - p) / 0.75, 0, 1) (the
map's tone targets through the default tone curve, --paper-above 0.75; span 1 minus the darkest
tone's target, as `nprt tam` gives it); for the report, its 3D texture's mean at r = p (layer k darker than the lightest holds
min(512, 16 k (k + 1)) of 512 rows, LINEAR in r between layer centres, CLAMP_TO_EDGE).
Writes OUT/hatching.json, OUT/hatching.md and OUT/hatching/*.png (every render, and one
comparison image per mesh: report above, tam below, close / default / far left to right).
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np
from PIL import Image

import nprt

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from machine import machine  # noqa: E402

DISTANCES = [1.2, 3.66, 14.6]
WIDTH, HEIGHT, FOV = 800, 600, 35.0
VIEW, LIGHT = (90.0, 10.0), "70,20"
DEFAULT_LIGHT = "-30,30"  # nprt's own (--light), for the bare paper the hatching issue asks of it


def report_tone(p):
    layers, size = 6, 512
    lines = np.array([min(size, 16 * k * (k + 1)) for k in range(layers)])
    intensity = 1.0 - lines[::-1] / size  # slice z: k = layers - 1 - z lines
    centres = (np.arange(layers) + 0.5) / layers
    return np.interp(p, centres, intensity)


PAPER_ABOVE = 0.75  # the default tone curve (styles.glsl tamTone, --paper-above)
PENCIL = "2B"  # the tam maps' grade (--pencil)


def tam_span():
    """1 minus the darkest tone's target of the default map, as `nprt tam` reports it (the
    pencil's grade sets it: tonal_art_map.hpp)."""
    exe = os.path.join(os.path.dirname(nprt._nprt.executable()), "nprt")
    with tempfile.TemporaryDirectory() as d:
        out = subprocess.run([exe, "tam", "--tam-size", "64", "--pencil", PENCIL, "--out", d], check=True,
                             capture_output=True, text=True)
    return 1.0 - json.loads(out.stdout)["tones"][-1]["target"]


def tam_tone(p):
    """The map's target intensity at p: tone x = clamp((a - p) / a, 0, 1) 6 (a = --paper-above),
    tone k's target 1 - (k / 6) span (tonal_art_map.hpp), linear between tones."""
    return 1.0 - TAM_SPAN * np.clip((PAPER_ABOVE - p) / PAPER_ABOVE, 0.0, 1.0)


def blur(image, mask, sigma=4.0):
    """Gaussian blur of image inside mask, normalised by the blurred mask (no bleed from outside)."""
    radius = int(3 * sigma)
    x = np.arange(-radius, radius + 1)
    k = np.exp(-x * x / (2 * sigma * sigma))
    k /= k.sum()

    def sep(a):
        a = np.apply_along_axis(lambda r: np.convolve(r, k, mode="same"), 1, a)
        return np.apply_along_axis(lambda c: np.convolve(c, k, mode="same"), 0, a)

    m = mask.astype(float)
    num, den = sep(image * m), sep(m)
    return np.where(den > 1e-6, num / np.maximum(den, 1e-6), 0.0)


def erode(mask, r):
    out = mask.copy()
    for _ in range(r):
        o = out.copy()
        o[1:, :] &= out[:-1, :]
        o[:-1, :] &= out[1:, :]
        o[:, 1:] &= out[:, :-1]
        o[:, :-1] &= out[:, 1:]
        out = o
    return out


def median_jump(depth):
    """The median window-depth difference between neighbouring pixels of the object."""
    gx, gy = np.abs(np.diff(depth, axis=1)), np.abs(np.diff(depth, axis=0))
    on = np.concatenate([gx[(depth[:, 1:] < 1) & (depth[:, :-1] < 1)], gy[(depth[1:, :] < 1) & (depth[:-1, :] < 1)]])
    return float(np.median(on)) if on.size else 1.0


def depth_edges(depth):
    """Pixels next to a depth discontinuity (an occluding contour inside the object's outline): a
    jump between neighbours over 10 times the median jump on the object."""
    e = np.zeros(depth.shape, bool)
    gx, gy = np.abs(np.diff(depth, axis=1)), np.abs(np.diff(depth, axis=0))
    jump = 10 * median_jump(depth)
    dx, dy = gx > jump, gy > jump
    e[:, 1:] |= dx
    e[:, :-1] |= dx
    e[1:, :] |= dy
    e[:-1, :] |= dy
    return e


def box(a, r):
    """Sum over (2r+1)^2 windows, by cumulative sums (zero outside)."""
    c = np.pad(a, ((r + 1, r), (r + 1, r))).cumsum(0).cumsum(1)
    n = 2 * r + 1
    return c[n:, n:] - c[:-n, n:] - c[n:, :-n] + c[:-n, :-n]


def frame_of(up):
    """(up, front, right) of shading/src/camera.cpp's frameOf."""
    if up == "z":
        return np.array([0, 0, 1.0]), np.array([0, -1.0, 0]), np.array([1.0, 0, 0])
    return np.array([0, 1.0, 0]), np.array([0, 0, 1.0]), np.array([1.0, 0, 0])


def orbit_matrix(up, azimuth, elevation, distance):
    """projection x view of camera.cpp's orbitCamera (the model is already in the unit sphere)."""
    u, f, r = frame_of(up)
    az, el = np.radians(azimuth), np.radians(elevation)
    eye = distance * (np.cos(el) * (np.cos(az) * f + np.sin(az) * r) + np.sin(el) * u)
    near, far = max(distance - 1.05, 0.01 * distance), distance + 1.05
    fwd = -eye / np.linalg.norm(eye)
    side = np.cross(fwd, u)
    side /= np.linalg.norm(side)
    upv = np.cross(side, fwd)
    view = np.eye(4)
    view[0, :3], view[1, :3], view[2, :3] = side, upv, -fwd
    view[:3, 3] = -view[:3, :3] @ eye
    t = 1 / np.tan(np.radians(FOV) / 2)
    proj = np.zeros((4, 4))
    proj[0, 0], proj[1, 1] = t / (WIDTH / HEIGHT), t
    proj[2, 2], proj[2, 3] = (far + near) / (near - far), 2 * far * near / (near - far)
    proj[3, 2] = -1
    return proj @ view


def reproject(depth_a, up, distance, az_a, az_b):
    """Window positions (x, y, z) in frame B of every pixel centre of frame A (rows top first)."""
    ys, xs = np.mgrid[0:HEIGHT, 0:WIDTH]
    ndc = np.stack([(xs + 0.5) / WIDTH * 2 - 1, 1 - (ys + 0.5) / HEIGHT * 2, depth_a * 2 - 1, np.ones_like(depth_a)])
    world = np.linalg.inv(orbit_matrix(up, az_a, VIEW[1], distance)) @ ndc.reshape(4, -1)
    clip = orbit_matrix(up, az_b, VIEW[1], distance) @ (world / world[3])
    n = clip[:3] / clip[3]
    return ((n[0] + 1) / 2 * WIDTH - 0.5).reshape(depth_a.shape), ((1 - n[1]) / 2 * HEIGHT - 0.5).reshape(
        depth_a.shape), ((n[2] + 1) / 2).reshape(depth_a.shape)


def bilinear(image, x, y):
    x0, y0 = np.clip(np.floor(x).astype(int), 0, WIDTH - 2), np.clip(np.floor(y).astype(int), 0, HEIGHT - 2)
    fx, fy = np.clip(x - x0, 0, 1), np.clip(y - y0, 0, 1)
    return ((1 - fx) * (1 - fy) * image[y0, x0] + fx * (1 - fy) * image[y0, x0 + 1] + (1 - fx) * fy * image[y0 + 1, x0]
            + fx * fy * image[y0 + 1, x0 + 1])


def render(V, F, up, method, distance, azimuth, style="pencil", seed=1, light=None):
    options = dict(up=up, distance=distance, fov=FOV, light=light or LIGHT, lines="none", seed=seed)
    if style == "pencil":
        options["hatching"] = method
        if method == "tam":
            options["pencil"] = PENCIL
    r = nprt.render(V, F, style=style, width=WIDTH, height=HEIGHT, view=(azimuth, VIEW[1]), threads=None,
                    **options)
    return r


def strokes(ia, region, jxx, jyy, jxy, step=0.25, reach=12.0):
    """Stroke width and core over `region`: at every pixel darker than 0.85 that is no lighter
    than the image 1 px either side across the strokes (the structure tensor's dominant gradient
    direction, from 17x17 windows), the full width at half depth: walking both ways across in
    quarter pixels (bilinear) to where the intensity first reaches 1 - (1 - core) / 2, linearly
    between the two samples that bracket it. Minima whose profile does not come back up to half
    depth within `reach` px either side (strokes merged into a dark tone) are left out, and
    counted. Returns (median width, 90th percentile, median core intensity, minima, left out)."""
    theta = 0.5 * np.arctan2(2 * jxy, jxx - jyy)
    cx, cy = np.cos(theta), np.sin(theta)  # across the strokes, in (column, row)
    ys, xs = np.nonzero(region & (ia < 0.85))
    ux, uy = cx[ys, xs], cy[ys, xs]
    core = ia[ys, xs]
    minimum = (core <= bilinear(ia, xs + ux, ys + uy)) & (core <= bilinear(ia, xs - ux, ys - uy))
    xs, ys, ux, uy, core = xs[minimum], ys[minimum], ux[minimum], uy[minimum], core[minimum]
    if core.size < 50:
        return None, None, None, int(core.size), 0
    half = 1.0 - (1.0 - core) / 2
    sides = []
    for sign in (1.0, -1.0):
        prev = core.copy()
        dist = np.full(core.shape, np.nan)
        for k in range(1, int(reach / step) + 1):
            t = k * step
            cur = bilinear(ia, xs + sign * t * ux, ys + sign * t * uy)
            hit = np.isnan(dist) & (cur >= half)
            frac = (half - prev) / np.maximum(cur - prev, 1e-9)
            dist[hit] = (t - step + step * np.clip(frac, 0, 1))[hit]
            prev = cur
        sides.append(dist)
    width = sides[0] + sides[1]
    ok = ~np.isnan(width)
    if ok.sum() < 50:
        return None, None, float(np.median(core)), int(core.size), int((~ok).sum())
    return (float(np.median(width[ok])), float(np.percentile(width[ok], 90)), float(np.median(core[ok])),
            int(core.size), int((~ok).sum()))


def metrics_for(V, F, up, method, distance, out_dir, name):
    tone_of = tam_tone if method == "tam" else report_tone
    focal = (HEIGHT / 2) / np.tan(np.radians(FOV / 2))
    delta = np.degrees(distance / focal)  # a point 0.5 from the axis moves 0.5 px
    a = render(V, F, up, method, distance, VIEW[0])
    b = render(V, F, up, method, distance, VIEW[0] + delta)
    da = render(V, F, up, method, distance, VIEW[0], style="diffuse")
    db = render(V, F, up, method, distance, VIEW[0] + delta, style="diffuse")
    Image.fromarray(a["colour"]).save(os.path.join(out_dir, f"{name}.png"))
    none = np.uint32(0xFFFFFFFF)
    ia, ib = a["colour"][..., 0] / 255.0, b["colour"][..., 0] / 255.0
    ta, tb = tone_of(da["colour"][..., 0] / 255.0), tone_of(db["colour"][..., 0] / 255.0)
    ma, mb = a["primid"] != none, b["primid"] != none
    ra, rb = ia - ta, ib - tb
    both = erode(ma & mb & ~depth_edges(a["depth"]) & ~depth_edges(b["depth"]), 2)
    rng = np.random.default_rng(7)
    x, y = ra[both], rb[both]
    change = float(np.mean(np.abs(x - y)) / np.mean(np.abs(x - rng.permutation(y)))) if x.size > 50 else None
    # Motion-compensated: the motion v of each pixel centre's surface point from A to B (depth
    # buffer, both cameras); r_A read at centre - v/2 and r_B at centre + v/2, both bilinearly,
    # so that both are resampled alike (a quarter pixel each) and a texture that sticks to the
    # surface compares equal; only where B's depth there agrees.
    ys, xs = np.mgrid[0:HEIGHT, 0:WIDTH]
    bx, by, bz = reproject(a["depth"], up, distance, VIEW[0], VIEW[0] + delta)
    vx, vy = bx - xs, by - ys
    ax_, ay_, bx_, by_ = xs - vx / 2, ys - vy / 2, xs + vx / 2, ys + vy / 2
    inside = both & (np.minimum(ax_, bx_) >= 0) & (np.maximum(ax_, bx_) <= WIDTH - 1) & \
        (np.minimum(ay_, by_) >= 0) & (np.maximum(ay_, by_) <= HEIGHT - 1)
    za = a["depth"] + (bz - a["depth"]) / 2  # the point's window depth halfway
    tol = 3 * median_jump(a["depth"])  # within a few pixels' worth of the surface's own slope
    seen = inside & (np.abs(bilinear(b["depth"], bx_, by_) - za) < tol) & \
        (np.abs(bilinear(a["depth"], ax_, ay_) - za) < tol)
    x, y = bilinear(ra, ax_, ay_)[seen], bilinear(rb, bx_, by_)[seen]
    flicker = float(np.mean(np.abs(x - y)) / np.mean(np.abs(x - rng.permutation(y)))) if x.size > 50 else None

    # Tone fidelity: the line's gain and bias for each of eight seeds (other strokes, other
    # offsets), their means; a small far object has few pixels, so one seed's line is noisy.
    inner = erode(ma, 6)
    bt = blur(ta, ma)
    fits, means = [], []
    for seed in range(1, 9):
        s = a if seed == 1 else render(V, F, up, method, distance, VIEW[0], seed=seed)
        i = s["colour"][..., 0] / 255.0
        means.append(float(i[s["primid"] != none].mean()))
        if inner.sum() > 50:
            fits.append(np.polyfit(bt[inner], blur(i, ma)[inner], 1))
    gain, bias = (np.mean(fits, axis=0) if fits else (float("nan"), float("nan")))
    spread = float(np.ptp([f[0] for f in fits])) if fits else float("nan")
    seed_diff = abs(means[0] - means[1])

    depth, prim = a["depth"], a["primid"]
    jumps = {"same": [], "cross": []}
    for dy, dx in ((0, 1), (1, 0)):
        p0 = (slice(0, HEIGHT - dy), slice(0, WIDTH - dx))
        p1 = (slice(dy, HEIGHT), slice(dx, WIDTH))
        ok = inner[p0] & inner[p1] & (np.abs(depth[p0] - depth[p1]) < 1e-4)
        j = np.abs(ra[p0] - ra[p1])
        same = prim[p0] == prim[p1]
        jumps["same"].append(j[ok & same])
        jumps["cross"].append(j[ok & ~same])
    same = np.concatenate(jumps["same"])
    cross = np.concatenate(jumps["cross"])
    seam = float(cross.mean() / same.mean()) if same.size >= 200 and cross.size >= 200 and same.mean() > 0 else None

    # Banding (the hatching-look issue): the image and the tone it asks for, both blurred (sigma
    # 4 px), RMS apart over the inner pixels: wide bands and clumps of strokes show here.
    banding = float(np.sqrt(np.mean((blur(ia, ma)[inner] - bt[inner]) ** 2))) if inner.sum() > 50 else None
    # Bare paper: pixels whose 3x3 neighbourhood holds no mark (every pixel >= 0.97), over the
    # object and over its lit part (p >= 0.8); and how much lighter than the diffuse term the
    # drawing is (mean intensity minus mean p over the object).
    lit = da["colour"][..., 0] / 255.0
    bare = erode((ia >= 0.97) | ~ma, 1) & ma
    paper_lit = float(bare[ma & (lit >= 0.8)].mean()) if (ma & (lit >= 0.8)).sum() > 50 else None
    paper = float(bare[ma].mean())
    lighter = float(ia[ma].mean() - lit[ma].mean())
    # The same share at nprt's default light (the hatching issue's "at the default light").
    d = render(V, F, up, method, distance, VIEW[0], light=DEFAULT_LIGHT)
    md = d["primid"] != none
    paper_default = float((erode((d["colour"][..., 0] / 255.0 >= 0.97) | ~md, 1) & md)[md].mean())

    gy, gx = np.gradient(ia)
    jxx, jyy, jxy = box(gx * gx * ma, 8), box(gy * gy * ma, 8), box(gx * gy * ma, 8)
    coh = np.sqrt((jxx - jyy) ** 2 + 4 * jxy ** 2) / np.maximum(jxx + jyy, 1e-12)
    p = da["colour"][..., 0] / 255.0
    # Single hatching: tones 0.5 .. 3 of 6 of the tam's curve.
    single = erode(ma, 8) & (p > PAPER_ABOVE * 0.5) & (p < PAPER_ABOVE * (1 - 0.5 / 6)) & (jxx + jyy > 1e-6)
    coherence = float(coh[single].mean()) if single.sum() > 50 else None
    dominant = float((coh[single] >= 0.5).mean()) if single.sum() > 50 else None
    width, width90, core, minima, merged = strokes(ia, single, jxx, jyy, jxy)
    return {
        "mesh": name.split("_")[0], "method": method, "distance": distance,
        "pixels": int(ma.sum()), "flicker": flicker, "pixel_change": change, "gain": float(gain), "bias": float(bias),
        "gain_range_over_seeds": spread,
        "seed_tone_difference": seed_diff, "seam_ratio": seam, "seam_pairs": [int(same.size), int(cross.size)],
        "coherence": coherence, "coherence_pixels": int(single.sum()), "dominant_direction": dominant,
        "stroke_width": width, "stroke_width_p90": width90, "stroke_core": core, "stroke_minima": minima,
        "stroke_minima_merged": merged,
        "banding": banding, "paper_lit": paper_lit, "paper": paper, "paper_default_light": paper_default,
        "lighter_than_diffuse": lighter,
    }


def speed():
    exe = os.path.join(os.path.dirname(nprt._nprt.executable()), "nprt_bench_raster")
    with tempfile.TemporaryDirectory() as d:
        j = os.path.join(d, "b.json")
        subprocess.run([exe, "--passes", "pencil,pencil-tam", "--no-gl", "--frames", "11", "--json", j],
                       check=True, stdout=subprocess.DEVNULL)
        with open(j) as f:
            rows = json.load(f)["results"]
    ms = {(r["pass"], r["threads"]): r["cpu_ms"] for r in rows if r.get("cull", "none") == "none"}
    return {"pencil_ms": {t: ms[("pencil", t)] for t in (1, 2)},
            "pencil_tam_ms": {t: ms[("pencil-tam", t)] for t in (1, 2)},
            "ratio": {t: ms[("pencil-tam", t)] / ms[("pencil", t)] for t in (1, 2)}}


def fmt(v, digits=2):
    return "-" if v is None or (isinstance(v, float) and np.isnan(v)) else f"{v:.{digits}f}"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--meshes", default="horse,camel")
    ap.add_argument("--out", default="docs")
    ap.add_argument("--no-speed", action="store_true", help="skip nprt_bench_raster")
    ap.add_argument("--methods", default="report,tam", help="hatching methods to measure (report,tam)")
    ap.add_argument("--pencil", default="2B", help="the tam maps' grade (nprt render --pencil)")
    a = ap.parse_args(argv)
    global TAM_SPAN, PENCIL
    PENCIL = a.pencil
    TAM_SPAN = tam_span()
    fig = os.path.join(a.out, "hatching")
    os.makedirs(fig, exist_ok=True)
    rows = []
    for mesh in a.meshes.split(","):
        V, F = nprt.read_mesh(nprt.resolve_mesh(mesh))
        up = "z" if mesh == "horse" else "y"
        for method in a.methods.split(","):
            for d in DISTANCES:
                name = f"{mesh}_{method}_{d:g}"
                print(f"hatch_metrics: {name}", file=sys.stderr, flush=True)
                rows.append(metrics_for(V, F, up, method, d, fig, name))
        if a.methods != "report,tam":
            continue
        tiles = [[Image.open(os.path.join(fig, f"{mesh}_{m}_{d:g}.png")).convert("L") for d in DISTANCES]
                 for m in ("report", "tam")]
        w, h = tiles[0][0].size
        sheet = Image.new("L", (3 * w, 2 * h), 255)
        for i, row in enumerate(tiles):
            for j, t in enumerate(row):
                sheet.paste(t, (j * w, i * h))
        sheet.resize((3 * w // 2, h)).save(os.path.join(fig, f"{mesh}_report_vs_tam.png"))
    result = {
        "machine": machine(),
        "renderer": "nprt CPU backend", "size": [WIDTH, HEIGHT], "view": VIEW, "light": LIGHT, "fov": FOV,
        "rows": rows,
    }
    if not a.no_speed:
        result["speed"] = speed()
    with open(os.path.join(a.out, "hatching.json"), "w") as f:
        json.dump(result, f, indent=1)
    lines = ["# Hatching quality: the report's method and tonal art maps", "",
             f"Measured by `bench/hatch_metrics.py` (definitions in its docstring) on {result['machine']}, "
             f"{result['renderer']}, {WIDTH}x{HEIGHT}, view {VIEW[0]:g},{VIEW[1]:g}, light {LIGHT}, no lines.", "",
             "| mesh | method | distance | flicker | pixel change | gain | bias | tone seed 1 vs 2 | seam ratio | "
             "coherence | one direction | stroke width, median / p90 px | stroke core | banding | "
             "bare paper, lit / all | bare paper, default light | lighter than diffuse |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['mesh']} | {r['method']} | {r['distance']:g} | {fmt(r['flicker'])} | "
                     f"{fmt(r['pixel_change'])} | {fmt(r['gain'])} | "
                     f"{fmt(r['bias'], 3)} | {fmt(r['seed_tone_difference'], 3)} | {fmt(r['seam_ratio'])} | "
                     f"{fmt(r['coherence'])} | {fmt(r['dominant_direction'])} | {fmt(r['stroke_width'], 1)} / "
                     f"{fmt(r['stroke_width_p90'], 1)} | {fmt(r['stroke_core'])} | {fmt(r['banding'], 3)} | {fmt(r['paper_lit'])} / {fmt(r['paper'])} | "
                     f"{fmt(r['paper_default_light'])} | "
                     f"{fmt(r['lighter_than_diffuse'])} |")
    if "speed" in result:
        s = result["speed"]
        lines += ["", "Frame time (horse, 1920x1080, nprt_bench_raster, median of 11): report "
                  f"{s['pencil_ms'][1]:.1f} / {s['pencil_ms'][2]:.1f} ms, tam {s['pencil_tam_ms'][1]:.1f} / "
                  f"{s['pencil_tam_ms'][2]:.1f} ms (1 / 2 threads): tam / report = {s['ratio'][1]:.2f} / "
                  f"{s['ratio'][2]:.2f}."]
    with open(os.path.join(a.out, "hatching.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
