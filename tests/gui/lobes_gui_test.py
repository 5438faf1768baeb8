"""The SH lobe view (the "lobes" tab) in a scripted `conescope gui` run under xvfb-run: the demo's
ground pixel with SSDO, capsule and dynamic occlusion on, measured on the screenshot and the
layout sidecar's lobe_view (gui_layout.cpp). One run of 2 GI frames at 160x90 (about 20 s here)."""
import json
import os
import tempfile
import unittest

from gui_test import RENDER, XVFB, read_png, region_stats, under_xvfb

# Render pixel (60, 70) of 160x90 is the demo's ground (as MouseAndKeys clicks it).
PICK = "60,70"
ON = ["--set", "ssdo.enabled=true", "--set", "capsules.occlusion=true", "--set", "dynamic.occlusion=true"]


@unittest.skipIf(XVFB is None, "xvfb-run is missing (install package xvfb: .ci/install-deps)")
class LobesTab(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.shot = os.path.join(cls.tmp.name, "lobes.png")
        cls.result = under_xvfb("gui", *RENDER, "--frames", "2", "--screenshot", cls.shot, "--view", "lobes",
                                "--pick", PICK, "--validate", *ON)
        cls.layout, cls.png = None, None
        if cls.result.returncode == 0:
            with open(os.path.join(cls.tmp.name, "lobes.layout.json")) as f:
                cls.layout = json.load(f)
            cls.png = read_png(cls.shot)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def setUp(self):
        self.assertEqual(self.result.returncode, 0, self.result.stdout + self.result.stderr)

    def test_the_tab_draws_the_lobe_and_sixteen_cones(self):
        self.assertEqual(self.layout["validation_errors"], 0)
        self.assertEqual(self.layout["view_tab"], "lobes")
        view = self.layout["lobe_view"]
        self.assertTrue(view["shown"])
        self.assertEqual(view["mode"], "pixel")
        self.assertEqual(view["cone_count"], 16)
        self.assertEqual(len(view["cones"]), 16)
        # The image is not empty: many colours and some contrast in the view's rect.
        r = self.layout["rects"]["view-image"]
        self.assertEqual([r["w"], r["h"]], view["image"])
        self.assertGreater(r["w"], 300)
        self.assertGreater(r["h"], 120)
        _, spread, colours = region_stats(self.png, int(r["x"]), int(r["y"]), int(r["w"]), int(r["h"]))
        self.assertGreater(colours, 40, "the lobes view looks empty")
        self.assertGreater(spread, 8.0)
        # The lobe (drawn alone at the same camera) covers at least 3 % of the image and the 16
        # cones at least a fifth: framed on them, not lost in a corner.
        self.assertGreaterEqual(view["lobe_coverage"], 0.03, view)
        self.assertGreaterEqual(view["cone_coverage"], 0.2, view)
        self.assertTrue(view["framed"])
        # A legend entry for every colour.
        entries = view["legend"]["entries"]
        for want in ("SSDO visibility cone (bent normal, its aperture)", "normal", "tangent plane"):
            self.assertIn(want, entries)
        self.assertIn("occlusion array", view["legend"]["ramp"])
        # The factor table is drawn beside or under the image.
        self.assertIn("lobes/factor-table", self.layout["rects"])

    def test_factors_multiply_to_the_array_the_passes_wrote(self):
        """The CPU re-evaluation of each factor (core/passes/occlusion_factors.h) multiplies to
        what the GPU left in the occlusion array at the pixel's texel, for every cone above the
        horizon, within 0.02 (the array is 8-bit, 0.004 a step; the SSDO's SH and the dynamic
        bake are half floats on the GPU)."""
        view = self.layout["lobe_view"]
        self.assertTrue(view["array_applied"])
        self.assertTrue(view["ssdo_pass_ran"])
        for c in view["cones"]:
            self.assertAlmostEqual(c["product"], c["visibility"], delta=0.02, msg=c)
            for f in ("ssdo", "capsule", "dynamic"):
                self.assertGreaterEqual(c[f], 0.0, c)
                self.assertLessEqual(c[f], 1.0 + 1e-6, c)
        # The ground pixel is partly occluded by something (else this test proves little).
        self.assertLess(min(c["visibility"] for c in view["cones"]), 0.98, view["cones"])
        # The cone view's table column shows the same array values.
        cone_axes = self.layout["cone_view"]["axes"]
        for axis, cone in zip(cone_axes, view["cones"]):
            self.assertAlmostEqual(axis["array_visibility"], cone["visibility"], places=6)
        # The demo has dynamic objects: the object mode is available.
        self.assertTrue(view["object"]["available"])


if __name__ == "__main__":
    unittest.main()
