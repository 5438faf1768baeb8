"""`conescope reference` and `conescope quality` driven as a user would: what they write, their
figures against the exact answers, and how they refuse bad input. Small sizes keep this quick."""
import json
import math
import os
import struct
import subprocess
import tempfile
import unittest

EXE = os.environ["CONESCOPE"]
BASELINE = os.environ["CONESCOPE_QUALITY_BASELINE"]
STAGE_FILES = ["direct", "one-bounce", "two-bounce", "irradiance", "irradiance-direct", "irradiance-bounce-1",
               "irradiance-bounce-2"]
VIEWS = ["final", "direct", "irradiance", "lights", "bounce-1", "bounce-2"]
STAGE_FIELDS = ["view", "conescope", "reference_stage", "kind", "pixels", "mean_luminance_conescope",
                "mean_luminance_reference", "mean_ratio", "relative_rmse", "exposure_scale", "matched_relative_rmse",
                "noise_floor"]


def with_defaults(args, defaults):
    """args, then each default flag (and its value) that args does not give."""
    out = list(args)
    for flag, value in defaults.items():
        if flag not in args:
            out += [flag, value]
    return out


def conescope(*args, timeout=600):
    return subprocess.run([EXE, *args], capture_output=True, text=True, timeout=timeout)


class ReferenceWritesEverything(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.out = os.path.join(cls.tmp.name, "ref")
        cls.args = ["reference", "--scene", "probe:area-light", "--size", "48x27", "--spp", "16"]
        cls.result = conescope(*cls.args, "--out", cls.out)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_files_and_progress(self):
        self.assertEqual(self.result.returncode, 0, self.result.stderr)
        for name in ["reference.exr", "reference-stderr.exr", "reference.png", "reference.json"] + \
                [f"stages/{s}.exr" for s in STAGE_FILES] + [f"stages/{s}-stderr.exr" for s in STAGE_FILES]:
            self.assertTrue(os.path.isfile(os.path.join(self.out, name)), name)
        for spp in (1, 2, 4, 8, 16):  # a line after each doubling
            self.assertIn(f"{spp} spp after", self.result.stdout)
        self.assertIn("M rays/s", self.result.stdout)
        self.assertEqual([n for n in os.listdir(self.out) if ".tmp-" in n], [])

    def test_json_schema(self):
        with open(os.path.join(self.out, "reference.json")) as f:
            j = json.load(f)
        self.assertEqual(j["schema"], "conescope-reference/1")
        self.assertEqual(j["scene"], "probe:area-light")
        self.assertEqual(j["size"], {"width": 48, "height": 27})
        self.assertTrue(j["complete"])
        r = j["reference"]
        self.assertEqual(r["spp"], 16)
        self.assertEqual(r["rays"]["camera"], 48 * 27 * 16)
        self.assertGreater(r["rays"]["shadow"], 0)
        self.assertEqual(r["rays"]["total"], r["rays"]["camera"] + r["rays"]["bounce"] + r["rays"]["shadow"])
        self.assertGreater(r["rays_per_second"], 0)
        self.assertEqual([s["name"] for s in r["stages"]], ["final"] + STAGE_FILES)
        # The floor is lit directly by the square only: no bounce light (the emitter is black,
        # the floor's light escapes), so the bounce stages are exactly 0.
        by_name = {s["name"]: s for s in r["stages"]}
        self.assertGreater(by_name["irradiance-direct"]["mean_rgb"][0], 0.1)
        self.assertEqual(by_name["irradiance-bounce-1"]["mean_rgb"], [0.0, 0.0, 0.0])

    def test_same_seed_same_image(self):
        out2 = os.path.join(self.tmp.name, "ref2")
        r = conescope(*self.args, "--out", out2)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(os.path.join(self.out, "reference.json")) as f:
            a = json.load(f)["reference"]["stages"]
        with open(os.path.join(out2, "reference.json")) as f:
            b = json.load(f)["reference"]["stages"]
        self.assertEqual(a, b)
        out3 = os.path.join(self.tmp.name, "ref3")
        r = conescope(*self.args, "--seed", "2", "--out", out3)
        with open(os.path.join(out3, "reference.json")) as f:
            c = json.load(f)["reference"]["stages"]
        self.assertNotEqual(a[0]["mean_rgb"], c[0]["mean_rgb"])


class QualityOnProbes(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.out = os.path.join(cls.tmp.name, "q")
        cls.json_file = os.path.join(cls.tmp.name, "extra.json")
        cls.result = conescope("quality", "--scene", "probe:area-light", "--size", "64x36", "--frames", "4", "--spp",
                               "16", "--out", cls.out, "--json", cls.json_file, "--validate")

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_table_maps_and_json(self):
        self.assertEqual(self.result.returncode, 0, self.result.stderr)
        for word in ["stage", "rel.RMSE", "matched", "noise", "probe probe:area-light: exact 0.7348"]:
            self.assertIn(word, self.result.stdout)
        for view in VIEWS:
            for suffix in ["-conescope.exr", "-reference.exr", "-reference-stderr.exr", "-error.exr", "-error.png"]:
                self.assertTrue(os.path.isfile(os.path.join(self.out, view + suffix)), view + suffix)
        with open(os.path.join(self.out, "quality.json")) as f:
            j = json.load(f)
        with open(self.json_file) as f:
            self.assertEqual(json.load(f), j)
        self.assertEqual(j["schema"], "conescope-quality/1")
        self.assertEqual([s["view"] for s in j["stages"]], VIEWS)
        for s in j["stages"]:
            for field in STAGE_FIELDS:
                self.assertIn(field, s, s["view"])
        self.assertAlmostEqual(j["probe"]["exact_radiance"], 0.7348, places=3)
        # The reference's centre pixels (16 spp) agree with the exact value within 5 standard
        # errors plus 2 % (the 2 x 2 centre pixels' footprint: the radiance falls off from the centre).
        p = j["probe"]
        self.assertLess(abs(p["reference_radiance"] - p["exact_radiance"]),
                        5 * p["reference_standard_error"] + 0.02 * p["exact_radiance"])
        self.assertGreater(p["conescope_radiance"], 0.0)

    def test_existing_json_refused(self):
        r = conescope("quality", "--scene", "probe:sun", "--size", "64x36", "--frames", "1", "--out",
                      os.path.join(self.tmp.name, "q2"), "--json", self.json_file)
        self.assertEqual(r.returncode, 2)
        self.assertIn("--json", r.stderr)
        self.assertIn("exists", r.stderr)


@unittest.skipUnless(os.environ.get("CONESCOPE_QUALITY_LIGHT") == "1", "the quality_light_tests ctest entry runs it")
class LightAgainstTheExactAnswers(unittest.TestCase):
    """Issue 12's figures, each against the exact answer or the reference, at 64x36 and 40
    frames (the ctz schedule has filled all 6 levels by frame 32). Each assert fails if the fix
    behind it is undone (the figure before the fix in brackets)."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.q = {}
        for scene in ["probe:sun", "probe:sky", "probe:point-light", "probe:area-light", "probe:sealed-box-2",
                      "probe:furnace", "cornell"]:
            out = os.path.join(cls.tmp.name, scene.replace(":", "-"))
            r = conescope("quality", "--scene", scene, "--size", "64x36", "--frames", "40", "--spp", "16", "--out", out)
            assert r.returncode == 0, f"{scene}: {r.stderr}"
            with open(os.path.join(out, "quality.json")) as f:
                cls.q[scene] = json.load(f)
        # The courtyard's regions need more pixels than 64x36 leaves them (their edges are cut).
        out = os.path.join(cls.tmp.name, "probe-courtyard")
        r = conescope("quality", "--scene", "probe:courtyard", "--size", "96x54", "--frames", "40", "--spp", "16", "--out", out)
        assert r.returncode == 0, f"probe:courtyard: {r.stderr}"
        with open(os.path.join(out, "quality.json")) as f:
            cls.q["probe:courtyard"] = json.load(f)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def ratio_to_exact(self, scene):
        p = self.q[scene]["probe"]
        return p["conescope_radiance"] / p["exact_radiance"]

    def stage(self, scene, view):
        return next(s for s in self.q[scene]["stages"] if s["view"] == view)

    def test_sun_sky_point_and_area_light_within_5_percent(self):
        # At 64x36: sun 0.999, sky 0.999, point light 0.980, area light 0.978 (before issue 12
        # at 160x90: 0.999, 0.991, 0, 0.237).
        for scene in ["probe:sun", "probe:sky", "probe:point-light", "probe:area-light"]:
            self.assertAlmostEqual(self.ratio_to_exact(scene), 1.0, delta=0.05, msg=scene)

    def test_direct_irradiance_at_the_pixels(self):
        # The `lights` stage: the sun, point-light and emitter cones alone (trace.debug_light=
        # lights) against the path tracer's direct irradiance E_1, over the whole image. At
        # 64x36: sun 1.000, point light 0.997, area light 0.998; Cornell 0.947 (its soft
        # shadows come from one cone per emitter cluster; not a target of its own).
        for scene in ["probe:sun", "probe:point-light", "probe:area-light"]:
            self.assertAlmostEqual(self.stage(scene, "lights")["mean_ratio"], 1.0, delta=0.03, msg=scene)
        self.assertAlmostEqual(self.stage("cornell", "lights")["mean_ratio"], 1.0, delta=0.10)

    def test_area_light_image_matches_the_reference(self):
        # The whole floor, not only its centre: mean 0.998 and relative RMSE 0.064 of the
        # reference at 160x90 (0.285 and 0.728 before); 10 % and 0.15 here.
        irr = self.stage("probe:area-light", "irradiance")
        self.assertAlmostEqual(irr["mean_ratio"], 1.0, delta=0.10)
        self.assertLess(irr["relative_rmse"], 0.15)

    def test_leak_through_two_voxel_walls(self):
        # The target: under 1 %. 0.06 % at 64x36 since issue 12's sixth pass (buried surfaces
        # dark, no shown-coverage floor, voxels a quarter of the footprint): 0.84 % with voxels
        # half the footprint; 1.02 % with buried surfaces lit (a wall's foot on the floor slab,
        # lit from below through the slab), which fails here; 2.5 % with both; 0.77 % with the
        # floor of 0.5 (the fifth pass); 3.3 % before the linear crossing count.
        self.assertLess(self.q["probe:sealed-box-2"]["probe"]["leak"]["fraction_conescope"], 0.01)

    def test_courtyard_regions(self):
        # Issue 12's targets, against the reference at 96x54: sunlit floor within 10 % (0.959),
        # shadowed floor and covered walls within 25 % (0.831, 0.902). With the shown-coverage
        # floor of 0.5 (the fifth pass) 0.926 / 0.719 / 0.625, which fails; with voxels half the
        # footprint 0.938 / 0.778 / 0.819. The sunlit and shadowed bounds also fail while a
        # solid's inner voxel faces blend in as black (tried: 0.896, 0.631, 0.421), if a
        # surface's back goes back to occluding (0.846, 0.428, 0.116) or cones sample voxels of
        # their footprint's size (0.772, 0.193, 0.144).
        ratio = {g["name"]: g["ratio"] for g in self.q["probe:courtyard"]["probe"]["regions"]}
        self.assertGreater(ratio["sunlit-floor"], 0.90)
        self.assertLess(ratio["sunlit-floor"], 1.10)
        self.assertGreater(ratio["shadowed-floor"], 0.75)
        self.assertLess(ratio["shadowed-floor"], 1.25)
        self.assertGreater(ratio["covered-walls"], 0.75)
        self.assertLess(ratio["covered-walls"], 1.25)

    def test_furnace_bounces(self):
        # The white furnace (exact final 2): bounce-1 0.939 and bounce-2 0.900 of the path
        # tracer at 64x36 (0.863 and 0.764 while a solid's inner voxel faces blended in as
        # black and a thin wall's voxel started its cones at the wall's centre). Both fail with a face lit about its own axis instead of its surface's
        # normal (tried: 0.648, 0.569), with a surface's back occluding (0.687, 0.517), and
        # bounce-1 with a voxel's emitter light leaving out every triangle whose plane, rather
        # than the triangle itself, comes within 0.87 voxel (0.822, 0.727).
        self.assertGreater(self.stage("probe:furnace", "bounce-1")["mean_ratio"], 0.90)
        self.assertGreater(self.stage("probe:furnace", "bounce-2")["mean_ratio"], 0.85)
        self.assertLess(self.stage("probe:furnace", "final")["mean_ratio"], 1.05)

    def test_cornell_irradiance(self):
        # 0.982 of the reference at 64x36 (0.955 with the shown-coverage floor of 0.5; 0.887 while
        # a solid's inner voxel faces blended in as black, 0.10 before issue 12).
        self.assertGreater(self.stage("cornell", "irradiance")["mean_ratio"], 0.92)
        self.assertLess(self.stage("cornell", "irradiance")["mean_ratio"], 1.05)

    def test_cornell_bounces(self):
        # bounce-1 1.094 and bounce-2 1.010 of the reference at 64x36 (1.038 and 1.093 at 160x90,
        # 64 spp), with the cascades centred 1.08 m ahead of the published camera (the scene's
        # cascades.centre_ahead), so level 0 holds the box; centred on the eye, the box falls in
        # the 8-16 cm levels (0.742, 0.635 before the inner-face fix). The upper bound is 1.15:
        # without the shown-coverage floor (issue 12's sixth pass) a voxel whose surface covers
        # part of a face shows that surface's whole radiance, and bounce-1 went from 1.048 to
        # 1.094 here. bounce-2 was 0.839 while a solid's inner voxel faces blended in as black.
        self.assertGreater(self.stage("cornell", "bounce-1")["mean_ratio"], 0.90)
        self.assertLess(self.stage("cornell", "bounce-1")["mean_ratio"], 1.15)
        self.assertGreater(self.stage("cornell", "bounce-2")["mean_ratio"], 0.92)
        self.assertLess(self.stage("cornell", "bounce-2")["mean_ratio"], 1.15)


class LeakProbe(unittest.TestCase):
    def test_sealed_box_reports_the_leak(self):
        with tempfile.TemporaryDirectory() as tmp:
            r = conescope("quality", "--scene", "probe:sealed-box-1", "--size", "64x36", "--frames", "4", "--spp", "4",
                          "--out", tmp, "--force")
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("leak: walls 1 level-0 voxels thick", r.stdout)
            with open(os.path.join(tmp, "quality.json")) as f:
                leak = json.load(f)["probe"]["leak"]
            self.assertEqual(leak["fraction_reference"], 0.0)
            self.assertGreaterEqual(leak["fraction_conescope"], 0.0)
            self.assertAlmostEqual(leak["wall_thickness_m"], 0.4, places=5)


class CourtyardRegions(unittest.TestCase):
    """probe:courtyard: no exact answer, three regions measured against the reference. Only the
    figures' presence is asserted here, not ConeScope's ratios against the targets (issue 12's
    light-transport work adds those)."""

    def test_regions_in_json_table_and_mask(self):
        with tempfile.TemporaryDirectory() as tmp:
            r = conescope("quality", "--scene", "probe:courtyard", "--frames", "4", "--spp", "4", "--out", tmp, "--force")
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("probe probe:courtyard: no exact answer", r.stdout)
            for word in ["regions (final radiance", "sunlit-floor", "shadowed-floor", "covered-walls", "ref.s.e."]:
                self.assertIn(word, r.stdout)
            with open(os.path.join(tmp, "quality.json")) as f:
                j = json.load(f)
            self.assertEqual(j["size"], {"width": 160, "height": 90})
            p = j["probe"]
            self.assertIsNone(p["exact_radiance"])
            self.assertIsNone(p["conescope_ratio"])
            regions = p["regions"]
            self.assertEqual([(g["name"], g["tolerance"]) for g in regions],
                             [("sunlit-floor", 0.10), ("shadowed-floor", 0.25), ("covered-walls", 0.25)])
            for g in regions:
                self.assertGreater(g["pixels"], 0, g["name"])
                for field in ["mean_luminance_conescope", "mean_luminance_reference", "ratio", "reference_standard_error"]:
                    self.assertIsInstance(g[field], float, (g["name"], field))
                    self.assertTrue(math.isfinite(g[field]), (g["name"], field))
                self.assertGreater(g["mean_luminance_reference"], 0.0, g["name"])
                self.assertGreater(g["reference_standard_error"], 0.0, g["name"])
            # In the reference the sun makes the sunlit floor the brightest of the three.
            ref = {g["name"]: g["mean_luminance_reference"] for g in regions}
            self.assertGreater(ref["sunlit-floor"], 2 * ref["shadowed-floor"])
            self.assertGreater(ref["sunlit-floor"], 2 * ref["covered-walls"])
            # The region mask, at the image's size: a PNG's IHDR holds width and height.
            with open(os.path.join(tmp, "regions.png"), "rb") as f:
                head = f.read(24)
            self.assertEqual(head[:8], b"\x89PNG\r\n\x1a\n")
            self.assertEqual(struct.unpack(">II", head[16:24]), (160, 90))


class FlickerProbe(unittest.TestCase):
    def test_pan_reports_frame_to_frame_change(self):
        with tempfile.TemporaryDirectory() as tmp:
            r = conescope("quality", "--scene", "probe:sun", "--size", "32x18", "--frames", "1", "--spp", "2", "--flicker",
                          "--out", tmp, "--force")
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("flicker: frame-to-frame change over a 16-degree pan", r.stdout)
            with open(os.path.join(tmp, "quality.json")) as f:
                flicker = json.load(f)["flicker"]
            self.assertEqual(flicker["frames"], 64)
            self.assertEqual(len(flicker["per_frame"]), 63)
            # The sun probe's floor is smooth and ConeScope exact on it: a 0.25-degree turn changes
            # little, in ConeScope as in the reference.
            self.assertLess(flicker["conescope_mean_change"], 0.1)
            self.assertGreater(flicker["reference_mean_change"], 0.0)


class BadInput(unittest.TestCase):
    def expect_refused(self, args, fragment):
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "out")
            r = conescope(*args, *([] if "--out" in args else ["--out", out]))
            self.assertEqual(r.returncode, 2, f"{args}: {r.stdout} {r.stderr}")
            self.assertIn(fragment, r.stderr, args)
            self.assertFalse(os.path.exists(os.path.join(out, "reference.exr")), "wrote output despite bad input")
            self.assertFalse(os.path.exists(os.path.join(out, "quality.json")), "wrote output despite bad input")

    def test_reference_flags(self):
        for args, fragment in [
                (["--spp", "0"], "--spp 0"), (["--spp", "-3"], "--spp -3"), (["--spp", "many"], "--spp"),
                (["--size", "8x8"], "--size 8x8"), (["--size", "wide"], "--size wide"),
                (["--max-bounces", "-1"], "--max-bounces -1"), (["--time", "-1"], "--time"),
                (["--threads", "-2"], "--threads -2"), (["--fov", "0"], "--fov"), (["--eye", "1,2"], "--eye 1,2"),
                (["--scene", "probe:nope"], "probe:nope: unknown probe scene"),
                (["--scene", "probe:sealed-box-99"], "probe:sealed-box-99"),
                (["--scene", "/nonexistent.obj"], "/nonexistent.obj"), (["--bogus"], "bogus")]:
            self.expect_refused(["reference", *with_defaults(args, {"--size": "32x18", "--spp": "1"})], fragment)

    def test_quality_flags(self):
        for args, fragment in [
                (["--spp", "0"], "--spp 0"), (["--max-bounces", "2000"], "--max-bounces 2000"),
                (["--frames", "0"], "--frames 0"), (["--scene", "probe:nope"], "probe:nope"),
                (["--set", "cascades.enabled=false"], "cascades.enabled=false"),
                (["--set", "view.shading=preview-direct"], "not cone-traced")]:
            self.expect_refused(["quality", *with_defaults(args, {"--size": "32x18", "--frames": "1", "--spp": "1"})],
                                fragment)

    def test_output_directory_is_protected(self):
        with tempfile.TemporaryDirectory() as tmp:
            with open(os.path.join(tmp, "notes.txt"), "w") as f:
                f.write("keep me")
            self.expect_refused(["reference", "--size", "32x18", "--spp", "1", "--out", tmp], "--force")
            with open(os.path.join(tmp, "notes.txt")) as f:
                self.assertEqual(f.read(), "keep me")


class Baseline(unittest.TestCase):
    """docs/quality-baseline.json: the figures ConeScope reaches, recorded (README "Quality")."""

    @classmethod
    def setUpClass(cls):
        with open(BASELINE) as f:
            cls.doc = json.load(f)
        cls.by_scene = {r["scene"]: r for r in cls.doc["results"]}

    def test_schema_and_scenes(self):
        self.assertEqual(self.doc["schema"], "conescope-quality-baseline/1")
        for scene in ["probe:sun", "probe:sky", "probe:area-light", "probe:point-light", "probe:furnace",
                      "probe:sealed-box-0.5", "probe:sealed-box-1", "probe:sealed-box-2", "probe:sealed-box-4",
                      "cornell"]:
            self.assertIn(scene, self.by_scene)
            self.assertEqual([s["view"] for s in self.by_scene[scene]["stages"]], VIEWS)

    def test_recorded_reference_matches_the_exact_answers(self):
        for scene, r in self.by_scene.items():
            if "probe" not in r or r["probe"]["exact_radiance"] is None:  # the courtyard has none
                continue
            p = r["probe"]
            self.assertLessEqual(abs(p["reference_radiance"] - p["exact_radiance"]),
                                 5 * p["reference_standard_error"] + 0.02 * p["exact_radiance"], scene)

    def test_conescope_today_is_what_was_recorded(self):
        """Re-measures the area-light probe as recorded: a change to ConeScope's light shows here
        (then re-record the baseline: README "Quality"), so the light-transport work has its before."""
        base = self.by_scene["probe:area-light"]
        with tempfile.TemporaryDirectory() as tmp:
            size = f'{self.doc["size"]}'
            r = conescope("quality", "--scene", "probe:area-light", "--size", size, "--frames",
                          str(self.doc["frames"]), "--spp", "16", "--out", tmp, "--force")
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(os.path.join(tmp, "quality.json")) as f:
                now = json.load(f)
        # ConeScope is deterministic on a device; across devices (and against a reference at
        # other spp) 2 % relative is the tolerance.
        self.assertAlmostEqual(now["probe"]["conescope_radiance"], base["probe"]["conescope_radiance"],
                               delta=0.02 * base["probe"]["conescope_radiance"])
        final_now = now["stages"][0]["mean_luminance_conescope"]
        final_base = base["stages"][0]["mean_luminance_conescope"]
        self.assertAlmostEqual(final_now, final_base, delta=0.02 * final_base)


if __name__ == "__main__":
    unittest.main()
