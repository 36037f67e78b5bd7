"""nprt from Python: meshes as numpy arrays, renders, curvature, backend comparisons, test surfaces.

Every function calls the command line's own C++ code (the extension ``nprt._nprt``), so a render
here and ``nprt render`` with the same options give the same bits. Scene options are the command
line's, as keywords (``--line-width 3`` is ``line_width=3``; ``--view 30,10`` is ``view=(30, 10)``,
``view="auto"``, the default, the view ``nprt render --view auto`` chooses),
checked by the same parser with the same messages. Bad arrays or values raise ValueError; an
unknown keyword raises TypeError naming the nearest known one. The GIL is released while
estimating and rendering, so Python threads overlap.

    import nprt
    V, F = nprt.read_mesh("horse")                 # a path, or a name looked up as --mesh does
    img = nprt.render(V, F, style="pencil", width=800, height=600, view=(30, 10), up="z")
    img["colour"]                                  # uint8 (h, w, 4), top row first, as PIL reads the PNG
"""

import sys as _sys

try:
    import numpy as _np  # noqa: F401  (the extension's arrays are numpy arrays)
except ImportError as _e:  # pragma: no cover - depends on the interpreter
    raise ImportError(
        "nprt needs numpy, which this python3 (" + _sys.executable + ") lacks: run Debian's /usr/bin/python3 "
        "(apt-get install python3-numpy), the interpreter nprt's module is built for") from _e
try:
    from . import _nprt
except ImportError as _e:  # pragma: no cover
    raise ImportError(
        "nprt's extension did not load in " + _sys.executable + " (" + str(_e) + "): it is built for Debian's "
        "/usr/bin/python3 by scripts/setup") from _e

__all__ = ["read_mesh", "sidecar", "mesh_info", "render", "Scene", "curvature", "compare", "test_surface", "test_surface_names",
           "run_job", "read_manifest"]


def read_mesh(path):
    """(V float32 [n, 3], F int32 [m, 3]) of a mesh file (.off .obj .ply .stl), or of a name such as
    "horse" looked up in NPRT_MODEL_PATH as ``--mesh`` does. The file's own up axis (its sidecar) is not
    applied: pass ``up=`` to render as ``nprt render`` would (the horse's is "z")."""
    return _nprt.read_mesh(str(path))


def resolve_mesh(path):
    """The file ``--mesh path`` would read."""
    return _nprt.resolve_mesh(str(path))


def sidecar(path):
    """What the mesh's sidecar (NAME.nprt, as ``nprt render`` finds it) says, as scene keywords:
    ``up``, ``rotate``, ``view`` where it gives them (``render(V, F, **nprt.sidecar(name))`` renders
    as ``nprt render --mesh name`` does); {} without one."""
    return _nprt.sidecar(str(path))


def mesh_info(V, F, name=None):
    """The dict ``nprt info --json`` prints for a file holding V and F ("mesh" is `name`, else None)."""
    return _nprt.mesh_info(V, F, "" if name is None else str(name))


def render(V, F, style="normals", width=800, height=600, view="auto", backend="cpu", threads=None, legend=True,
           **options):
    """Renders V, F as ``nprt render`` does, returning a dict of arrays, rows top first:
    ``colour`` uint8 [h, w, 4] (RGBA, as PIL reads the PNG), ``depth`` float32 [h, w] (window depth,
    1 where nothing was drawn), ``primid`` uint32 [h, w] (the face index, 0xFFFFFFFF where nothing).

    `options`: every scene option of ``nprt render --help`` as a keyword (up, light, lines, cull, fov,
    distance, pose, line_width, line_width_scale, crease_angle, line_visibility, hatch_scale, seed, hatching,
    directions, tam_size, paper_above, pencil, paper, estimator, normals,
    rings, degree, curvature, curvature_range, supersample: the colour resolved, the depth the
    nearest sample's, no primitive ids; samples=4: multisampled as GL, the depth and primitive ids
    sample 0's). `backend` "cpu" or "gl"; `threads` None: all cores;
    `legend` False: the curvature style without its colour bar (``--no-legend``)."""
    options.update(style=style, width=width, height=height, view=view)
    return _nprt.render(V, F, options, backend, bool(legend), int(threads or 0))


class Scene:
    """V, F made into a scene once, for many renders: every preprocessing product (normals,
    curvature, directions, hatch coordinates, the tonal art map, lines, Embree's BVH) is kept, and
    each render only sets the size and the camera, so a turntable costs its frames alone. A render
    gives the bits ``render(V, F, ...)`` gives with the same options.

        scene = nprt.Scene(V, F, style="pencil", up="z", width=640, height=480)
        frames = [scene.render(view=(az, 10))["colour"] for az in range(0, 360, 10)]
        cam = scene.camera(view=(30, 10))      # view and projection matrices, near, far, eye

    `options`: the scene options of ``render``; the view, pose, width and height given to
    ``render`` or ``camera`` replace the scene's for that call (None: the scene's)."""

    def __init__(self, V, F, style="normals", width=800, height=600, view="auto", **options):
        options.update(style=style, width=width, height=height, view=view)
        self._scene = _nprt.Scene(V, F, options)

    def render(self, view=None, pose=None, width=None, height=None, backend="cpu", threads=None, legend=True):
        """The dict of arrays ``render`` returns, for this view (``(az, el)``), or free camera
        (``pose``, as ``nprt view`` prints it), at this size."""
        return self._scene.render(dict(view=view, pose=pose, width=width, height=height), backend, bool(legend),
                                  int(threads or 0))

    def camera(self, view=None, pose=None, width=None, height=None):
        """The camera of that render: ``view`` and ``projection`` float32 [4, 4] (rows as written on
        paper: clip = projection @ view @ [x, y, z, 1] for the normalised model), ``near`` and ``far``
        (to linearise the depth: z_eye = near far / (far - d (far - near)) for window depth d, GL's
        default depth range) and ``eye``."""
        return self._scene.camera(dict(view=view, pose=pose, width=width, height=height))


def curvature(V, F, estimator="taubin1995", normals="auto", rings=2, degree=2):
    """Principal curvature per vertex, as ``nprt curvature`` computes it: a dict of numpy arrays
    k1, k2 (float32 [n], k1 >= k2), t1, t2 (float32 [n, 3], their directions), normal (float32 [n, 3]),
    valid (bool [n])."""
    return _nprt.curvature(V, F, dict(estimator=estimator, normals=normals, rings=rings, degree=degree))


def compare(V, F, backends="cpu,gl", out=None, threads=None, **options):
    """Renders with two backends (``cpu,gl`` or ``cpu,embree``) and compares them pixel by pixel, as
    ``nprt compare`` does: returns report.json's dict (its "mismatches" list included). With `out`, the
    folder gets cpu.png, gl.png, diff.png, overlay.png, report.json and report.html too. `options`:
    the scene keywords of render (style, width, height, view, ...)."""
    return _nprt.compare(V, F, options, backends, "" if out is None else str(out), int(threads or 0))


def lines(V, F, out=None, threads=None, **options):
    """The view's lines as ``nprt lines`` draws them: returns its figures (chains, closed_chains,
    paths, closed_paths, hidden_paths, mean_path_length_px, feature_size, types) and ``path_list``,
    each path a dict: ``type``, ``points`` float32 [n, 2] (image pixels, origin top left), ``closed``,
    ``qi`` (how many surfaces hide it). With `out`, the SVG (or .pdf) is written too. `options`: the
    scene keywords of render (lines, width, height, view, ...; no style) and lines' own (hidden, fill,
    line_style, taper, smooth, format, check: True adds the view map's figures as ``view_map``;
    fill="flat" draws its regions)."""
    if out is not None:
        options["out"] = str(out)
    return _nprt.lines(V, F, options, int(threads or 0))


def test_surface(name, level=2, sampling="regular", seed=7):
    """(V, F, exact) of one of the curvature benchmark's analytic surfaces (test_surface_names()):
    `level` 0, 1, 2, ... each halving the edge; `sampling` "regular", "jittered" or "irregular".
    `exact` holds numpy arrays k1, k2, t1, t2, normal, umbilic, boundary, and curvature_scale."""
    return _nprt.test_surface(str(name), int(level), str(sampling), int(seed))


def test_surface_names():
    """The names test_surface takes."""
    return _nprt.test_surface_names()


def read_manifest(path):
    """A batch manifest (JSON Lines) as ``nprt batch`` reads it: {"jobs": [{"id", "args", "line",
    "index"}], "errors": [(index, "FILE:LINE: what was expected")], "entries": n}."""
    return _nprt.read_manifest(str(path))


def run_job(job, manifest_dir=".", threads=None):
    """Runs one manifest job ({"id": ..., "args": [...]}) as ``nprt batch`` does, in a fresh staging
    folder, and returns {"id", "done", "status_line" (status.jsonl's line), "files" {relative path:
    bytes}}. What runs it: NPRT_EXECUTABLE, else the nprt this module was built with."""
    from . import jobs
    return jobs.run(job, manifest_dir, threads)
