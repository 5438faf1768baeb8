"""`conescope bench` (schema conescope-bench/5): the roofline, achieved-against-roofline per pass,
the profiling overhead, the specular group (P24, on cornell-mirror's mirror block), the
subsurface section (P23; cornell-mirror is opaque, so it reads 0) and the particles (P22:
cornell-mirror has none, so only the cost against the count), at a size small enough to be quick (160x90, 2 levels of 16^3, one
measured frame, small micro-passes). Checks the JSON's new fields for sane values and that a bad
roofline.* value is refused with its name."""
import json
import os
import subprocess
import tempfile
import unittest

EXE = os.environ["CONESCOPE"]
SMALL_BENCH = ["bench", "--scene", "cornell-mirror", "--size", "160x90", "--frames", "1",
               "--set", "cascades.count=2", "--set", "cascades.resolution=16",
               "--set", "roofline.invocations=16384", "--set", "roofline.bandwidth_mib=4", "--set", "roofline.repeats=3"]


def conescope(*args, timeout=600):
    return subprocess.run([EXE, *args], capture_output=True, text=True, timeout=timeout)


class BenchRoofline(unittest.TestCase):
    def test_json_has_roofline_achieved_and_overhead(self):
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "bench.json")
            r = conescope(*SMALL_BENCH, "--validate", "--json", out)
            self.assertEqual(r.returncode, 0, r.stderr[-2000:] + r.stdout[-2000:])
            with open(out) as f:
                j = json.load(f)
            self.assertEqual(j["schema"], "conescope-bench/5")
            roof = j["roofline"]
            self.assertEqual(roof["volume"], "RGBA16F 96x32x16")
            self.assertEqual(roof["samples_counted"], roof["samples_dispatched"])
            self.assertEqual(roof["samples_dispatched"], 16384 * 64)
            self.assertEqual(len(roof["sample_ms"]), 3)
            self.assertGreater(roof["samples_per_s"], 0)
            self.assertGreater(roof["bytes_per_s"], 0)
            self.assertEqual(roof["bytes_per_run"], 2 * 4 * 1024 * 1024)
            # The 1/4-resolution target is measured on the diffuse passes alone (P17: the trace,
            # its upscale and fail cases, combine), which both groups hold; its "groups_speed" is
            # the whole groups' ratio.
            variants = {v["name"]: v for v in j["variants"]}
            for name in ("optimized", "full-resolution"):
                self.assertGreater(variants[name]["diffuse_passes_median_ms"], 0, name)
                self.assertLessEqual(variants[name]["diffuse_passes_median_ms"], variants[name]["median_ms"], name)
            quarter = j["targets"][2]
            self.assertEqual(quarter["what"], "1/4 trace + upscale vs full resolution")
            self.assertAlmostEqual(quarter["speed"], variants["full-resolution"]["diffuse_passes_median_ms"] /
                                   variants["optimized"]["diffuse_passes_median_ms"])
            self.assertAlmostEqual(quarter["groups_speed"], variants["full-resolution"]["median_ms"] /
                                   variants["optimized"]["median_ms"])
            self.assertEqual(quarter["passes"], "screen-trace + fail-reset + upscale + fail-args + fail-trace + "
                                                "fail-count-readback + combine")
            passes = {a["pass"]: a for a in j["achieved"]}
            self.assertEqual(sorted(passes), ["cascade-far", "cascade-light", "screen-trace"])
            for name, a in passes.items():
                self.assertGreater(a["samples_per_frame"], 0, name)
                self.assertGreater(a["samples_per_s"], 0, name)
                self.assertGreater(a["fraction_of_roofline"], 0, name)
                self.assertLessEqual(a["fraction_of_roofline"], 1.5, name)
            self.assertEqual(passes["screen-trace"]["counting_image_max_difference"], 0)
            o = j["profiling_overhead"]
            self.assertEqual(o["pairs"], 3)
            self.assertEqual(len(o["on_ms"]), 3)
            self.assertEqual(len(o["off_ms"]), 3)
            self.assertGreater(o["off_median_ms"], 0)
            # Sane, not the target: on a shared 2-core machine the ratio moves by a few percent.
            self.assertGreater(o["on_over_off"], 0.5)
            self.assertLess(o["on_over_off"], 2.0)
            spec = j["specular"]
            self.assertGreater(spec["march_median_ms"], 0)
            self.assertGreater(spec["jump_flood_per_level_ms"], 0)
            self.assertAlmostEqual(spec["jump_flood_all_levels_ms"], 2 * spec["jump_flood_per_level_ms"], places=6)
            self.assertGreater(spec["share"], 0)
            self.assertLess(spec["share"], 1)
            self.assertAlmostEqual(spec["talk_share"], 3.5 / 12, places=6)
            mem = spec["memory"]
            # R = 16, 2 levels: SH (4R x 2R x R RGBA16F), distance (R x 2R x R RGBA16F), seeds
            # (4R x R x R r32ui: the one level a ctz frame updates), the 32 x 32 RGBA16F split-sum table.
            self.assertEqual(mem["cascade_side_bytes"], 4 * 16 * 32 * 16 * 8 + 16 * 32 * 16 * 8 + 4 * 16 * 16 * 16 * 4 + 32 * 32 * 8)
            # The B10G11R11 reflected radiance at 160x90 (the march image is 1 x 1 unless
            # specular.march_image; combine computes the diffuse factor), the G-buffer's RGBA8
            # material attachment.
            self.assertEqual(mem["per_pixel_bytes"], 160 * 90 * 4 + 8 + 160 * 90 * 4)
            # P23: the subsurface section. cornell-mirror has no translucent material, so the pass
            # does not run: 0 ms and a share of 0, said in the text (the demo's lamp heads run it).
            sub = j["subsurface"]
            self.assertEqual(sub["variant"], spec["variant"])
            self.assertFalse(sub["ran"])
            self.assertEqual(sub["median_ms"], 0)
            self.assertEqual(sub["share"], 0)
            self.assertGreater(sub["gi_frame_ms"], 0)
            self.assertGreater(sub["upscale_combine_median_ms"], 0)
            self.assertIn("subsurface (P23)", r.stdout)
            self.assertIn("did not run: no translucent material", r.stdout)
            self.assertIn("specular (P24)", r.stdout)
            part = j["particles"]
            self.assertEqual(part["scene_particles"], 0)
            self.assertEqual(part["total_ms"], 0)  # no emitters: none of P22's passes ran
            self.assertEqual([row["count"] for row in part["against_count"]], [100, 1000, 10000])
            for row in part["against_count"]:
                for name in ("particle-volume", "particle-light", "particle-bin", "particles", "brute_draw_ms"):
                    self.assertGreater(row[name], 0, (row["count"], name))
                self.assertAlmostEqual(row["binned_draw_ms"], row["particle-bin"] + row["particles"])
                self.assertAlmostEqual(row["brute_over_binned"], row["brute_draw_ms"] / row["binned_draw_ms"])
                self.assertGreater(row["bins"]["tiles"], 0)
                self.assertLessEqual(row["bins"]["overflowed"], row["bins"]["tiles"])
            self.assertIn("particles (P22) against the particle count", r.stdout)
            self.assertIn("achieved / roofline", r.stdout)
            self.assertIn("profiling overhead", r.stdout)

    def test_bad_roofline_value_is_refused(self):
        r = conescope("bench", "--set", "roofline.repeats=0")
        self.assertEqual(r.returncode, 2)
        self.assertIn("roofline.repeats: 0 is out of range [1, 100]", r.stderr)
        r = conescope("bench", "--set", "roofline.bandwidth_mib=lots")
        self.assertEqual(r.returncode, 2)
        self.assertIn("roofline.bandwidth_mib", r.stderr)
        self.assertNotIn("unknown parameter", r.stderr)


if __name__ == "__main__":
    unittest.main()
