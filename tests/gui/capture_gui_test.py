"""The Capture panel under Xvfb: the Record button (scripted with --record) writes a capture that
`conescope replay --check` reproduces hash for hash, and an open capture (--capture,
--capture-frame) shows a frame's stored image in the viewport and its stored cascade texture in
the cascades view without re-running it; and the refusals of those flags."""
import json
import os
import sqlite3
import tempfile
import unittest

from gui_test import EXE, XVFB, conescope, pixel, read_png, under_xvfb

SAMPLES = os.environ["CONESCOPE_SAMPLES"]
DAMAGED = os.path.join(os.environ["CONESCOPE_TEST_DATA"], "captures", "damaged")
# Small, coarse cascades: a GI frame near 50 ms on lavapipe.
FAST = ["--scene", "cornell", "--size", "64x36", "--set", "cascades.resolution=16", "--set", "cascades.count=3",
        "--set", "cascades.voxel_size=0.08"]


def query(path, sql, *params):
    db = sqlite3.connect("file:" + path + "?mode=ro", uri=True)
    try:
        return db.execute(sql, params).fetchall()
    finally:
        db.close()


@unittest.skipIf(XVFB is None, "xvfb-run is missing (install package xvfb: .ci/install-deps)")
class CapturePanel(unittest.TestCase):
    def test_recording_from_the_gui_replays_hash_for_hash(self):
        with tempfile.TemporaryDirectory() as tmp:
            capture = os.path.join(tmp, "gui.capture")
            shot = os.path.join(tmp, "rec.png")
            r = under_xvfb("gui", *FAST, "--frames", "4", "--record", capture, "--screenshot", shot)
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
            with open(os.path.join(tmp, "rec.layout.json")) as f:
                layout = json.load(f)
            self.assertEqual(layout["recording"]["frames"], 4)
            self.assertIn("Capture", layout["rects"])
            self.assertIn("capture-record", layout["rects"])
            self.assertEqual(query(capture, "SELECT camera_path, frames_planned FROM capture"), [("gui", 0)])
            self.assertEqual(query(capture, "SELECT count(*) FROM frame"), [(4,)])
            self.assertEqual(query(capture, "SELECT count(*) FROM image WHERE name IN ('final', 'final-ldr')"), [(8,)])
            self.assertIsNotNone(query(capture, "SELECT finished_utc FROM capture")[0][0])
            replay = conescope("replay", capture, "--check")
            self.assertEqual(replay.returncode, 0, replay.stdout + replay.stderr)
            outputs = query(capture, "SELECT count(*) FROM output")[0][0]
            self.assertGreaterEqual(outputs, 4 * 12)  # final, final-ldr and every pass's image, per frame
            self.assertIn("check passed: %d output(s) match" % outputs, replay.stdout)

    def test_an_open_capture_shows_its_stored_frame_and_cascades(self):
        sample = os.path.join(SAMPLES, "cornell-walk-cascades.capture")
        with tempfile.TemporaryDirectory() as tmp:
            shot = os.path.join(tmp, "open.png")
            r = under_xvfb("gui", *FAST, "--frames", "1", "--capture", sample, "--capture-frame", "1", "--screenshot", shot)
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
            with open(os.path.join(tmp, "open.layout.json")) as f:
                layout = json.load(f)
            c = layout["capture"]
            self.assertEqual((c["frame"], c["frames"], c["message"]), (1, 2, ""))
            self.assertTrue(c["stored_image_in_viewport"])
            self.assertEqual(c["cascade_texture"], "occlusion")
            self.assertEqual(layout["view_tab"], "cascades")
            # The viewport shows the capture's stored final-ldr of frame 1, not the live 64x36 render.
            (w, h, data), = query(sample, "SELECT width, height, data FROM image WHERE frame = 1 AND name = 'final-ldr'")
            self.assertEqual(c["image_size"], {"w": w, "h": h})
            png = read_png(shot)
            r = layout["rects"]["viewport-image"]
            self.assertAlmostEqual(r["w"] / r["h"], w / h, delta=0.02)
            diffs = []
            for y in range(1, h, 3):
                for x in range(1, w, 3):
                    sx, sy = int(r["x"] + (x + 0.5) * r["w"] / w), int(r["y"] + (y + 0.5) * r["h"] / h)
                    stored = data[(y * w + x) * 4:(y * w + x) * 4 + 3]
                    diffs.append(sum(abs(p - q) for p, q in zip(pixel(png, sx, sy), stored)) / 3.0)
            self.assertLess(sum(diffs) / len(diffs), 2.0, "the viewport is not the stored image")


class CaptureFlagRefusals(unittest.TestCase):
    def expect_refused(self, args, fragment):
        r = conescope("gui", *args)
        self.assertEqual(r.returncode, 2, f"{args}: {r.stdout} {r.stderr}")
        self.assertIn(fragment, r.stderr, args)

    def test_bad_capture_flags(self):
        sample = os.path.join(SAMPLES, "cornell-static.capture")
        with tempfile.TemporaryDirectory() as tmp:
            existing = os.path.join(tmp, "mine.capture")
            with open(existing, "w") as f:
                f.write("mine")
            self.expect_refused(["--frames", "1", "--record", existing], "--record " + existing + ": file exists")
            with open(existing) as f:
                self.assertEqual(f.read(), "mine")
            self.expect_refused(["--record", os.path.join(tmp, "no", "x.capture")], "does not exist")
            self.expect_refused(["--capture", os.path.join(DAMAGED, "truncated-mid-page.capture")], "truncated capture")
            self.expect_refused(["--capture", os.path.join(tmp, "none.capture")], "no such file")
            self.expect_refused(["--capture", sample, "--capture-frame", "9"], "--capture-frame 9")
            self.expect_refused(["--capture-frame", "1"], "--capture-frame: needs --capture")


if __name__ == "__main__":
    unittest.main()
