#!/usr/bin/python3
"""The default view, measured: for each shared mesh (its up axis from its sidecar in data/models),
how much of the image the model covers from each azimuth (every 15 degrees) at elevations 0, 10,
20 and 30 (a depth-only render at 160x120, occlusion included), against what `--view auto`
chooses (elevation 10, the azimuth that covers the most: shading/scene.hpp's chooseView) and the
old default, view 0,0. A view that covers more shows more of the model: the horse and the camel
from behind cover half of what they cover from the side. Writes OUT/view-study.md,
OUT/view-study.json and OUT/images/view-study.png (three-tone at 0,0 above, auto below).

    PYTHONPATH=build/python /usr/bin/python3 bench/view_study.py --out docs
"""

import argparse
import json
import os
import sys

import numpy as np
from PIL import Image

import nprt

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from machine import machine  # noqa: E402

MESHES = ["horse", "camel", "bunny", "elephant-with-holes", "fandisk", "eight", "mesh_with_border", "torus_quad"]
ELEVATIONS = [0, 10, 20, 30]
AZIMUTHS = list(range(0, 360, 15))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default="docs")
    args = ap.parse_args(argv)
    rows, tiles = [], []
    for name in MESHES:
        V, F = nprt.read_mesh(nprt.resolve_mesh(name))
        up = nprt.sidecar(name).get("up", "y")
        scene = nprt.Scene(V, F, style="depth", width=160, height=120, lines="none", up=up)
        cover = {(az, el): int((scene.render(view=(az, el))["depth"] < 1).sum()) for el in ELEVATIONS for az in AZIMUTHS}
        most = max(cover.values())
        at10 = {az: cover[(az, 10)] for az in AZIMUTHS}
        auto = max(AZIMUTHS, key=lambda az: (at10[az], -az))
        # What nprt's own --view auto chose: the same image as this azimuth's at elevation 10.
        chosen = nprt.render(V, F, style="depth", width=160, height=120, lines="none", up=up, view="auto")["depth"]
        agrees = bool(np.array_equal(chosen, scene.render(view=(auto, 10))["depth"]))
        rows.append(dict(mesh=name, up=up, auto_azimuth=auto, agrees_with_nprt=agrees,
                         cover_0_0=cover[(0, 0)] / most, cover_auto=cover[(auto, 10)] / most,
                         best_any=max(cover, key=cover.get), worst_at_10=min(at10.values()) / most))
        pair = [nprt.render(V, F, style="three-tone", width=320, height=240, up=up, view=v)["colour"]
                for v in ((0, 0), (auto, 10))]
        tiles.append(pair)
        print(f"{name}: auto {auto},10 covers {cover[(auto, 10)] / most:.2f} of the most, 0,0 {cover[(0, 0)] / most:.2f}",
              file=sys.stderr)
    os.makedirs(os.path.join(args.out, "images"), exist_ok=True)
    sheet = np.concatenate([np.concatenate([t[k] for t in tiles], axis=1) for k in range(2)], axis=0)
    Image.fromarray(sheet).convert("RGB").save(os.path.join(args.out, "images", "view-study.png"))
    with open(os.path.join(args.out, "view-study.json"), "w") as f:
        json.dump(dict(machine=machine(), renderer="nprt CPU backend", rows=rows), f, indent=1)
    lines = [
        "# The default view",
        "",
        f"Measured by `bench/view_study.py` on {machine()}, nprt CPU backend: the share of the image (160x120, "
        "depth style, no lines) the model covers, over the most it covers from any of the azimuths 0, 15, ... 345 "
        "at elevations 0, 10, 20, 30. `--view auto` (the default where a mesh's sidecar gives no view) takes "
        "elevation 10 and the azimuth that covers the most there.",
        "",
        "| mesh | up | auto view | covers, auto | covers, view 0,0 | least at elevation 10 | most of all at | nprt agrees |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(f"| {r['mesh']} | {r['up']} | {r['auto_azimuth']},10 | {r['cover_auto']:.2f} | {r['cover_0_0']:.2f} "
                     f"| {r['worst_at_10']:.2f} | {r['best_any'][0]},{r['best_any'][1]} | {'yes' if r['agrees_with_nprt'] else 'no'} |")
    lines += ["", "Coverage sees how much of the model shows, not what: on the animals, the eight and the open patch "
              "the auto view is the side (from behind, 0,0 showed half as much); the fandisk's auto view covers a "
              "little more than 0,0 and shows fewer of its creases. A mesh whose best view is known says it in its "
              "sidecar (`view = AZ,EL`, as data/models/horse.nprt does with the report's 90,10).",
              "", "Three-tone at view 0,0 (top) and the auto view (bottom), " + ", ".join(MESHES) + ":", "",
              "![view 0,0 and auto](images/view-study.png)", ""]
    with open(os.path.join(args.out, "view-study.md"), "w") as f:
        f.write("\n".join(lines))


if __name__ == "__main__":
    main()
