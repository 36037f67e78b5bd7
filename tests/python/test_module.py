"""`import nprt` against the command line it wraps: the same bits, the same checks and messages.

Run by ctest (label python) as /usr/bin/python3 -m pytest, with PYTHONPATH naming the build's
python/ folder and NPRT the executable; Debian's python3-pytest, numpy and PIL."""

import json
import os
import subprocess
import sys
import threading

import numpy as np
import pytest
from PIL import Image

import nprt

NPRT = os.environ.get("NPRT") or nprt._nprt.executable()


def cli(*args, check=True):
    r = subprocess.run([NPRT, *args], capture_output=True, text=True)
    if check and r.returncode != 0:
        raise AssertionError("nprt %s: exit %d: %s" % (" ".join(args), r.returncode, r.stderr))
    return r


def png(path):
    return np.asarray(Image.open(path).convert("RGBA"))


@pytest.fixture(scope="module")
def horse():
    return nprt.read_mesh("horse")


def test_read_mesh_gives_the_files_numbers_exactly(tmp_path):
    off = tmp_path / "q.off"
    off.write_text("OFF\n5 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.1 0.2 0.30000001\n4 0 1 2 3\n3 0 1 1\n")
    V, F = nprt.read_mesh(off)
    assert V.dtype == np.float32 and V.shape == (5, 3) and V.flags.c_contiguous
    assert F.dtype == np.int32 and F.shape == (2, 3)
    assert V[4].tolist() == [np.float32(0.1), np.float32(0.2), np.float32(0.30000001)]
    assert F.tolist() == [[0, 1, 2], [0, 2, 3]]  # the quad as a fan; the repeated-index triangle dropped


def test_mesh_info_is_info_json(horse, tmp_path):
    for name in ("horse", "data/models/fandisk.off"):
        V, F = nprt.read_mesh(name) if name != "horse" else horse
        want = json.loads(cli("info", "--mesh", name, "--json").stdout)
        got = nprt.mesh_info(V, F, name=want["mesh"])
        assert got == want


@pytest.mark.parametrize("style,extra", [
    ("pencil", ["--lines", "silhouette,crease"]),
    ("three-tone", []),
    ("curvature", ["--curvature", "gaussian", "--estimator", "rusinkiewicz2004"]),
    ("primid", ["--cull", "back"]),
    ("pencil", ["--supersample", "2"]),
    ("three-tone", ["--samples", "4", "--lines", "silhouette,crease"]),
])
def test_render_is_the_cli_render_bit_for_bit(horse, tmp_path, style, extra):
    out = tmp_path / (style + ".png")
    cli("render", "--mesh", "horse", "--style", style, "--width", "160", "--height", "120", "--view", "30,10",
        *extra, "--out", str(out))
    keywords = {extra[i][2:].replace("-", "_"): extra[i + 1] for i in range(0, len(extra), 2)}
    V, F = horse
    r = nprt.render(V, F, style=style, width=160, height=120, view=(30, 10), up="z", **keywords)
    assert r["colour"].shape == (120, 160, 4) and r["colour"].dtype == np.uint8
    assert np.array_equal(r["colour"], png(out))


def test_supersampled_scene_renders_as_render_does_without_primitive_ids(horse):
    r = nprt.render(*horse, style="three-tone", width=80, height=60, view=(30, 10), up="z", supersample=3)
    scene = nprt.Scene(*horse, style="three-tone", width=40, height=30, up="z", supersample=3)
    s = scene.render(view=(30, 10), width=80, height=60)
    assert r["colour"].shape == (60, 80, 4)
    assert np.array_equal(r["colour"], s["colour"])
    assert np.all(r["primid"] == 0xFFFFFFFF)  # a resolved pixel has no one primitive
    assert r["depth"].min() < 1.0  # the nearest sample's depth


def test_render_gl_backend_is_the_cli_gl_render(horse, tmp_path):
    out = tmp_path / "gl.png"
    cli("render", "--mesh", "horse", "--style", "flat", "--backend", "gl", "--width", "96", "--height", "64",
        "--out", str(out))
    r = nprt.render(*horse, style="flat", width=96, height=64, backend="gl", up="z")
    assert np.array_equal(r["colour"], png(out))


def test_primid_and_depth_agree_with_the_primid_style(horse):
    r = nprt.render(*horse, style="primid", width=200, height=150, view=(60, 20), up="z")
    c = r["colour"].astype(np.int64)
    decoded = (c[..., 0] | (c[..., 1] << 8) | (c[..., 2] << 16)) - 1  # the style's colour is id + 1
    covered = r["primid"] != 0xFFFFFFFF
    assert covered.sum() > 1000
    assert np.array_equal(decoded[covered], r["primid"][covered].astype(np.int64))
    assert (decoded[~covered] == -1).all()
    assert r["primid"][covered].max() < len(horse[1])
    assert (r["depth"][~covered] == 1.0).all() and (r["depth"][covered] < 1.0).all()
    assert (r["depth"][covered] >= 0.0).all()


def test_any_layout_and_dtype_of_the_arrays_gives_the_same_image(horse):
    V, F = horse
    want = nprt.render(V, F, style="normals", width=64, height=48)["colour"]
    variants = [(np.asfortranarray(V), F), (V.astype(np.float64), F.astype(np.int64)),
                (V, F.astype(np.uint32)), (np.ascontiguousarray(np.hstack([V, V])[:, :3]), F[::1]),
                (V.tolist(), F.tolist())]
    for v, f in variants:
        assert np.array_equal(nprt.render(v, f, style="normals", width=64, height=48)["colour"], want)


def test_bad_arrays_are_value_errors_with_the_readers_words(tmp_path):
    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], np.float32)
    F = np.array([[0, 1, 2]])
    cases = [
        (V[:, :2], F, "V: expected an array of shape (n, 3)"),
        (V, F.astype(np.float64), "F: expected vertex indices (integers), found dtype float64"),
        (V, np.array([[0, 1, 3]]), "F[0]: expected vertex indices in [0, 2], found 3"),
        (V, np.array([[0, 1, -1]]), "F[0]: expected vertex indices in [0, 2], found -1"),
        (V, F[:0], "F: expected at least one face, found none"),
        (V, np.array([[0, 1, 1]]), "F: expected at least one non-degenerate face"),
        (np.array([[0, 0, np.nan], [1, 0, 0], [0, 1, 0]]), F, "V[0]: expected finite vertex coordinates"),
        (np.array([[0, 0, 1e-40], [1, 0, 0], [0, 1, 0]]), F, "V[0]: expected vertex coordinates that are zero or"),
        ("text", F, "V: expected an array of shape (n, 3) of vertex coordinates (float or integer), found shape ()"),
        ([["a", "b", "c"]] * 3, F, "V: expected vertex coordinates (float or integer), found dtype <U1"),
    ]
    for v, f, words in cases:
        with pytest.raises(ValueError) as e:
            nprt.render(v, f)
        assert str(e.value).startswith(words), str(e.value)
    # The CLI says the same after its file:line.
    bad = tmp_path / "nan.off"
    bad.write_text("OFF\n3 1 0\n0 0 1e39\n1 0 0\n0 1 0\n3 0 1 2\n")  # finite as a double, not as a float
    r = cli("render", "--mesh", str(bad), "--out", str(tmp_path / "x.png"), check=False)
    assert r.returncode == 1 and "expected finite vertex coordinates (single precision)" in r.stderr
    assert not (tmp_path / "x.png").exists()


def test_bad_options_are_refused_as_the_cli_refuses_them(horse, tmp_path):
    V, F = horse
    for keywords, cli_args in [
        (dict(style="pencl"), ["--style", "pencl"]),
        (dict(view=(1,)), ["--view", "1"]),
        (dict(width=0), ["--width", "0"]),
        (dict(lines="silhouete"), ["--lines", "silhouete"]),
        (dict(estimator="taubin"), ["--estimator", "taubin"]),
        # Numbers that are not finite or out of range: the same single check as the CLI's.
        (dict(fov=float("nan")), ["--fov", "nan"]),
        (dict(line_width=float("inf")), ["--line-width", "inf"]),
        (dict(paper_above=float("nan"), style="pencil"), ["--paper-above", "nan", "--style", "pencil"]),
        (dict(pose="3e38,0,0,0,0,0"), ["--pose", "3e38,0,0,0,0,0"]),
        (dict(seed=-1, style="pencil"), ["--seed", "-1", "--style", "pencil"]),
    ]:
        with pytest.raises(ValueError) as e:
            nprt.render(V, F, **keywords)
        r = cli("render", "--mesh", "horse", "--out", str(tmp_path / "x.png"), *cli_args, check=False)
        assert r.returncode == 2 and str(e.value) in r.stderr, (str(e.value), r.stderr)
    with pytest.raises(TypeError, match="did you mean 'line_width'"):
        nprt.render(V, F, line_widht=3)
    with pytest.raises(TypeError, match="unknown keyword argument 'mesh'"):
        nprt.render(V, F, mesh="horse")
    with pytest.raises(ValueError, match="backend: expected one of cpu, gl"):
        nprt.render(V, F, backend="vulkan")
    with pytest.raises(ValueError, match="expected at least one face"):
        nprt.curvature(V, F[:0])


def test_curvature_is_the_cli_csv_exactly(tmp_path):
    V, F = nprt.read_mesh("data/models/fandisk.off")
    for estimator, extra in [("taubin1995", {}), ("quadric", {"rings": 3})]:
        out = tmp_path / "k.csv"
        args = ["curvature", "--mesh", "data/models/fandisk.off", "--estimator", estimator, "--out", str(out)]
        for k, v in extra.items():
            args += ["--" + k, str(v)]
        cli(*args)
        csv = np.loadtxt(out, delimiter=",", skiprows=1)
        c = nprt.curvature(V, F, estimator=estimator, **extra)
        assert c["k1"].dtype == np.float32 and c["t1"].shape == (len(V), 3)
        assert np.array_equal(c["k1"], csv[:, 1].astype(np.float32))  # %.9g round-trips a float exactly
        assert np.array_equal(c["k2"], csv[:, 2].astype(np.float32))
        assert np.array_equal(c["t1"], csv[:, 3:6].astype(np.float32))
        assert np.array_equal(c["t2"], csv[:, 6:9].astype(np.float32))
        assert np.array_equal(c["valid"], csv[:, 9] == 1)


def test_test_surface_is_the_exact_sphere():
    V, F, exact = nprt.test_surface("sphere", 2)
    assert "sphere" in nprt.test_surface_names()
    assert np.allclose(np.linalg.norm(V, axis=1), 1.0, atol=1e-6)
    assert (exact["k1"] == 1).all() and (exact["k2"] == 1).all() and exact["umbilic"].all()
    assert np.allclose(exact["normal"], V, atol=1e-6)
    assert exact["curvature_scale"] == 1.0
    # Rusinkiewicz 2004 with Max 1999 normals is exact on a sphere up to float rounding (docs/curvature/
    # table.md: RMS 7e-6); Taubin 1995's RMS there is 0.151, as the curvature benchmark's table says.
    k = nprt.curvature(V, F, estimator="rusinkiewicz2004")
    assert k["valid"].all() and np.abs(k["k1"] - 1).max() < 1e-4 and np.abs(k["k2"] - 1).max() < 1e-4
    k = nprt.curvature(V, F)
    assert round(float(np.sqrt(np.mean((k["k1"] - 1.0) ** 2))), 3) == 0.151
    with pytest.raises(ValueError, match="did you mean 'torus'"):
        nprt.test_surface("toru", 1)


def test_compare_gives_report_json(horse, tmp_path):
    report = nprt.compare(*horse, style="flat", width=120, height=90, up="z", out=tmp_path / "cmp")
    on_disk = json.loads((tmp_path / "cmp" / "report.json").read_text())
    for key in ("pixels", "covered_cpu", "covered_gl", "mismatch_pixels", "mismatch_unexplained", "within1_share"):
        assert report[key] == on_disk[key]
    assert report["mismatch_unexplained"] == 0 and report["pixels"] == 120 * 90
    assert len(report["mismatches"]) == report["mismatches_listed"]
    cmd = cli("compare", "--mesh", "horse", "--style", "flat", "--width", "120", "--height", "90", "--out",
              str(tmp_path / "cli"))
    from_cli = json.loads(cmd.stdout)
    for key in ("covered_cpu", "covered_gl", "identical_pixels", "mismatch_pixels"):
        assert report[key] == from_cli[key]


def test_lines_gives_the_cli_figures_and_the_paths(horse, tmp_path):
    options = dict(view=(90, 10), width=400, height=300, up="z", lines="contour,suggestive,ridge", hidden="dashed")
    got = nprt.lines(*horse, out=tmp_path / "h.svg", **options)
    want = json.loads(cli("lines", "--mesh", "horse", "--view", "90,10", "--width", "400", "--height", "300",
                          "--lines", "contour,suggestive,ridge", "--hidden", "dashed", "--out",
                          str(tmp_path / "cli.svg")).stdout)
    for key in ("chains", "closed_chains", "paths", "closed_paths", "hidden_paths", "mean_path_length_px", "types"):
        assert got[key] == want[key], key
    # The same drawing, byte for byte but for the comment naming the command.
    strip = lambda p: [l for l in p.read_text().splitlines() if not l.startswith("<!--")]
    assert strip(tmp_path / "h.svg") == strip(tmp_path / "cli.svg")
    paths = got["path_list"]
    assert len(paths) == got["paths"] + got["hidden_paths"]
    assert sum(p["qi"] == 0 for p in paths) == got["paths"]
    for p in paths:
        assert p["points"].dtype == np.float32 and p["points"].shape[1] == 2 and len(p["points"]) >= 2
        assert p["type"] in ("contour", "suggestive", "ridge")
        assert (p["points"] >= -1).all() and (p["points"][:, 0] <= 401).all() and (p["points"][:, 1] <= 301).all()
    # No file without out; a bad option in the CLI's words.
    assert nprt.lines(*horse, **options)["paths"] == got["paths"]
    with pytest.raises(ValueError, match="hidden"):
        nprt.lines(*horse, hidden="maybe")


def test_lines_view_map_regions_and_checks_as_the_cli(horse, tmp_path):
    options = dict(view=(90, 10), width=320, height=240, up="z")
    got = nprt.lines(*horse, out=tmp_path / "h.svg", fill="flat", check=True, **options)
    want = json.loads(cli("lines", "--mesh", "horse", "--view", "90,10", "--width", "320", "--height", "240",
                          "--fill", "flat", "--check", "--out", str(tmp_path / "cli.svg")).stdout)
    assert got["view_map"] == want["view_map"]
    assert got["view_map"]["surface_faces"] > 0 and got["view_map"]["faces"] >= got["view_map"]["surface_faces"]
    strip = lambda p: [l for l in p.read_text().splitlines() if not l.startswith("<!--")]
    assert strip(tmp_path / "h.svg") == strip(tmp_path / "cli.svg")
    assert '<g id="regions"' in (tmp_path / "h.svg").read_text()
    assert "view_map" not in nprt.lines(*horse, check=False, **options)
    with pytest.raises(ValueError, match="check"):
        nprt.lines(*horse, check="yes")


def test_the_gil_is_released_while_rendering(horse):
    """With a switch interval of 5 s a thread that holds the GIL keeps it until it ends (the render
    below takes well under a second), so this thread's loop would not run at all while the render
    thread lives; with the GIL released in C++ it runs its full count while the render is there.
    F is int64 already, so that no numpy cast on the way in (which releases the GIL itself) lets
    this thread run: mesh_info, which keeps the GIL, gives 0 spins here."""
    V, F = horse[0], horse[1].astype(np.int64)
    inside = threading.Event()
    result = {}

    def work():
        inside.set()
        result["r"] = nprt.render(V, F, style="pencil", width=640, height=480, threads=1)

    interval = sys.getswitchinterval()
    sys.setswitchinterval(5.0)
    try:
        t = threading.Thread(target=work)
        t.start()
        inside.wait()
        spins = 0
        while t.is_alive() and spins < 1000000:
            spins += 1
        t.join()
    finally:
        sys.setswitchinterval(interval)
    assert spins == 1000000
    assert result["r"]["colour"].shape == (480, 640, 4)


def test_threads_give_the_same_image(horse):
    V, F = horse
    one = nprt.render(V, F, style="pencil", width=200, height=150, threads=1)
    two = nprt.render(V, F, style="pencil", width=200, height=150, threads=2)
    for k in ("colour", "depth", "primid"):
        assert np.array_equal(one[k], two[k])


@pytest.mark.parametrize("style,keywords", [
    ("pencil", dict(lines="silhouette,crease", line_visibility="embree")),
    ("curvature", dict(curvature="k1")),
    ("three-tone", dict(lines="contour")),
])
def test_scene_renders_are_render_bit_for_bit_at_every_view_pose_and_size(horse, style, keywords):
    V, F = horse
    scene = nprt.Scene(V, F, style=style, up="z", width=160, height=120, **keywords)
    pose = "0.2,-3,0.5,10,-5,20"
    for view, size, p in [((30, 10), (160, 120), None), ((200, -20), (97, 131), None), (None, (120, 90), pose),
                          ((30, 10), (160, 120), None)]:
        w, h = size
        got = scene.render(view=view, pose=p, width=w, height=h)
        want = nprt.render(V, F, style=style, up="z", width=w, height=h, view=view or (0, 0), pose=p, **keywords)
        for k in ("colour", "depth", "primid"):
            assert np.array_equal(got[k], want[k]), (style, view, size, p, k)


def test_scene_camera_projects_the_depth_buffer(horse):
    V, F = horse
    scene = nprt.Scene(V, F, style="flat", up="z")
    r = scene.render(view=(40, 15), width=200, height=150)
    cam = scene.camera(view=(40, 15), width=200, height=150)
    assert cam["view"].shape == (4, 4) and cam["projection"].shape == (4, 4)
    # A drawn pixel's window depth, unprojected through the matrices, lies in [near, far] in front
    # of the eye, and the linearised depth from near and far is that point's eye-space distance.
    ys, xs = np.nonzero(r["primid"] != 0xFFFFFFFF)
    y, x = ys[len(ys) // 2], xs[len(xs) // 2]
    d = float(r["depth"][y, x])
    ndc = np.array([(x + 0.5) / 200 * 2 - 1, 1 - (y + 0.5) / 150 * 2, 2 * d - 1, 1.0])
    eye = np.linalg.inv(cam["projection"]) @ ndc
    eye /= eye[3]
    n, f = cam["near"], cam["far"]
    assert n < -eye[2] < f
    assert abs(n * f / (f - d * (f - n)) - (-eye[2])) < 1e-4 * f
    with pytest.raises(ValueError, match="--width"):
        scene.render(width=0)
    with pytest.raises(TypeError, match="unexpected keyword|got an unexpected"):
        scene.render(style="pencil")


def test_sidecar_keywords_render_as_the_cli_reads_the_mesh(horse, tmp_path):
    # The horse's sidecar (data/models/horse.nprt) stands it up and gives its view.
    assert nprt.sidecar("horse") == {"up": "z", "view": (90.0, 10.0)}
    assert nprt.sidecar("camel") == {}  # no sidecar: nothing said
    out = tmp_path / "h.png"
    cli("render", "--mesh", "horse", "--style", "flat", "--width", "96", "--height", "72", "--out", str(out))
    V, F = horse
    img = nprt.render(V, F, style="flat", width=96, height=72, **nprt.sidecar("horse"))["colour"]
    assert np.array_equal(img, png(out))
    # Without a sidecar's view, the default is --view auto, the same in both.
    cli("render", "--mesh", "camel", "--style", "flat", "--width", "96", "--height", "72", "--out", str(out))
    C = nprt.read_mesh("camel")
    assert np.array_equal(nprt.render(*C, style="flat", width=96, height=72)["colour"], png(out))
