#!/usr/bin/python3
"""nprt view in a real X server: an Xvfb started here on a free display, Mesa llvmpipe through
GLX, input through the server (xdotool, XTEST), the window's content read back from the server
(ImageMagick's import), compared with `nprt render` of the same pose.

    tests/viewer_x11.py NPRT_BINARY      (ctest runs it, label viewer)

Needs Debian's xvfb, xdotool, imagemagick (scripts/setup installs them)."""
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
import unittest

NPRT = None
W, H = 480, 360
MESH = "camel"


def run(cmd, **kw):
    return subprocess.run(cmd, capture_output=True, text=True, **kw)


def differing_pixels(a, b, fuzz=None):
    """Pixels whose RGB differ (ImageMagick compare -metric AE; with fuzz, by more than it)."""
    cmd = ["compare", "-metric", "AE", "-channel", "RGB"] + (["-fuzz", fuzz] if fuzz else []) + [a, b, "null:"]
    r = run(cmd)
    return int(float(r.stderr.split()[0]))


class Xvfb:
    def __enter__(self):
        r, w = os.pipe()
        self.proc = subprocess.Popen(["Xvfb", "-displayfd", str(w), "-screen", "0", "1280x1024x24", "-nolisten", "tcp"]
                                     + self.extra, pass_fds=[w], stderr=subprocess.DEVNULL)
        os.close(w)
        with os.fdopen(r) as f:
            self.display = ":" + f.readline().strip()
        return self

    extra = []

    def __exit__(self, *exc):
        self.proc.terminate()
        self.proc.wait(timeout=10)


class Viewer:
    """nprt view running in the Xvfb, its stdout collected in a file."""

    def __init__(self, env, tmp, *args):
        self.log = os.path.join(tmp, "viewer.log")
        self.out = open(self.log, "w")
        self.env = env
        self.proc = subprocess.Popen([NPRT, "--threads", "2", "view", "--mesh", MESH, "--width", str(W), "--height",
                                      str(H)] + list(args), stdout=self.out, stderr=subprocess.STDOUT, env=env, cwd=tmp)
        self.window = self.xdo("search", "--sync", "--onlyvisible", "--name", "^nprt view").split()[0]
        self.xdo("windowfocus", "--sync", self.window)
        self.wait_for(lambda text: "backend:" in text)
        time.sleep(1.0)
        self.key("o")  # hide the light's sphere: `nprt render` draws none
        self.wait_for(lambda text: "light sphere: hidden" in text)

    def xdo(self, *args):
        r = run(["xdotool"] + list(args), env=self.env, timeout=30)
        if r.returncode:
            raise RuntimeError("xdotool %s: %s" % (args, r.stderr))
        return r.stdout

    def text(self):
        self.out.flush()
        with open(self.log) as f:
            return f.read()

    def wait_for(self, pred, timeout=30):
        t0 = time.time()
        while time.time() - t0 < timeout:
            if pred(self.text()):
                return
            time.sleep(0.1)
        raise AssertionError("timed out; the viewer said:\n" + self.text())

    def key(self, k, hold=None):
        if hold is None:
            self.xdo("key", k)
        else:
            self.xdo("keydown", k)
            time.sleep(hold)
            self.xdo("keyup", k)

    def poses(self):
        return [tuple(float(v) for v in m.split(",")) for m in re.findall(r"^pose: (\S+)$", self.text(), re.M)]

    def capture(self, path):
        time.sleep(0.5)
        r = run(["import", "-window", self.window, path], env=self.env, timeout=30)
        assert r.returncode == 0, r.stderr
        return path

    def close(self):
        if self.proc.poll() is None:
            self.xdo("key", "Escape")
            self.proc.wait(timeout=30)
        self.out.close()
        return self.proc.returncode


def render(tmp, name, pose, style, *extra, size=(W, H)):
    path = os.path.join(tmp, name)
    r = run([NPRT, "render", "--mesh", MESH, "--width", str(size[0]), "--height", str(size[1]), "--style", style, "--pose=" +
             ",".join("%.9g" % v for v in pose), "--out", path] + list(extra))
    assert r.returncode == 0, r.stderr
    return path


class ViewerInX(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="nprt-viewer-")
        cls.x = Xvfb().__enter__()
        cls.env = dict(os.environ, DISPLAY=cls.x.display)

    @classmethod
    def tearDownClass(cls):
        cls.x.__exit__(None, None, None)
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def viewer(self, *args):
        v = Viewer(self.env, self.tmp, *args)
        self.addCleanup(v.close)
        return v

    def test_w_held_moves_forward_by_speed_times_time(self):
        v = self.viewer("--style", "three-tone", "--view", "0,0")
        start = v.poses()[-1]
        t0 = time.time()
        v.key("w", hold=1.0)
        held = time.time() - t0  # xdotool's own latency included: the viewer saw at most this long
        v.wait_for(lambda text: len(re.findall(r"^pose:", text, re.M)) >= 2)
        end = v.poses()[-1]
        moved = sum((a - b) ** 2 for a, b in zip(start[:3], end[:3])) ** 0.5
        # Speed: 1 model unit per second (the unit sphere's radius); frames quantise the times seen.
        self.assertGreater(moved, 0.85)
        self.assertLess(moved, held + 0.1)
        self.assertLess(end[2], start[2])  # the camel is seen from +z looking down -z: forward is -z

    def test_r_cycles_styles_in_order_b_switches_backend_e_prints_fps(self):
        v = self.viewer("--style", "normals")
        for _ in range(7):
            v.key("r")
            time.sleep(0.3)
        v.wait_for(lambda text: text.count("style:") >= 8, timeout=60)
        styles = re.findall(r"^style: (\S+)$", v.text(), re.M)
        self.assertEqual(styles, ["normals", "depth", "flat", "three-tone", "pencil", "gooch", "curvature", "normals"])
        v.key("b")
        v.wait_for(lambda text: "backend: gl" in text)
        v.key("e")
        v.wait_for(lambda text: len(re.findall(r"^fps: [0-9.]+, [0-9.]+ ms/frame .* backend gl", text, re.M)) >= 2)

    def test_a_scene_not_made_yet_is_made_while_the_window_goes_on_drawing(self):
        # Cache off: the pencil scene without lines (L: no switch made ahead leads there) has its
        # curvature and solves made anew (some 300 ms here), on another thread, while the frames
        # show the pencil scene with lines.
        v = Viewer(dict(self.env, NPRT_CACHE="off"), self.tmp, "--style", "pencil")
        self.addCleanup(v.close)
        v.key("l")
        v.wait_for(lambda text: re.search(r"^scene: pencil, ", text, re.M), timeout=60)
        meanwhile = int(re.search(r"^scene: pencil, .* (\d+) frames shown meanwhile$", v.text(), re.M).group(1))
        self.assertGreater(meanwhile, 0)

    def test_the_scenes_r_and_t_switch_to_next_are_made_ahead(self):
        # Cache off: from three-tone, the pencil scene (R's next) is made unasked; R then shows it
        # without making it again, the window being `nprt render` of the pose; from pencil, the
        # next estimator's (T's) and gooch (R's) are made ahead too.
        v = Viewer(dict(self.env, NPRT_CACHE="off"), self.tmp, "--style", "three-tone")
        self.addCleanup(v.close)
        v.wait_for(lambda text: re.search(r"^scene: pencil with lines, .*ahead of a switch$", text, re.M), timeout=60)
        v.key("r")
        v.wait_for(lambda text: "style: pencil" in text)
        v.wait_for(lambda text: len(re.findall(r"^scene: .*ahead of a switch$", text, re.M)) >= 3, timeout=60)
        text = v.text()
        self.assertEqual(len(re.findall(r"^scene: pencil with lines, ", text, re.M)), 2, text)  # quadric's, T's next
        self.assertRegex(text, r"(?m)^scene: gooch with lines, .*ahead of a switch$")
        self.assertNotRegex(text, r"(?m)^scene: pencil.*frames shown meanwhile$")
        shown = v.capture(os.path.join(self.tmp, "ahead.png"))
        expected = render(self.tmp, "ahead-r.png", v.poses()[-1], "pencil")
        self.assertEqual(differing_pixels(shown, expected), 0)

    def test_h_lists_the_keys_in_the_title_bar_and_on_the_terminal(self):
        v = self.viewer("--style", "flat")
        name = lambda: v.xdo("getwindowname", v.window).strip()
        self.assertIn("H: keys", name())
        v.key("h")
        v.wait_for(lambda text: "the report's own keys" in text)
        t0 = time.time()
        while "keys: drag look" not in name() and time.time() - t0 < 10:
            time.sleep(0.1)
        self.assertIn("R style", name())
        time.sleep(1.5)  # the frame-rate title, once a second, leaves the keys alone
        self.assertIn("keys: drag look", name())
        v.key("h")
        t0 = time.time()
        while "FPS - H: keys" not in name() and time.time() - t0 < 10:
            time.sleep(0.1)
        self.assertIn("FPS - H: keys", name())

    def test_o_shows_the_light_sphere_where_the_light_is(self):
        v = self.viewer("--style", "flat")
        plain = v.capture(os.path.join(self.tmp, "no-sphere.png"))
        v.key("o")
        v.wait_for(lambda text: "light sphere: shown" in text)
        with_sphere = v.capture(os.path.join(self.tmp, "sphere.png"))
        # The default light (-30, 30 degrees from the view direction) is up and to the left: the
        # sphere's pixels are there, in its colour (255, 217, 51).
        changed = differing_pixels(plain, with_sphere)
        self.assertGreater(changed, 50)
        r = run(["convert", with_sphere, "-crop", "%dx%d+0+0" % (W // 2, H // 2), "-fill", "black", "+opaque",
                 "rgb(255,217,51)", "-format", "%[fx:mean*w*h]", "info:"])
        self.assertGreater(float(r.stdout), 50)

    def test_q_spins_the_model_p_writes_the_screenshot(self):
        v = self.viewer("--style", "flat")
        v.key("q")
        time.sleep(1.0)
        v.key("q")
        v.wait_for(lambda text: len(re.findall(r"^pose:", text, re.M)) >= 2)
        spin = v.poses()[-1][5]
        self.assertGreater(spin, 20.0)  # 45 degrees a second, for about a second
        v.key("p")
        v.wait_for(lambda text: "screenshot:" in text)
        shot = os.path.join(self.tmp, re.search(r"^screenshot: (\S+)$", v.text(), re.M).group(1))
        size = run(["identify", "-format", "%wx%h", shot]).stdout
        self.assertEqual(size, "%dx%d" % (W, H))

    def test_window_content_is_nprt_render_bit_for_bit_on_cpu_and_within_thresholds_on_gl(self):
        for style in ("three-tone", "pencil"):
            v = self.viewer("--style", style)
            for step in (("mousemove", "--window", v.window, "240", "180"), ("mousedown", "1"),
                         ("mousemove", "--window", v.window, "270", "160"), ("mouseup", "1")):
                v.xdo(*step)
                time.sleep(0.2)
            v.wait_for(lambda text: len(re.findall(r"^pose:", text, re.M)) >= 2)
            pose = v.poses()[-1]
            shown = v.capture(os.path.join(self.tmp, "x-%s.png" % style))
            expected = render(self.tmp, "r-%s.png" % style, pose, style)
            self.assertEqual(differing_pixels(shown, expected), 0, style)
            v.key("b")
            v.wait_for(lambda text: "backend: gl" in text)
            shown_gl = v.capture(os.path.join(self.tmp, "x-%s-gl.png" % style))
            # GL (llvmpipe's default texture path here) against the CPU image: the compare
            # thresholds, within 1 of 255 on 99.9% of pixels.
            self.assertLessEqual(differing_pixels(shown_gl, expected, fuzz="0.4%"), W * H // 1000, style)
            self.assertEqual(v.close(), 0)

    def test_replay_frames_are_nprt_render_of_their_recorded_poses(self):
        script = os.path.join(self.tmp, "flight.txt")
        with open(script, "w") as f:
            f.write("0.0 key down o\n0.0 key up o\n0.0 key down w\n0.4 key up w\n0.4 mouse move 200 200\n0.45 mouse down left\n"
                    "0.6 mouse move 260 180\n0.65 mouse up left\n0.7 key down r\n0.72 key up r\n"
                    "0.8 key down d\n1.0 key up d\n1.05 resize 400 300\n")
        out = os.path.join(self.tmp, "frames")
        r = run([NPRT, "view", "--mesh", MESH, "--width", str(W), "--height", str(H), "--style", "three-tone",
                 "--replay", script, "--frames", "66", "--out-dir", out], env=self.env, timeout=300)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        with open(os.path.join(out, "poses.txt")) as f:
            lines = f.read().split("\n")
        self.assertEqual(len([l for l in lines if l]), 66)
        for i in (0, 30, 40, 62, 65):
            name, pose, style, backend, size, lines_on, light, estimator = lines[i].split()[:8]
            # The resize at 1.05 s (frame 63) re-renders at the new size from the next frame on.
            want = (W, H) if i <= 62 else (400, 300)
            self.assertEqual((backend, size), ("cpu", "%dx%d" % want))
            expected = render(self.tmp, "replay-%d.png" % i, [float(x) for x in pose.split(",")], style,
                              "--light", light, size=want)
            self.assertEqual(differing_pixels(os.path.join(out, name), expected), 0, lines[i])
        self.assertEqual(lines[65].split()[2], "pencil")  # R pressed at 0.7 s: three-tone -> pencil


    def test_multisampled_replay_frames_are_nprt_render_samples_4(self):
        # --samples 4 in the viewer: the CPU frames are `nprt render --samples 4` of their poses bit
        # for bit; after B the GL frames are within the compare's thresholds of it.
        script = os.path.join(self.tmp, "msaa.txt")
        with open(script, "w") as f:
            f.write("0.0 key down o\n0.0 key up o\n0.0 key down w\n0.3 key up w\n0.4 key down b\n0.42 key up b\n")
        out = os.path.join(self.tmp, "msaa-frames")
        r = run([NPRT, "view", "--mesh", MESH, "--width", str(W), "--height", str(H), "--style", "three-tone",
                 "--samples", "4", "--replay", script, "--frames", "40", "--out-dir", out], env=self.env, timeout=300)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        with open(os.path.join(out, "poses.txt")) as f:
            lines = [l for l in f.read().split("\n") if l]
        for i in (0, 10, 39):
            name, pose, style, backend = lines[i].split()[:4]
            self.assertEqual(backend, "cpu" if i < 39 else "gl")
            expected = render(self.tmp, "msaa-%d.png" % i, [float(x) for x in pose.split(",")], style, "--samples", "4")
            single = render(self.tmp, "msaa-1-%d.png" % i, [float(x) for x in pose.split(",")], style)
            self.assertGreater(differing_pixels(expected, single), 100)  # the edges are blended
            shown = os.path.join(out, name)
            if backend == "cpu":
                self.assertEqual(differing_pixels(shown, expected), 0, lines[i])
            else:
                self.assertLessEqual(differing_pixels(shown, expected, fuzz="0.4%"), W * H // 1000, lines[i])

    def test_a_replay_without_quit_ends_at_its_last_event(self):
        script = os.path.join(self.tmp, "no-quit.txt")
        with open(script, "w") as f:
            f.write("0.0 key down w\n0.2 key up w\n")
        r = run([NPRT, "view", "--mesh", MESH, "--width", "64", "--height", "48", "--replay", script], env=self.env,
                timeout=60)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)


class BadInput(unittest.TestCase):
    def test_no_display(self):
        env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
        r = run([NPRT, "view", "--mesh", MESH], env=env, timeout=60)
        self.assertEqual(r.returncode, 1)
        self.assertEqual(r.stderr.count("\n"), 1, r.stderr)
        self.assertRegex(r.stderr, r"^nprt: error: view: no display: DISPLAY is not set")

    def test_a_display_without_opengl(self):
        Xvfb.extra = ["-extension", "GLX"]
        try:
            with Xvfb() as x:
                r = run([NPRT, "view", "--mesh", MESH], env=dict(os.environ, DISPLAY=x.display), timeout=60)
        finally:
            Xvfb.extra = []
        self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
        self.assertRegex(r.stderr, r"^nprt: error: view: the display offers no OpenGL 4.5 core context")

    def test_malformed_replay_before_any_window(self):
        with tempfile.NamedTemporaryFile("w", suffix=".txt", delete=False) as f:
            f.write("0.0 key down w\n0.5 key sideways w\n")
        env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}  # no window could open anyway
        r = run([NPRT, "view", "--mesh", MESH, "--replay", f.name, "--frames", "3"], env=env, timeout=60)
        os.unlink(f.name)
        self.assertEqual(r.returncode, 1)
        self.assertRegex(r.stderr, r"^nprt: error: %s:2: expected 'key down\|up K'" % re.escape(f.name))


if __name__ == "__main__":
    NPRT = os.path.abspath(sys.argv.pop(1))
    unittest.main(verbosity=2)
