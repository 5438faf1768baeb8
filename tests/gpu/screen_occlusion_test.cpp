// The occlusion of the 16 cones (P19 SSDO, P20 capsules, P21 dynamic objects), read back and
// checked: neutral when its factors are neutral, SSDO in a right-angle corner and in a groove
// against the exact visibility, a capsule's contact occlusion under it, following it as it moves
// (on a plane, and the demo scene's three walkers), a dynamic mesh's baked occlusion falling
// off with distance and following it, and P23's screen-space thickness against the exact width
// of two poles.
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

// A long straight groove along z under the sky: a floor strip x in [0, w] between two walls of
// height h, each 1 m thick, so that seen from above the depth buffer is the solid geometry (an
// SSDO step that enters a wall below its top stays behind the visible surface). Camera straight
// down over the centre line.
constexpr float kGrooveWidth = 0.9f, kGrooveHeight = 0.4f;

Scene groove_under_sky() {
    Scene s;
    s.name = "test-groove";
    s.materials = {{"white", glm::vec3(0.5f), glm::vec3(0.0f)}};
    const float w = kGrooveWidth, h = kGrooveHeight;
    add_box(s, "floor", {-1.5f, -0.3f, -10.0f}, {w + 1.5f, 0.0f, 10.0f}, 0);
    add_box(s, "wall-left", {-1.0f, 0.0f, -10.0f}, {0.0f, h, 10.0f}, 0);
    add_box(s, "wall-right", {w, 0.0f, -10.0f}, {w + 1.0f, h, 10.0f}, 0);
    s.sky.radiance = {0.5f, 0.5f, 0.5f};
    s.camera.eye = {0.5f * w, 2.4f, 0.0f};
    s.camera.target = {0.5f * w, 0.0f, 0.0f};
    s.camera.up = {0.0f, 0.0f, -1.0f};
    s.camera.fov_y_deg = 50.0f;
    return s;
}

// The exact visibility of a floor point x m from the left wall of an infinite groove (width w,
// walls of height h), counting only occluders within `reach` of it: a direction is blocked when
// its ray meets a wall's inner face, below the top, within that distance. Quadrature over the
// upper hemisphere (400 x 800 directions, even in solid angle). Returns the visible solid angle
// and the linear SH band's x coefficient (the SSDO's vec4 .w: + leans towards +x).
struct GrooveVisibility {
    double omega = 0.0, sh_x = 0.0;
};

GrooveVisibility exact_groove_visibility(double x, double w, double h, double reach) {
    struct Direction {
        double dx, dy;
    };
    static const std::vector<Direction> hemisphere = [] {
        const int n = 400;
        std::vector<Direction> d;
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < 2 * n; ++j) {
                const double cos_t = (i + 0.5) / n, sin_t = std::sqrt(1.0 - cos_t * cos_t);
                const double phi = (j + 0.5) / (2 * n) * 2.0 * 3.14159265358979;
                d.push_back({sin_t * std::cos(phi), cos_t});
            }
        return d;
    }();
    const double d_omega = 2.0 * 3.14159265358979 / double(hemisphere.size());
    GrooveVisibility v;
    for (const Direction& d : hemisphere) {
        double t = 1e30;  // distance along the ray to the wall plane it heads for
        if (d.dx < 0.0) t = x / -d.dx;
        if (d.dx > 0.0) t = (w - x) / d.dx;
        if (t < reach && t * d.dy < h) continue;  // blocked
        v.omega += d_omega;
        v.sh_x += d_omega * double(shv::SH_Y1) * d.dx;
    }
    return v;
}

// SSDO's visible solid angle (SH Y00 / Y0) and bent normal (the linear band's x) on the groove's
// floor, averaged over the pixels of each 0.1 m band across its width (9 bands, the middle one on
// the centre line), against the exact ones (each averaged over 5 points of its band), R = 0.6 m.
// The SSDO marches 4 steps, the last at R itself (ssdo.comp): its visible solid angle must be
// the exact one for a reach of R within 4 % of the hemisphere (2 pi sr; the per-pixel noise and
// the gaps between the steps; measured: at most 2.6 %, 0.16 sr, more open than exact, by the
// walls; before the last step was put at R it reached only 7/8 R to R and the centre line was
// 0.34 sr, 5.4 %, too open). The linear band's x within 5 % of the open hemisphere's linear
// band (pi Y1) of the exact one at R (measured: within 3.0 %, 0.3202 against 0.3659); the bent
// normal leans towards the centre line in the bands whose exact lean is over that tolerance, and
// the floor is symmetric: mirrored bands agree within the same tolerances (3 % and 5 %), the
// middle band's lean is 0 within 5 %. The floor pixels read lie within |z| < 0.3 m, where every
// SSDO step that can meet a wall (x from -R to w + R, z within R of the strip, below the walls'
// top) projects onto the screen (checked): off screen the SSDO calls a direction open.
TEST_F(ScreenOcclusionTest, SsdoInAGrooveMatchesTheExactVisibility) {
    const Scene s = groove_under_sky();
    const double w = kGrooveWidth, h = kGrooveHeight, radius = 0.6, pi = 3.14159265358979;
    const float z_max = 0.3f;
    auto r = render(s, {"cascades.schedule=all", "cascades.count=3", "ssdo.enabled=true", "ssdo.samples=32",
                        "ssdo.half_resolution=false", "ssdo.radius=0.6"},
                    2);
    const gpu::FrameConstants fc = r->frame_constants(0.0, 0);
    for (float cx : {float(-radius), float(w + radius)})
        for (float cy : {0.0f, float(h)})
            for (float cz : {-z_max - float(radius), z_max + float(radius)}) {
                const glm::vec4 clip = fc.view_proj * glm::vec4(cx, cy, cz, 1.0f);
                const glm::vec2 uv = glm::vec2(clip) / clip.w * 0.5f + 0.5f;
                ASSERT_TRUE(uv.x > 0.0f && uv.x < 1.0f && uv.y > 0.0f && uv.y < 1.0f)
                    << "the SSDO's reach from the floor read (" << cx << ", " << cy << ", " << cz << ") is off screen";
            }
    const ImageSnapshot sh = snapshot_image(r->screen_occlusion()->ssdo_visibility());
    const ImageSnapshot depth = snapshot_image(r->gbuffer().depth);
    const ImageSnapshot normal = snapshot_image(r->gbuffer().normal);
    constexpr int kBands = 9;
    double omega[kBands] = {}, lean[kBands] = {};
    int count[kBands] = {};
    for (uint32_t y = 0; y < sh.height; ++y)
        for (uint32_t x = 0; x < sh.width; ++x) {
            if (normal.at(x, y, 3) == 0.0f || normal.at(x, y, 1) < 0.9f) continue;
            const glm::vec3 p = world_position_of_pixel(fc.inv_view_proj, x, y, depth.width, depth.height, depth.at(x, y, 0));
            if (p.y > 0.05f || p.x < 0.0f || p.x >= float(w) || std::abs(p.z) > z_max) continue;  // the floor strip
            const int band = std::min(int(p.x / 0.1f), kBands - 1);
            const glm::vec4 c(sh.at(x, y, 0), sh.at(x, y, 1), sh.at(x, y, 2), sh.at(x, y, 3));
            omega[band] += shv::sh2_visible_solid_angle(c);
            lean[band] += c.w;
            ++count[band];
        }
    const double omega_tol = 0.04 * 2.0 * pi, lean_tol = 0.05 * pi * double(shv::SH_Y1);
    GrooveVisibility exact[kBands];
    for (int band = 0; band < kBands; ++band) {
        ASSERT_GT(count[band], 30) << "band " << band << " has too few floor pixels";
        omega[band] /= count[band];
        lean[band] /= count[band];
        for (int k = 0; k < 5; ++k) {
            const GrooveVisibility e = exact_groove_visibility((band + (k + 0.5) / 5.0) * 0.1, w, h, radius);
            exact[band].omega += e.omega / 5.0;
            exact[band].sh_x += e.sh_x / 5.0;
        }
        const double x = (band + 0.5) * 0.1;
        std::printf("groove %.2f m from the left wall (%d px): visible %.3f sr, exact %.3f sr; lean %+.4f, exact %+.4f\n",
                    x, count[band], omega[band], exact[band].omega, lean[band], exact[band].sh_x);
        EXPECT_NEAR(omega[band], exact[band].omega, omega_tol) << "visible solid angle at " << x << " m";
        EXPECT_NEAR(lean[band], exact[band].sh_x, lean_tol) << "bent normal at " << x << " m";
        if (exact[band].sh_x > lean_tol) {
            EXPECT_GT(lean[band], 0.0) << "bent normal at " << x << " m leans into the left wall";
        }
        if (exact[band].sh_x < -lean_tol) {
            EXPECT_LT(lean[band], 0.0) << "bent normal at " << x << " m leans into the right wall";
        }
    }
    EXPECT_NEAR(lean[kBands / 2], 0.0, lean_tol) << "the centre line's bent normal leans";
    for (int band = 0; band < kBands / 2; ++band) {
        EXPECT_NEAR(omega[band], omega[kBands - 1 - band], omega_tol) << "bands " << band << " and its mirror";
        EXPECT_NEAR(lean[band], -lean[kBands - 1 - band], lean_tol) << "bands " << band << " and its mirror";
    }
}

// The ground texels of the full-resolution occlusion array around one capsule (axis segment a-b):
// each one's world position, normal, distance to the segment and cosine-weighted mean open
// fraction (weights max(0, n . d_i) over the 16 cone directions: the cones facing the ground in
// the proportion they light it).
struct GroundOcclusion {
    glm::vec3 p, n;
    float segment_distance;
    double open;
};

float distance_to_segment(glm::vec3 p, glm::vec3 a, glm::vec3 b) {
    const glm::vec3 ab = b - a;
    const float s = glm::clamp(glm::dot(p - a, ab) / glm::dot(ab, ab), 0.0f, 1.0f);
    return glm::length(p - (a + s * ab));
}

// A ground pixel near the capsule's foot: facing up, within 2 m of the height of the ground under
// the bottom sphere (no roofs), off the capsule itself.
bool is_ground_near(glm::vec3 p, float normal_y, glm::vec3 a, glm::vec3 b, float radius) {
    return normal_y >= 0.8f && std::abs(p.y - (a.y - radius)) < 2.0f && distance_to_segment(p, a, b) >= 1.1f * radius;
}

std::vector<GroundOcclusion> ground_occlusion(Renderer& r, double t, glm::vec3 a, glm::vec3 b, float radius) {
    const ImageSnapshot occ = snapshot_image_layers(r.screen_occlusion()->occlusion());
    const ImageSnapshot depth = snapshot_image(r.gbuffer().depth), normal = snapshot_image(r.gbuffer().normal);
    EXPECT_EQ(occ.width, depth.width) << "the test reads the array at full resolution";
    const glm::mat4 inv = r.frame_constants(t, 0).inv_view_proj;
    const auto& dirs = cascade_directions();
    std::vector<GroundOcclusion> out;
    for (uint32_t y = 0; y < occ.height; ++y)
        for (uint32_t x = 0; x < occ.width; ++x) {
            if (normal.at(x, y, 3) == 0.0f) continue;
            const glm::vec3 p = world_position_of_pixel(inv, x, y, depth.width, depth.height, depth.at(x, y, 0));
            if (!is_ground_near(p, normal.at(x, y, 1), a, b, radius)) continue;
            const glm::vec3 n = glm::normalize(glm::vec3(normal.at(x, y, 0), normal.at(x, y, 1), normal.at(x, y, 2)));
            double num = 0.0, den = 0.0;
            for (uint32_t c = 0; c < occ.channels; ++c) {
                const double weight = std::max(0.0f, glm::dot(n, dirs[c]));
                num += weight * occ.at(x, y, c);
                den += weight;
            }
            out.push_back({p, n, distance_to_segment(p, a, b), num / den});
        }
    return out;
}

// The demo scene's three walkers (capsules of radius 0.3 m walking at 1.0-1.4 m/s), only the
// capsules occluding (ssdo and dynamic occlusion off). Each is seen straight down from 8 m over
// the middle of its walk between t = 0 and t = 1.5 s (one cascade level of 16^3 0.4 m voxels,
// centred on the ground there, to keep the test short). At each time, on the ground around its foot (the bottom
// sphere's centre, xz), the cosine-weighted open fraction by ring of horizontal distance: below
// 0.95 at 0.35-0.6 m (measured 0.83-0.86), rising ring by ring (within 0.005: one R8 step is
// 0.004) and exactly 1 beyond capsules.range radii of its axis (the pass's own cut-off, plus 2 %
// for the depth's reconstruction). The darkness's centroid (weights 1 - open) moves with the
// capsule: its displacement within 0.15 m (2 texels at 0.083 m) of the capsule's own (1.4-2.1 m;
// measured within 0.1 m). On level ground (the ring's mean normal within 10 degrees of +y:
// walker-01 and -02, 2-5 degrees) the centroid is within 0.15 m of the foot (measured 0.1 m); on
// walker-03's hillside (30 degrees) it sits uphill of the foot, the uphill ground being nearer
// the axis, by under 0.6 m (measured 0.48 m). On the final image at t = 0: the ground's luminance
// at 0.35-0.6 m of the foot drops by over 2.5 % with the capsules on (the sun, which the array
// does not touch, is most of the light there; measured 3.4-4.6 %), and 2.2-3 m away, where the
// array is exactly open, it is unchanged within 0.2 % (the neutral test's half-float rounding;
// measured equal).
TEST_F(ScreenOcclusionTest, DemoWalkersDarkenARingAroundTheirFeetThatMovesWithThem) {
    const Scene demo = make_demo_scene();
    ASSERT_EQ(demo.capsules.size(), 3u);
    const std::vector<std::string> off = {"cascades.schedule=all", "cascades.count=1", "cascades.resolution=16",
                                          "cascades.centre_ahead=8", "ssdo.enabled=false", "dynamic.occlusion=false",
                                          "capsules.occlusion=false",
                                          "ssdo.half_resolution=false", "capsules.range=6"};
    std::vector<std::string> on = off;
    on.push_back("capsules.occlusion=true");
    const float range = 6.0f;  // capsules.range, in radii
    const double times[2] = {0.0, 1.5};
    for (const Capsule& capsule : demo.capsules) {
        glm::vec3 a[2], b[2];
        for (int k = 0; k < 2; ++k) capsule.endpoints_at(times[k], a[k], b[k]);
        const glm::vec3 mid = 0.5f * (a[0] + a[1]);
        Scene s = demo;
        s.camera.eye = mid + glm::vec3(0.0f, 8.0f, 0.0f);
        s.camera.target = mid;
        s.camera.up = {0.0f, 0.0f, -1.0f};
        s.camera.fov_y_deg = 50.0f;
        const char* name = capsule.name.c_str();

        auto r = render(s, on, 1, times[0]);
        const glm::mat4 inv = r->frame_constants(times[0], 0).inv_view_proj;
        const ImageSnapshot depth = snapshot_image(r->gbuffer().depth), normal = snapshot_image(r->gbuffer().normal);
        const ImageSnapshot dark = snapshot_image(r->radiance());
        glm::vec2 centroid[2];
        for (int k = 0; k < 2; ++k) {
            if (k == 1) {
                r->render_frame(times[1]);
                r->finish();
            }
            const glm::vec2 foot(a[k].x, a[k].z);
            const glm::vec4 clip = r->frame_constants(times[k], 0).view_proj * glm::vec4(a[k], 1.0f);
            ASSERT_LT(std::max(std::abs(clip.x), std::abs(clip.y)), 0.8f * clip.w) << name << " is not on screen";
            const std::vector<GroundOcclusion> ground = ground_occlusion(*r, times[k], a[k], b[k], capsule.radius);
            const float rings[] = {0.35f, 0.6f, 0.9f, 1.3f, 1.75f};
            double mean[4] = {}, beyond_min = 1.0;
            int count[4] = {}, beyond = 0;
            glm::dvec2 weighted(0.0);
            glm::vec3 ring_normal(0.0f);
            double total = 0.0;
            for (const GroundOcclusion& g : ground) {
                const float d = glm::length(glm::vec2(g.p.x, g.p.z) - foot);
                for (int i = 0; i < 4; ++i)
                    if (d >= rings[i] && d < rings[i + 1]) {
                        mean[i] += g.open;
                        ++count[i];
                        ring_normal += g.n;
                    }
                if (g.segment_distance > 1.02f * range * capsule.radius) {
                    beyond_min = std::min(beyond_min, g.open);
                    ++beyond;
                }
                weighted += glm::dvec2(g.p.x, g.p.z) * (1.0 - g.open);
                total += 1.0 - g.open;
            }
            for (int i = 0; i < 4; ++i) {
                ASSERT_GT(count[i], 20) << name << " ring " << i << " at t=" << times[k];
                mean[i] /= count[i];
            }
            ring_normal = glm::normalize(ring_normal);
            const float tilt_deg = glm::degrees(std::acos(ring_normal.y));
            std::printf("%s t=%.1f: open by ring %.2f-%.2f-%.2f-%.2f-%.2f m (%d %d %d %d px): %.4f %.4f %.4f %.4f; "
                        "beyond %.2f m of the axis (%d px) min %.4f; ground tilt %.1f deg\n",
                        name, times[k], rings[0], rings[1], rings[2], rings[3], rings[4], count[0], count[1], count[2],
                        count[3], mean[0], mean[1], mean[2], mean[3], range * capsule.radius, beyond, beyond_min,
                        tilt_deg);
            EXPECT_LT(mean[0], 0.95) << name << " t=" << times[k];
            for (int i = 0; i + 1 < 4; ++i)
                EXPECT_LE(mean[i], mean[i + 1] + 0.005) << name << " ring " << i << " t=" << times[k];
            ASSERT_GT(beyond, 100) << name;
            EXPECT_EQ(beyond_min, 1.0) << name << " t=" << times[k];
            ASSERT_GT(total, 0.0);
            centroid[k] = glm::vec2(weighted / total);
            const glm::vec2 offset = centroid[k] - foot;
            const glm::vec2 uphill = -glm::vec2(ring_normal.x, ring_normal.z);
            std::printf("%s t=%.1f: darkness centroid (%.3f, %.3f), foot (%.3f, %.3f), uphill (%.3f, %.3f)\n", name,
                        times[k], centroid[k].x, centroid[k].y, foot.x, foot.y, uphill.x, uphill.y);
            if (tilt_deg < 10.0f) {
                EXPECT_LT(glm::length(offset), 0.15f) << name << " t=" << times[k];
            } else {
                EXPECT_LT(glm::length(offset), 0.6f) << name << " t=" << times[k];
                EXPECT_GT(glm::dot(offset, glm::normalize(uphill)), 0.8f * glm::length(offset))
                    << name << " t=" << times[k] << ": the ring's centroid is not uphill of the foot";
            }
        }
        const glm::vec2 walked(a[1].x - a[0].x, a[1].z - a[0].z), moved = centroid[1] - centroid[0];
        std::printf("%s walked (%.3f, %.3f) m, its darkness moved (%.3f, %.3f) m\n", name, walked.x, walked.y, moved.x,
                    moved.y);
        EXPECT_GE(glm::length(walked), 1.0f) << name;
        EXPECT_LT(glm::length(moved - walked), 0.15f) << name;

        // The final image at t = 0 against the capsules off (one frame each: the one cascade level
        // as converged in both).
        r.reset();  // render() replaces the parameters the last renderer reads
        const ImageSnapshot lit = snapshot_image(render(s, off, 1, times[0])->radiance());
        const glm::vec2 foot(a[0].x, a[0].z);
        auto ground_luminance = [&](const ImageSnapshot& img, float r0, float r1) {
            double sum = 0.0;
            int n = 0;
            for (uint32_t y = 0; y < img.height; ++y)
                for (uint32_t x = 0; x < img.width; ++x) {
                    if (normal.at(x, y, 3) == 0.0f) continue;
                    const glm::vec3 p = world_position_of_pixel(inv, x, y, depth.width, depth.height, depth.at(x, y, 0));
                    if (!is_ground_near(p, normal.at(x, y, 1), a[0], b[0], capsule.radius)) continue;
                    const float d = glm::length(glm::vec2(p.x, p.z) - foot);
                    if (d < r0 || d >= r1) continue;
                    sum += 0.2126 * img.at(x, y, 0) + 0.7152 * img.at(x, y, 1) + 0.0722 * img.at(x, y, 2);
                    ++n;
                }
            EXPECT_GT(n, 20) << name << " ring " << r0 << "-" << r1 << " m";
            return n ? sum / n : 0.0;
        };
        const double near_off = ground_luminance(lit, 0.35f, 0.6f), near_on = ground_luminance(dark, 0.35f, 0.6f);
        const double far_off = ground_luminance(lit, 2.2f, 3.0f), far_on = ground_luminance(dark, 2.2f, 3.0f);
        std::printf("%s t=0: ground luminance at 0.35-0.6 m %.4f -> %.4f (%+.2f %%), at 2.2-3 m %.4f -> %.4f (%+.3f %%)\n",
                    name, near_off, near_on, 100.0 * (near_on / near_off - 1.0), far_off, far_on,
                    100.0 * (far_on / far_off - 1.0));
        EXPECT_LT(near_on, 0.975 * near_off) << name;
        EXPECT_NEAR(far_on, far_off, 0.002 * far_off) << name;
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

// P23's screen-space thickness (ssdo.thickness): two square poles, 0.1 m and 0.3 m wide, on a
// floor, seen face on from 3 m. At a pixel of a pole's front face a distance x from its centre
// line the nearest way out that the depth buffer shows is sideways, past the nearer side edge,
// so the thickness is 2 (w/2 - |x|) (the perspective moves the silhouette by under 3 mm at these
// depths). Measured per pixel over each face's middle half. The depth buffer places the way out
// only to its pixel (1.55 cm at 3 m here), which the found exit overshoots by about half a
// pixel, so the width reads about a pixel wide: the tolerance is the mean signed error within
// 5 % of the width plus 1.5 pixels, and the mean ratio within 20 % (a constant w across the face
// would read 1.39 on the thin pole). Measured: +1.1 cm and 1.14 on the 0.1 m pole, +2.1 cm and
// 1.10 on the 0.3 m one. The floor, which has no way out within the radius, reads exactly
// 2 ssdo.radius; so does everything with ssdo.thickness off.
TEST_F(ScreenOcclusionTest, ThicknessIsThePolesWidthAndTheFloorIsThick) {
    Scene s;
    s.name = "test-poles";
    s.materials = {{"white", glm::vec3(0.5f), glm::vec3(0.0f)}};
    add_box(s, "floor", {-6.0f, -0.3f, -10.0f}, {6.0f, 0.0f, 6.0f}, 0);
    const float centres[2] = {-0.5f, 0.5f}, widths[2] = {0.1f, 0.3f};
    for (int k = 0; k < 2; ++k)
        add_box(s, "pole", {centres[k] - widths[k] / 2, 0.0f, -widths[k] / 2}, {centres[k] + widths[k] / 2, 2.0f, widths[k] / 2}, 0);
    s.sky.radiance = {0.5f, 0.5f, 0.5f};
    s.camera.eye = {0.0f, 1.0f, 3.0f};
    s.camera.target = {0.0f, 1.0f, 0.0f};
    s.camera.fov_y_deg = 50.0f;
    const float radius = 0.5f;
    auto measure = [&](bool thickness_on) {
        auto r = render(s, {"cascades.schedule=all", "cascades.count=2", "ssdo.enabled=true", "ssdo.half_resolution=false",
                            "ssdo.radius=0.5", std::string("ssdo.thickness=") + (thickness_on ? "true" : "false")},
                        1, 0.0, 320, 180);
        ScreenOcclusion& occ = *r->screen_occlusion();
        const ImageSnapshot t = snapshot_image(occ.thickness());
        const ImageSnapshot depth = snapshot_image(r->gbuffer().depth);
        const ImageSnapshot normal = snapshot_image(r->gbuffer().normal);
        const glm::mat4 inv = r->frame_constants(0.0, 0).inv_view_proj;
        struct Result { double ratio[2] = {}, diff[2] = {}; int face[2] = {}; int floor = 0, floor_thick = 0; } out;
        for (uint32_t y = 0; y < t.height; ++y)
            for (uint32_t x = 0; x < t.width; ++x) {
                if (normal.at(x, y, 3) == 0.0f) continue;
                const glm::vec3 p = world_position_of_pixel(inv, x, y, depth.width, depth.height, depth.at(x, y, 0));
                const float got = t.at(x, y, 0);
                if (normal.at(x, y, 1) > 0.9f && std::abs(p.x) > 1.2f) {  // floor, 0.95 m or more from a pole
                    ++out.floor;
                    if (std::abs(got - 2.0f * radius) < 1e-3f) ++out.floor_thick;
                    continue;
                }
                if (normal.at(x, y, 2) < 0.9f || p.y < 0.6f || p.y > 1.4f) continue;  // a pole's front face, its middle
                for (int k = 0; k < 2; ++k) {
                    const float off = std::abs(p.x - centres[k]);
                    if (off > widths[k] / 4) continue;
                    if (!thickness_on) {
                        out.ratio[k] += got / (2.0f * radius);
                    } else {
                        out.ratio[k] += got / (2.0f * (widths[k] / 2 - off));
                        out.diff[k] += got - 2.0f * (widths[k] / 2 - off);
                    }
                    ++out.face[k];
                }
            }
        return out;
    };
    const auto on = measure(true);
    for (int k = 0; k < 2; ++k) {
        ASSERT_GT(on.face[k], 20) << "too few pixels of pole " << k;
        const double mean = on.ratio[k] / on.face[k];
        std::printf("pole %.1f m wide: thickness / exact %.3f, thickness - exact %.4f m, over %d pixels\n", widths[k], mean,
                    on.diff[k] / on.face[k], on.face[k]);
        const double pixel_m = 2.0 * 3.0 * std::tan(glm::radians(25.0)) / 180.0;
        EXPECT_NEAR(on.diff[k] / on.face[k], 0.0, 0.05 * widths[k] + 1.5 * pixel_m) << "pole " << widths[k] << " m wide";
        EXPECT_NEAR(mean, 1.0, 0.2) << "pole " << widths[k] << " m wide";
    }
    ASSERT_GT(on.floor, 1000);
    std::printf("floor: %d of %d texels read 2 ssdo.radius\n", on.floor_thick, on.floor);
    EXPECT_GE(on.floor_thick, int(0.99 * on.floor)) << "the floor has no way out within the radius";
    const auto off = measure(false);
    for (int k = 0; k < 2; ++k) EXPECT_NEAR(off.ratio[k] / off.face[k], 1.0, 1e-3) << "ssdo.thickness=false reads thick";
    EXPECT_EQ(off.floor_thick, off.floor);
}

}  // namespace
}  // namespace cs::test
