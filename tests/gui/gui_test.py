"""GUI tests: drive `conescope gui` (path in $CONESCOPE). The scripted runs need an X server and
run under `xvfb-run -a`; the bad-input and no-display checks need none. The screenshot is checked
pixel by pixel: not blank, every panel at its place with its title bar, the viewport showing the
same image `conescope run` renders, and the 3D views drawn; what the 3D views show is measured on
their images (the sidecar's cone_view and cascade_view). Every run gets a config folder of its own
(XDG_CONFIG_HOME), so the user's remembered layout never changes a test and a test never changes it."""
import atexit
import json
import math
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import unittest
import zlib

EXE = os.environ["CONESCOPE"]
RENDER = ["--size", "160x90"]
# The default layout (WindowLayout in workbench/gui/window_layout.h) of the 1280x800 window.
PANELS = {"Viewport": (0, 0, 640, 430), "Timings": (0, 430, 640, 370), "3D views": (640, 0, 640, 470),
          "Parameters": (640, 470, 340, 330), "Memory": (980, 470, 300, 120), "Capture": (980, 590, 300, 210)}
XVFB = shutil.which("xvfb-run")
XDOTOOL = shutil.which("xdotool")


CONFIG_ROOT = tempfile.mkdtemp(prefix="conescope-gui-test-config-")
atexit.register(shutil.rmtree, CONFIG_ROOT, True)
LAYOUT_FILE = os.path.join("conescope", "gui-layout.json")  # under XDG_CONFIG_HOME


def isolated_env(env=None, config_home=None):
    """The environment of a GUI run: XDG_CONFIG_HOME a fresh folder (or `config_home`)."""
    env = dict(os.environ if env is None else env)
    env["XDG_CONFIG_HOME"] = config_home or tempfile.mkdtemp(dir=CONFIG_ROOT)
    return env


def conescope(*args, env=None, timeout=600):
    return subprocess.run([EXE, *args], capture_output=True, text=True, timeout=timeout,
                          env=env if env is not None else isolated_env())


def lsan_tracer_crashed(stderr):
    """LeakSanitizer's own stop-the-world tracer segfaulting at exit ("Tracer caught signal 11",
    then "LeakSanitizer has encountered a fatal error"): a known intermittent fault of the
    sanitizer runtime (google/sanitizers#1353), not a leak report and not ours. Seen once in the
    sanitizer run of a GUI test whose frame had finished and written its files."""
    return "Tracer caught signal" in stderr and "LeakSanitizer has encountered a fatal error" in stderr


def under_xvfb(*args, config_home=None):
    cmd = [XVFB, "-a", "-s", "-screen 0 1280x1024x24", EXE, *args]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=600, env=isolated_env(config_home=config_home))
    if r.returncode != 0 and lsan_tracer_crashed(r.stderr):
        # Once more, the same run; --force: the first run's screenshot is already there.
        print("under_xvfb: LeakSanitizer's tracer crashed at exit (not a leak report); running once more",
              file=sys.stderr)
        again = cmd + (["--force"] if "--screenshot" in args and "--force" not in args else [])
        r = subprocess.run(again, capture_output=True, text=True, timeout=600, env=isolated_env(config_home=config_home))
    return r


def gui_for_input(args, ready, config_home=None):
    """Starts `conescope ARGS` under Xvfb for xdotool; once a line of its stdout holds `ready`,
    returns the process, xdo(*args) (xdotool on its display) and its window id. The shell prints
    the virtual display xvfb-run made, so xdotool can reach it."""
    proc = subprocess.Popen(
        [XVFB, "-a", "-s", "-screen 0 1280x1024x24", "sh", "-c", 'echo "X $DISPLAY $XAUTHORITY"; exec "$0" "$@"',
         EXE, *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=isolated_env(config_home=config_home))
    env = dict(os.environ)
    for line in proc.stdout:
        if line.startswith("X "):
            _, env["DISPLAY"], env["XAUTHORITY"] = line.split()
        if ready in line:
            break

    def xdo(*xargs):
        return subprocess.run([XDOTOOL, *xargs], env=env, capture_output=True, text=True, timeout=30)
    window = xdo("search", "--sync", "--name", "ConeScope").stdout.split()[0]
    return proc, xdo, window


def distinguishable_cones(cone_view, min_pixels=8.0):
    """The cones whose projected axis end lies on the image and at least `min_pixels` from every
    other cone's axis end."""
    ends = [(a["direction"], a["end"]) for a in cone_view["axes"] if a["on_screen"]]
    apart = []
    for d, (x, y) in ends:
        if all(((x - ox) ** 2 + (y - oy) ** 2) ** 0.5 >= min_pixels for od, (ox, oy) in ends if od != d):
            apart.append(d)
    return apart


def read_png(path):
    """8-bit RGB/RGBA non-interlaced PNG -> (width, height, channels, rows of bytes)."""
    with open(path, "rb") as f:
        data = f.read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    pos, idat, header = 8, b"", None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    width, height, depth, colour, _, _, interlace = header
    assert depth == 8 and colour in (2, 6) and interlace == 0, header
    channels = 3 if colour == 2 else 4
    raw = zlib.decompress(idat)
    stride = width * channels
    rows, previous = [], bytearray(stride)
    for y in range(height):
        kind = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        if kind == 1:
            for i in range(channels, stride):
                line[i] = (line[i] + line[i - channels]) & 255
        elif kind == 2:
            for i in range(stride):
                line[i] = (line[i] + previous[i]) & 255
        elif kind == 3:
            for i in range(stride):
                left = line[i - channels] if i >= channels else 0
                line[i] = (line[i] + ((left + previous[i]) >> 1)) & 255
        elif kind == 4:
            for i in range(stride):
                a = line[i - channels] if i >= channels else 0
                b = previous[i]
                c = previous[i - channels] if i >= channels else 0
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(line)
        previous = line
    return width, height, channels, rows


def pixel(png, x, y):
    _, _, ch, rows = png
    return tuple(rows[y][x * ch:x * ch + 3])


def region_stats(png, x0, y0, w, h, step=2):
    values = [pixel(png, x, y) for y in range(y0, y0 + h, step) for x in range(x0, x0 + w, step)]
    grey = [sum(v) / 3.0 for v in values]
    mean = sum(grey) / len(grey)
    var = sum((g - mean) ** 2 for g in grey) / len(grey)
    return mean, var ** 0.5, len(set(values))


@unittest.skipIf(XVFB is None, "xvfb-run is missing (install package xvfb: .ci/install-deps)")
class ScriptedScreenshot(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.shot = os.path.join(cls.tmp.name, "shot.png")
        cls.result = under_xvfb("gui", *RENDER, "--frames", "2", "--screenshot", cls.shot, "--view", "cascades",
                                "--validate")
        cls.layout = None
        cls.png = None
        if cls.result.returncode == 0:
            with open(os.path.join(cls.tmp.name, "shot.layout.json")) as f:
                cls.layout = json.load(f)
            cls.png = read_png(cls.shot)
        # The same frames headless: the viewport must show this image.
        cls.headless_out = os.path.join(cls.tmp.name, "run")
        cls.headless = conescope("run", *RENDER, "--frames", "2", "--out", cls.headless_out)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def setUp(self):
        self.assertEqual(self.result.returncode, 0, self.result.stdout + self.result.stderr)

    def test_exits_cleanly_with_validation_on(self):
        self.assertIn("validation on", self.result.stdout)
        self.assertNotIn("validation error", self.result.stderr)
        self.assertEqual(self.layout["validation_errors"], 0)
        self.assertIn("UI frame", self.result.stdout)
        self.assertEqual(self.layout["gi_frames"], 2)
        self.assertEqual(self.layout["render_size"], {"w": 160, "h": 90})
        self.assertEqual(self.layout["view_tab"], "cascades")
        leftovers = [n for n in os.listdir(self.tmp.name) if ".tmp-" in n]
        self.assertEqual(leftovers, [])

    def test_screenshot_is_the_whole_window_and_not_blank(self):
        width, height, _, _ = self.png
        self.assertEqual((width, height), (1280, 800))
        mean, spread, colours = region_stats(self.png, 0, 0, width, height, step=4)
        self.assertGreater(spread, 10.0)
        self.assertGreater(colours, 200)

    def test_panels_are_where_they_should_be(self):
        rects = self.layout["rects"]
        for name, (x, y, w, h) in PANELS.items():
            r = rects[name]
            self.assertEqual((r["x"], r["y"], r["w"], r["h"]), (x, y, w, h), name)
            # Its title bar: a flat band across the top of the panel (ImGui's dark style), unlike
            # the panel body below it, left of the enlarge button at its right end.
            band = [pixel(self.png, xx, y + 4) for xx in range(x + 120, x + w - 80, 8)]
            self.assertLessEqual(len(set(band)), 2, f"{name}: no title bar at y={y + 4}")
            button = rects[name + "/enlarge"]
            self.assertTrue(x + w - 80 <= button["x"] and button["x"] + button["w"] <= x + w and button["y"] < y + 19,
                            f"{name}: no enlarge button at the right end of its title bar: {button}")
        # Inner rects sit inside their panels.
        def inside(inner, outer):
            return (inner["x"] >= outer["x"] and inner["y"] >= outer["y"] and
                    inner["x"] + inner["w"] <= outer["x"] + outer["w"] + 1 and
                    inner["y"] + inner["h"] <= outer["y"] + outer["h"] + 1)
        self.assertTrue(inside(rects["viewport-image"], rects["Viewport"]))
        self.assertTrue(inside(rects["view-image"], rects["3D views"]))
        self.assertTrue(inside(rects["timings-plot"], rects["Timings"]))
        self.assertTrue(inside(rects["memory-total"], rects["Memory"]))

    def test_viewport_shows_the_rendered_image(self):
        self.assertEqual(self.headless.returncode, 0, self.headless.stderr)
        final = read_png(os.path.join(self.headless_out, "final.png"))
        fw, fh = final[0], final[1]
        r = self.layout["rects"]["viewport-image"]
        self.assertAlmostEqual(r["w"] / r["h"], fw / fh, delta=0.02)
        # Sample the centre of every 4th render pixel (drawn magnified, nearest filtering).
        diffs = []
        for y in range(1, fh, 4):
            for x in range(1, fw, 4):
                sx = int(r["x"] + (x + 0.5) * r["w"] / fw)
                sy = int(r["y"] + (y + 0.5) * r["h"] / fh)
                a, b = pixel(self.png, sx, sy), pixel(final, x, y)
                diffs.append(sum(abs(p - q) for p, q in zip(a, b)) / 3.0)
        diffs.sort()
        self.assertLess(sum(diffs) / len(diffs), 4.0, "viewport differs from `conescope run`'s final.png")
        self.assertLess(diffs[int(len(diffs) * 0.95)], 12.0)
        _, spread, _ = region_stats(self.png, int(r["x"]), int(r["y"]), int(r["w"]), int(r["h"]))
        self.assertGreater(spread, 8.0, "viewport image is flat")

    def test_clicking_a_voxel_reads_a_drawn_voxel_under_the_click(self):
        pick = self.layout["voxel_pick"]  # the scripted click at a drawn voxel's centre
        self.assertIn("voxel", pick, f"the click at {pick['pixel']} found no voxel")
        luminance = 0.2126 * pick["value"][0] + 0.7152 * pick["value"][1] + 0.0722 * pick["value"][2]
        self.assertGreater(luminance, pick["threshold"], "picked a voxel that is not drawn")
        # The picked voxel is under the click: its centre within a voxel's size on screen.
        dx = pick["picked_centre_pixel"][0] - pick["pixel"][0]
        dy = pick["picked_centre_pixel"][1] - pick["pixel"][1]
        self.assertLessEqual((dx * dx + dy * dy) ** 0.5, 1.8 * pick["voxel_pixels"] + 1, pick)

    def test_cascades_view_opens_on_the_camera_level_with_voxels_filling_the_image(self):
        check_cascade_view_on_open(self, self.layout, self.result.stdout)
        self.assertTrue(self.layout["cascade_view"]["shown"])

    def test_3d_view_is_drawn(self):
        r = self.layout["rects"]["view-image"]
        self.assertGreater(r["w"], 300)
        self.assertGreater(r["h"], 200)
        _, spread, colours = region_stats(self.png, int(r["x"]), int(r["y"]), int(r["w"]), int(r["h"]))
        self.assertGreater(colours, 20, "3D view looks empty")
        self.assertGreater(self.layout["view_render_ms"], 0.0)


def check_cascade_view_on_open(test, layout, stdout):
    """The cascades view as it opens without --texture: of occupancy and the light textures, on the
    one that shows the most at the camera's level (measured on the snapshots, said in the legend
    and on stdout), with at least 5 % of its image in voxel cubes; the scene and camera drawn."""
    view = layout["cascade_view"]
    # At least 5 % of the view image is voxel cubes (rendered alone at the same camera and size).
    test.assertGreaterEqual(view["voxel_coverage"], 0.05, view)
    test.assertGreater(view["drawn_voxels"], 0)
    opening = view["opening"]
    test.assertIsNotNone(opening, "opened without --texture: the view chose, and says so")
    measured = {c["texture"]: c for c in opening["candidates"]}
    test.assertIn("occlusion", measured)
    test.assertTrue({"direct", "bounce-bounce"} & set(measured), f"no light texture measured: {measured}")
    chosen = measured[opening["texture"]]
    test.assertEqual(view["texture"], opening["texture"])
    test.assertEqual((view["level"], view["slot"], view["drawn_voxels"]),
                     (chosen["level"], chosen["slot"], chosen["drawn_voxels"]))
    for name, c in measured.items():  # none shows more: finer level first, then more voxels
        if c["drawn_voxels"] > 0:
            test.assertLessEqual((chosen["level"], -chosen["drawn_voxels"]), (c["level"], -c["drawn_voxels"]), name)
    test.assertIn("gui: cascades view " + opening["reason"], stdout)
    # A legend entry for every colour: the ramp, the level boxes, the camera, the scene; and why.
    legend = view["legend"]
    test.assertEqual(legend["note"], opening["reason"])
    test.assertIn(opening["texture"], legend["ramp"])
    test.assertIn("camera", legend["entries"])
    test.assertIn("scene (its albedo, faint)", legend["entries"])
    test.assertIn(f"level {view['level']} box", legend["entries"])


def check_cone_view(test, layout):
    """The cone view as the issue asks, measured on its image: the cones cover at least a fifth of
    it, and at least 12 of the 16 can be told apart (their axis ends at least 8 pixels apart)."""
    view = layout["cone_view"]
    test.assertGreaterEqual(view["cone_coverage"], 0.2, view)
    apart = distinguishable_cones(view)
    test.assertGreaterEqual(len(apart), 12, f"only cones {apart} can be told apart: {view['axes']}")
    # A legend for every colour: the levels (the default colouring), the cone kinds, the normal.
    entries = view["legend"]["entries"]
    test.assertTrue(any(e.startswith("level ") for e in entries), entries)
    test.assertIn("normal, hemisphere", entries)


@unittest.skipIf(XVFB is None, "xvfb-run is missing (install package xvfb: .ci/install-deps)")
class ConeViewOnCornell(unittest.TestCase):
    """The cone view of the centre pixel of the Cornell box (the back wall), started with a damaged
    layout file: the file is named and ignored, the default layout used and rewritten on exit. The
    cascades view, measured as it would open at the same size (5 GI frames: level 2, the finest
    with voxels of the box, is filled on the fifth)."""

    def test_cones_are_framed_and_told_apart_and_a_damaged_layout_is_ignored(self):
        with tempfile.TemporaryDirectory() as tmp:
            config = os.path.join(tmp, "config")
            layout_file = os.path.join(config, LAYOUT_FILE)
            os.makedirs(os.path.dirname(layout_file))
            with open(layout_file, "w") as f:
                f.write('{"schema": "conescope-gui-window/1", "splits": {"columns": 0.5')  # cut off
            shot = os.path.join(tmp, "cones.png")
            r = under_xvfb("gui", "--scene", "cornell", *RENDER, "--frames", "5", "--view", "cones", "--screenshot", shot,
                           config_home=config)
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
            with open(os.path.join(tmp, "cones.layout.json")) as f:
                layout = json.load(f)
            with open(layout_file) as f:
                rewritten = json.load(f)
        self.assertIn(f"layout file {layout_file}: not valid JSON", r.stderr)
        self.assertIn("ignored", r.stderr)
        self.assertFalse(layout["window_layout"]["read"])
        self.assertIn(layout_file, layout["window_layout"]["message"])
        r3 = layout["rects"]["3D views"]
        self.assertEqual((r3["x"], r3["y"], r3["w"], r3["h"]), PANELS["3D views"])
        self.assertEqual(rewritten["schema"], "conescope-gui-window/1")
        self.assertTrue(layout["cone_pick"])
        check_cone_view(self, layout)
        self.assertFalse(layout["cascade_view"]["shown"])
        check_cascade_view_on_open(self, layout, r.stdout)


@unittest.skipIf(XVFB is None or XDOTOOL is None, "xvfb-run or xdotool is missing (.ci/install-deps installs both)")
class RoomAndRememberedLayout(unittest.TestCase):
    """Through the X server: dragging the split between the columns moves it, the enlarge button in
    the 3D views' title bar gives that panel the whole window; the layout file written on exit
    holds both and the next start reads it."""

    def test_drag_enlarge_and_the_next_start_remembers(self):
        with tempfile.TemporaryDirectory() as tmp:
            config = os.path.join(tmp, "config")
            shot = os.path.join(tmp, "room.png")
            proc, xdo, window = gui_for_input(["gui", *RENDER, "--frames", "10", "--screenshot", shot],
                                              "first frame shown", config_home=config)
            xdo("windowfocus", "--sync", window)
            # The split between the columns (x = 640 by default), dragged to x = 768 below the
            # viewport's split; then the 3D views' enlarge button, at the right end of its title bar.
            xdo("mousemove", "--window", window, "640", "700")
            xdo("sleep", "0.3")
            xdo("mousedown", "1")
            for x in (660, 700, 740, 768):
                xdo("sleep", "0.15")
                xdo("mousemove", "--window", window, str(x), "700")
            xdo("sleep", "0.3")
            xdo("mouseup", "1")
            xdo("sleep", "0.3")
            button = (1280 - 6 - 28, 9)
            xdo("mousemove", "--window", window, str(button[0]), str(button[1]))
            xdo("sleep", "0.3")
            xdo("click", "1")
            out, err = proc.communicate(timeout=600)
            self.assertEqual(proc.returncode, 0, out + err)
            with open(os.path.join(tmp, "room.layout.json")) as f:
                first = json.load(f)
            with open(os.path.join(config, LAYOUT_FILE)) as f:
                saved = json.load(f)

            # The next start reads the file.
            again = os.path.join(tmp, "again.png")
            r = under_xvfb("gui", *RENDER, "--frames", "1", "--screenshot", again, config_home=config)
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
            with open(os.path.join(tmp, "again.layout.json")) as f:
                second = json.load(f)
            png = read_png(again)

        b = first["rects"]["3D views/enlarge"]
        self.assertTrue(b["x"] <= button[0] < b["x"] + b["w"] and b["y"] <= button[1] < b["y"] + b["h"],
                        f"the click at {button} missed the button at {b}")
        self.assertAlmostEqual(saved["splits"]["columns"], 768 / 1280, delta=0.02, msg=saved)
        self.assertEqual(saved["enlarged"], "3D views", saved)
        for layout in (first, second):
            self.assertEqual(layout["window_layout"]["enlarged"], "3D views")
            self.assertEqual([k for k in layout["rects"] if k in PANELS], ["3D views"], "only the enlarged panel is drawn")
            image = layout["rects"]["view-image"]
            self.assertGreaterEqual(image["w"], 1000, image)
            self.assertGreaterEqual(image["h"], 600, image)
        self.assertTrue(second["window_layout"]["read"], second["window_layout"])
        self.assertEqual(second["window_layout"]["splits"]["columns"], saved["splits"]["columns"])
        # The enlarged 3D view is drawn, not an empty panel.
        v = second["rects"]["view-image"]
        _, _, colours = region_stats(png, int(v["x"]), int(v["y"]), int(v["w"]), int(v["h"]), step=4)
        self.assertGreater(colours, 20)


@unittest.skipIf(XVFB is None or XDOTOOL is None, "xvfb-run or xdotool is missing (.ci/install-deps installs both)")
class EnlargeKeysAndResetCamera(unittest.TestCase):
    """Through the X server, one run on the cone view (docked): F11 over the 3D views panel gives its
    image at least 1000x600 of the 1280x800 window, Esc gives it its docked size back; then the wheel
    backs the camera off, and the reset camera button frames the cones again (a fifth of the image,
    as they open). The cone table folded (the remembered layout says so): open, it takes 470 px
    beside the enlarged image. Where the button is comes from the GUI's own `gui: rects` line."""

    def test_f11_and_esc_enlarge_and_restore_and_reset_camera_frames_again(self):
        with tempfile.TemporaryDirectory() as tmp:
            config = os.path.join(tmp, "config")
            os.makedirs(os.path.join(config, "conescope"))
            with open(os.path.join(config, LAYOUT_FILE), "w") as f:
                f.write('{"schema": "conescope-gui-window/1", "cone_table_open": false}')
            shot = os.path.join(tmp, "keys.png")
            proc, xdo, window = gui_for_input(["gui", "--scene", "cornell", *RENDER, "--frames", "3", "--view", "cones",
                                               "--linger", "9", "--screenshot", shot], "views filled", config_home=config)
            line = proc.stdout.readline()
            self.assertTrue(line.startswith("gui: rects "), line)
            rects = json.loads(line[len("gui: rects "):])
            xdo("windowfocus", "--sync", window)
            panel = rects["3D views"]
            xdo("mousemove", "--window", window, str(int(panel["x"] + panel["w"] / 2)), str(int(panel["y"] + 8)))
            # Held a while: ImGui 1.86 sees a key only when a UI frame (every 33 ms) finds it down.
            for key in ("F11", "Escape"):
                xdo("keydown", key)
                xdo("sleep", "0.2")
                xdo("keyup", key)
                xdo("sleep", "1.5")
            image = rects["view-image"]  # docked again: where it was
            xdo("mousemove", "--window", window, str(int(image["x"] + image["w"] / 2)), str(int(image["y"] + image["h"] / 2)))
            for _ in range(10):  # the wheel down: 1.15 times farther each notch
                xdo("click", "5")
                xdo("sleep", "0.12")
            xdo("sleep", "0.5")
            button = rects["cones/reset-camera"]
            xdo("mousemove", "--window", window, str(int(button["x"] + button["w"] / 2)), str(int(button["y"] + button["h"] / 2)))
            xdo("sleep", "0.3")
            xdo("click", "1")
            out, err = proc.communicate(timeout=600)
            self.assertEqual(proc.returncode, 0, out + err)
            with open(os.path.join(tmp, "keys.layout.json")) as f:
                layout = json.load(f)

        sizes = [(v["w"], v["h"], v["enlarged"]) for v in layout["view_image_sizes"] if v["tab"] == "cones"]
        docked = (int(image["w"]), int(image["h"]), "")
        enlarged = [v for v in sizes if v[2] == "3D views"]
        self.assertTrue(enlarged, f"F11 over the panel did not enlarge it: {sizes}")
        self.assertGreaterEqual(enlarged[0][0], 1000, sizes)
        self.assertGreaterEqual(enlarged[0][1], 600, sizes)
        self.assertEqual(sizes[-1], docked, f"Esc did not give the docked size back: {sizes}")
        self.assertEqual(layout["window_layout"]["enlarged"], "")
        # The wheel moved the camera; the button framed it again.
        events = layout["camera_events"].get("cones", {})
        self.assertGreaterEqual(events.get("zoom", 0), 5, events)
        self.assertEqual(events.get("reset", 0), 1, f"the click at {button} missed reset camera: {events}")
        view = layout["cone_view"]
        self.assertEqual(tuple(view["image"]), docked[:2])
        self.assertGreaterEqual(view["cone_coverage"], 0.2, view)
        self.assertTrue(view["framed"])


@unittest.skipIf(XVFB is None or XDOTOOL is None, "xvfb-run or xdotool is missing (.ci/install-deps installs both)")
class ConeHover(unittest.TestCase):
    """Hovering a row of the cone table lights its cone, hovering a cone in the cone view lights
    its row (the 3D views enlarged, the table beside the image). A first run finds where a cone's
    axis ends and where the rows are; the second, identical one hovers there, the row first."""

    ENLARGED = '{"schema": "conescope-gui-window/1", "enlarged": "3D views"}'
    ARGS = ["gui", "--scene", "cornell", *RENDER, "--frames", "3", "--view", "cones"]

    def test_a_cone_lights_its_row_and_a_row_its_cone(self):
        with tempfile.TemporaryDirectory() as tmp:
            config = os.path.join(tmp, "config")
            os.makedirs(os.path.join(config, "conescope"))
            layout_file = os.path.join(config, LAYOUT_FILE)
            with open(layout_file, "w") as f:
                f.write(self.ENLARGED)
            first_shot = os.path.join(tmp, "first.png")
            r = under_xvfb(*self.ARGS, "--screenshot", first_shot, config_home=config)
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
            with open(os.path.join(tmp, "first.layout.json")) as f:
                first = json.load(f)
            view = first["cone_view"]
            image = first["rects"]["view-image"]
            apart = [a for a in view["axes"] if a["traced"] and a["direction"] in distinguishable_cones(view)]
            self.assertTrue(apart, view)
            cone = apart[0]
            at_cone = (int(image["x"] + cone["end"][0]), int(image["y"] + cone["end"][1]))
            row_cone = next(a["direction"] for a in view["axes"] if a["direction"] != cone["direction"])
            row = first["rects"][f"cone-row-{row_cone}"]
            at_row = (int(row["x"] + 10), int(row["y"] + row["h"] / 2))

            with open(layout_file, "w") as f:
                f.write(self.ENLARGED)
            shot = os.path.join(tmp, "hover.png")
            proc, xdo, window = gui_for_input([*self.ARGS, "--linger", "4", "--screenshot", shot], "views filled",
                                              config_home=config)
            xdo("mousemove", "--window", window, str(at_row[0]), str(at_row[1]))
            xdo("sleep", "1.2")
            xdo("mousemove", "--window", window, str(at_cone[0]), str(at_cone[1]))
            out, err = proc.communicate(timeout=600)
            self.assertEqual(proc.returncode, 0, out + err)
            with open(os.path.join(tmp, "hover.layout.json")) as f:
                second = json.load(f)
            png = read_png(shot)

        hovers = second["cone_view"]["hovers"]
        self.assertIn({"cone": cone["direction"], "in": "view"}, hovers, f"hovering {at_cone} (cone {cone['direction']}'s end)")
        self.assertIn({"cone": row_cone, "in": "table"}, hovers, f"hovering {at_row} (row {row_cone})")
        self.assertEqual(second["cone_view"]["hover"], cone["direction"], "the cone under the mouse is lit")
        # Its row's background (90, 110, 170 over the table's), unlike the other rows (the mouse
        # is over the view, so this is not ImGui's own hover colour).
        lit = second["rects"][f"cone-row-{cone['direction']}"]
        other = second["rects"][f"cone-row-{(cone['direction'] + 2) % 16}"]
        x = int(lit["x"] + lit["w"] - 30)  # right of the text
        lit_px = pixel(png, x, int(lit["y"] + lit["h"] / 2))
        other_px = pixel(png, x, int(other["y"] + other["h"] / 2))
        self.assertGreater(lit_px[2], other_px[2] + 40, (lit_px, other_px))


class DamagedLayoutFiles(unittest.TestCase):
    """Each kind of bad layout file is named, said what is wrong with it and ignored: never a
    crash. Without a display (the file is read before the window opens), so each run is short."""

    CASES = {
        "not JSON": ("{splits", "not valid JSON"),
        "not an object": ("[1, 2]", "expected a JSON object"),
        "no schema": ('{"splits": {}}', "schema is not conescope-gui-window/1 (missing)"),
        "other schema": ('{"schema": "conescope-gui-window/9"}', 'schema is not conescope-gui-window/1 (it is "conescope-gui-window/9")'),
        "split out of range": ('{"schema": "conescope-gui-window/1", "splits": {"columns": 2.0}}', "split 'columns' is 2.0, outside 0.15..0.85"),
        "split not a number": ('{"schema": "conescope-gui-window/1", "splits": {"memory": "wide"}}', "split 'memory' must be a number"),
        "unknown split": ('{"schema": "conescope-gui-window/1", "splits": {"diagonal": 0.5}}', "unknown split 'diagonal'"),
        "unknown panel": ('{"schema": "conescope-gui-window/1", "enlarged": "Console"}', "'enlarged' is \"Console\", not a panel"),
        "bad flag": ('{"schema": "conescope-gui-window/1", "cone_table_open": "yes"}', "'cone_table_open' must be true or false"),
        "empty": ("", "not valid JSON"),
    }

    def run_without_display(self, env):
        env = {k: v for k, v in env.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
        return conescope("gui", *RENDER, "--frames", "1", env=env)

    def test_each_damage_is_named_and_ignored(self):
        for case, (text, message) in self.CASES.items():
            with self.subTest(case), tempfile.TemporaryDirectory() as config:
                path = os.path.join(config, LAYOUT_FILE)
                os.makedirs(os.path.dirname(path))
                with open(path, "w") as f:
                    f.write(text)
                r = self.run_without_display(isolated_env(config_home=config))
                self.assertEqual(r.returncode, 1, r.stdout + r.stderr)  # no window: not a crash
                self.assertIn(f"layout file {path}: {message}", r.stderr)
                self.assertIn("ignored: the default layout is used", r.stderr)

    def test_a_folder_in_its_place_and_the_xdg_rules(self):
        with tempfile.TemporaryDirectory() as config:
            path = os.path.join(config, LAYOUT_FILE)
            os.makedirs(path)  # a folder where the file should be
            r = self.run_without_display(isolated_env(config_home=config))
            self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
            self.assertIn(f"layout file {path}: not a regular file", r.stderr)
        # A relative XDG_CONFIG_HOME is not valid (XDG base directory rules): ~/.config is used.
        with tempfile.TemporaryDirectory() as home:
            path = os.path.join(home, ".config", LAYOUT_FILE)
            os.makedirs(os.path.dirname(path))
            with open(path, "w") as f:
                f.write("nonsense")
            env = dict(os.environ, HOME=home, XDG_CONFIG_HOME="relative/config")
            r = self.run_without_display(env)
            self.assertIn(f"layout file {path}: not valid JSON", r.stderr)


@unittest.skipIf(XVFB is None, "xvfb-run is missing (install package xvfb: .ci/install-deps)")
class ReferenceViews(unittest.TestCase):
    """The `reference` and `error` views on the sun probe, whose floor ConeScope gets right (3 / pi
    under the image centre): the reference shows it through the same tone curve, and the error
    map is white (no error) there."""

    def scripted(self, view):
        with tempfile.TemporaryDirectory() as tmp:
            shot = os.path.join(tmp, "shot.png")
            r = under_xvfb("gui", "--scene", "probe:sun", *RENDER, "--frames", "8", "--view", view, "--screenshot", shot)
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(os.path.join(tmp, "shot.layout.json")) as f:
                layout = json.load(f)
            return read_png(shot), layout

    def centre(self, png, layout):
        r = layout["rects"]["viewport-image"]
        return pixel(png, int(r["x"] + r["w"] / 2), int(r["y"] + r["h"] / 2))

    def test_reference_view_shows_the_path_traced_floor(self):
        png, layout = self.scripted("reference")
        ref = layout["reference"]
        self.assertTrue(ref["matches_frame"], ref)
        self.assertGreaterEqual(ref["spp"], 1)
        # ACES(3 / pi) = 0.794, sRGB-encoded 0.90: 230 of 255, grey (+- 6 for the footprint).
        for c in self.centre(png, layout)[:3]:
            self.assertAlmostEqual(c, 230, delta=6)
        self.assertLess(abs(ref["final"]["mean_ratio"] - 1.0), 0.05, ref)

    def test_error_view_is_white_where_conescope_is_right(self):
        png, layout = self.scripted("error")
        self.assertIsNotNone(layout["reference"]["final"])
        red, green, blue = self.centre(png, layout)[:3]
        # Within 5 % of the reference: the diverging map is within 11 of white (0.85 * 255 * 0.05).
        self.assertGreater(min(red, green, blue), 255 - 12, (red, green, blue))


@unittest.skipIf(XVFB is None, "xvfb-run is missing (install package xvfb: .ci/install-deps)")
class MaterialViews(unittest.TestCase):
    """The `roughness` and `metalness` views (the G-buffer's material attachment as grey) on
    `cornell-mirror`, one G-buffer frame each (cascades off): the tall block is the mirror
    (roughness 0.02, metalness 1), the back wall diffuse (roughness 1, metalness 0), and pixels
    without geometry, outside the box, are black in both."""

    def scripted(self, view):
        with tempfile.TemporaryDirectory() as tmp:
            shot = os.path.join(tmp, "shot.png")
            r = under_xvfb("gui", "--scene", "cornell-mirror", *RENDER, "--frames", "1", "--set", "cascades.enabled=false",
                           "--view", view, "--screenshot", shot)
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(os.path.join(tmp, "shot.layout.json")) as f:
                layout = json.load(f)
            self.assertEqual(layout["viewport_view"], view)
            return read_png(shot), layout["rects"]["viewport-image"]

    def grey_at(self, png, rect, x, y):
        """The viewport image's pixel over render pixel (x, y) of the 160x90 frame."""
        px = pixel(png, int(rect["x"] + (x + 0.5) / 160 * rect["w"]), int(rect["y"] + (y + 0.5) / 90 * rect["h"]))
        self.assertEqual(px[0], px[1])
        self.assertEqual(px[1], px[2])
        return px[0]

    # Render pixels, from the published camera (fov 39.31 degrees, 16:9): the tall block's front
    # face near (0.344, 0.165, 0.27) m at (72, 57); the back wall above the blocks at (80, 28);
    # the left edge of the frame, beside the box, at (2, 45).
    BLOCK, WALL, OUTSIDE = (72, 57), (80, 28), (2, 45)

    def test_roughness_view(self):
        png, rect = self.scripted("roughness")
        self.assertLessEqual(self.grey_at(png, rect, *self.BLOCK), 8)   # 0.02 * 255 = 5
        self.assertGreaterEqual(self.grey_at(png, rect, *self.WALL), 250)
        self.assertEqual(self.grey_at(png, rect, *self.OUTSIDE), 0)

    def test_metalness_view(self):
        png, rect = self.scripted("metalness")
        self.assertGreaterEqual(self.grey_at(png, rect, *self.BLOCK), 250)
        self.assertLessEqual(self.grey_at(png, rect, *self.WALL), 3)
        self.assertEqual(self.grey_at(png, rect, *self.OUTSIDE), 0)


@unittest.skipIf(XVFB is None, "xvfb-run is missing (install package xvfb: .ci/install-deps)")
class SpecularViews(unittest.TestCase):
    """P24's march views on `cornell-mirror` with the cascades on: the mirror block has a
    specular lobe (the march's heat map), the diffuse back wall has none (dark grey, 40)."""

    BLOCK, WALL = MaterialViews.BLOCK, MaterialViews.WALL

    def rgb_at(self, view):
        with tempfile.TemporaryDirectory() as tmp:
            shot = os.path.join(tmp, "shot.png")
            r = under_xvfb("gui", "--scene", "cornell-mirror", *RENDER, "--frames", "3", "--view", view,
                           "--screenshot", shot)
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(os.path.join(tmp, "shot.layout.json")) as f:
                layout = json.load(f)
            self.assertEqual(layout["viewport_view"], view)
            png, rect = read_png(shot), layout["rects"]["viewport-image"]
            at = lambda x, y: pixel(png, int(rect["x"] + (x + 0.5) / 160 * rect["w"]),
                                    int(rect["y"] + (y + 0.5) / 90 * rect["h"]))[:3]
            return at(*self.BLOCK), at(*self.WALL)

    def test_steps_and_hit_distance_show_the_mirror_alone(self):
        for view in ("specular-steps", "specular-hit-distance"):
            block, wall = self.rgb_at(view)
            self.assertEqual(tuple(wall), (40, 40, 40), view)
            self.assertNotEqual(tuple(block), (40, 40, 40), view)


def scripted_view(test, scene, view, frames="2", extra=()):
    """One scripted run at RENDER's size with viewport view `view`: (png, layout, stdout)."""
    with tempfile.TemporaryDirectory() as tmp:
        shot = os.path.join(tmp, "shot.png")
        r = under_xvfb("gui", "--scene", scene, *RENDER, "--frames", frames, "--view", view, *extra, "--screenshot", shot)
        test.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        with open(os.path.join(tmp, "shot.layout.json")) as f:
            layout = json.load(f)
        png = read_png(shot)
    test.assertEqual(layout["viewport_view"], view)
    test.assertEqual(layout["validation_errors"], 0)
    return png, layout, r.stdout


def render_pixels(png, layout):
    """The viewport image as the 160x90 render's pixels: a function (x, y) -> RGB, and every
    render pixel that is not black."""
    rect = layout["rects"]["viewport-image"]
    at = lambda x, y: pixel(png, int(rect["x"] + (x + 0.5) / 160 * rect["w"]), int(rect["y"] + (y + 0.5) / 90 * rect["h"]))
    lit = [(x, y) for y in range(90) for x in range(160) if any(at(x, y))]
    return at, lit


@unittest.skipIf(XVFB is None, "xvfb-run is missing (install package xvfb: .ci/install-deps)")
class ParticleViews(unittest.TestCase):
    """P22's viewport views and the cascades view of the particles' occlusion volume on `demo`
    (2 GI frames, t = 1/30 s: the pre-warmed smoke column over house-09 stands, ~120 particles).
    Render pixels, found on these runs' images: the smoke column near (83, 28), a hillside with
    no particle in front at (20, 70), the sky at (150, 10)."""

    SMOKE, GROUND, SKY = (83, 28), (20, 70), (150, 10)

    def smoke_max(self, at):
        """The brightest channel over the 3 x 3 render pixels around SMOKE."""
        return max(max(at(self.SMOKE[0] + dx, self.SMOKE[1] + dy)) for dx in (-1, 0, 1) for dy in (-1, 0, 1))

    def test_particles_view_and_the_cascades_view_of_the_occlusion_volume(self):
        # One run for both: the viewport shows `particles`, the cascades tab the particle volume.
        png, layout, stdout = scripted_view(self, "demo", "particles", extra=("--texture", "particle-volume"))
        at, lit = render_pixels(png, layout)
        # The particles alone over black: the sunlit smoke shows (measured 141..178 there), the
        # ground and the sky, with no particle in front, are black; and particles cover little.
        self.assertGreater(self.smoke_max(at), 80)
        self.assertEqual(at(*self.GROUND), (0, 0, 0))
        self.assertEqual(at(*self.SKY), (0, 0, 0))
        self.assertLess(len(lit), 160 * 90 // 20, "more than 5 % of the image under particles")

        self.assertEqual(layout["view_tab"], "cascades")
        view = layout["cascade_view"]
        self.assertTrue(view["shown"])
        self.assertEqual(view["texture"], "particle-volume")
        volume = view["particle_volume"]
        self.assertIsNotNone(volume, view)
        self.assertFalse(volume["empty"])
        self.assertGreater(volume["particles"], 50)
        self.assertEqual(volume["drawn_voxels"], view["drawn_voxels"])
        self.assertGreater(volume["drawn_voxels"], 0)
        # The range is of the drawn voxels: above the threshold (1/m), and a smoke's extinction
        # well below 100 1/m (demo's densest voxel measured 2.7).
        self.assertGreater(volume["extinction_min"], volume["threshold"])
        self.assertGreaterEqual(volume["extinction_max"], volume["extinction_min"])
        self.assertLess(volume["extinction_max"], 100.0)
        self.assertGreater(volume["extinction_integral_m2"], 0.0)
        # A cube: 32 voxels of `voxel` metres on every axis.
        for lo, hi in zip(volume["box_min"], volume["box_max"]):
            self.assertAlmostEqual(hi - lo, volume["resolution"] * volume["voxel"], places=3)
        self.assertGreater(view["voxel_coverage"], 0.0)
        legend = view["legend"]
        self.assertEqual(legend["ramp"], "particle extinction, 1/m")
        self.assertIn("particle volume box", legend["entries"])
        self.assertIn(f"{volume['drawn_voxels']} of 32^3 voxels above", legend["note"])
        self.assertIn("gui: cascades view shows the " + legend["note"], stdout)
        # The scripted click at a drawn voxel reads a voxel above the threshold.
        pick = layout["voxel_pick"]
        self.assertIn("voxel", pick, pick)
        self.assertGreater(pick["value"][0], volume["threshold"])

    def test_particle_lighting_view(self):
        png, layout, _ = scripted_view(self, "demo", "particle-lighting")
        at, lit = render_pixels(png, layout)
        # The per-vertex irradiance / pi, unblended: brighter than the blended smoke of the
        # particles view (opacity 0.45 over black), measured 185..210 at the column.
        self.assertGreater(self.smoke_max(at), 150)
        self.assertEqual(at(*self.GROUND), (0, 0, 0))
        self.assertEqual(at(*self.SKY), (0, 0, 0))
        self.assertLess(len(lit), 160 * 90 // 20)


@unittest.skipIf(XVFB is None, "xvfb-run is missing (install package xvfb: .ci/install-deps)")
class SubsurfaceViews(unittest.TestCase):
    """P23's views. On `demo` (2 GI frames) the one lamp head in view, render pixel (91, 43), is
    the only translucent surface (frosted glass, translucency 0.7); on `cornell` nothing is
    translucent. The cornell run also shows the cascades tab's particle volume empty."""

    LAMP = (91, 43)

    def test_translucency_view(self):
        png, layout, _ = scripted_view(self, "demo", "translucency")
        at, lit = render_pixels(png, layout)
        # 0.7 as grey: 0.7 * 255 = 178.5 (the G-buffer's stored 0.7 rounds to either side).
        grey = at(*self.LAMP)
        self.assertEqual(len(set(grey)), 1, grey)
        self.assertAlmostEqual(grey[0], 178.5, delta=1)
        # Every opaque surface (and the sky) black: only lamp heads lit.
        self.assertEqual(at(*ParticleViews.GROUND), (0, 0, 0))
        self.assertLessEqual(len(lit), 4, lit)

    def test_subsurface_view(self):
        png, layout, _ = scripted_view(self, "demo", "subsurface")
        at, lit = render_pixels(png, layout)
        # Auto-exposed on the pixels the pass lit: the lamp head is the 95th percentile, shown at
        # 0.8 (about 231 in sRGB; measured 224..233), and nothing else is lit.
        self.assertGreater(min(at(*self.LAMP)), 180)
        self.assertEqual(at(*ParticleViews.GROUND), (0, 0, 0))
        self.assertLessEqual(len(lit), 4, lit)

    def test_subsurface_view_is_black_without_translucency(self):
        png, layout, _ = scripted_view(self, "cornell", "subsurface")
        _, lit = render_pixels(png, layout)
        self.assertEqual(lit, [], "the pass adds nothing to an opaque scene")

    def test_thickness_view_and_an_empty_particle_volume(self):
        png, layout, _ = scripted_view(self, "cornell", "thickness", extra=("--texture", "particle-volume"))
        at, _ = render_pixels(png, layout)
        # Twice the distance to the nearest way out of the object the depth buffer shows, black 0
        # to white 2 ssdo.radius: the middle of the back wall is far from its edges (thick,
        # measured 235), the tall block's narrow front face near its own (thin, measured 40); no
        # geometry is dark blue.
        wall, block = at(*MaterialViews.WALL), at(*MaterialViews.BLOCK)
        self.assertEqual(len(set(wall)), 1, wall)
        self.assertEqual(len(set(block)), 1, block)
        self.assertGreater(wall[0], 200)
        self.assertLess(block[0], 100)
        self.assertEqual(at(*MaterialViews.OUTSIDE), (20, 30, 70))
        # The cascades tab on the particle volume of a scene without particles: its empty state.
        view = layout["cascade_view"]
        self.assertEqual(view["texture"], "particle-volume")
        self.assertTrue(view["particle_volume"]["empty"])
        self.assertEqual((view["drawn_voxels"], view["particle_volume"]["particles"]), (0, 0))
        self.assertEqual(view["legend"]["note"], "particle volume: no particles this frame")
        self.assertNotIn("particle volume box", view["legend"]["entries"])


@unittest.skipIf(XVFB is None, "xvfb-run is missing (install package xvfb: .ci/install-deps)")
class DistanceView(unittest.TestCase):
    """The `distance` tab (P24's jump-flood distance fields) in one scripted run on `cornell`: it
    opens on level 0's geometry field, draws the slice (R x R voxel centres), an isosurface and
    gradient arrows, and a click on the slice reads the voxel it was aimed at."""

    def test_distance_tab_draws_the_field_and_a_pick_reads_it(self):
        with tempfile.TemporaryDirectory() as tmp:
            shot = os.path.join(tmp, "shot.png")
            r = under_xvfb("gui", "--scene", "cornell", *RENDER, "--frames", "3", "--view", "distance", "--screenshot", shot)
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
            with open(os.path.join(tmp, "shot.layout.json")) as f:
                layout = json.load(f)
            png = read_png(shot)
        self.assertEqual(layout["view_tab"], "distance")
        self.assertIn("tab/distance", layout["rects"])
        view = layout["distance_view"]
        self.assertTrue(view["shown"], view)
        self.assertEqual((view["level"], view["field"]), (0, "geometry"))
        side = int(round(view["slice_points"] ** 0.5))
        self.assertGreaterEqual(side, 8)
        self.assertEqual(side * side, view["slice_points"])
        self.assertGreater(view["iso_points"], 0, "the box's walls have no 2-voxel isosurface")
        self.assertGreater(view["glyphs"], 0)
        self.assertIn("voxels to the nearest surface", view["legend"]["ramp"])
        # The view's image is not blank.
        rect = layout["rects"]["view-image"]
        _, spread, colours = region_stats(png, int(rect["x"]), int(rect["y"]), int(rect["w"]), int(rect["h"]))
        self.assertGreater(colours, 20, "the distance view looks empty")
        # The aimed click read a voxel of the level, its geometry distance the texture's there when
        # the click landed on the slice itself (the isosurface in front may take it).
        pick = view["pick"]
        self.assertIsNotNone(pick, "the slice's middle voxel is off screen")
        self.assertIn("voxel", pick, pick)
        if pick["voxel"] == pick["aimed_at"]:
            self.assertAlmostEqual(pick["geometry"], pick["aimed_value"], places=3)
        self.assertGreaterEqual(pick["geometry"], 0.0)
        # The centre pixel's march: the Cornell box's walls are diffuse, so the probe says no lobe.
        self.assertEqual(view["march"]["end"], "no-lobe", view["march"])
        self.assertEqual((view["march"]["steps"], view["march"]["spheres"]), (0, 0))

    def test_the_picked_mirror_pixels_march_is_drawn_as_spheres(self):
        """On `cornell-mirror`, --pick on the mirror block's front face: the specular pass's probe
        recorded that pixel's march (the GPU's, one cone at roughness 0.02), the view draws one
        sphere per step with the distance it read as radius, framed from the side, and the steps lie
        on the recorded ray."""
        with tempfile.TemporaryDirectory() as tmp:
            shot = os.path.join(tmp, "shot.png")
            r = under_xvfb("gui", "--scene", "cornell-mirror", *RENDER, "--frames", "3", "--view", "distance",
                           "--pick", "%d,%d" % MaterialViews.BLOCK, "--screenshot", shot)
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
            with open(os.path.join(tmp, "shot.layout.json")) as f:
                layout = json.load(f)
            png = read_png(shot)
        march = layout["distance_view"]["march"]
        self.assertEqual(march["texel"], list(MaterialViews.BLOCK))
        self.assertEqual(march["cones"], 1)
        self.assertGreater(march["steps"], 2, march)
        self.assertEqual(march["spheres"], march["steps"])
        self.assertIn(march["end"], ("covered", "sky", "out-of-steps"))
        o, d = march["origin"], march["direction"]
        self.assertAlmostEqual(sum(c * c for c in d), 1.0, places=4)
        last_t = -1.0
        for step in march["first_steps"]:
            self.assertGreater(step["t"], last_t)
            last_t = step["t"]
            on_ray = [o[i] + d[i] * step["t"] for i in range(3)]
            self.assertLess(max(abs(a - b) for a, b in zip(on_ray, step["point"])), 1e-4, step)
            self.assertGreaterEqual(step["distance_m"], 0.0)
        # The framed march fills the view: many colours, not the empty background.
        rect = layout["rects"]["view-image"]
        _, _, colours = region_stats(png, int(rect["x"]), int(rect["y"]), int(rect["w"]), int(rect["h"]))
        self.assertGreater(colours, 20, "the distance view looks empty")


@unittest.skipIf(XVFB is None, "xvfb-run is missing (install package xvfb: .ci/install-deps)")
class LobesOfParticlesAndBackLight(unittest.TestCase):
    """The lobes tab's particle mode (P22) and back-light mode (P23), one scripted run each."""

    SLAB = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data", "scenes", "json", "slab.json")

    def scripted(self, *args):
        with tempfile.TemporaryDirectory() as tmp:
            shot = os.path.join(tmp, "shot.png")
            r = under_xvfb("gui", *args, *RENDER, "--frames", "2", "--view", "lobes", "--screenshot", shot)
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
            with open(os.path.join(tmp, "shot.layout.json")) as f:
                layout = json.load(f)
            png = read_png(shot)
        rect = layout["rects"]["view-image"]
        _, _, colours = region_stats(png, int(rect["x"]), int(rect["y"]), int(rect["w"]), int(rect["h"]))
        return layout["lobe_view"], colours

    def test_a_pick_in_the_chimney_smoke_draws_its_billboards_vertex_lobes(self):
        """On the demo, the pixel (83, 30) of the 160x90 frame shows the chimney's smoke over the
        sky: particle-light's probe recorded the SH of the particle in front there, the view draws
        its 9 vertex lobes (filling part of the image), each vertex's isotropic irradiance at least
        pi Y0 c0 of its luminance SH less 2 % (the sun's shadowed share only adds), and the
        reference the brightest vertex's pi Y0 c0."""
        view, colours = self.scripted("--scene", "demo", "--lobe-mode", "particle", "--pick", "83,30")
        self.assertEqual(view["mode"], "particle", view["particle"])
        p = view["particle"]
        self.assertTrue(p["available"], p)
        self.assertEqual(len(p["vertices"]), 9)
        self.assertTrue(0 <= p["vertex"] < 9)
        self.assertLess(p["uv"][0] ** 2 + p["uv"][1] ** 2, 1.0)
        pi_y0 = math.pi * 0.282094792
        isotropic = []
        for v in p["vertices"]:
            lum = 0.2126 * v["irradiance"][0] + 0.7152 * v["irradiance"][1] + 0.0722 * v["irradiance"][2]
            self.assertGreaterEqual(lum, pi_y0 * v["sh_luminance"][0] * 0.98, v)
            isotropic.append(pi_y0 * v["sh_luminance"][0])
        self.assertAlmostEqual(p["reference_irradiance"], max(isotropic), places=4)
        self.assertGreater(view["lobe_coverage"], 0.03, "the vertex lobes fill too little of the view")
        self.assertGreater(colours, 20, "the lobes view looks empty")
        self.assertIn("opaque", view["subsurface"]["note"])

    def test_a_pick_on_the_translucent_slab_draws_the_back_light_samples(self):
        """On tests/data/scenes/json/slab.json (a 0.1 m slab of translucency 0.8, the sun behind
        it), the centre pixel lies on the slab: the subsurface pass's probe recorded its march,
        subsurface.steps (4) samples on the view ray at t = thickness (k + 1) / 4, and the view
        draws a lobe for each sample that shows light to the far side. There are no particles."""
        view, colours = self.scripted("--scene", self.SLAB, "--lobe-mode", "subsurface", "--pick", "80,45")
        self.assertEqual(view["mode"], "subsurface", view["subsurface"])
        t = view["subsurface"]
        self.assertTrue(t["available"], t)
        self.assertAlmostEqual(t["translucency"], 0.8, places=5)
        self.assertEqual(len(t["samples"]), 4)
        o, d = t["origin"], t["direction"]
        self.assertLess(abs(o[2] - 0.05), 0.01, "the march starts on the slab's front face (z = 0.05 m)")
        for k, sample in enumerate(t["samples"]):
            self.assertAlmostEqual(sample["t"], t["thickness_m"] * (k + 1) / 4, places=5)
            on_ray = [o[i] + d[i] * sample["t"] for i in range(3)]
            self.assertLess(max(abs(a - b) for a, b in zip(on_ray, sample["point"])), 1e-4, sample)
        shown = sum(1 for sample in t["samples"] if sample["coverage"] > 0)
        self.assertGreater(shown, 0, t)
        self.assertEqual(t["drawn_lobes"], shown)
        self.assertGreater(view["lobe_coverage"], 0.01, "the sample lobes fill too little of the view")
        self.assertGreater(colours, 20, "the lobes view looks empty")
        self.assertFalse(view["particle"]["available"])
        self.assertIn("no particle", view["particle"]["note"])


@unittest.skipIf(XVFB is None, "xvfb-run is missing (install package xvfb: .ci/install-deps)")
class ShaderHotReloadAndConeView(unittest.TestCase):
    """One scripted run (to keep the suite short) on the cones tab, picking a ground pixel, that
    also edits a shader."""

    def run_editing(self, shaders, edit, frames="4"):
        """A scripted run on a copy of shaders/ that applies `edit` once the watcher is up."""
        tmp = os.path.dirname(shaders)
        shot = os.path.join(tmp, "shot.png")
        env = isolated_env(dict(os.environ, CONESCOPE_SHADER_DIR=shaders))
        proc = subprocess.Popen([XVFB, "-a", "-s", "-screen 0 1280x1024x24", EXE, "gui", *RENDER, "--frames", frames,
                                 "--screenshot", shot, "--view", "cones", "--pick", "60,70"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
        for line in proc.stdout:
            if "hot reload watching" in line:
                edit()
                break
        out, err = proc.communicate(timeout=600)
        self.assertEqual(proc.returncode, 0, out + err)
        with open(os.path.join(tmp, "shot.layout.json")) as f:
            layout = json.load(f)
        # The existing screenshot is protected; --force would overwrite it.
        again = under_xvfb("gui", *RENDER, "--frames", "1", "--screenshot", shot)
        self.assertEqual(again.returncode, 2)
        self.assertIn("--force", again.stderr)
        return read_png(shot), layout

    TONEMAP_STORE = "imageStore(out_ldr, pixel, vec4(linear_to_srgb(c), 1.0));"

    def run_editing_tonemap(self, rewrite, frames="4"):
        """run_editing on a copy of shaders/ whose tonemap.comp becomes rewrite(its text)."""
        src = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "shaders")
        with tempfile.TemporaryDirectory() as tmp:
            shaders = os.path.join(tmp, "shaders")
            shutil.copytree(src, shaders)
            tonemap = os.path.join(shaders, "tonemap.comp")

            def edit():
                with open(tonemap) as f:
                    text = f.read()
                self.assertIn(self.TONEMAP_STORE, text)
                with open(tonemap, "w") as f:
                    f.write(rewrite(text))
            return self.run_editing(shaders, edit, frames)

    def test_saved_shader_replaces_the_running_one(self):
        png, layout = self.run_editing_tonemap(
            lambda text: text.replace(self.TONEMAP_STORE, "imageStore(out_ldr, pixel, vec4(1.0, 0.0, 1.0, 1.0));"))
        r = layout["rects"]["viewport-image"]
        for fx, fy in ((0.2, 0.2), (0.5, 0.5), (0.8, 0.7)):
            self.assertEqual(pixel(png, int(r["x"] + fx * r["w"]), int(r["y"] + fy * r["h"])), (255, 0, 255),
                             "the edited tonemap (all magenta) should be running")
        # The cones tab: the centre pixel's cones were picked and drawn.
        self.assertEqual(layout["view_tab"], "cones")
        self.assertTrue(layout["cone_pick"], "pixel 60,70 (the ground) should hit the demo scene")
        self.assertEqual(layout["cone_pixel"], [60, 70])
        v = layout["rects"]["view-image"]
        _, _, colours = region_stats(png, int(v["x"]), int(v["y"]), int(v["w"]), int(v["h"]))
        self.assertGreater(colours, 20, "cone view looks empty")
        check_cone_view(self, layout)
        self.assertEqual(layout["shader_error"], "")
        self.assertIn("reloaded 1 shader(s): tonemap.comp", layout["shader_status"])

    def test_shader_whose_bindings_disagree_with_the_pass_is_refused_and_the_old_one_kept(self):
        # Compiles, but declares a binding the tonemap pass's table does not have.
        def rewrite(text):
            text = text.replace("void main()", "layout(set = 0, binding = 3) uniform sampler2D extra_input;\nvoid main()", 1)
            return text.replace(self.TONEMAP_STORE,
                                "imageStore(out_ldr, pixel, vec4(1.0, 0.0, 1.0, 1.0) + texelFetch(extra_input, pixel, 0));")
        png, layout = self.run_editing_tonemap(rewrite, frames="6")
        self.assertIn("pass 'tonemap' (tonemap.comp): binding 3: the shader declares 'extra_input' as a 2D sampled "
                      "image, the pass's table has no binding 3", layout["shader_error"])
        self.assertIn("the shaders before the reload are kept", layout["shader_error"])
        r = layout["rects"]["viewport-image"]
        self.assertNotEqual(pixel(png, int(r["x"] + 0.5 * r["w"]), int(r["y"] + 0.5 * r["h"])), (255, 0, 255),
                            "the refused tonemap must not be running")
        self.assertEqual(layout["validation_errors"], 0)


@unittest.skipIf(XVFB is None or XDOTOOL is None, "xvfb-run or xdotool is missing (.ci/install-deps installs both)")
class MouseAndKeys(unittest.TestCase):
    """Real input through the X server: a click on the viewport picks that pixel's cones, W flies."""

    def test_click_picks_the_pixels_cones_and_w_flies_forward(self):
        with tempfile.TemporaryDirectory() as tmp:
            shot = os.path.join(tmp, "input.png")
            proc, xdo, window = gui_for_input(["gui", *RENDER, "--frames", "5", "--screenshot", shot], "first frame shown")
            xdo("windowfocus", "--sync", window)
            # Render pixel (60, 70) of 160x90 (the ground) in the viewport image, whose rect the
            # sidecar reports: window (244, 342).
            click = (244, 342)
            xdo("mousemove", "--window", window, str(click[0]), str(click[1]))
            xdo("click", "1")
            xdo("keydown", "w")
            xdo("sleep", "0.6")
            xdo("keyup", "w")
            out, err = proc.communicate(timeout=600)
            self.assertEqual(proc.returncode, 0, out + err)
            with open(os.path.join(tmp, "input.layout.json")) as f:
                layout = json.load(f)

        r = layout["rects"]["viewport-image"]
        expected = [int((click[0] - r["x"]) / r["w"] * 160), int((click[1] - r["y"]) / r["h"] * 90)]
        self.assertEqual(layout["cone_picked_by"], "click")
        self.assertEqual(layout["cone_pixel"], expected)
        self.assertTrue(layout["cone_pick"])
        self.assertEqual(layout["view_tab"], "cones", "a pick opens the cone view")
        # W moved the eye towards the target (2 m/s for about 0.6 s), the view direction unchanged.
        eye, target = layout["camera"]["eye"], layout["camera"]["target"]
        start, start_target = layout["scene_camera"]["eye"], layout["scene_camera"]["target"]
        moved = [e - s for e, s in zip(eye, start)]
        forward = [t - e for t, e in zip(start_target, start)]
        norm = lambda v: sum(c * c for c in v) ** 0.5
        self.assertGreater(norm(moved), 0.3, f"the eye did not move: {eye}")
        self.assertLess(norm(moved), 5.0)
        cos = sum(m * f for m, f in zip(moved, forward)) / (norm(moved) * norm(forward))
        self.assertGreater(cos, 0.999, f"the eye moved {moved}, not forward {forward}")
        new_forward = [t - e for t, e in zip(target, eye)]
        cos_view = sum(a * b for a, b in zip(new_forward, forward)) / (norm(new_forward) * norm(forward))
        self.assertGreater(cos_view, 0.9999, "flying forward must not turn the camera")


class GuiRefusals(unittest.TestCase):
    def expect_refused(self, args, fragment):
        r = conescope("gui", *args)
        self.assertEqual(r.returncode, 2, f"{args}: {r.stdout} {r.stderr}")
        self.assertIn(fragment, r.stderr, args)

    def test_bad_flags(self):
        with tempfile.TemporaryDirectory() as tmp:
            self.expect_refused(["--view", "nope", "--frames", "1"], "--view nope")
            self.expect_refused(["--texture", "nope"], "--texture nope")
            self.expect_refused(["--cascade-mode", "blobs"], "--cascade-mode blobs")
            self.expect_refused(["--cone-colour", "pink"], "--cone-colour pink")
            self.expect_refused([*RENDER, "--frames", "1", "--pick", "160,10"], "--pick 160,10")
            self.expect_refused([*RENDER, "--frames", "1", "--pick", "a,b"], "--pick a,b")
            self.expect_refused(["--frames", "0"], "--frames 0")
            self.expect_refused(["--frames", "1", "--screenshot", os.path.join(tmp, "missing", "s.png")], "does not exist")
            self.expect_refused(["--frames", "1", "--screenshot", os.path.join(tmp, "s.jpg")], ".png")
            self.expect_refused(["--screenshot", os.path.join(tmp, "s.png")], "--frames")
            existing = os.path.join(tmp, "old.png")
            with open(existing, "w") as f:
                f.write("keep")
            self.expect_refused(["--frames", "1", "--screenshot", existing], "--force")
            with open(existing) as f:
                self.assertEqual(f.read(), "keep")
            self.expect_refused(["--size", "tiny"], "--size tiny")

    def test_no_display_says_so(self):
        env = {k: v for k, v in isolated_env().items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
        r = conescope("gui", *RENDER, "--frames", "1", env=env)
        self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
        self.assertIn("cannot open a window", r.stderr)
        self.assertIn("xvfb-run", r.stderr)
        self.assertIn("conescope run", r.stderr)

    def test_help(self):
        r = conescope("gui", "--help")
        self.assertEqual(r.returncode, 0)
        for flag in ("--frames", "--screenshot", "--view", "--texture", "--cascade-mode", "--size"):
            self.assertIn(flag, r.stdout)


if __name__ == "__main__":
    unittest.main()
