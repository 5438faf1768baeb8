// Phase B: per-pixel diffuse by cone tracing (P17, P18, P25), read back and checked.
#include <cmath>
#include <map>

#include "core/frame/renderer.h"
#include "core/passes/screen_diffuse.h"
#include "core/snapshot.h"
#include "gpu/gpu_test.h"
#include "gpu/test_scenes.h"

namespace cs::test {
namespace {

class ScreenTraceTest : public RendererTest {};

// Relative RMSE of linear radiance (rgb), sqrt(sum |a - b|^2 / sum |b|^2).
double relative_rmse(const ImageSnapshot& a, const ImageSnapshot& b) {
    double num = 0, den = 0;
    for (size_t i = 0; i < a.pixels.size(); ++i) {
        if (i % 4 == 3) continue;
        num += double(a.pixels[i] - b.pixels[i]) * (a.pixels[i] - b.pixels[i]);
        den += double(b.pixels[i]) * b.pixels[i];
    }
    return std::sqrt(num / std::max(den, 1e-20));
}

// A 40 m square slab, albedo 0.5, its top at y = 0, under a uniform sky; camera above it
// looking straight down, so the whole image is the flat plane facing the camera.
Scene plane_under_sky() {
    Scene s;
    s.name = "test-plane";
    s.materials = {{"white", glm::vec3(0.5f), glm::vec3(0.0f)}};
    add_box(s, "slab", {-20.0f, -0.3f, -20.0f}, {20.0f, 0.0f, 20.0f}, 0);
    s.sky.radiance = {0.2f, 0.4f, 0.8f};
    s.camera.eye = {0.1f, 6.0f, 0.1f};
    s.camera.target = {0.1f, 0.0f, 0.1f};
    s.camera.up = {0.0f, 0.0f, -1.0f};
    s.camera.fov_y_deg = 40.0f;
    return s;
}

TEST_F(ScreenTraceTest, WhitePlaneUnderUniformSkyShadesToAlbedoTimesL) {
    const Scene s = plane_under_sky();
    auto r = render(s, {"cascades.schedule=all", "cascades.count=4"}, 3);
    const ImageSnapshot radiance = snapshot_image(r->radiance());
    const glm::vec3 want = 0.5f * s.sky.radiance;
    double sum[3] = {0, 0, 0};
    for (uint32_t y = 0; y < radiance.height; ++y)
        for (uint32_t x = 0; x < radiance.width; ++x)
            for (int c = 0; c < 3; ++c) sum[c] += radiance.at(x, y, uint32_t(c));
    const double n = double(radiance.width) * radiance.height;
    for (int c = 0; c < 3; ++c) {
        // 5%: cones start half a voxel off the plane (P25) and the first samples still see a
        // little of the plane's own voxels.
        EXPECT_NEAR(sum[c] / n, want[c], 0.05 * want[c]) << "channel " << c;
    }
    EXPECT_EQ(r->fail_counts_per_frame().back(), 0u) << "a flat plane facing the camera has no fail cases";
}

TEST_F(ScreenTraceTest, FailCasesSitOnDepthEdges) {
    Scene s = plane_under_sky();
    add_box(s, "block", {-0.8f, 0.0f, -0.6f}, {0.9f, 1.5f, 0.7f}, 0);  // stands up towards the camera
    // Rails about one pixel wide at 160x90: thinner than a low-resolution texel, so the upscale
    // finds no low-resolution sample on them.
    add_box(s, "rail-1", {-2.0f, 0.0f, 1.2f}, {2.0f, 0.8f, 1.25f}, 0);
    add_box(s, "rail-2", {1.4f, 0.0f, -2.0f}, {1.45f, 0.8f, 2.0f}, 0);
    auto r = render(s, {"cascades.schedule=all", "cascades.count=4"}, 2);
    ASSERT_GT(r->fail_counts_per_frame().back(), 10u);
    const ImageSnapshot mask = snapshot_image(r->screen_diffuse()->fail_mask());
    const ImageSnapshot depth = snapshot_image(r->gbuffer().depth);
    const gpu::FrameConstants c = r->frame_constants(0.0, 0);
    auto view_depth = [&](int x, int y) {
        const glm::vec2 ndc = (glm::vec2(x, y) + 0.5f) / glm::vec2(depth.width, depth.height) * 2.0f - 1.0f;
        glm::vec4 w = c.inv_view_proj * glm::vec4(ndc, depth.at(uint32_t(x), uint32_t(y), 0), 1.0f);
        return glm::length(glm::vec3(w) / w.w - s.camera.eye);
    };
    int fails = 0, on_edge = 0;
    const int scale = 4;
    for (int y = 0; y < int(mask.height); ++y)
        for (int x = 0; x < int(mask.width); ++x) {
            if (mask.at(uint32_t(x), uint32_t(y), 0) < 0.5f) continue;
            ++fails;
            // A depth discontinuity (> 5%) within one low-resolution footprint of the pixel.
            const float z = view_depth(x, y);
            bool edge = false;
            for (int dy = -scale; dy <= scale && !edge; ++dy)
                for (int dx = -scale; dx <= scale && !edge; ++dx) {
                    const int nx = std::clamp(x + dx, 0, int(mask.width) - 1), ny = std::clamp(y + dy, 0, int(mask.height) - 1);
                    edge = std::abs(view_depth(nx, ny) - z) > 0.05f * z;
                }
            on_edge += edge;
        }
    EXPECT_EQ(uint32_t(fails), r->fail_counts_per_frame().back()) << "mask and append buffer agree";
    EXPECT_EQ(on_edge, fails) << "every fail case lies near a depth edge";
}

// The fail list holds max(trace.fail_list_fraction x pixels, trace.fail_list_min_entries)
// entries (issue 13: not one a pixel). Squeezed to 8 on the rails scene, the frame has more fail
// cases than that, so none is traced again: each keeps the blend of its samples without the
// tolerances (finite, lit; the same whatever order the cases were appended in, so replays hash
// equal), the mask still marks them all, and every other pixel is bit for bit the default run's.
TEST_F(ScreenTraceTest, AnOverflowingFailListTracesNoneAndKeepsTheBlend) {
    Scene s = plane_under_sky();
    add_box(s, "block", {-0.8f, 0.0f, -0.6f}, {0.9f, 1.5f, 0.7f}, 0);
    add_box(s, "rail-1", {-2.0f, 0.0f, 1.2f}, {2.0f, 0.8f, 1.25f}, 0);
    add_box(s, "rail-2", {1.4f, 0.0f, -2.0f}, {1.45f, 0.8f, 2.0f}, 0);
    auto full = render(s, {"cascades.schedule=all", "cascades.count=4"}, 2);
    const ImageSnapshot full_irradiance = snapshot_image(full->screen_diffuse()->irradiance());
    const ImageSnapshot full_mask = snapshot_image(full->screen_diffuse()->fail_mask());
    const uint32_t all_fails = full->fail_counts_per_frame().back();
    EXPECT_EQ(full->screen_diffuse()->fail_capacity(), 160u * 90u) << "the minimum entries cover a small frame";
    full.reset();
    auto r = render(s, {"cascades.schedule=all", "cascades.count=4", "trace.fail_list_fraction=0.0005",
                        "trace.fail_list_min_entries=8"}, 2);
    const uint32_t capacity = r->screen_diffuse()->fail_capacity();
    ASSERT_EQ(capacity, 8u);  // max(ceil(0.0005 x 160 x 90), 8)
    ASSERT_GT(all_fails, capacity + 10);
    EXPECT_EQ(r->fail_counts_per_frame().back(), all_fails) << "the count goes on past the capacity";
    const ImageSnapshot mask = snapshot_image(r->screen_diffuse()->fail_mask());
    const ImageSnapshot irradiance = snapshot_image(r->screen_diffuse()->irradiance());
    uint32_t fails = 0, kept_trace = 0, other_differ = 0;
    for (uint32_t y = 0; y < mask.height; ++y)
        for (uint32_t x = 0; x < mask.width; ++x) {
            EXPECT_EQ(mask.at(x, y, 0), full_mask.at(x, y, 0)) << "the mask marks the same fail cases";
            bool same = true;
            for (uint32_t c = 0; c < 3; ++c) same = same && irradiance.at(x, y, c) == full_irradiance.at(x, y, c);
            if (mask.at(x, y, 0) < 0.5f) {
                other_differ += !same;
                continue;
            }
            ++fails;
            kept_trace += same;
            for (uint32_t c = 0; c < 3; ++c) {
                const float e = irradiance.at(x, y, c);
                EXPECT_TRUE(std::isfinite(e) && e > 0.0f) << "fail case (" << x << ", " << y << ") is " << e;
            }
        }
    std::printf("fail cases %u, list capacity %u: %u of them equal to their own trace (want 0)\n", fails, capacity,
                kept_trace);
    EXPECT_EQ(fails, all_fails);
    EXPECT_EQ(kept_trace, 0u) << "no fail case may hold its own trace: the list overflowed";
    EXPECT_EQ(other_differ, 0u) << "pixels that are no fail case must not change";
}

// Image test: the optimized path (pre-combined, near/far, 1/4 resolution with upscale and
// fail-case traces) against the same frames rendered with every optimization off, on the same
// cascade state (schedule `all`, same frames). Metric: relative RMSE of linear radiance.
double optimized_vs_reference(ScreenTraceTest& t, const Scene& s, std::vector<std::string> common, int frames) {
    common.push_back("cascades.schedule=all");
    std::vector<std::string> reference = common;
    for (const char* r : {"trace.precombined=false", "trace.near_far=false", "trace.scale=1"}) reference.push_back(r);
    auto ref = t.render(s, reference, frames);
    const ImageSnapshot ref_image = snapshot_image(ref->radiance());
    ref.reset();
    auto opt = t.render(s, common, frames);
    return relative_rmse(snapshot_image(opt->radiance()), ref_image);
}

TEST_F(ScreenTraceTest, CornellOptimizedMatchesReference) {
    const double e = optimized_vs_reference(*this, make_cornell_scene(), {"cascades.count=4"}, 2);
    std::printf("cornell 160x90: relative RMSE optimized vs reference = %.4f\n", e);
    // Measured 0.2% before the light-transport fix (issue 12), 1.7% after: the indirect light is
    // about five times brighter, and a direction's opacity is no longer linear in its 3 faces'
    // occlusion (seen_through_faces), so pre-combining before the trilinear filter (P13) and
    // filtering before combining (the 3-face path) differ more.
    EXPECT_LT(e, 0.025);
}

TEST_F(ScreenTraceTest, DemoOptimizedMatchesReference) {
    const double e = optimized_vs_reference(*this, make_demo_scene(), {"cascades.count=4"}, 2);
    std::printf("demo 160x90: relative RMSE optimized vs reference = %.4f\n", e);
    EXPECT_LT(e, 0.07);  // measured 2.9% before the light-transport fix, 5.4% after (see above)
}

// The per-bounce debug views (trace.debug_light): on one frozen cascade state, the irradiance
// the cones gather from Direct Light (the first bounce at the pixel) and from Bounce Light (the
// second) are each positive, the second is weaker than the first (albedo < 1), and what they
// gather from Bounce-Bounce (direct + 1st + 2nd bounce + the boost, P9/P11, and the emitters'
// own light) is at least their sum, since a cone trace is linear in the light it gathers.
// Measured: 0.0095, 0.0016 and 0.0497 W/m^2 (mostly the ceiling light seen through the cones).
TEST_F(ScreenTraceTest, EachBounceViewGathersItsOwnLight) {
    // A temporary scene on purpose: the renderer keeps its own copy. When it kept a reference,
    // frame_constants read this destroyed scene's sun (a stack use after scope under ASan).
    auto r = render(make_cornell_scene(), {"cascades.count=4", "cascades.schedule=all", "trace.scale=1"}, 8);
    ASSERT_TRUE(params_->set("cascades.paused", "true").ok());  // the same cascades for every view
    std::map<std::string, double> mean;
    for (const char* light : {"direct", "bounce", "bounce-bounce"}) {
        ASSERT_TRUE(params_->set("trace.debug_light", light).ok());
        if (std::string(light) == "bounce-bounce") {  // the same 3-face full-length path as the others
            ASSERT_TRUE(params_->set("trace.precombined", "false").ok());
            ASSERT_TRUE(params_->set("trace.near_far", "false").ok());
        }
        r->render_frame(8 / 30.0);
        r->finish();
        const ImageSnapshot e = snapshot_image(r->screen_diffuse()->irradiance());
        const ImageSnapshot depth = snapshot_image(r->gbuffer().depth);
        double sum = 0;
        size_t n = 0;
        for (uint32_t y = 0; y < e.height; ++y)
            for (uint32_t x = 0; x < e.width; ++x) {
                if (depth.at(x, y, 0) >= 1.0f) continue;  // sky
                sum += (e.at(x, y, 0) + e.at(x, y, 1) + e.at(x, y, 2)) / 3.0;
                ++n;
            }
        ASSERT_GT(n, 1000u);
        mean[light] = sum / double(n);
    }
    std::printf("cornell mean irradiance gathered: direct %.4f, bounce %.4f, bounce-bounce %.4f\n", mean["direct"],
                mean["bounce"], mean["bounce-bounce"]);
    EXPECT_GT(mean["direct"], 0.0);
    EXPECT_GT(mean["bounce"], 0.0);
    EXPECT_LT(mean["bounce"], mean["direct"]);
    EXPECT_GE(mean["bounce-bounce"], 0.99 * (mean["direct"] + mean["bounce"]));
}

}  // namespace
}  // namespace cs::test
