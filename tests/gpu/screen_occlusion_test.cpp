// The occlusion of the 16 cones (P19 SSDO, P20 capsules, P21 dynamic objects), read back and
// checked: neutral when its factors are neutral, SSDO in a right-angle corner against the exact
// visibility, a capsule's contact occlusion under it, following it as it moves, and a dynamic
// mesh's baked occlusion falling off with distance and following it.
#include <cmath>

#include "core/cascades/cascade_config.h"
#include "core/cascades/cone_footprint.h"
#include "core/frame/renderer.h"
#include "core/passes/screen_diffuse.h"
#include "core/passes/screen_occlusion.h"
#include "core/snapshot.h"
#include "gpu/gpu_test.h"
#include "gpu/test_scenes.h"
#include "shaders/shared/sh_visibility_cpp.h"


namespace cs::test {
namespace {

class ScreenOcclusionTest : public GpuTest {
public:
    std::unique_ptr<Renderer> render(const Scene& scene, std::vector<std::string> sets, int frames, double t0 = 0.0,
                                     uint32_t w = 160, uint32_t h = 90) {
        params_ = std::make_unique<ParamRegistry>();
        Renderer::declare_params(*params_);
        for (const auto& [name, value] : scene.params) EXPECT_TRUE(params_->set(name, value).ok()) << name;
        for (const auto& s : sets) EXPECT_TRUE(params_->set_assignment(s).ok()) << s;
        auto r = std::make_unique<Renderer>(ctx(), scene, *params_, w, h);
        for (int f = 0; f < frames; ++f) r->render_frame(t0 + f / 30.0);
        r->finish();
        return r;
    }

protected:
    std::unique_ptr<ParamRegistry> params_;
};

double relative_rmse(const ImageSnapshot& a, const ImageSnapshot& b) {
    double num = 0, den = 0;
    for (size_t i = 0; i < a.pixels.size(); ++i) {
        if (i % 4 == 3) continue;
        num += double(a.pixels[i] - b.pixels[i]) * (a.pixels[i] - b.pixels[i]);
        den += double(b.pixels[i]) * b.pixels[i];
    }
    return std::sqrt(num / std::max(den, 1e-20));
}

// A floor (y = 0) meeting a tall wall (x = 0) at a right angle, the camera looking down at the
// corner; sky only.
Scene corner_under_sky() {
    Scene s;
    s.name = "test-corner";
    s.materials = {{"white", glm::vec3(0.5f), glm::vec3(0.0f)}};
    add_box(s, "floor", {-0.5f, -0.3f, -10.0f}, {12.0f, 0.0f, 10.0f}, 0);
    add_box(s, "wall", {-0.5f, 0.0f, -10.0f}, {0.0f, 8.0f, 10.0f}, 0);
    s.sky.radiance = {0.5f, 0.5f, 0.5f};
    s.camera.eye = {1.2f, 3.0f, 0.0f};
    s.camera.target = {0.9f, 0.0f, 0.0f};
    s.camera.up = {0.0f, 0.0f, -1.0f};
    s.camera.fov_y_deg = 50.0f;
    return s;
}

// With the array on but every factor neutral (SSDO at strength 0, no capsules), the upscale's and
// the fail trace's per-cone path must give the image of the array off. Tolerance: relative RMSE
// 2e-3 (the split into direct and indirect parts rounds through half floats).
TEST_F(ScreenOcclusionTest, NeutralOcclusionLeavesTheImageAsWithout) {
    const Scene s = corner_under_sky();
    for (const char* scale : {"trace.scale=4", "trace.scale=1"}) {
        auto off = render(s, {"cascades.schedule=all", "cascades.count=3", scale}, 2);
        const ImageSnapshot a = snapshot_image(off->radiance());
        auto on = render(s, {"cascades.schedule=all", "cascades.count=3", scale, "ssdo.enabled=true", "ssdo.strength=0"}, 2);
        const ImageSnapshot b = snapshot_image(on->radiance());
        EXPECT_LT(relative_rmse(b, a), 2e-3) << scale;
    }
}

// Exact visible solid angle at floor point x m from the wall, within radius R: quadrature over
// the upper hemisphere; a direction is blocked when it reaches the wall plane within R.
double exact_corner_visible_solid_angle(double x, double radius) {
    const int n = 400;
    double sum = 0.0;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < 2 * n; ++j) {
            const double cos_t = (i + 0.5) / n, sin_t = std::sqrt(1.0 - cos_t * cos_t);
            const double phi = (j + 0.5) / (2 * n) * 2.0 * 3.14159265358979;
            const double dx = sin_t * std::cos(phi);
            const bool blocked = dx < 0.0 && x / -dx < radius;
            if (!blocked) sum += 2.0 * 3.14159265358979 / (double(n) * 2 * n);
        }
    return sum;
}

// SSDO's visible solid angle (SH Y00 / Y0) along the floor against the exact one, averaged over
// the pixels of each 0.1 m band of distance from the wall (the per-pixel rotation's noise
// averages out). Tolerance: 5 % of the hemisphere (measured: within 2 %) (2 pi sr) per band; and the bent normal leans
// away from the wall.
TEST_F(ScreenOcclusionTest, SsdoInARightAngleCornerMatchesTheExactVisibility) {
    const Scene s = corner_under_sky();
    const float radius = 0.5f;
    auto r = render(s, {"cascades.schedule=all", "cascades.count=3", "ssdo.enabled=true", "ssdo.samples=32", "ssdo.half_resolution=false",
                        "ssdo.radius=0.5"},
                    2);
    ScreenOcclusion& occ = *r->screen_occlusion();
    const ImageSnapshot sh = snapshot_image(occ.ssdo_visibility());
    const ImageSnapshot depth = snapshot_image(r->gbuffer().depth);
    const ImageSnapshot normal = snapshot_image(r->gbuffer().normal);
    const glm::mat4 inv = r->frame_constants(0.0, 0).inv_view_proj;
    double sum[6] = {}, lean[6] = {};
    int count[6] = {};
    for (uint32_t y = 0; y < sh.height; ++y)
        for (uint32_t x = 0; x < sh.width; ++x) {
            if (normal.at(x, y, 3) == 0.0f || normal.at(x, y, 1) < 0.9f) continue;  // the floor only
            const glm::vec3 p = world_position_of_pixel(inv, x, y, depth.width, depth.height, depth.at(x, y, 0));
            const int band = int(p.x / 0.1f);
            if (band < 0 || band >= 6 || std::abs(p.z) > 1.0f) continue;
            const glm::vec4 c(sh.at(x, y, 0), sh.at(x, y, 1), sh.at(x, y, 2), sh.at(x, y, 3));
            sum[band] += shv::sh2_visible_solid_angle(c);
            lean[band] += c.w;  // the linear band's x: + leans away from the wall
            ++count[band];
        }
    for (int band = 0; band < 6; ++band) {
        ASSERT_GT(count[band], 10) << "band " << band << " has too few floor pixels";
        const double x = (band + 0.5) * 0.1;
        const double exact = exact_corner_visible_solid_angle(x, radius);
        const double got = sum[band] / count[band];
        EXPECT_NEAR(got, exact, 0.05 * 2.0 * 3.14159265358979) << "floor at " << x << " m from the wall";
        if (x < radius) {
            EXPECT_GT(lean[band], 0.0) << "bent normal at " << x << " m leans into the wall";
        }
        std::printf("corner %.2f m: visible %.3f sr, exact %.3f sr\n", x, got, exact);
    }
}

// A plane under the sky with one capsule standing on it, walking along +x at 1 m/s; camera
// straight down.
Scene capsule_on_plane() {
    Scene s;
    s.name = "test-capsule";
    s.materials = {{"white", glm::vec3(0.5f), glm::vec3(0.0f)}};
    add_box(s, "slab", {-20.0f, -0.3f, -20.0f}, {20.0f, 0.0f, 20.0f}, 0);
    s.sky.radiance = {0.5f, 0.5f, 0.5f};
    Capsule c;
    c.name = "walker";
    c.base = {-1.0f, 0.32f, 0.0f};
    c.height = 1.2f;
    c.radius = 0.3f;
    c.path.waypoints = {{0.0f, 0.0f, 0.0f}, {4.0f, 0.0f, 0.0f}};
    c.path.speed_mps = 1.0f;
    c.path.loop = false;
    s.capsules.push_back(c);
    s.camera.eye = {0.0f, 9.0f, 0.01f};
    s.camera.target = {0.0f, 0.0f, 0.0f};
    s.camera.up = {0.0f, 0.0f, -1.0f};
    s.camera.fov_y_deg = 40.0f;
    return s;
}

// Mean radiance of the floor in a ring between r0 and r1 metres (horizontally) of `centre`.
double ring_mean(const ImageSnapshot& radiance, const ImageSnapshot& depth, const ImageSnapshot& normal,
                 const glm::mat4& inv, glm::vec2 centre, float r0, float r1) {
    double sum = 0.0;
    int n = 0;
    for (uint32_t y = 0; y < radiance.height; ++y)
        for (uint32_t x = 0; x < radiance.width; ++x) {
            if (normal.at(x, y, 3) == 0.0f || normal.at(x, y, 1) < 0.9f) continue;
            const glm::vec3 p = world_position_of_pixel(inv, x, y, depth.width, depth.height, depth.at(x, y, 0));
            if (p.y > 0.05f) continue;  // the capsule's top
            const float d = glm::length(glm::vec2(p.x, p.z) - centre);
            if (d < r0 || d > r1) continue;
            sum += radiance.at(x, y, 1);
            ++n;
        }
    EXPECT_GT(n, 5) << "no floor pixels in the ring";
    return n ? sum / n : 0.0;
}

// The floor just around the capsule's foot darkens by at least 10 % with capsule occlusion on;
// 3 m away it is unchanged (within 1 %); at a later time the dark ring is at the capsule's new
// place.
TEST_F(ScreenOcclusionTest, CapsuleDarkensTheGroundAroundItsFootAndTheRingMoves) {
    const Scene s = capsule_on_plane();
    for (double t : {0.0, 2.0}) {
        glm::vec3 a, b;
        s.capsules[0].endpoints_at(t, a, b);
        const glm::vec2 foot(a.x, a.z);
        auto off = render(s, {"cascades.schedule=all", "cascades.count=3"}, 2, t);
        const glm::mat4 inv = off->frame_constants(t, 0).inv_view_proj;
        const ImageSnapshot depth = snapshot_image(off->gbuffer().depth), normal = snapshot_image(off->gbuffer().normal);
        const ImageSnapshot lit = snapshot_image(off->radiance());
        auto on = render(s, {"cascades.schedule=all", "cascades.count=3", "capsules.occlusion=true", "ssdo.half_resolution=false"},
                         2, t);
        const ImageSnapshot shaded = snapshot_image(on->radiance());
        const double near_off = ring_mean(lit, depth, normal, inv, foot, 0.35f, 0.6f);
        const double near_on = ring_mean(shaded, depth, normal, inv, foot, 0.35f, 0.6f);
        const double far_off = ring_mean(lit, depth, normal, inv, foot + glm::vec2(-3.0f, 0.0f), 0.0f, 0.4f);
        const double far_on = ring_mean(shaded, depth, normal, inv, foot + glm::vec2(-3.0f, 0.0f), 0.0f, 0.4f);
        std::printf("t=%.0f: ring at the foot %.4f -> %.4f, 3 m away %.4f -> %.4f\n", t, near_off, near_on, far_off,
                    far_on);
        EXPECT_LT(near_on, 0.9 * near_off) << "at t=" << t;
        EXPECT_NEAR(far_on, far_off, 0.01 * far_off) << "at t=" << t;
    }
}

// A plane under the sky with one dynamic box (0.6 m, its bottom 0.3 m above the floor) moving
// along +x at 1 m/s from x = -1; camera straight down from 9 m.
Scene dynamic_box_on_plane() {
    Scene s;
    s.name = "test-dynamic-box";
    s.materials = {{"white", glm::vec3(0.5f), glm::vec3(0.0f)}};
    add_box(s, "slab", {-20.0f, -0.3f, -20.0f}, {20.0f, 0.0f, 20.0f}, 0);
    add_box(s, "crate", {-1.3f, 0.3f, -0.3f}, {-0.7f, 0.9f, 0.3f}, 0);
    Mesh& crate = s.meshes.back();
    crate.dynamic = true;
    crate.path.waypoints = {{0.0f, 0.0f, 0.0f}, {4.0f, 0.0f, 0.0f}};
    crate.path.speed_mps = 1.0f;
    crate.path.loop = false;
    s.sky.radiance = {0.5f, 0.5f, 0.5f};
    s.camera.eye = {0.0f, 9.0f, 0.01f};
    s.camera.target = {0.0f, 0.0f, 0.0f};
    s.camera.up = {0.0f, 0.0f, -1.0f};
    s.camera.fov_y_deg = 40.0f;
    return s;
}

// The floor texels of the occlusion array (full resolution), each with its world position and
// its mean open fraction over the 16 layers.
struct FloorOcclusion {
    glm::vec3 p;
    double open;
};

std::vector<FloorOcclusion> floor_occlusion(Renderer& r, double t) {
    const ImageSnapshot occ = snapshot_image_layers(r.screen_occlusion()->occlusion());
    const ImageSnapshot depth = snapshot_image(r.gbuffer().depth), normal = snapshot_image(r.gbuffer().normal);
    EXPECT_EQ(occ.width, depth.width) << "the test reads the array at full resolution";
    const glm::mat4 inv = r.frame_constants(t, 0).inv_view_proj;
    std::vector<FloorOcclusion> out;
    for (uint32_t y = 0; y < occ.height; ++y)
        for (uint32_t x = 0; x < occ.width; ++x) {
            if (normal.at(x, y, 3) == 0.0f || normal.at(x, y, 1) < 0.9f) continue;
            const glm::vec3 p = world_position_of_pixel(inv, x, y, depth.width, depth.height, depth.at(x, y, 0));
            if (p.y > 0.05f) continue;  // the crate's top
            double open = 0.0;
            for (uint32_t c = 0; c < occ.channels; ++c) open += occ.at(x, y, c);
            out.push_back({p, open / occ.channels});
        }
    return out;
}

// Under and beside the crate the cones are partly closed (mean open fraction at 0.45-0.7 m from
// its axis below 0.97); the open fraction rises with distance ring by ring (monotone within
// 0.005, one R8 step is 0.004) and is exactly 1 beyond the grid (over 2.5 m away). At t = 2 s the
// darkness's centroid (weights 1 - open) has moved with the crate: within 0.15 m (one array
// texel at this framing is 0.073 m: 2 texels) of the crate's own displacement, 2 m along +x, and
// each centroid within 0.15 m of the crate's axis; the floor's radiance beside it drops by over 5 %.
TEST_F(ScreenOcclusionTest, DynamicObjectOcclusionFallsOffAndFollowsTheObject) {
    const Scene s = dynamic_box_on_plane();
    const std::vector<std::string> on = {"cascades.schedule=all", "cascades.count=3", "dynamic.occlusion=true",
                                         "ssdo.half_resolution=false"};
    glm::vec2 centroid[2];
    const double times[2] = {0.0, 2.0};
    for (int k = 0; k < 2; ++k) {
        const double t = times[k];
        auto r = render(s, on, 2, t);
        const double last = t + 1.0 / 30.0;             // the time of the frame read back
        const glm::vec2 axis(-1.0f + float(last), 0.0f);  // the crate's centre then, xz
        ASSERT_EQ(r->screen_occlusion()->dynamic_grids().size(), 1u);
        const std::vector<FloorOcclusion> floor = floor_occlusion(*r, last);
        const float rings[] = {0.45f, 0.7f, 1.0f, 1.4f, 2.0f};
        double mean[4] = {}, far_min = 1.0;
        int count[4] = {};
        glm::dvec2 weighted(0.0);
        double total = 0.0;
        for (const FloorOcclusion& f : floor) {
            const float d = glm::length(glm::vec2(f.p.x, f.p.z) - axis);
            for (int i = 0; i < 4; ++i)
                if (d >= rings[i] && d < rings[i + 1]) {
                    mean[i] += f.open;
                    ++count[i];
                }
            if (d > 2.5f) far_min = std::min(far_min, f.open);
            weighted += glm::dvec2(f.p.x, f.p.z) * (1.0 - f.open);
            total += 1.0 - f.open;
        }
        for (int i = 0; i < 4; ++i) {
            ASSERT_GT(count[i], 10) << "ring " << i << " at t=" << t;
            mean[i] /= count[i];
        }
        std::printf("t=%.0f: open fraction by ring %.2f-%.2f-%.2f-%.2f-%.2f m: %.4f %.4f %.4f %.4f; beyond 2.5 m min "
                    "%.4f\n",
                    t, rings[0], rings[1], rings[2], rings[3], rings[4], mean[0], mean[1], mean[2], mean[3], far_min);
        EXPECT_LT(mean[0], 0.97) << "t=" << t;
        for (int i = 0; i + 1 < 4; ++i) EXPECT_LE(mean[i], mean[i + 1] + 0.005) << "ring " << i << " at t=" << t;
        EXPECT_EQ(far_min, 1.0) << "t=" << t;
        ASSERT_GT(total, 0.0);
        centroid[k] = glm::vec2(weighted / total);
        std::printf("t=%.0f: darkness centroid (%.3f, %.3f), crate at (%.3f, %.3f)\n", t, centroid[k].x, centroid[k].y,
                    axis.x, axis.y);
        EXPECT_NEAR(centroid[k].x, axis.x, 0.15f) << "t=" << t;
        EXPECT_NEAR(centroid[k].y, axis.y, 0.15f) << "t=" << t;
        if (k == 0) {
            // The array reaches the image: the sky light (all of it through the cones here) on
            // the floor beside the crate drops with the occlusion on.
            auto off = render(s, {"cascades.schedule=all", "cascades.count=3"}, 2, t);
            const glm::mat4 inv = off->frame_constants(last, 0).inv_view_proj;
            const ImageSnapshot depth = snapshot_image(off->gbuffer().depth), normal = snapshot_image(off->gbuffer().normal);
            const double lit = ring_mean(snapshot_image(off->radiance()), depth, normal, inv, axis, 0.45f, 0.7f);
            const double shaded = ring_mean(snapshot_image(r->radiance()), depth, normal, inv, axis, 0.45f, 0.7f);
            std::printf("floor 0.45-0.7 m from the crate: radiance %.4f off, %.4f on\n", lit, shaded);
            EXPECT_LT(shaded, 0.95 * lit);
        }
    }
    const glm::vec2 moved = centroid[1] - centroid[0];
    EXPECT_NEAR(moved.x, 2.0f, 0.15f);
    EXPECT_NEAR(moved.y, 0.0f, 0.15f);
}

// With dynamic.occlusion off (the array still written, by capsules.occlusion on in a scene with
// no capsules) or at dynamic.strength 0, every texel of the array is exactly 1.
// Also P25's curvature bias alone (ssdo.enabled off): the SSDO gathers for the metric but must
// not occlude the cones (it did, once capsules were on, before OCCLUSION_SSDO_CONES).
TEST_F(ScreenOcclusionTest, DynamicObjectOffAtStrengthZeroOrTheBiasAloneLeaveTheArrayOpen) {
    const Scene s = dynamic_box_on_plane();
    for (const char* variant : {"dynamic.occlusion=false", "dynamic.strength=0", "ssdo.curvature_bias=true"}) {
        std::vector<std::string> sets = {"cascades.schedule=all", "cascades.count=3", "capsules.occlusion=true",
                                         "ssdo.half_resolution=false", variant};
        if (std::string(variant) == "dynamic.strength=0") sets.push_back("dynamic.occlusion=true");
        auto r = render(s, sets, 2);
        const ImageSnapshot occ = snapshot_image_layers(r->screen_occlusion()->occlusion());
        float lowest = 1.0f;
        for (float v : occ.pixels) lowest = std::min(lowest, v);
        EXPECT_EQ(lowest, 1.0f) << variant;
    }
}

// The parameters refuse values out of their ranges.
TEST_F(ScreenOcclusionTest, DynamicParametersRefuseBadValues) {
    ParamRegistry p;
    Renderer::declare_params(p);
    EXPECT_FALSE(p.set_assignment("dynamic.strength=1.5").ok());
    EXPECT_FALSE(p.set_assignment("dynamic.bake_resolution=65").ok());
    EXPECT_FALSE(p.set_assignment("dynamic.bake_rays=8").ok());
    EXPECT_FALSE(p.set_assignment("dynamic.occlusion=maybe").ok());
    EXPECT_TRUE(p.set_assignment("dynamic.bake_resolution=64").ok());
}

// P25: on an open plane under a uniform sky (exact irradiance pi L) the irradiance (relative RMSE
// against pi L over the plane's pixels) stays within 1 % with the curvature bias on and off, and
// the bias adds at most 0.001 to it. The bias was built to lift the cones off the plane's own
// voxels (error 0.084 off, 0.0075 on); since a surface occludes only what looks at its front
// (docs/pipeline-decisions.md, "A surface occludes what looks at its front") a cone is no longer
// stopped by its own plane and the error is 0.0008 either way, at any height of the plane in its
// voxel. Beside a low kerb the metric is high, so the floor's irradiance keeps its contact
// darkening (within 3 % of the bias off).
double plane_irradiance_error(const ImageSnapshot& irradiance, const ImageSnapshot& normal, glm::vec3 exact) {
    double num = 0, den = 0;
    for (uint32_t y = 0; y < irradiance.height; ++y)
        for (uint32_t x = 0; x < irradiance.width; ++x) {
            if (normal.at(x, y, 3) == 0.0f) continue;
            for (int c = 0; c < 3; ++c) {
                const double d = irradiance.at(x, y, uint32_t(c)) - exact[c];
                num += d * d;
                den += double(exact[c]) * exact[c];
            }
        }
    return std::sqrt(num / std::max(den, 1e-20));
}

TEST_F(ScreenOcclusionTest, CurvatureBiasKeepsThePlaneExactAndTheCornerOcclusion) {
    Scene plane;
    plane.name = "test-plane";
    plane.materials = {{"white", glm::vec3(0.5f), glm::vec3(0.0f)}};
    // Its top in the middle of a 0.4 m voxel, where the plane's own voxel shades its cones (a
    // plane on a voxel boundary is voxelized into the voxel below and does not).
    add_box(plane, "slab", {-20.0f, -0.3f, -20.0f}, {20.0f, 0.2f, 20.0f}, 0);
    plane.sky.radiance = {0.5f, 0.5f, 0.5f};
    plane.camera.eye = {0.1f, 6.0f, 0.1f};
    plane.camera.target = {0.1f, 0.0f, 0.1f};
    plane.camera.up = {0.0f, 0.0f, -1.0f};
    plane.camera.fov_y_deg = 40.0f;
    const glm::vec3 exact = 3.14159265f * plane.sky.radiance;
    const std::vector<std::string> common = {"cascades.schedule=all", "cascades.count=3", "ssdo.radius=0.6"};
    auto with = [&](std::vector<std::string> extra) {
        std::vector<std::string> sets = common;
        sets.insert(sets.end(), extra.begin(), extra.end());
        return sets;
    };
    auto off = render(plane, with({}), 2);
    const double error_off = plane_irradiance_error(snapshot_image(off->screen_diffuse()->irradiance()),
                                                    snapshot_image(off->gbuffer().normal), exact);
    auto on = render(plane, with({"ssdo.curvature_bias=true"}), 2);
    const double error_on = plane_irradiance_error(snapshot_image(on->screen_diffuse()->irradiance()),
                                                   snapshot_image(on->gbuffer().normal), exact);
    std::printf("plane irradiance relative RMSE: bias off %.4f, curvature bias on %.4f\n", error_off, error_on);
    EXPECT_LT(error_off, 0.01);
    EXPECT_LT(error_on, 0.01);
    EXPECT_LT(error_on, error_off + 0.001);

    // A kerb 0.3 m high beside the floor: a bias of 1.5 voxels (0.6 m) would start the cones above
    // it and lose its contact darkening; the metric (occluded fraction) keeps the bias low there.
    Scene kerb = plane;
    kerb.meshes.clear();
    add_box(kerb, "floor", {-20.0f, -0.3f, -20.0f}, {20.0f, 0.0f, 20.0f}, 0);
    add_box(kerb, "kerb", {-0.4f, 0.0f, -10.0f}, {0.0f, 0.3f, 10.0f}, 0);
    kerb.camera.eye = {0.6f, 4.0f, 0.01f};
    kerb.camera.target = {0.6f, 0.0f, 0.0f};
    auto near_kerb = [&](Renderer& r) {
        const ImageSnapshot e = snapshot_image(r.screen_diffuse()->irradiance());
        const ImageSnapshot depth = snapshot_image(r.gbuffer().depth), normal = snapshot_image(r.gbuffer().normal);
        const glm::mat4 inv = r.frame_constants(0.0, 0).inv_view_proj;
        double sum = 0;
        int n = 0;
        for (uint32_t y = 0; y < e.height; ++y)
            for (uint32_t x = 0; x < e.width; ++x) {
                if (normal.at(x, y, 3) == 0.0f || normal.at(x, y, 1) < 0.9f) continue;
                const glm::vec3 p = world_position_of_pixel(inv, x, y, depth.width, depth.height, depth.at(x, y, 0));
                if (p.y > 0.05f || p.x < 0.05f || p.x > 0.3f || std::abs(p.z) > 1.0f) continue;
                sum += e.at(x, y, 1);
                ++n;
            }
        EXPECT_GT(n, 10);
        return n ? sum / n : 0.0;
    };
    auto kerb_off = render(kerb, with({}), 2);
    const double dark_off = near_kerb(*kerb_off);
    auto kerb_on = render(kerb, with({"ssdo.curvature_bias=true"}), 2);
    const double dark_on = near_kerb(*kerb_on);
    auto kerb_flat = render(kerb, with({"trace.bias=1.5"}), 2);
    const double dark_flat = near_kerb(*kerb_flat);
    std::printf("floor 0.05-0.3 m from a 0.3 m kerb: bias off %.4f, curvature bias on %.4f, bias 1.5 everywhere %.4f "
                "(open plane %.4f)\n",
                dark_off, dark_on, dark_flat, double(exact.y));
    EXPECT_GT(dark_flat, 1.05 * dark_off) << "a high bias everywhere should lose the kerb's darkening";
    EXPECT_NEAR(dark_on, dark_off, 0.03 * dark_off);
}

}  // namespace
}  // namespace cs::test
