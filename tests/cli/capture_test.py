"""Capture CLI tests: `record`, `replay` (--check, --from/--to, --update-reference), `compare`,
the damaged-file corpus, and a recording killed with SIGKILL. They drive the real executable
($CONESCOPE) and read the capture files with Python's own sqlite3, as a user could."""
import hashlib
import json
import os
import shutil
import signal
import sqlite3
import subprocess
import tempfile
import time
import unittest

EXE = os.environ["CONESCOPE"]
DATA = os.environ["CONESCOPE_TEST_DATA"]
DAMAGED = os.path.join(DATA, "captures", "damaged")
SAMPLES = os.environ["CONESCOPE_SAMPLES"]
# Small, coarse cascades (16^3 voxels of 8 cm, 3 levels) keep a frame near 50 ms on lavapipe and
# still hold the whole box, so every pass has something to show.
FAST = ["--scene", "cornell", "--size", "64x36", "--set", "cascades.resolution=16", "--set", "cascades.count=3",
        "--set", "cascades.voxel_size=0.08"]


def conescope(*args, timeout=300):
    return subprocess.run([EXE, *args], capture_output=True, text=True, timeout=timeout)


def md5(path):
    with open(path, "rb") as f:
        return hashlib.md5(f.read()).hexdigest()


def query(path, sql, *params):
    db = sqlite3.connect("file:" + path + "?mode=ro", uri=True)
    try:
        return db.execute(sql, params).fetchall()
    finally:
        db.close()


def edit(path, sql, *params):
    db = sqlite3.connect(path)
    db.execute(sql, params)
    db.commit()
    db.close()


class RecordAndReplay(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.capture = os.path.join(cls.tmp.name, "a.capture")
        cls.record = conescope("record", *FAST, "--frames", "4", "--store", "final,passes", "--set-at",
                               "2:trace.scale=1", "--validate", "-o", cls.capture)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def copy(self, name):
        path = os.path.join(self.tmp.name, name)
        shutil.copyfile(self.capture, path)
        return path

    def test_record_writes_a_versioned_sqlite_capture(self):
        self.assertEqual(self.record.returncode, 0, self.record.stderr)
        self.assertIn("wrote " + self.capture, self.record.stdout)
        self.assertEqual(query(self.capture, "PRAGMA user_version"), [(1,)])
        self.assertEqual(query(self.capture, "PRAGMA application_id"), [(0x43534350,)])
        (fmt, w, h, planned, finished, source, blob_len), = query(
            self.capture, "SELECT format, width, height, frames_planned, finished_utc, scene_source, length(scene_blob)"
            " FROM capture")
        self.assertEqual((fmt, w, h, planned), ("conescope-capture", 64, 36, 4))
        self.assertTrue(finished)
        self.assertEqual((source, blob_len), ("builtin:cornell", 0))  # a built-in scene is named, not embedded
        self.assertEqual(query(self.capture, "SELECT count(*) FROM frame"), [(4,)])
        changes = dict(query(self.capture, "SELECT frame, param_changes_json FROM frame"))
        self.assertEqual(json.loads(changes[2]), {"trace.scale": "1"})
        self.assertEqual(json.loads(changes[0]), {})
        params = json.loads(query(self.capture, "SELECT params_json FROM capture")[0][0])
        self.assertEqual(params["cascades.resolution"], "16")
        passes = [p for (p,) in query(self.capture, "SELECT pass FROM pass_timing WHERE frame = 0 ORDER BY pass_index")]
        self.assertEqual(passes[-1], "tonemap")
        self.assertIn("screen-trace", passes)
        self.assertIn("upscale", passes)
        # trace.scale is not live: the recording starts a new renderer for frame 2, with no upscale.
        self.assertIn("frame 2: a parameter that is not live changed: new renderer", self.record.stdout)
        later = [p for (p,) in query(self.capture, "SELECT pass FROM pass_timing WHERE frame = 2")]
        self.assertNotIn("upscale", later)
        self.assertIn("screen-trace", later)
        names = [n for (n,) in query(self.capture, "SELECT name FROM output WHERE frame = 3")]
        self.assertIn("final", names)
        self.assertIn("final-ldr", names)
        self.assertIn("pass/gbuffer/gbuffer-albedo", names)
        stored = [n for (n,) in query(self.capture, "SELECT name FROM image WHERE frame = 3")]
        self.assertIn("final", stored)
        self.assertIn("pass/screen-trace/screen-trace-irradiance", stored)

    def test_replay_twice_matches_the_recording_and_itself(self):
        reports = []
        for i in range(2):
            out = os.path.join(self.tmp.name, "replay%d" % i)
            r = conescope("replay", self.capture, "--check", "--validate", "--out", out)
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
            self.assertIn("check passed", r.stdout)
            self.assertIn("same device and driver", r.stdout)
            self.assertIn("ratio", r.stdout)  # timings as ratios
            with open(os.path.join(out, "replay.json")) as f:
                reports.append(json.load(f))
            self.assertTrue(os.path.isfile(os.path.join(out, "final.png")))
        for rep in reports:
            self.assertEqual(rep["schema"], "conescope-replay/1")
            self.assertEqual(rep["mismatches"], 0)
            self.assertTrue(rep["same_device"])
            self.assertEqual(len(rep["frames"]), 4)
            self.assertTrue(all(o["match"] and o["compared"] == "hash" for f in rep["frames"] for o in f["outputs"]))
        # Both runs hashed equal to the recorded hashes, hence to each other.
        self.assertEqual(reports[0]["outputs_compared"], reports[1]["outputs_compared"])

    def test_replaying_never_modifies_the_capture(self):
        before = md5(self.capture)
        r = conescope("replay", self.capture, "--to", "1")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(md5(self.capture), before)
        self.assertFalse(os.path.exists(self.capture + "-journal"))

    def test_from_to_rebuilds_state_then_checks(self):
        r = conescope("replay", self.capture, "--check", "--from", "2", "--to", "3")
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn("frames 0..1 run first", r.stdout)
        self.assertIn("replaying frames 2..3", r.stdout)

    def test_a_changed_output_fails_the_check_naming_frame_pass_and_amount(self):
        path = self.copy("tampered.capture")
        name = "pass/screen-trace/screen-trace-irradiance"
        edit(path, "UPDATE output SET hash = '0000000000000000' WHERE frame = 1 AND name = ?", name)
        # The stored image changes too, so the check can say by how much.
        edit(path, "UPDATE image SET data = zeroblob(length(data)) WHERE frame = 1 AND name = ?", name)
        r = conescope("replay", path, "--check")
        self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
        self.assertIn("MISMATCH frame 1 " + name + ": hash differs (relative RMSE", r.stdout)
        self.assertIn("check FAILED: 1 of", r.stdout)
        self.assertIn("--update-reference", r.stdout)
        # On purpose: --update-reference re-records the expected outputs, then the check passes.
        u = conescope("replay", path, "--update-reference")
        self.assertEqual(u.returncode, 0, u.stdout + u.stderr)
        self.assertIn("updated the reference outputs", u.stdout)
        self.assertFalse(os.path.exists(path + ".update-tmp"))
        c = conescope("replay", path, "--check")
        self.assertEqual(c.returncode, 0, c.stdout + c.stderr)
        # The updated capture keeps the inputs and the kinds of stored images.
        self.assertEqual(query(path, "SELECT count(*) FROM image"), query(self.capture, "SELECT count(*) FROM image"))
        self.assertEqual(query(path, "SELECT param_changes_json FROM frame WHERE frame = 2"),
                         query(self.capture, "SELECT param_changes_json FROM frame WHERE frame = 2"))

    def test_another_device_compares_stored_images_by_the_metric(self):
        path = self.copy("other-device.capture")
        edit(path, "UPDATE capture SET device_name = 'Some GPU', driver = 'other driver'")
        edit(path, "DELETE FROM image WHERE name = 'final-ldr'")  # leaves final-ldr a hash only
        out = os.path.join(self.tmp.name, "other")
        r = conescope("replay", path, "--check", "--out", out)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn("another device", r.stdout)
        with open(os.path.join(out, "replay.json")) as f:
            rep = json.load(f)
        outputs = [o for fr in rep["frames"] for o in fr["outputs"]]
        by_metric = [o for o in outputs if o["compared"] == "relative-rmse"]
        self.assertTrue(by_metric)
        self.assertTrue(all(o["relative_rmse"] == 0.0 for o in by_metric))  # the same device really
        self.assertTrue(all(o["compared"] == "no" for o in outputs if o["name"] == "final-ldr"))  # not comparable
        self.assertEqual(rep["outputs_not_compared"], 4)
        # A stored image off by more than the tolerance fails.
        edit(path, "UPDATE capture SET tolerance = 0.001")
        edit(path, "UPDATE image SET data = zeroblob(length(data)) WHERE frame = 3 AND name = 'final'")
        bad = conescope("replay", path, "--check")
        self.assertEqual(bad.returncode, 1, bad.stdout + bad.stderr)
        self.assertIn("MISMATCH frame 3 final: relative RMSE above the capture's tolerance", bad.stdout)

    def test_recording_never_overwrites_without_force(self):
        path = self.copy("existing.capture")
        before = md5(path)
        r = conescope("record", *FAST, "--frames", "1", "-o", path)
        self.assertEqual(r.returncode, 2)
        self.assertIn("file exists; pass --force", r.stderr)
        self.assertEqual(md5(path), before)
        mine = os.path.join(self.tmp.name, "notes.txt")
        with open(mine, "w") as f:
            f.write("mine")
        self.assertEqual(conescope("record", *FAST, "--frames", "1", "-o", mine).returncode, 2)
        with open(mine) as f:
            self.assertEqual(f.read(), "mine")
        forced = conescope("record", *FAST, "--frames", "1", "--force", "-o", path)
        self.assertEqual(forced.returncode, 0, forced.stderr)
        self.assertEqual(query(path, "SELECT count(*) FROM frame"), [(1,)])

    def test_compare_reports_parameter_change_timing_ratios_and_image_differences(self):
        b = os.path.join(self.tmp.name, "b.capture")
        r = conescope("record", *FAST, "--frames", "4", "--store", "final,passes", "--set-at", "2:trace.scale=1",
                      "--set", "trace.bias=1.5", "-o", b)
        self.assertEqual(r.returncode, 0, r.stderr)
        report = os.path.join(self.tmp.name, "compare.json")
        c = conescope("compare", self.capture, b, "--json", report)
        self.assertEqual(c.returncode, 0, c.stdout + c.stderr)
        self.assertIn("parameter ", c.stdout)
        self.assertIn("ratio", c.stdout)
        self.assertIn("relative RMSE", c.stdout)
        with open(report) as f:
            rep = json.load(f)
        self.assertEqual(rep["schema"], "conescope-compare/1")
        self.assertEqual(len(rep["param_differences"]), 1)
        self.assertGreater(rep["outputs_differ"], 0)
        self.assertTrue(any(d["relative_rmse"] and d["relative_rmse"] > 0 for d in rep["differences"]))
        self.assertTrue(all(t["ratio"] is None or t["ratio"] > 0 for t in rep["timings"]))
        again = conescope("compare", self.capture, b, "--json", report)
        self.assertEqual(again.returncode, 2)
        self.assertIn("--json " + report + ": file exists", again.stderr)
        other = os.path.join(self.tmp.name, "demo.capture")
        self.assertEqual(conescope("record", "--scene", "demo", "--size", "64x36", "--frames", "1", "--set",
                                   "cascades.resolution=16", "-o", other).returncode, 0)
        d = conescope("compare", self.capture, other)
        self.assertEqual(d.returncode, 2)
        self.assertIn("not captures of the same inputs: the scenes differ", d.stderr)

    def test_particles_replay_hash_for_hash(self):
        # P22: a scene file with an emitter is embedded with the emitters (scene blob layout 4),
        # and its replay simulates the same particles: every output, the final image that holds
        # them included, hashes as recorded.
        path = os.path.join(self.tmp.name, "particles.capture")
        scene = os.path.join(DATA, "scenes", "json", "particles.json")
        r = conescope("record", "--scene", scene, "--size", "64x36", "--frames", "3", "--set", "cascades.resolution=16",
                      "--set", "cascades.count=3", "--validate", "-o", path)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        (layout,), = query(path, "SELECT hex(substr(scene_blob, 1, 4)) FROM capture")
        self.assertEqual(layout, "04000000")
        passes = [p for (p,) in query(path, "SELECT pass FROM pass_timing WHERE frame = 2")]
        self.assertIn("particles", passes)
        r = conescope("replay", path, "--check", "--validate", "--out", os.path.join(self.tmp.name, "particles-replay"))
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn("check passed", r.stdout)

    def test_moved_objects_fail_the_check(self):
        # The demo sample has walking capsules and moving meshes; its recorded positions are checked.
        path = os.path.join(self.tmp.name, "moved.capture")
        shutil.copyfile(os.path.join(SAMPLES, "demo-orbit.capture"), path)
        objects = json.loads(query(path, "SELECT objects_json FROM frame WHERE frame = 1")[0][0])
        self.assertTrue(any(o["kind"] == "capsule" for o in objects))
        self.assertTrue(any(o["kind"] == "mesh" and len(o["values"]) == 16 for o in objects))
        capsule = next(o for o in objects if o["kind"] == "capsule")
        capsule["values"][0] += 0.5
        edit(path, "UPDATE frame SET objects_json = ? WHERE frame = 1", json.dumps(objects))
        r = conescope("replay", path, "--check", "--to", "1")
        self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
        self.assertIn("MISMATCH frame 1 objects: capsule '%s' is off by up to 0.5 m" % capsule["name"], r.stdout)

    def test_bad_replay_flags(self):
        for args, fragment in [
            (["--from", "9"], "--from 9: the capture has frames 0..3"),
            (["--from", "2", "--to", "1"], "--to 1: expected a frame from 2 to 3"),
            (["--update-reference", "--check"], "cannot be combined"),
            (["--from", "x"], "--from"),
        ]:
            r = conescope("replay", self.capture, *args)
            self.assertEqual(r.returncode, 2, args)
            self.assertIn(fragment, r.stderr, args)


class BadInput(unittest.TestCase):
    def test_bad_record_flags_exit_2_before_writing(self):
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "x.capture")
            for args, fragment in [
                (["--frames", "2", "--set-at", "trace.scale=1"], "expected FRAME:name=value"),
                (["--frames", "2", "--set-at", "5:trace.scale=1"], "frame 5 is outside the recording's frames 0..1"),
                (["--frames", "2", "--set-at", "x:trace.scale=1"], "'x' is not a frame number"),
                (["--frames", "2", "--set-at", "1:no.such=1"], "no.such"),
                (["--frames", "2", "--set-at", "1:trace.scale=banana"], "trace.scale"),
                (["--frames", "2", "--store", "everything"], "--store everything: expected final, passes or none"),
                (["--frames", "2", "--cascades", "sparkles"], "--cascades sparkles: unknown texture"),
                (["--frames", "2", "--cascades", "occlusion", "--cascade-frames", "4"], "--cascade-frames 4"),
                (["--frames", "2", "--camera-path", os.path.join(tmp, "none.json")], "--camera-path"),
                (["--frames", "2", "--tolerance", "-1"], "--tolerance"),
                (["--frames", "0"], "--frames 0"),
            ]:
                r = conescope("record", *FAST, *args, "-o", out)
                self.assertEqual(r.returncode, 2, (args, r.stderr))
                self.assertIn(fragment, r.stderr, args)
                self.assertFalse(os.path.exists(out), args)
            r = conescope("record", *FAST, "--frames", "1", "-o", os.path.join(tmp, "no", "dir", "x.capture"))
            self.assertEqual(r.returncode, 2)
            self.assertIn("does not exist", r.stderr)
            r = conescope("record", *FAST, "--frames", "1")
            self.assertEqual(r.returncode, 2)
            self.assertIn("-o", r.stderr)

    def test_every_damaged_capture_is_refused_by_name(self):
        with open(os.path.join(DAMAGED, "manifest.json")) as f:
            manifest = json.load(f)
        self.assertGreaterEqual(len(manifest), 20)
        for name, fragment in sorted(manifest.items()):
            path = os.path.join(DAMAGED, name)
            before = md5(path)
            for command in (["replay", path, "--check"], ["compare", path, path]):
                r = conescope(*command)
                self.assertEqual(r.returncode, 2, (name, command, r.stdout, r.stderr))
                self.assertIn(path + ": ", r.stderr, name)
                self.assertIn(fragment, r.stderr, name)
            self.assertEqual(md5(path), before, name + " was modified")

    def test_missing_capture(self):
        r = conescope("replay", "/nonexistent.capture")
        self.assertEqual(r.returncode, 2)
        self.assertIn("/nonexistent.capture: no such file", r.stderr)


class KilledRecording(unittest.TestCase):
    def test_sigkill_mid_recording_still_replays_its_complete_frames(self):
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "killed.capture")
            proc = subprocess.Popen([EXE, "record", *FAST, "--frames", "500", "-o", path],
                                    stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            frames = 0
            deadline = time.time() + 120
            while time.time() < deadline and frames < 3:
                time.sleep(0.2)
                try:
                    frames = query(path, "SELECT count(*) FROM frame")[0][0]
                except sqlite3.Error:
                    pass  # not created yet, or mid-transaction
            proc.send_signal(signal.SIGKILL)
            proc.wait()
            self.assertGreaterEqual(frames, 3, "the recording did not get going")
            before = md5(path)
            r = conescope("replay", path, "--check")
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
            self.assertTrue("did not finish" in r.stdout or "was interrupted" in r.stdout, r.stdout)
            self.assertIn("check passed", r.stdout)
            self.assertEqual(md5(path), before, "replay modified the killed recording")


if __name__ == "__main__":
    unittest.main()
