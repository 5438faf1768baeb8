"""CLI tests: drive the real `conescope` executable (path in $CONESCOPE) and check what it writes
and how it refuses bad input. Small sizes and few frames keep this quick on lavapipe."""
import json
import os
import re
import shutil
import subprocess
import tempfile
import unittest

EXE = os.environ["CONESCOPE"]
DATA = os.environ["CONESCOPE_TEST_DATA"]
SMALL = ["--size", "160x90", "--frames", "3"]
VOXELIZE_CHAIN = ["cascade-voxelize-clear", "cascade-voxelize", "cascade-solid-fill", "cascade-resolve"]
CASCADE_PASSES = ["cascade-scroll", "cascade-scroll-commit", *VOXELIZE_CHAIN, "cascade-light",
                  "cascade-light-fill", "cascade-light-commit", "cascade-propagate", "cascade-precombine", "cascade-far",
                  "cascade-sh", "cascade-jfa-seed", "cascade-jfa-step", "cascade-distance"]
# P19-P21: off by default, so they take no samples here.
OCCLUSION_PASSES = ["ssdo", "capsule-occlusion", "dynamic-occlusion"]
# "subsurface" (P23) runs here because the demo's lamp heads are translucent.
SCREEN_PASSES = ["screen-trace", "fail-reset", "upscale", "fail-args", "fail-trace", "fail-count-readback", "specular",
                 "subsurface", "combine"]
# P22: the occlusion volume first (group cascade-update), the light and the draw after combine;
# the demo has particles (smoke, dust), so they run every frame.
PARTICLE_VOLUME = ["particle-volume"]
PARTICLE_PASSES = ["particle-light", "particle-bin", "particles"]


def conescope(*args, timeout=300):
    return subprocess.run([EXE, *args], capture_output=True, text=True, timeout=timeout)


class RunWritesEverything(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.out = os.path.join(cls.tmp.name, "run")
        cls.result = conescope("run", "--scene", "demo", *SMALL, "--out", cls.out, "--validate", "--dump-passes")

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_exit_code_and_device_line(self):
        self.assertEqual(self.result.returncode, 0, self.result.stderr)
        self.assertIn("device 0:", self.result.stdout)
        self.assertIn("validation on", self.result.stdout)
        self.assertNotIn("validation error", self.result.stderr)

    def test_prints_the_pass_table_with_budget_groups(self):
        for word in ("gbuffer", "preview-direct", "tonemap", "cascade-update", "screen-trace", "specular",
                     "upscale-combine", "budget ms"):
            self.assertIn(word, self.result.stdout)

    def test_every_file_is_written(self):
        for name in ("final.exr", "final.png", "timings.json", "trace.json",
                     "passes/gbuffer/gbuffer-albedo.exr", "passes/gbuffer/gbuffer-normal.exr",
                     "passes/gbuffer/gbuffer-depth.exr", "passes/gbuffer/gbuffer-emission.exr",
                     "passes/combine/final-radiance.exr", "passes/tonemap/final-ldr.png",
                     "passes/screen-trace/screen-trace-irradiance.exr", "passes/upscale/fail-mask.exr"):
            path = os.path.join(self.out, name)
            self.assertTrue(os.path.isfile(path), name)
            self.assertGreater(os.path.getsize(path), 100, name)
        with open(os.path.join(self.out, "final.png"), "rb") as f:
            self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
        with open(os.path.join(self.out, "final.exr"), "rb") as f:
            self.assertEqual(f.read(4), b"\x76\x2f\x31\x01")  # OpenEXR magic
        leftovers = [n for n in os.listdir(self.out) if ".tmp-" in n]
        self.assertEqual(leftovers, [], "temporary files left behind")

    def test_timings_json_schema(self):
        with open(os.path.join(self.out, "timings.json")) as f:
            t = json.load(f)
        self.assertEqual(t["schema"], "conescope-timings/1")
        self.assertIn("llvmpipe", t["device"]["name"].lower() + t["device"]["driver"].lower())
        self.assertEqual(t["size"], {"width": 160, "height": 90})
        self.assertEqual(t["frames"], 3)
        self.assertEqual(t["validation"], {"enabled": True, "errors": 0})
        names = [p["name"] for p in t["passes"]]
        self.assertEqual(names, PARTICLE_VOLUME + CASCADE_PASSES + ["gbuffer"] + OCCLUSION_PASSES + SCREEN_PASSES +
                         PARTICLE_PASSES + ["preview-direct", "tonemap"])
        for p in t["passes"]:
            # scroll: only on frames where a level moves; preview-direct: a debug view. The
            # occlusion passes run every frame: the demo scene turns them on.
            if p["name"].startswith("cascade-scroll") or p["name"] == "preview-direct":
                self.assertEqual(p["samples"], 0, p["name"])
                continue
            self.assertEqual(p["samples"], 3, p["name"])
            for key in ("gpu_ms", "cpu_ms"):
                s = p[key]
                self.assertLessEqual(s["min"], s["median"])
                self.assertLessEqual(s["median"], s["max"])
            self.assertGreater(p["gpu_ms"]["min"], 0.0, p["name"])
        groups = {g["name"]: g for g in t["groups"]}
        self.assertEqual([groups[n]["budget_ms"] for n in ("cascade-update", "screen-trace", "specular", "upscale-combine")],
                         [3.0, 3.0, 3.5, 2.5])
        self.assertGreater(groups["other"]["measured_median_ms"], 0.0)
        self.assertGreater(groups["cascade-update"]["measured_median_ms"], 0.0)
        self.assertGreater(groups["screen-trace"]["measured_median_ms"], 0.0)
        self.assertGreater(groups["upscale-combine"]["measured_median_ms"], 0.0)
        # P24: the jump flood (3 passes) and the march.
        self.assertGreater(groups["specular"]["measured_median_ms"], 0.0)
        self.assertEqual(groups["specular"]["passes"], 4)
        # P5 (ctz): frames 0, 1, 2 update levels 5, 0, 1.
        self.assertEqual([f["cascade_levels"] for f in t["per_frame"]], [[5], [0], [1]])
        for f in t["per_frame"]:
            self.assertGreater(f["cascade_update_gpu_ms"], 0.0)
            self.assertGreater(f["fail_pixels"], 0)  # the demo has depth edges
        resources = {r["name"]: r["bytes"] for r in t["memory"]["resources"]}
        self.assertGreaterEqual(resources["gbuffer-albedo"], 160 * 90 * 8)
        self.assertGreaterEqual(resources["cascade-albedo"], 192 * 192 * 32 * 4)  # RGBA8
        self.assertGreaterEqual(resources["cascade-precombined"], 512 * 192 * 32 * 8)
        # The light pass's `*_next` scratch holds the one level a ctz frame updates (issue 13).
        self.assertEqual(resources["cascade-direct-light-next"], 192 * 32 * 32 * 8)
        # P19-P21's images are in the ledger (made at set-up, with the occlusion on or off): the
        # 16-deep array and the SSDO's SH, curvature and thickness, at half of 160x90
        # (ssdo.half_resolution).
        self.assertGreaterEqual(resources["occlusion-array"], 80 * 45 * 16)
        self.assertGreaterEqual(resources["ssdo-visibility"], 80 * 45 * 8)
        self.assertGreaterEqual(resources["ssdo-curvature"], 80 * 45)
        self.assertGreaterEqual(resources["ssdo-thickness"], 80 * 45 * 4)
        self.assertEqual(t["memory"]["total_bytes"], sum(resources.values()))
        self.assertEqual(t["params"]["tonemap.operator"], "aces")
        # P21's bake at load, one grid per dynamic mesh of the demo, at the default 16^3 x 128 rays.
        setup = t["setup"]
        self.assertEqual(setup["dynamic_grids"], 2)
        self.assertEqual([m["mesh"] for m in setup["dynamic_meshes"]], ["float-block", "cart"])
        self.assertEqual((setup["dynamic_bake_resolution"], setup["dynamic_bake_rays"]), (16, 128))
        self.assertGreater(setup["dynamic_bake_ms"], 0.0)
        self.assertAlmostEqual(setup["dynamic_bake_ms"], sum(m["bake_ms"] for m in setup["dynamic_meshes"]), places=6)
        for m in setup["dynamic_meshes"]:
            self.assertGreater(m["bake_ms"], 0.0, m["mesh"])
            self.assertLess(m["interior_texels"], 16 ** 3, m["mesh"])

    def test_trace_json_has_gpu_and_cpu_tracks(self):
        with open(os.path.join(self.out, "trace.json")) as f:
            trace = json.load(f)
        events = [e for e in trace["traceEvents"] if e["ph"] == "X"]
        gpu = [e for e in events if e["cat"] == "gpu"]
        cpu = [e for e in events if e["cat"] == "cpu"]
        # One event per pass run. Frames 0, 1, 2 update levels 5, 0, 1 (ctz), each filled for the
        # first time: the voxelize chain runs once a frame; propagation runs from the level
        # below the updated one to the top: 1, 5 and 5 runs. No scroll, no preview-direct; the
        # three occlusion passes once a frame (the demo scene turns them on). The jump flood's step
        # runs log2(R) + 1 times a frame (R = 32 here: 6).
        single = len(CASCADE_PASSES) - 2 - len(VOXELIZE_CHAIN) - 2 + 1 + len(SCREEN_PASSES) + 1 + len(OCCLUSION_PASSES)
        single += len(PARTICLE_VOLUME) + len(PARTICLE_PASSES)  # P22: the demo's particles, every frame
        jfa_runs = 6
        expected = sum(single + len(VOXELIZE_CHAIN) + propagate_runs + jfa_runs for propagate_runs in (1, 5, 5))
        self.assertEqual(len(gpu), expected)
        self.assertEqual(len(cpu), expected)
        propagate = [e for e in gpu if e["name"] == "cascade-propagate"]
        self.assertEqual([e["args"]["run"] for e in propagate], [0, 0, 1, 2, 3, 4, 0, 1, 2, 3, 4])
        self.assertEqual({e["tid"] for e in gpu} & {e["tid"] for e in cpu}, set())
        self.assertTrue(all(e["dur"] > 0 for e in gpu))
        thread_names = {e["args"]["name"] for e in trace["traceEvents"] if e["ph"] == "M" and e["name"] == "thread_name"}
        self.assertEqual(thread_names, {"GPU passes", "CPU recording"})


class GiMemoryAt1080p(unittest.TestCase):
    """Issue 13: the GI's device memory at 1920x1080 on demo, from timings.json's ledger, at most
    200 MB (a third of the talk's 600 MB). GI: every resource but the G-buffer, the final images,
    the meshes and the scene's buffers. Measured 186.7 MiB = 195.8 MB; each saving behind it
    asserted by its resource's size, so undoing one names itself."""

    def test_the_gi_at_1920x1080_fits_in_200_mb(self):
        with tempfile.TemporaryDirectory() as out:
            r = conescope("run", "--scene", "demo", "--size", "1920x1080", "--frames", "1", "--out", out)
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(os.path.join(out, "timings.json")) as f:
                resources = {e["name"]: e["bytes"] for e in json.load(f)["memory"]["resources"]}
        gi = {n: b for n, b in resources.items()
              if not n.startswith(("gbuffer-", "final-", "mesh-", "scene-"))}
        total = sum(gi.values())
        largest = sorted(gi.items(), key=lambda e: -e[1])[:8]
        print("GI %.1f MiB = %.1f MB; largest: %s" % (total / 2**20, total / 1e6,
              ", ".join("%s %.1f" % (n, b / 2**20) for n, b in largest)))
        self.assertLessEqual(total, 200e6)
        pixels = 1920 * 1080
        r32 = 32 * 32 * 32  # voxels of one level at the default resolution
        self.assertEqual(resources["cascade-direct-light-next"], 6 * r32 * 8)  # one level a ctz frame
        self.assertEqual(resources["cascade-jfa-seeds"], 4 * r32 * 4)
        self.assertEqual(resources["cascade-occlusion"], 6 * 6 * r32 * 4)  # RG16F
        self.assertEqual(resources["cascade-albedo"], 6 * 6 * r32 * 4)  # RGBA8
        self.assertNotIn("cascade-emission", resources)  # Input is written by cascade-resolve
        self.assertNotIn("specular-diffuse-factor", resources)  # combine computes it
        self.assertEqual(resources["specular-radiance"], pixels * 4)  # B10G11R11
        self.assertEqual(resources["subsurface-radiance"], pixels * 4)  # B10G11R11 (the lamp heads are translucent)
        self.assertEqual(resources["fail-mask"], pixels)  # R8
        self.assertEqual(resources["fail-pixels"], 16 + 4 * pixels // 8)  # trace.fail_list_fraction 1/8
        self.assertLess(resources["particle-vertex-light"], 1 << 20)  # the demo's emitters' 127 live at most


class RunsOtherScenes(unittest.TestCase):
    def test_cornell_and_overrides(self):
        with tempfile.TemporaryDirectory() as tmp:
            r = conescope("run", "--scene", "cornell", *SMALL, "--out", tmp, "--eye", "0.278,0.273,-0.7",
                          "--target", "0.278,0.273,0.3", "--fov", "45", "--set", "tonemap.exposure=2",
                          "--set", "tonemap.operator=clamp")
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(os.path.join(tmp, "timings.json")) as f:
                t = json.load(f)
            self.assertEqual(t["scene"], "cornell")
            self.assertEqual(t["params"]["tonemap.exposure"], "2")
            self.assertEqual(t["setup"]["dynamic_grids"], 0)  # no dynamic meshes: nothing baked
            self.assertEqual(t["setup"]["dynamic_meshes"], [])

    def test_rerun_into_own_output_directory(self):
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "o")
            self.assertEqual(conescope("run", *SMALL, "--out", out).returncode, 0)
            self.assertEqual(conescope("run", *SMALL, "--out", out).returncode, 0)


class ExportCascades(unittest.TestCase):
    def test_vti_files_sit_at_the_levels_world_position(self):
        with tempfile.TemporaryDirectory() as tmp:
            r = conescope("export", "cascades", "--scene", "cornell", "--frames", "2", "--size", "160x90",
                          "--set", "cascades.resolution=16", "--set", "cascades.count=2",
                          "--set", "cascades.schedule=all", "--set", "cascades.voxel_size=0.05",
                          "--only", "albedo,occlusion", "--out", tmp)
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(os.path.join(tmp, "cascades.json")) as f:
                index = json.load(f)
            self.assertEqual(index["resolution"], 16)
            files = {e["file"]: e for e in index["files"]}
            self.assertEqual(sorted(files), ["albedo-level0.vti", "albedo-level1.vti",
                                             "occlusion-level0.vti", "occlusion-level1.vti"])
            # Cornell camera at (0.278, 0.273, -0.8) looking along +z; the scene centres the
            # levels 1.08 m ahead (cascades.centre_ahead), at c = (0.278, 0.273, 0.28): level 1
            # (voxel 0.1 m) starts at (floor(c / 0.1) - 8) * 0.1 = (-0.6, -0.6, -0.6).
            e = files["albedo-level1.vti"]
            self.assertAlmostEqual(e["spacing"], 0.1, places=6)
            for got, want in zip(e["origin"], (-0.6, -0.6, -0.6)):
                self.assertAlmostEqual(got, want, places=5)
            with open(os.path.join(tmp, "albedo-level1.vti")) as f:
                head = f.read(2000)
            m = re.search(r'<ImageData WholeExtent="([^"]+)" Origin="([^"]+)" Spacing="([^"]+)"', head)
            self.assertIsNotNone(m, head[:400])
            self.assertEqual(m.group(1), "0 16 0 16 0 16")
            for got, want in zip(map(float, m.group(2).split()), e["origin"]):
                self.assertAlmostEqual(got, want, places=5)
            self.assertAlmostEqual(float(m.group(3).split()[0]), 0.1, places=6)
            for face in ("+x", "-x", "+y", "-y", "+z", "-z"):
                self.assertIn('Name="%s"' % face, open(os.path.join(tmp, "albedo-level1.vti")).read())
            self.assertTrue(os.path.getsize(os.path.join(tmp, "scene.vtp")) > 1000)

    def test_bad_input(self):
        with tempfile.TemporaryDirectory() as tmp:
            r = conescope("export", "cascades", "--only", "albedo,nonsense", "--out", tmp)
            self.assertEqual(r.returncode, 2)
            self.assertIn("--only nonsense", r.stderr)
            r = conescope("export", "cascades", "--set", "cascades.enabled=false", "--out", os.path.join(tmp, "x"))
            self.assertEqual(r.returncode, 2)
            self.assertIn("cascades.enabled", r.stderr)
            r = conescope("export")
            self.assertEqual(r.returncode, 2)
            r = conescope("bench", "cascades", "--frames", "5")
            self.assertEqual(r.returncode, 2)
            self.assertIn("--frames 5", r.stderr)
            existing = os.path.join(tmp, "bench.json")
            with open(existing, "w") as f:
                f.write("{}")
            r = conescope("bench", "cascades", "--json", existing)
            self.assertEqual(r.returncode, 2)
            self.assertIn("--force", r.stderr)
            with open(existing) as f:
                self.assertEqual(f.read(), "{}")
            r = conescope("bench", "--frames", "0")
            self.assertEqual(r.returncode, 2)
            self.assertIn("--frames 0", r.stderr)
            r = conescope("bench", "--json", existing)
            self.assertEqual(r.returncode, 2)
            self.assertIn("--force", r.stderr)
            r = conescope("run", "--set", "cascades.resolution=100", "--out", os.path.join(tmp, "y"))
            self.assertEqual(r.returncode, 2)
            self.assertIn("cascades.resolution", r.stderr)


class ProgressOnATerminal(unittest.TestCase):
    """Long work shows progress (workbench/progress_line.h): on a terminal one line rewritten in
    place with frames done, the rate and the time left; into a pipe nothing for short work."""

    def test_run_rewrites_one_line_on_a_terminal(self):
        import pty
        master, slave = pty.openpty()
        with tempfile.TemporaryDirectory() as tmp:
            p = subprocess.Popen([EXE, "run", "--scene", "probe:sun", "--frames", "3", "--size", "32x18",
                                  "--out", tmp, "--force"], stdout=subprocess.DEVNULL, stderr=slave)
            os.close(slave)
            err = b""
            while True:
                try:
                    chunk = os.read(master, 4096)
                except OSError:  # the child closed the terminal
                    break
                if not chunk:
                    break
                err += chunk
            self.assertEqual(p.wait(timeout=300), 0, err)
            os.close(master)
        text = err.decode(errors="replace")
        self.assertIn("\rrun: frame 3/3", text)
        self.assertIn(", done", text)
        self.assertTrue(text.rstrip(" ").endswith("\n"), repr(text[-80:]))

    def test_short_run_into_a_pipe_prints_no_progress(self):
        with tempfile.TemporaryDirectory() as tmp:
            r = conescope("run", "--scene", "probe:sun", "--frames", "2", "--size", "32x18", "--out", tmp, "--force")
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertNotIn("run: frame", r.stderr)


class Help(unittest.TestCase):
    def test_help_everywhere(self):
        for args in (["--help"], ["run", "--help"], ["devices", "--help"], ["params", "--help"],
                     ["export", "cascades", "--help"], ["bench", "--help"], ["bench", "cascades", "--help"]):
            r = conescope(*args)
            self.assertEqual(r.returncode, 0, args)
            self.assertIn("Usage", r.stdout, args)

    def test_devices_and_params(self):
        r = conescope("devices")
        self.assertEqual(r.returncode, 0)
        self.assertIn("0:", r.stdout)
        r = conescope("params")
        self.assertEqual(r.returncode, 0)
        self.assertIn("tonemap.exposure", r.stdout)


class BadInputExits2(unittest.TestCase):
    def expect_refused(self, args, fragment):
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "out")
            r = conescope(*args, *([] if "--out" in args else ["--out", out]))
            self.assertEqual(r.returncode, 2, f"{args}: {r.stdout} {r.stderr}")
            self.assertIn(fragment, r.stderr, args)
            self.assertNotIn("internal error", r.stderr, args)
            self.assertFalse(os.path.exists(os.path.join(out, "final.png")), "wrote output despite bad input")

    def test_bad_flags_and_values(self):
        self.expect_refused(["run", "--no-such-flag"], "no-such-flag")
        self.expect_refused(["no-such-command"], "no-such-command")
        self.expect_refused(["run", "--size", "10x10"], "--size 10x10")
        self.expect_refused(["run", "--size", "big"], "--size big")
        self.expect_refused(["run", "--frames", "0"], "--frames 0")
        self.expect_refused(["run", "--frames", "many"], "--frames")
        self.expect_refused(["run", "--eye", "1,2"], "--eye 1,2")
        self.expect_refused(["run", "--target", "a,b,c"], "--target")
        self.expect_refused(["run", "--fov", "190"], "--fov")
        self.expect_refused(["run", "--set", "tonemap.exposure=abc"], "tonemap.exposure: 'abc' is not a number")
        self.expect_refused(["run", "--set", "no.such=1"], "unknown parameter 'no.such'")
        self.expect_refused(["run", "--set", "tonemap.operator=fancy"], "is not one of")
        self.expect_refused(["run", "--set", "novalue"], "name=value")
        self.expect_refused(["run", "--device", "7"], "--device 7")
        self.expect_refused(["run", "--eye", "1,1,1", "--target", "1,1,1"], "same point")

    def test_bad_scenes(self):
        self.expect_refused(["run", "--scene", "/nonexistent/scene.json"], "/nonexistent/scene.json")
        self.expect_refused(["run", "--scene", "scene.xyz"], "scene.xyz")
        bad = os.path.join(DATA, "cli", "bad_syntax.json")
        self.expect_refused(["run", "--scene", bad], "bad_syntax.json:3")

    def test_bad_numbers_in_scenes(self):
        scenes = os.path.join(DATA, "scenes")
        self.expect_refused(["run", "--scene", os.path.join(scenes, "nan_vertex.obj")],
                            "nan_vertex.obj: vertex 3 (line 4): y coordinate 'nan' is not a finite number")
        self.expect_refused(["run", "--scene", os.path.join(scenes, "json", "nan_mesh.json")],
                            "nan_vertex.obj: vertex 3 (line 4)")
        self.expect_refused(["run", "--scene", os.path.join(scenes, "huge_vertex.obj")],
                            "huge_vertex.obj: vertex 2 (line 3): x coordinate 1e30 is beyond the scene bound")
        self.expect_refused(["run", "--scene", os.path.join(scenes, "json", "eye_string.json")],
                            "'camera.eye[2]' must be a number, got a string \"x\"")
        # P22: a bad emitter field is refused naming the emitter and the field.
        self.expect_refused(["run", "--scene", os.path.join(scenes, "json", "bad_particle_rate.json")],
                            "'particles.dust.rate' must be > 0 particles per second, got -5")

    def test_bad_translucency_in_a_scene_file(self):
        # P23: a material's translucency is a factor in [0, 1] like roughness; outside it (or not
        # a number) the scene is refused, exit 2, naming the file, the material and the field.
        mesh = os.path.join(DATA, "scenes", "box.obj")
        with tempfile.TemporaryDirectory() as tmp:
            for value, fragment in [("1.5", "'materials.white.translucency' must be in [0, 1], got 1.5"),
                                    ("-0.1", "'materials.white.translucency' must be in [0, 1], got -0.1"),
                                    ('"frosted"', "'materials.white.translucency' must be a number, got a string")]:
                path = os.path.join(tmp, "translucent.json")
                with open(path, "w") as f:
                    f.write('{"mesh": %s, "materials": {"white": {"translucency": %s}}}' % (json.dumps(mesh), value))
                self.expect_refused(["run", "--scene", path], fragment)
                self.expect_refused(["run", "--scene", path], "translucent.json")

    def test_output_directory_is_protected(self):
        with tempfile.TemporaryDirectory() as tmp:
            precious = os.path.join(tmp, "notes.txt")
            with open(precious, "w") as f:
                f.write("keep me")
            self.expect_refused(["run", *SMALL, "--out", tmp], "--force")
            with open(precious) as f:
                self.assertEqual(f.read(), "keep me")
            file_out = os.path.join(tmp, "afile")
            with open(file_out, "w") as f:
                f.write("x")
            self.expect_refused(["run", *SMALL, "--out", file_out], "not a directory")


class DamagedShaderBinaries(unittest.TestCase):
    """A missing or damaged SPIR-V file is an error naming it (exit 1), not an abort."""

    def run_with(self, damage):
        spirv = os.environ.get("CONESCOPE_SPIRV_BUILD_DIR")
        if not spirv:
            self.skipTest("CONESCOPE_SPIRV_BUILD_DIR not set")
        with tempfile.TemporaryDirectory() as tmp:
            copy = os.path.join(tmp, "spirv")
            shutil.copytree(spirv, copy)
            damage(copy)
            env = dict(os.environ, CONESCOPE_SPIRV_DIR=copy)
            return subprocess.run([EXE, "run", "--scene", "probe:sun", "--size", "32x18", "--frames", "1", "--out",
                                   os.path.join(tmp, "out")], capture_output=True, text=True, timeout=120, env=env)

    def test_missing_file(self):
        r = self.run_with(lambda d: os.remove(os.path.join(d, "upscale.comp.spv")))
        self.assertEqual(r.returncode, 1, r.stderr)
        self.assertIn("upscale.comp.spv: compiled shader not found", r.stderr)

    def test_not_spirv(self):
        def damage(d):
            with open(os.path.join(d, "tonemap.comp.spv"), "wb") as f:
                f.write(b"not spirv at all")
        r = self.run_with(damage)
        self.assertEqual(r.returncode, 1, r.stderr)
        self.assertIn("tonemap.comp.spv: not a SPIR-V file", r.stderr)

    def test_invalid_spirv_with_a_good_header(self):
        def damage(d):
            path = os.path.join(d, "combine.comp.spv")
            with open(path, "rb") as f:
                data = bytearray(f.read())
            data[40:48] = b"\xff" * 8  # inside the module: the header still says SPIR-V
            with open(path, "wb") as f:
                f.write(data)
        r = self.run_with(damage)
        self.assertEqual(r.returncode, 1, r.stderr)
        self.assertIn("combine.comp.spv: invalid SPIR-V", r.stderr)


if __name__ == "__main__":
    unittest.main()
