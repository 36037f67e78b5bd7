#!/usr/bin/python3
"""What a user waits for: whole commands timed from outside (the latency issue).

    bench/latency.py [--build build] [--repeats 9] [--out docs]

Each command is run `--repeats` times as a new process (exec to exit, wall clock, the median and
the spread), beside a C "hello world" compiled here and timed the same way in the same run, and
run once more under LD_DEBUG=libs to count the shared libraries it loads (OpenImageIO's among
them or not). Renders are of the horse, 2 threads, to PNG in a temporary folder, each with
--no-cache (every preprocessing product computed) and with a warm cache (core/cache.hpp: the
products of an earlier run read back). Writes
OUT/latency.json and OUT/latency.md; run on an otherwise idle machine.
"""

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from machine import machine  # noqa: E402

HORSE = "../shared/meshes/horse.off"


def timed(cmd, repeats, env=None):
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env, check=True)
        times.append(time.perf_counter() - t)
    return 1000 * statistics.median(times), 1000 * min(times), 1000 * max(times)


def libraries(cmd, env=None):
    """The shared objects the dynamic loader opened (LD_DEBUG=libs, 'calling init' lines): nprt's
    program, which bin/nprt (static, app/launcher.cpp) executes."""
    e = dict(env or os.environ, LD_DEBUG="libs")
    r = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=e, text=True, errors="replace")
    inits = [line.split("calling init:")[1].strip() for line in r.stderr.splitlines() if "calling init:" in line]
    return len(inits), any("libOpenImageIO" in x for x in inits)


TOP = ("read", "scene", "embree line visibility", "render", "encode", "write")


def stages(cmd, env=None):
    """The command's stage totals (NPRT_STAGES=1: core/stages.hpp), ms; {} for other programs."""
    e = dict(env or os.environ, NPRT_STAGES="1")
    r = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=e, text=True, errors="replace")
    for line in r.stderr.splitlines():
        if line.startswith("nprt: stages "):
            return json.loads(line[len("nprt: stages "):])
    return {}


def breakdown(st, total):
    """'read 28 · scene 585 (hatching 339 ...) · ... · other 40': the top-level stages, the
    scene's parts that took time, and the rest of the wall time (exec, loading, exit)."""
    if not st:
        return "-"
    parts = []
    for name in TOP:
        if name not in st:
            continue
        text = f"{name} {st[name]:.0f}"
        if name == "scene":
            inner = [f"{k[len('scene: '):]} {v:.0f}" for k, v in st.items() if k.startswith("scene: ") and v >= 1]
            if inner:
                text += " (" + ", ".join(inner) + ")"
        parts.append(text)
    parts.append(f"other {max(total - sum(st.get(n, 0) for n in TOP), 0):.0f}")
    return " · ".join(parts)


def plot(rows, machine, path):
    """Each nprt render's wall time as stacked bars of its stages (the rest: exec, loading, exit)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    # A sweep's frames are encoded on several threads at once: its stages add up to more than its
    # wall time, so it is in the table only.
    shown = [r for r in rows if r["stages_ms"] and "--views" not in r["command"]]
    colours = dict(zip(TOP + ("other",), plt.get_cmap("tab10").colors))
    fig, ax = plt.subplots(figsize=(10, 0.42 * len(shown) + 1.6))
    for i, r in enumerate(shown):
        left = 0.0
        st = r["stages_ms"]
        for name in TOP + ("other",):
            w = st.get(name, 0.0) if name != "other" else max(r["median_ms"] - sum(st.get(n, 0) for n in TOP), 0)
            if w <= 0:
                continue
            ax.barh(i, w, left=left, color=colours[name], label=name if i == 0 or name not in
                    ax.get_legend_handles_labels()[1] else None)
            left += w
    ax.set_yticks(range(len(shown)), [r["command"] for r in shown], fontsize=8)
    ax.invert_yaxis()
    ax.set_xlabel("wall ms (stages from one more run, NPRT_STAGES=1)")
    ax.set_title(f"nprt commands, exec to exit: {machine}", fontsize=10)
    ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def batch_rate(nprt, d, repeats, threads="1", kind="48"):
    """jobs/s of `nprt --threads T batch`, a fresh output folder each run, the cache warm: "48"
    is tests/python/test_batch.py's manifest (4 meshes x 3 styles x 4 views, 160x120), "20" the
    latency issue's 20 default-pencil views of the horse at 640x480."""
    lines = []
    if kind == "48":
        jobs = [(mesh, style, view, "160", "120") for mesh in ("horse", "camel", "data/models/fandisk.off", "bunny")
                for style in ("three-tone", "pencil", "normals") for view in ("0,0", "90,10", "200,-20", "300,40")]
    else:
        jobs = [("horse", "pencil", f"{18 * k},10", "640", "480") for k in range(20)]
    for mesh, style, view, w, h in jobs:
        i = f"{os.path.basename(mesh).split('.')[0]}-{style}-{view.replace(',', '_')}"
        lines.append(json.dumps({"id": i, "args": ["render", "--mesh", mesh, "--style", style, "--view", view,
                                                   "--width", w, "--height", h, "--out", i + ".png"]}))
    manifest = os.path.join(d, f"jobs{kind}.jsonl")
    with open(manifest, "w") as f:
        f.write("\n".join(lines) + "\n")
    times = []
    for k in range(repeats + 1):  # the first fills the cache
        out = os.path.join(d, f"batch{kind}-{k}")
        t = time.perf_counter()
        subprocess.run([nprt, "--threads", threads, "batch", "--manifest", manifest, "--out", out],
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True)
        times.append(time.perf_counter() - t)
    return len(lines) / statistics.median(times[1:])


GLFW_FLOOR = r"""#include <GLFW/glfw3.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
static double ms(void) { struct timespec t; clock_gettime(CLOCK_MONOTONIC, &t); return t.tv_sec * 1e3 + t.tv_nsec / 1e6; }
int main(int argc, char** argv) {
  double t0 = ms();
  if (!glfwInit()) return 1;
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4); glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE); glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, 1);
  GLFWwindow* w = glfwCreateWindow(atoi(argv[1]), atoi(argv[2]), "floor", 0, 0);
  if (!w) return 1;
  glfwMakeContextCurrent(w);
  glfwSwapBuffers(w);
  printf("first frame: %.3f ms\n", ms() - t0);
  glfwTerminate();
  return 0;
}
"""


def viewer_first_frames(nprt, d, repeats, cache):
    """The viewer's first frame under an Xvfb started here (llvmpipe through GLX), as it prints it
    ("first frame: T ms after the viewer started"), for three-tone and pencil, the cache warm;
    beside it the floor: a C program that only opens a GLFW window with a 4.5 core context of the
    same size and swaps once, timed the same way in-process. {} without Xvfb or GLFW's headers."""
    floor = os.path.join(d, "glfw_floor")
    with open(floor + ".c", "w") as f:
        f.write(GLFW_FLOOR)
    if not shutil.which("Xvfb") or subprocess.run(["cc", "-O2", floor + ".c", "-o", floor, "-lglfw"],
                                                   capture_output=True).returncode != 0:
        return {}
    r, w = os.pipe()
    xvfb = subprocess.Popen(["Xvfb", "-displayfd", str(w), "-screen", "0", "1920x1200x24", "-nolisten", "tcp"],
                            pass_fds=[w], stderr=subprocess.DEVNULL)
    os.close(w)
    with os.fdopen(r) as f:
        env = dict(os.environ, DISPLAY=":" + f.readline().strip())
    quit_script = os.path.join(d, "quit.txt")
    with open(quit_script, "w") as f:
        f.write("0.05 quit\n")

    def first_frame(cmd):
        times = []
        for _ in range(repeats + 1):  # the first fills the cache
            out = subprocess.run(cmd, capture_output=True, text=True, env=env).stdout
            times += [float(line.split()[2]) for line in out.splitlines() if line.startswith("first frame:")]
        return statistics.median(times[1:]) if len(times) > 1 else float("nan")

    try:
        size = ["1280", "720"]
        view = [nprt, "--cache", cache, "--threads", "2", "view", "--mesh", HORSE, "--width", size[0], "--height",
                size[1], "--replay", quit_script]
        return {"size": "x".join(size), "glfw_floor_ms": first_frame([floor] + size),
                "three_tone_ms": first_frame(view + ["--style", "three-tone"]),
                "pencil_ms": first_frame(view + ["--style", "pencil"])}
    finally:
        xvfb.terminate()
        xvfb.wait(timeout=10)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--build", default="build")
    ap.add_argument("--repeats", type=int, default=9)
    ap.add_argument("--out", default="docs")
    a = ap.parse_args(argv)
    nprt = os.path.join(a.build, "bin", "nprt")
    with tempfile.TemporaryDirectory() as d:
        hello = os.path.join(d, "hello")
        with open(hello + ".c", "w") as f:
            f.write('#include <stdio.h>\nint main(void) { puts("hello"); return 0; }\n')
        subprocess.run(["cc", "-O2", hello + ".c", "-o", hello], check=True)
        py_env = dict(os.environ, PYTHONPATH=os.path.join(a.build, "python"))
        cache = os.path.join(d, "cache")
        cold = [nprt, "--no-cache", "--threads", "2", "render", "--mesh", HORSE, "--view", "90,10"]
        warm = [nprt, "--cache", cache, "--threads", "2", "render", "--mesh", HORSE, "--view", "90,10"]
        hd = ["--width", "1920", "--height", "1080"]
        sq = ["--width", "512", "--height", "512"]
        out = lambda name: ["--out", os.path.join(d, name)]  # noqa: E731
        scene36 = ("import nprt; V, F = nprt.read_mesh('horse'); s = nprt.Scene(V, F, style='pencil', up='z', "
                   "width=640, height=480); [s.render(view=(a, 10)) for a in range(0, 360, 10)]")
        cases = [("C hello world", [hello], None),
                 ("nprt --version", [nprt, "--version"], None),
                 ("nprt --help", [nprt, "--help"], None),
                 ("nprt info --mesh horse", [nprt, "info", "--mesh", HORSE], None)]
        for style, args in (("three-tone", ["--style", "three-tone"]),
                            ("pencil (report)", ["--style", "pencil", "--hatching", "report"]),
                            ("pencil (default)", ["--style", "pencil"])):
            for size, dims in (("512x512", sq), ("1920x1080", hd)):
                cases.append((f"render {style} {size}, no cache", cold + args + dims + out("a.png"), None))
                cases.append((f"render {style} {size}, warm cache", warm + args + dims + out("b.png"), None))
        cases += [
            ("render three-tone 512x512 to EXR", cold + ["--style", "three-tone"] + sq + out("e.exr"), None),
            ("render pencil 640x480 --views 0:360:10,10 (36 frames)",
             warm + ["--style", "pencil", "--width", "640", "--height", "480", "--views", "0:360:10,10"] +
             out("t/f.png"), None),
            ("python3 -c 'pass'", ["/usr/bin/python3", "-c", "pass"], None),
            ("python3 -c 'import nprt'", ["/usr/bin/python3", "-c", "import nprt"], py_env),
            ("python3: nprt.Scene, 36 pencil frames 640x480", ["/usr/bin/python3", "-c", scene36],
             dict(py_env, NPRT_CACHE_DIR=cache)),
        ]
        print("latency: batch", file=sys.stderr, flush=True)
        rate = batch_rate(nprt, d, 3)
        rate20 = batch_rate(nprt, d, 3, threads="2", kind="20")
        print("latency: turntable", file=sys.stderr, flush=True)
        turntable, _, _ = timed(warm + ["--style", "three-tone"] + hd + ["--turntable", "360"] + out("tt/f.png"), 3)
        print("latency: viewer", file=sys.stderr, flush=True)
        viewer = viewer_first_frames(nprt, d, a.repeats, cache)
        rows = []
        for name, cmd, env in cases:
            print(f"latency: {name}", file=sys.stderr, flush=True)
            med, lo, hi = timed(cmd, a.repeats, env)
            n, oiio = libraries(cmd, env)
            st = stages(cmd, env) if cmd[0] == nprt else {}
            rows.append({"command": name, "argv": cmd, "median_ms": med, "min_ms": lo, "max_ms": hi,
                         "libraries": n, "openimageio": oiio, "stages_ms": st})
    hello_ms = rows[0]["median_ms"]
    result = {"machine": machine(), "repeats": a.repeats, "rows": rows,
              "batch_jobs_per_s": rate, "batch20_pencil_640x480_jobs_per_s": rate20,
              "turntable360_three_tone_1080p_ms": turntable, "viewer_first_frame": viewer}
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "latency.json"), "w") as f:
        json.dump(result, f, indent=1)
    lines = ["# Latency: whole commands, exec to exit", "",
             f"Measured by `bench/latency.py` on {result['machine']}, median of {a.repeats} runs (min - max), "
             "CPU backend, horse, 2 threads, PNG unless named.", "",
             "| command | wall ms | min - max | / hello | shared libraries | OpenImageIO | stages, ms (one more run) |",
             "|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['command']} | {r['median_ms']:.1f} | {r['min_ms']:.1f} - {r['max_ms']:.1f} | "
                     f"{r['median_ms'] / hello_ms:.1f} | {r['libraries']} | {'yes' if r['openimageio'] else 'no'} | "
                     f"{breakdown(r['stages_ms'], r['median_ms'])} |")
    lines += ["", f"`nprt --threads 1 batch`, 48 jobs (4 meshes x 3 styles x 4 views, 160x120; in the batch's worker, "
              f"the cache warm), median of 3: {rate:.1f} jobs/s; `nprt --threads 2 batch`, 20 "
              f"default-pencil views of the horse at 640x480: {rate20:.1f} jobs/s. A 360-view turntable of the horse "
              f"at 1920x1080 in three-tone (`render --turntable 360`, one process, the cache warm, the PNGs "
              f"written), median of 3: {turntable / 1000:.2f} s.", ""]
    if viewer:
        lines += [f"`nprt view` under Xvfb (llvmpipe through GLX), the horse at {viewer['size']}, the cache warm, "
                  f"median of {a.repeats}, from the viewer's start to its first frame shown: three-tone "
                  f"{viewer['three_tone_ms']:.0f} ms, pencil {viewer['pencil_ms']:.0f} ms; a C program that only "
                  f"opens a GLFW window with a 4.5 core context of that size and swaps once: "
                  f"{viewer['glfw_floor_ms']:.0f} ms, timed the same way.", ""]
    lines += ["![where the time goes](latency.png)"]
    with open(os.path.join(a.out, "latency.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    plot(rows, result["machine"], os.path.join(a.out, "latency.png"))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
