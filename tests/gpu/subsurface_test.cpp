// P23, the subsurface look (issue 16): a thin and a thick square pole of the same translucent
// material, lit by the sun from behind, seen face on. The thin one lets more of its back light
// through; the thickness the SSDO measures is the poles' known width; opaque pixels and scenes
// without translucency render bit for bit as without the pass.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/cascades/cone_footprint.h"
#include "core/frame/renderer.h"
#include "core/passes/screen_occlusion.h"
#include "core/passes/subsurface.h"
#include "core/snapshot.h"
#include "gpu/gpu_test.h"
#include "gpu/test_scenes.h"
#include "shaders/shared/prelude.h"

// The SH cascades' lookup, compiled as C++ (the probe test recomputes what each sample saw).
namespace cs::test::subsurface_sh_shared {
using namespace cs::glsl;
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#include "shaders/shared/sh_cascade.glsl"
#pragma GCC diagnostic pop
}  // namespace cs::test::subsurface_sh_shared

namespace cs::test {
namespace {
namespace shared = subsurface_sh_shared;

class SubsurfaceTest : public RendererTest {};

constexpr uint32_t kW = 160, kH = 90;
constexpr float kCentres[2] = {-0.35f, 0.35f}, kWidths[2] = {0.1f, 0.3f};
constexpr float kMfp = 0.15f;  // subsurface.mfp's default

// Two square poles (0.1 m and 0.3 m, as deep as they are wide) of one material on a floor, the
// sun behind them (towards -z and up), a dim sky; the camera 1.5 m in front of them at +z, so a
// pixel is 1.55 cm at the poles and the thin pole's face is 6 pixels wide.
Scene back_lit_poles(float translucency) {
    Scene s;
    s.name = "test-back-lit-poles";
    s.materials = {{"floor", glm::vec3(0.5f), glm::vec3(0.0f)}, {"crystal", glm::vec3(0.8f), glm::vec3(0.0f)}};
    s.materials[1].translucency = translucency;
    add_box(s, "floor", {-4.0f, -0.3f, -6.0f}, {4.0f, 0.0f, 4.0f}, 0);
    for (int k = 0; k < 2; ++k)
        add_box(s, "pole", {kCentres[k] - kWidths[k] / 2, 0.0f, -kWidths[k] / 2},
                {kCentres[k] + kWidths[k] / 2, 2.0f, kWidths[k] / 2}, 1);
    s.sun.direction = glm::normalize(glm::vec3(0.0f, 0.6f, -1.0f));
    s.sun.irradiance = glm::vec3(3.0f);
    s.sky.radiance = glm::vec3(0.02f);
    s.camera.eye = {0.0f, 1.0f, 1.5f};
    s.camera.target = {0.0f, 1.0f, 0.0f};
    s.camera.fov_y_deg = 50.0f;
    return s;
}

const std::vector<std::string> kSets = {"cascades.schedule=all", "cascades.count=2", "ssdo.half_resolution=false",
                                        "ssdo.radius=0.5"};

float luminance(const ImageSnapshot& im, uint32_t x, uint32_t y) {
    return 0.2126f * im.at(x, y, 0) + 0.7152f * im.at(x, y, 1) + 0.0722f * im.at(x, y, 2);
}

// A pixel of a pole's front face, in the middle half of its width and height: the pole's index,
// and the exact thickness there, 2 (w/2 - |x|) (the SSDO's width to the nearer side edge;
// screen_occlusion_test's derivation).
struct PolePixel {
    uint32_t x, y;
    int pole;
    float exact_thickness;
};

std::vector<PolePixel> pole_pixels(Renderer& r) {
    const ImageSnapshot depth = snapshot_image(r.gbuffer().depth);
    const ImageSnapshot normal = snapshot_image(r.gbuffer().normal);
    const glm::mat4 inv = r.frame_constants(0.0, 0).inv_view_proj;
    std::vector<PolePixel> out;
    for (uint32_t y = 0; y < kH; ++y)
        for (uint32_t x = 0; x < kW; ++x) {
            if (normal.at(x, y, 3) == 0.0f || normal.at(x, y, 2) < 0.9f) continue;
            const glm::vec3 p = world_position_of_pixel(inv, x, y, kW, kH, depth.at(x, y, 0));
            if (p.y < 0.6f || p.y > 1.4f) continue;
            for (int k = 0; k < 2; ++k) {
                const float off = std::abs(p.x - kCentres[k]);
                if (off <= kWidths[k] / 4) out.push_back({x, y, k, 2.0f * (kWidths[k] / 2 - off)});
            }
        }
    return out;
}

// The thin pole lit from behind is brighter than the thick one; what the pass adds is frosted by
// exp(-thickness / mfp) of the thickness the SSDO measured, and that thickness is the pole's.
//
// Expected ratio: the two poles' backs receive the same sun, so what comes through differs by
// the frost alone. Over the middle half of a face the thickness runs from w/2 to w, and the mean
// of exp(-t / mfp) over it is mfp / (w/2) (e^(-w/(2 mfp)) - e^(-w/mfp)): 0.609 for 0.1 m, 0.233
// for 0.3 m, a ratio of 2.62 (the measured thickness reads about a pixel wide, which lowers
// both). Asserted: the ratio of the mean added luminance within 15 % of the ratio of the mean
// transmittances actually applied (which holds if both backs gather the same light), and above
// 1.8. Thickness: the mean signed error within 5 % of the width plus 1.5 pixels (1.55 cm), as
// screen_occlusion_test's. The transmittance exp(-t / mfp) of the thickness image is checked
// through the probe at three pole pixels (TheProbeRecordsThePassesOwnMarch): the image is rgb
// only (B10G11R11).
TEST_F(SubsurfaceTest, ThinSlabLitFromBehindIsBrighterThanThickAndThicknessIsTheWidth) {
    auto r = render(back_lit_poles(1.0f), kSets, 4, kW, kH);
    ASSERT_NE(r->subsurface(), nullptr);
    ASSERT_TRUE(r->subsurface()->runs());
    const std::vector<PolePixel> pixels = pole_pixels(*r);
    const ImageSnapshot through = snapshot_image(r->subsurface()->radiance());
    const ImageSnapshot thickness = snapshot_image(r->screen_occlusion()->thickness());
    ASSERT_EQ(thickness.width, kW);  // ssdo.half_resolution=false

    double added[2] = {}, transmittance[2] = {}, error[2] = {};
    int count[2] = {};
    for (const PolePixel& px : pixels) {
        const float t = thickness.at(px.x, px.y, 0);
        const float expected_t = std::exp(-t / kMfp);
        added[px.pole] += luminance(through, px.x, px.y);
        transmittance[px.pole] += expected_t;
        error[px.pole] += t - px.exact_thickness;
        ++count[px.pole];
    }
    const double pixel_m = 2.0 * 1.5 * std::tan(glm::radians(25.0)) / kH;
    for (int k = 0; k < 2; ++k) {
        ASSERT_GT(count[k], 20) << "too few pixels of pole " << k;
        const double mean_error = error[k] / count[k];
        std::printf("pole %.1f m: thickness - exact %+.4f m, mean transmittance %.3f, mean added luminance %.4f, "
                    "over %d pixels\n",
                    kWidths[k], mean_error, transmittance[k] / count[k], added[k] / count[k], count[k]);
        EXPECT_NEAR(mean_error, 0.0, 0.05 * kWidths[k] + 1.5 * pixel_m) << "pole " << kWidths[k] << " m";
        EXPECT_GT(added[k], 0.0) << "pole " << kWidths[k] << " m: no light came through";
    }
    const double ratio = (added[0] / count[0]) / (added[1] / count[1]);
    const double frost_ratio = (transmittance[0] / count[0]) / (transmittance[1] / count[1]);
    std::printf("thin / thick: added light %.3f, transmittance %.3f (closed form over the exact widths: 2.62)\n", ratio,
                frost_ratio);
    EXPECT_GT(ratio, 1.8);
    EXPECT_NEAR(ratio / frost_ratio, 1.0, 0.15);
    // What the backs send out, added / (translucency 1 x transmittance): the sunlit back face's
    // radiance, albedo / pi x E_sun cos (cos = 1 / sqrt(1.36), the sun 31 degrees above -z): 0.655,
    // plus a little sky and bounce. Within 20 % (measured: 0.584 and 0.616, the SH's coarse voxels
    // mixing in the unlit sides).
    const double sunlit_back = 0.8 / 3.14159265 * 3.0 / std::sqrt(1.36);
    for (int k = 0; k < 2; ++k) {
        const double back = added[k] / transmittance[k];
        std::printf("pole %.1f m: back radiance %.3f, the sunlit back's %.3f\n", kWidths[k], back, sunlit_back);
        EXPECT_NEAR(back / sunlit_back, 1.0, 0.2) << "pole " << kWidths[k] << " m";
    }
}

// With the pass on, pixels whose material has translucency 0 (the floor) are bit for bit those of
// subsurface.enabled=false, and the poles' pixels are the image without the pass plus what the
// pass wrote (to half-float rounding of the sum: 2^-10 relative, plus 1e-6). A scene with no
// translucent material (the same poles at translucency 0) does not run the pass and is bit for
// bit the translucent scene with the pass off: the material term alone changes nothing else.
TEST_F(SubsurfaceTest, ZeroTranslucencyGivesTheImageWithoutThePassBitForBit) {
    // Two frames: bit-exactness holds at any frame, and the suite stays short.
    auto on = render(back_lit_poles(1.0f), kSets, 2, kW, kH);
    const ImageSnapshot with = snapshot_image(on->radiance());
    const ImageSnapshot through = snapshot_image(on->subsurface()->radiance());
    const ImageSnapshot material = snapshot_image(on->gbuffer().material);
    on.reset();
    std::vector<std::string> off_sets = kSets;
    off_sets.push_back("subsurface.enabled=false");
    auto off = render(back_lit_poles(1.0f), off_sets, 2, kW, kH);
    EXPECT_FALSE(off->subsurface()->runs());
    const ImageSnapshot without = snapshot_image(off->radiance());
    off.reset();
    auto opaque = render(back_lit_poles(0.0f), kSets, 2, kW, kH);
    EXPECT_FALSE(opaque->subsurface()->runs());
    const ImageSnapshot opaque_img = snapshot_image(opaque->radiance());

    int opaque_pixels = 0, opaque_differ = 0, translucent_pixels = 0, sum_off = 0, brighter = 0;
    for (uint32_t y = 0; y < kH; ++y)
        for (uint32_t x = 0; x < kW; ++x) {
            const bool translucent = material.at(x, y, 3) > 0.0f;
            for (uint32_t c = 0; c < 3; ++c) {
                const float a = with.at(x, y, c), b = without.at(x, y, c);
                if (!translucent) {
                    if (a != b) ++opaque_differ;
                } else {
                    const float expect = b + through.at(x, y, c);
                    if (std::abs(a - expect) > expect * 9.8e-4f + 1e-6f) ++sum_off;
                }
            }
            if (translucent) {
                ++translucent_pixels;
                if (luminance(with, x, y) > luminance(without, x, y)) ++brighter;
            } else {
                ++opaque_pixels;
            }
        }
    ASSERT_GT(opaque_pixels, 1000);
    ASSERT_GT(translucent_pixels, 200);
    EXPECT_EQ(opaque_differ, 0) << "opaque pixels' channels changed by the subsurface pass";
    EXPECT_EQ(sum_off, 0) << "translucent pixels' channels that are not the image without the pass plus the pass's";
    EXPECT_GT(brighter, translucent_pixels / 2) << "the back light should brighten most translucent pixels";
    EXPECT_EQ(opaque_img.pixels, without.pixels) << "the scene without translucency differs from the pass off";
}

// The probe behind the SH lobe view's back-light samples records the pass's own march: at a pole
// pixel, subsurface.steps samples on the view ray (within 1e-4 m) at t = thickness (k + 1) / steps
// (the thickness the image holds there), each sample's "seen" what sh_cascade_seen gives of the
// SH it recorded (to 1e-5: the same function, compiled as C++), their coverage-weighted mean the
// recorded back light and what the pixel adds the pass's image (its B10G11R11 rounding: 2^-7 of
// the value in r and g, 2^-6 in b). At three pole pixels the recorded transmittance is
// exp(-thickness / mfp) of the thickness image (1e-5 relative). A floor pixel (translucency 0)
// records that nothing was marched; a cleared probe reads nothing.
TEST_F(SubsurfaceTest, TheProbeRecordsThePassesOwnMarch) {
    auto r = render(back_lit_poles(1.0f), kSets, 2, kW, kH);
    SubsurfacePass& pass = *r->subsurface();
    const std::vector<PolePixel> pixels = pole_pixels(*r);
    ASSERT_FALSE(pixels.empty());
    const PolePixel px = pixels[pixels.size() / 2];
    int frame = 2;
    auto probe_at = [&](glm::uvec2 pixel) {
        pass.set_probe(pixel);
        r->render_frame(frame++ / 30.0);
        r->finish();
        return pass.read_probe();
    };
    const std::optional<SubsurfaceTrace> m = probe_at({px.x, px.y});
    ASSERT_TRUE(m.has_value());
    ASSERT_TRUE(m->marched);
    const ImageSnapshot through = snapshot_image(pass.radiance());
    const ImageSnapshot thickness = snapshot_image(r->screen_occlusion()->thickness());
    const int steps = pass.settings().steps;
    ASSERT_EQ(int(m->samples.size()), steps);
    EXPECT_NEAR(m->thickness_m, thickness.at(px.x, px.y, 0), 1e-6f);
    EXPECT_NEAR(m->translucency, 1.0f, 1e-6f);
    glm::vec3 gathered(0.0f);
    float covered = 0.0f, worst_seen = 0.0f;
    for (int k = 0; k < steps; ++k) {
        const SubsurfaceSample& sm = m->samples[size_t(k)];
        EXPECT_NEAR(sm.t, m->thickness_m * float(k + 1) / float(steps), 1e-5f);
        EXPECT_LT(glm::length(sm.point - (m->origin + m->direction * sm.t)), 1e-4f);
        const shared::ShVoxel v{sm.sh[0], sm.sh[1], sm.sh[2], sm.sh[3]};
        const glm::vec4 seen = shared::sh_cascade_seen(v, -m->direction);
        worst_seen = std::max({worst_seen, glm::length(glm::vec3(seen) - sm.seen), std::abs(seen.a - sm.coverage)});
        gathered += sm.seen * sm.coverage;
        covered += sm.coverage;
    }
    std::printf("probe at (%u, %u), pole %d: %d samples through %.3f m, coverage summed %.3f, back (%.3f, %.3f, %.3f); "
                "worst gap of seen against the recorded SH %.1e\n",
                px.x, px.y, px.pole, steps, double(m->thickness_m), double(covered), double(m->back.r), double(m->back.g),
                double(m->back.b), double(worst_seen));
    EXPECT_LT(worst_seen, 1e-5f);
    ASSERT_GT(covered, 0.0f);
    EXPECT_LT(glm::length(gathered / covered - m->back), 1e-5f);
    EXPECT_NEAR(m->covered, covered, 1e-5f);
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(m->result[c], through.at(px.x, px.y, uint32_t(c)), (c == 2 ? 1.0f / 64.0f : 1.0f / 128.0f) * m->result[c] + 1e-6f);
    // The frost: exp(-thickness / mfp) of the thickness the image holds, at three pole pixels.
    for (const PolePixel& q : {pixels.front(), px, pixels.back()}) {
        const std::optional<SubsurfaceTrace> mq = probe_at({q.x, q.y});
        ASSERT_TRUE(mq.has_value() && mq->marched);
        const float expected_t = std::exp(-thickness.at(q.x, q.y, 0) / kMfp);
        EXPECT_NEAR(mq->transmittance, expected_t, 1e-5f * expected_t + 1e-7f) << "pixel " << q.x << ", " << q.y;
    }
    EXPECT_GT(glm::length(m->result), 0.0f);

    const std::optional<SubsurfaceTrace> floor = probe_at({kW / 2, kH - 3});  // the floor, in front of the poles
    ASSERT_TRUE(floor.has_value());
    EXPECT_FALSE(floor->marched);
    EXPECT_TRUE(floor->samples.empty());
    pass.set_probe(std::nullopt);
    r->render_frame(frame / 30.0);
    r->finish();
    EXPECT_FALSE(pass.read_probe().has_value());
}

TEST_F(SubsurfaceTest, ParametersRefuseBadValues) {
    ParamRegistry p;
    Renderer::declare_params(p);
    EXPECT_FALSE(p.set("subsurface.mfp", "0").ok());
    EXPECT_FALSE(p.set("subsurface.steps", "0").ok());
    EXPECT_FALSE(p.set("subsurface.strength", "-1").ok());
    EXPECT_TRUE(p.set("subsurface.mfp", "0.5").ok());
    EXPECT_TRUE(p.set("subsurface.enabled", "false").ok());
}

}  // namespace
}  // namespace cs::test
