"""The SH lobe view (the "lobes" tab) in scripted `conescope gui` runs under xvfb-run, with SSDO,
capsule and dynamic occlusion on, measured on the screenshot and the layout sidecar's lobe_view
(gui_layout.cpp): the demo's ground beside a walker (pixel mode), and the ground beside the cart
(object mode). Two runs of 2 GI frames at 160x90 (about 10 s each here)."""
import json
import os
import tempfile
import unittest

from gui_test import RENDER, XVFB, read_png, region_stats, under_xvfb

# Render pixel (84, 44) of 160x90 is the demo's ground within capsules.range of walker-01 at t = 1/30 s.
PICK = "84,44"
# A camera over the cart at its start (x = -60, z = -1.5); the centre pixel is the road beside it.
CART = ["--eye", "-55,4,5", "--target", "-60,0.3,-1.5"]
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
        cls.cart_shot = os.path.join(cls.tmp.name, "cart.png")
        cls.cart = under_xvfb("gui", *RENDER, "--frames", "2", "--screenshot", cls.cart_shot, "--view", "lobes",
                              "--lobe-mode", "object", *CART, *ON)
        cls.cart_layout = None
        if cls.cart.returncode == 0:
            with open(os.path.join(cls.tmp.name, "cart.layout.json")) as f:
                cls.cart_layout = json.load(f)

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
        # The lobe (drawn alone at the same camera) covers at least 2.5 % of the docked 610x180
        # image (seen: 3.3 %; 2.1 % with the cones 1.6 long) and the 16 cones at least a fifth
        # (seen: 0.26): framed on them, not lost in a corner.
        self.assertGreaterEqual(view["lobe_coverage"], 0.025, view)
        self.assertGreaterEqual(view["cone_coverage"], 0.2, view)
        self.assertTrue(view["framed"])
        # A legend entry for every colour.
        entries = view["legend"]["entries"]
        for want in ("SSDO visibility cone (bent normal, its aperture)", "normal", "tangent plane"):
            self.assertIn(want, entries)
        self.assertIn("occlusion array", view["legend"]["ramp"])
        # The factor table is drawn beside or under the image.
        self.assertIn("lobes/factor-table", self.layout["rects"])

    def check_factors(self, view):
        """The CPU re-evaluation of each factor (core/passes/occlusion_factors.h) multiplies to
        what the GPU left in the occlusion array at the pixel's texel, for every cone, within 0.02
        (the array is 8-bit, 0.004 a step; the SSDO's SH and the dynamic bake are half floats on
        the GPU). Seen: 0.004 at the walker, 0.003 at the cart."""
        self.assertTrue(view["array_applied"])
        self.assertTrue(view["ssdo_pass_ran"])
        self.assertEqual(len(view["factors"]), 16)
        for c in view["factors"]:
            self.assertAlmostEqual(c["product"], c["array"], delta=0.02, msg=c)
            for f in ("ssdo", "capsule", "dynamic"):
                self.assertGreaterEqual(c[f], 0.0, c)
                self.assertLessEqual(c[f], 1.0 + 1e-6, c)

    def test_factors_multiply_to_the_array_beside_a_walker(self):
        view = self.layout["lobe_view"]
        self.check_factors(view)
        # The walker occludes some cone here (else the capsule factor is not tested at all).
        self.assertGreaterEqual(view["capsules_near"], 1)
        self.assertLess(min(c["capsule"] for c in view["factors"]), 0.95, view["factors"])
        for cone, factors in zip(view["cones"], view["factors"]):
            self.assertEqual(cone["visibility"], factors["array"])
        # The cone view's table column shows the same array values.
        for axis, factors in zip(self.layout["cone_view"]["axes"], view["factors"]):
            self.assertAlmostEqual(axis["array_visibility"], factors["array"], places=6)
        # The demo has dynamic objects: the object mode is available.
        self.assertTrue(view["object"]["available"])

    def test_object_mode_draws_the_carts_bake_and_its_factors_match(self):
        self.assertEqual(self.cart.returncode, 0, self.cart.stdout + self.cart.stderr)
        view = self.cart_layout["lobe_view"]
        self.assertEqual(view["mode"], "object")
        # Every 3rd of 16 texels per axis: 5 x 5 x 5 lobes, covering at least 5 % of the image
        # (seen: 17 %).
        self.assertEqual(view["object"]["drawn_lobes"], 125)
        self.assertGreaterEqual(view["lobe_coverage"], 0.05, view)
        self.assertIn("mesh 'cart'", view["legend"]["note"])
        self.check_factors(view)
        self.assertGreaterEqual(view["objects_near"], 1)
        self.assertLess(min(c["dynamic"] for c in view["factors"]), 0.9, view["factors"])


if __name__ == "__main__":
    unittest.main()
