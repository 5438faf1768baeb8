// Phase A, the voxel cascades (P1-P16), read back from the GPU and checked against numbers
// worked out from the test scenes. Scenes are built here from boxes with known extents.
#include <algorithm>
#include <cmath>

#include "core/cascades/cascades.h"
#include "core/frame/renderer.h"
#include "core/snapshot.h"
#include "gpu/gpu_test.h"
#include "gpu/test_scenes.h"

namespace cs::test {
namespace {

constexpr int kR = 32;

Scene empty_scene(glm::vec3 eye) {
    Scene s;
    s.name = "test";
    s.materials = {{"white", glm::vec3(0.8f), glm::vec3(0.0f)}};
    s.camera.eye = eye;
    s.camera.target = eye + glm::vec3(0.0f, 0.0f, -1.0f);
    return s;
}

// Room with walls `wall` m thick: inner [0.4, 2.8]^3, outer [0.4 - wall, 2.8 + wall]^3.
void add_room(Scene& s, uint32_t material, float wall = 0.2f) {
    add_box(s, "room-outer", glm::vec3(0.4f - wall), glm::vec3(2.8f + wall), material);
    add_box(s, "room-inner", glm::vec3(0.4f), glm::vec3(2.8f), material, true);
}

class CascadesTest : public RendererTest {
public:
    // Renders `frames` frames at 32x32 with the given parameter overrides (resolution 32 always).
    std::unique_ptr<Renderer> render(const Scene& scene, std::vector<std::string> sets, int frames) {
        sets.push_back("cascades.resolution=" + std::to_string(kR));
        return RendererTest::render(scene, sets, frames, 32, 32);
    }
};

// Value of `slot` (face 0..5 or direction 0..15), level l, voxel (i,j,k), channel c.
float at(const VolumeSnapshot& v, int slot, int l, int i, int j, int k, int c) {
    return v.at(uint32_t(slot * kR + i), uint32_t(l * kR + j), uint32_t(k), uint32_t(c));
}

TEST_F(CascadesTest, SolidBoxVoxelizesFilled) {
    // Level 0: voxel 0.1 m, camera at 1.605 -> the level spans [0, 3.2]^3.
    Scene s = empty_scene(glm::vec3(1.605f));
    s.materials[0].albedo = {0.6f, 0.5f, 0.4f};
    const glm::vec3 lo(0.425f, 0.625f, 0.825f), hi(2.425f, 1.825f, 2.425f);  // 2.0 x 1.2 x 1.6 m
    add_box(s, "box", lo, hi, 0);
    auto r = render(s, {"cascades.count=1", "cascades.voxel_size=0.1", "cascades.schedule=all"}, 1);
    const auto& level = r->cascades()->constants().levels[0];
    ASSERT_EQ(glm::vec3(level.origin_voxel), glm::vec3(0.0f));
    const VolumeSnapshot occ = snapshot_volume(r->cascades()->textures().occlusion);
    const VolumeSnapshot albedo = snapshot_volume(r->cascades()->textures().albedo);

    int opaque = 0;
    for (int k = 0; k < kR; ++k)
        for (int j = 0; j < kR; ++j)
            for (int i = 0; i < kR; ++i) {
                const glm::vec3 c = (glm::vec3(i, j, k) + 0.5f) * 0.1f;
                float min_occ = 1.0f, max_occ = 0.0f;
                for (int f = 0; f < 6; ++f) {
                    min_occ = std::min(min_occ, at(occ, f, 0, i, j, k, 0));
                    max_occ = std::max(max_occ, at(occ, f, 0, i, j, k, 0));
                }
                opaque += min_occ >= 0.5f;
                const bool deep_inside = glm::all(glm::greaterThan(c, lo + 0.1f)) && glm::all(glm::lessThan(c, hi - 0.1f));
                const bool far_outside = glm::any(glm::lessThan(c, lo - 0.1f)) || glm::any(glm::greaterThan(c, hi + 0.1f));
                if (deep_inside) {
                    ASSERT_EQ(min_occ, 1.0f) << "hole inside the box at " << i << "," << j << "," << k;
                }
                if (far_outside) {
                    ASSERT_EQ(max_occ, 0.0f) << "occlusion outside the box at " << i << "," << j << "," << k;
                }
            }
    // 20 x 12 x 16 voxel centres lie inside: 3840 voxels of 1 litre = 3.84 m^3, the box's volume.
    const double volume = opaque * 0.001;
    EXPECT_NEAR(volume, 3.84, 0.02 * 3.84) << opaque << " opaque voxels";
    // The surface voxel holding the +x face (x = 2.425 in voxel 24) shows the albedo on its
    // +x face and nothing on its -x face, which no surface faces.
    EXPECT_NEAR(at(albedo, 0, 0, 24, 10, 15, 0), 0.6f, 2e-3f);
    EXPECT_NEAR(at(albedo, 0, 0, 24, 10, 15, 2), 0.4f, 2e-3f);
    EXPECT_EQ(at(albedo, 1, 0, 24, 10, 15, 0), 0.0f);
    // The first inner layer (P8) carries the surface attributes; deeper voxels are black.
    EXPECT_NEAR(at(albedo, 0, 0, 23, 10, 15, 0), 0.6f, 2e-3f);
    EXPECT_EQ(at(albedo, 0, 0, 15, 10, 15, 0), 0.0f);
}

TEST_F(CascadesTest, OneVoxelWallsHaveNoHolesAlongAnyAxis) {
    Scene s = empty_scene(glm::vec3(1.605f));
    // Three 6 cm slabs, each inside one voxel layer, one facing each axis, kept apart.
    add_box(s, "wall-x", {0.42f, 0.6f, 0.6f}, {0.48f, 2.2f, 2.2f}, 0);
    add_box(s, "wall-y", {0.6f, 2.62f, 0.6f}, {2.2f, 2.68f, 2.2f}, 0);
    add_box(s, "wall-z", {0.6f, 0.6f, 2.82f}, {2.2f, 2.2f, 2.88f}, 0);
    auto r = render(s, {"cascades.count=1", "cascades.voxel_size=0.1", "cascades.schedule=all"}, 1);
    const VolumeSnapshot occ = snapshot_volume(r->cascades()->textures().occlusion);
    int holes = 0;
    for (int a = 6; a < 22; ++a)
        for (int b = 6; b < 22; ++b) {
            // Looking along the wall's normal through its voxel layer, both faces are opaque.
            for (int side = 0; side < 2; ++side) {
                holes += at(occ, 0 + side, 0, 4, a, b, 0) < 0.99f;   // wall-x: voxel layer i = 4
                holes += at(occ, 2 + side, 0, a, 26, b, 0) < 0.99f;  // wall-y: j = 26
                holes += at(occ, 4 + side, 0, a, b, 28, 0) < 0.99f;  // wall-z: k = 28
            }
        }
    EXPECT_EQ(holes, 0);
}

TEST_F(CascadesTest, UniformSkyGivesIrradiancePiL) {
    // A lone 8 cm quad facing up in the middle of a voxel, under a uniform sky: its +Y face
    // reflects albedo / pi * E, with E = pi L for an unoccluded hemisphere.
    Scene s = empty_scene(glm::vec3(1.605f));
    s.materials[0].albedo = glm::vec3(0.5f);
    s.sky.radiance = {0.5f, 1.0f, 2.0f};
    Mesh quad;
    quad.name = "probe";
    for (glm::vec2 c : {glm::vec2(1.61f, 1.61f), glm::vec2(1.69f, 1.61f), glm::vec2(1.69f, 1.69f), glm::vec2(1.61f, 1.69f)})
        quad.vertices.push_back({glm::vec3(c.x, 1.65f, c.y), glm::vec3(0, 1, 0), 0});
    quad.indices = {0, 1, 2, 0, 2, 3};
    s.meshes.push_back(quad);
    auto r = render(s, {"cascades.count=2", "cascades.voxel_size=0.1", "cascades.schedule=all"}, 2);
    const VolumeSnapshot direct = snapshot_volume(r->cascades()->textures().direct);
    const glm::vec3 want = 0.5f * s.sky.radiance;
    for (int c = 0; c < 3; ++c) {
        const float got = at(direct, 2, 0, 16, 16, 16, c);
        // 5%: the probe's own voxel, one voxel behind each cone's start, leaks into the first
        // trilinear samples and shades the cones a little.
        EXPECT_NEAR(got, want[c], 0.05f * want[c]) << "channel " << c << ": irradiance " << got / 0.5f * 3.14159f
                                                   << " vs pi L = " << 3.14159f * s.sky.radiance[c];
        EXPECT_EQ(at(direct, 3, 0, 16, 16, 16, c), 0.0f) << "the quad's underside reflects nothing";
    }
}

TEST_F(CascadesTest, BouncesInAClosedWhiteBoxEachAddLess) {
    Scene s = empty_scene(glm::vec3(1.605f));
    add_room(s, 0);
    s.materials.push_back({"lamp", glm::vec3(0.8f), glm::vec3(20.0f)});
    add_box(s, "lamp", {1.3f, 2.72f, 1.3f}, {1.9f, 2.78f, 1.9f}, 1);
    // The talk's Bounce-Bounce (direct + 1st + 2nd bounce), without the boost.
    auto r = render(s, {"cascades.count=2", "cascades.voxel_size=0.1", "cascades.schedule=all", "bounce.boost_scale=0",
                        "bounce.infinite=false"}, 6);
    auto& t = r->cascades()->textures();
    const VolumeSnapshot direct = snapshot_volume(t.direct),
                         bounce = snapshot_volume(t.bounce), bb = snapshot_volume(t.bounce_bounce);
    double d = 0, b = 0, second = 0;
    for (int f = 0; f < 6; ++f)
        for (int k = 0; k < kR; ++k)
            for (int j = 0; j < kR; ++j)
                for (int i = 0; i < kR; ++i)
                    for (int c = 0; c < 3; ++c) {
                        d += at(direct, f, 0, i, j, k, c);
                        b += at(bounce, f, 0, i, j, k, c);
                        // The lamp is a light (lights.emitters): Bounce-Bounce leaves its emission out.
                        second += at(bb, f, 0, i, j, k, c) - at(direct, f, 0, i, j, k, c) - at(bounce, f, 0, i, j, k, c);
                    }
    std::printf("closed white box (albedo 0.8): direct %.2f, first bounce %.2f, second bounce %.2f\n", d, b, second);
    EXPECT_GT(d, 0.0);
    EXPECT_GT(b, 0.0);
    EXPECT_GT(second, 0.0);
    EXPECT_LT(b, d) << "the first bounce adds less than the direct light";
    EXPECT_LT(second, b) << "the second bounce adds less than the first";
    EXPECT_GT(b, 0.1 * d) << "a white box should bounce a good part of its light";
    // Bounce-Bounce >= direct + bounce >= direct, everywhere.
    for (int k = 0; k < kR; k += 3)
        for (int j = 0; j < kR; j += 3)
            for (int i = 0; i < kR; i += 3)
                for (int f = 0; f < 6; ++f)
                    ASSERT_GE(at(bb, f, 0, i, j, k, 0) + 1e-3f, at(direct, f, 0, i, j, k, 0) + at(bounce, f, 0, i, j, k, 0));
}

// bounce.infinite: Bounce-Bounce gathers last step's Bounce-Bounce, so each step adds one more
// bounce. In a closed white room each bounce brings back about q = (first bounce / direct) of
// the one before, so after n steps every bounce sums to direct (1 - q^n) / (1 - q), against the
// talk's direct + 1st + 2nd bounce. A white room (albedo 1) so that q is large: a closed room of
// albedo 1 returns nearly all its light (the lamp's albedo is 0.8). Measured: q 0.913;
// Bounce-Bounce 5.3 % above the 12-step series, the talk's three bounces 0.36 of it. The
// tolerance is 8 %: the higher bounces are spread more evenly than the first, so their q is not
// exactly the first's, and with q near 1 the sum is steep in it (12 steps: a q 1 % higher adds
// 5 %); 0.8 % at q 0.698. q was 0.39 while a solid's inner voxel faces blended in as black and
// 0.698 while they still counted as black down to half the blended occlusion (issue 12's
// shown-coverage floor, removed once buried surfaces went dark).
TEST_F(CascadesTest, InfiniteBouncesSumTheSeries) {
    Scene s = empty_scene(glm::vec3(1.605f));
    s.materials[0].albedo = glm::vec3(1.0f);
    add_room(s, 0);
    s.materials.push_back({"lamp", glm::vec3(0.8f), glm::vec3(20.0f)});
    add_box(s, "lamp", {1.3f, 2.72f, 1.3f}, {1.9f, 2.78f, 1.9f}, 1);
    auto sums = [&](bool infinite, int frames) {
        auto r = render(s, {"cascades.count=2", "cascades.voxel_size=0.1", "cascades.schedule=all",
                            infinite ? "bounce.infinite=true" : "bounce.infinite=false"}, frames);
        auto& t = r->cascades()->textures();
        const VolumeSnapshot direct = snapshot_volume(t.direct), bounce = snapshot_volume(t.bounce),
                             bb = snapshot_volume(t.bounce_bounce);
        std::array<double, 3> sum{0, 0, 0};  // direct, first bounce, Bounce-Bounce
        for (int f = 0; f < 6; ++f)
            for (int k = 0; k < kR; ++k)
                for (int j = 0; j < kR; ++j)
                    for (int i = 0; i < kR; ++i)
                        for (int c = 0; c < 3; ++c) {
                            sum[0] += at(direct, f, 0, i, j, k, c);
                            sum[1] += at(bounce, f, 0, i, j, k, c);
                            sum[2] += at(bb, f, 0, i, j, k, c);
                        }
        return sum;
    };
    const auto talk = sums(false, 6), every = sums(true, 12);
    const int steps = 12;  // schedule=all: level 0 is lit once a frame
    const double q = every[1] / every[0], series = every[0] * (1.0 - std::pow(q, steps)) / (1.0 - q);
    std::printf("closed white room: direct %.2f, first bounce %.2f (q %.3f); Bounce-Bounce: talk %.2f, "
                "every bounce %.2f, series direct (1 - q^%d) / (1 - q) %.2f\n", every[0], every[1], q, talk[2],
                every[2], steps, series);
    EXPECT_GT(q, 0.85) << "a closed room of albedo 1 returns most of its light at each bounce";
    EXPECT_NEAR(every[2], series, 0.08 * series);
    EXPECT_LT(talk[2], 0.97 * series) << "the talk's three bounces should fall short of the series";
}

// Mean radiance leaving the faces that look into a sealed room, over the mean of the faces
// that look out of it, with the sun and sky outside.
double sealed_room_leak(CascadesTest& t, float wall) {
    Scene s = empty_scene(glm::vec3(1.605f));
    add_room(s, 0, wall);
    s.sun.direction = glm::normalize(glm::vec3(0.3f, 1.0f, 0.2f));
    s.sun.irradiance = glm::vec3(3.0f);
    s.sky.radiance = glm::vec3(0.3f);
    auto r = t.render(s, {"cascades.count=2", "cascades.voxel_size=0.1", "cascades.schedule=all"}, 5);
    const VolumeSnapshot bb = snapshot_volume(r->cascades()->textures().bounce_bounce);
    const VolumeSnapshot normal = snapshot_volume(r->cascades()->textures().normal);
    const VolumeSnapshot albedo = snapshot_volume(r->cascades()->textures().albedo);
    // Faces of surface voxels that look into the room against those that look out of it.
    double inside = 0, outside = 0;
    int n_inside = 0, n_outside = 0;
    for (int k = 0; k < kR; ++k)
        for (int j = 0; j < kR; ++j)
            for (int i = 0; i < kR; ++i) {
                if (at(normal, 0, 0, i, j, k, 3) < 1.0f) continue;  // surface voxels only
                const glm::vec3 c = (glm::vec3(i, j, k) + 0.5f) * 0.1f;
                for (int f = 0; f < 6; ++f) {
                    if (at(albedo, f, 0, i, j, k, 1) <= 0.0f) continue;  // no surface faces that way
                    const glm::vec3 q = c + face_direction(f) * 0.1f;
                    const bool into_room = glm::all(glm::greaterThan(q, glm::vec3(0.4f))) && glm::all(glm::lessThan(q, glm::vec3(2.8f)));
                    const bool out_of_box = glm::any(glm::lessThan(q, glm::vec3(0.4f - wall))) || glm::any(glm::greaterThan(q, glm::vec3(2.8f + wall)));
                    const double v = at(bb, f, 0, i, j, k, 1);
                    if (into_room) {
                        inside += v;
                        ++n_inside;
                    } else if (out_of_box) {
                        outside += v;
                        ++n_outside;
                    }
                }
            }
    EXPECT_GT(n_inside, 100);
    EXPECT_GT(n_outside, 100);
    return (inside / std::max(n_inside, 1)) / (outside / std::max(n_outside, 1));
}

TEST_F(CascadesTest, SealedBoxWithTheLightOutsideStaysDark) {
    // Walls two voxels of level 1 thick (0.4 m): the light stays out (measured 0.0001; 0.0013
    // with opacities compounded per step, before issue 12's linear crossing count).
    const double thick = sealed_room_leak(*this, 0.4f);
    std::printf("sealed box, 0.4 m walls: leaked fraction (inside / outside radiance) = %.4f\n", thick);
    EXPECT_LT(thick, 0.001);
    // Walls one voxel of level 1 thick (0.2 m): the trilinear smear of a one-voxel wall still adds
    // up to one crossing (cone_march), so little gets through: measured 0.0036 (0.0200 with
    // the cones in voxels half their footprint, 0.0016 while a solid's inner faces still counted
    // as black down to half the occlusion, 0.0093 while a surface's back occluded too, 0.0216
    // before the linear crossing count).
    const double thin = sealed_room_leak(*this, 0.2f);
    std::printf("sealed box, 0.2 m walls: leaked fraction (inside / outside radiance) = %.4f\n", thin);
    EXPECT_LT(thin, 0.015);
}

// Where two boxes touch (a wall standing on a floor slab, a block on the floor), each box's face
// on the contact plane is a surface to the voxelizer, facing into the other box. The light pass
// starts a voxel's cones a voxel out, past the facing surface, so such a face was lit from
// beyond it: under a one-voxel slab, by the sky below. A surface that another faces across its
// face into the next voxel is buried and sends out only what that surface leaves uncovered
// (cascade_light.comp). Here a block stands on a slab one voxel thick: the block's underside
// and the slab's top under it send out nothing; the slab's top beside the block is sunlit.
// Measured: buried / lit 0.0000 (0.078 without the rule: the threshold 0.01 fails it).
TEST_F(CascadesTest, BuriedSurfacesSendNoLight) {
    Scene s = empty_scene(glm::vec3(1.605f));
    add_box(s, "slab", {0.4f, 0.7f, 0.4f}, {2.8f, 0.8f, 2.8f}, 0);
    add_box(s, "block", {1.2f, 0.8f, 1.2f}, {2.0f, 1.6f, 2.0f}, 0);
    s.sun.direction = glm::normalize(glm::vec3(0.3f, 1.0f, 0.2f));
    s.sun.irradiance = glm::vec3(3.0f);
    s.sky.radiance = glm::vec3(0.3f);
    auto r = render(s, {"cascades.count=2", "cascades.voxel_size=0.1", "cascades.schedule=all"}, 5);
    const VolumeSnapshot bb = snapshot_volume(r->cascades()->textures().bounce_bounce);
    const VolumeSnapshot normal = snapshot_volume(r->cascades()->textures().normal);
    constexpr int kPlusY = 2, kMinusY = 3;
    // Voxel j = 8 spans y 0.8-0.9: the block's underside (facing down) lies in it, the slab's top
    // (facing up) in j = 7, each in the voxel behind it. Inside the block's footprint, a voxel
    // from its edge (i, k 13-18 of 12-19).
    double buried = 0, lit = 0;
    int n_buried = 0, n_lit = 0;
    for (int k = 5; k < 27; ++k)
        for (int i = 5; i < 27; ++i) {
            const bool under = i >= 13 && i <= 18 && k >= 13 && k <= 18;
            const bool beside = i < 10 || i > 21 || k < 10 || k > 21;
            if (under) {
                ASSERT_LT(at(normal, kMinusY, 0, i, 8, k, 1), -0.5f) << "the block's underside is not in voxel " << i << ",8," << k;
                ASSERT_GT(at(normal, kPlusY, 0, i, 7, k, 1), 0.5f) << "the slab's top is not in voxel " << i << ",7," << k;
                buried += at(bb, kMinusY, 0, i, 8, k, 1) + at(bb, kPlusY, 0, i, 7, k, 1);
                n_buried += 2;
            } else if (beside) {
                lit += at(bb, kPlusY, 0, i, 7, k, 1);
                ++n_lit;
            }
        }
    const double ratio = (buried / n_buried) / (lit / n_lit);
    std::printf("buried faces / sunlit slab top: %.4f (sunlit %.3f)\n", ratio, lit / n_lit);
    EXPECT_GT(lit / n_lit, 0.1);
    EXPECT_LT(ratio, 0.01);
}

// The pre-combined texture (P13) against its definition, worked out here from the face
// textures: per direction d, the radiance is the face blend of premultiplied light over the
// face blend of the surfaces shown (at least half the blend of occlusion), and the alpha is the rate at which a ray along d crosses surfaces,
// sum_a |d_a| occlusion_a per voxel of length, with the radiance premultiplied by that rate.
TEST_F(CascadesTest, PrecombinedIsEachDirectionsViewOfItsThreeFaces) {
    Scene s = empty_scene(glm::vec3(1.605f));
    add_room(s, 0);
    add_box(s, "block", {1.03f, 0.4f, 1.11f}, {1.77f, 1.52f, 1.98f}, 0);  // surfaces inside voxels
    s.sky.radiance = glm::vec3(0.3f);
    s.sun.direction = glm::normalize(glm::vec3(0.3f, 1.0f, 0.2f));
    s.sun.irradiance = glm::vec3(3.0f);
    auto r = render(s, {"cascades.count=2", "cascades.voxel_size=0.1", "cascades.schedule=all"}, 2);
    auto& t = r->cascades()->textures();
    const VolumeSnapshot bb = snapshot_volume(t.bounce_bounce), occ = snapshot_volume(t.occlusion),
                         pre = snapshot_volume(t.precombined);
    const auto& dirs = cascade_directions();
    double max_err = 0.0;
    int checked = 0, unlike_a_blend = 0;
    for (int d = 0; d < kCascadeDirections; ++d) {
        const glm::vec3 dir = dirs[size_t(d)];
        const glm::vec3 w = glm::abs(dir) / (std::abs(dir.x) + std::abs(dir.y) + std::abs(dir.z));
        const int faces[3] = {dir.x > 0 ? 1 : 0, dir.y > 0 ? 3 : 2, dir.z > 0 ? 5 : 4};
        for (int k = 0; k < kR; ++k)
            for (int j = 0; j < kR; ++j)
                for (int i = 0; i < kR; ++i) {
                    double occlusion = 0, rate = 0, shown = 0;
                    glm::dvec3 premultiplied(0.0);
                    for (int a = 0; a < 3; ++a) {
                        const double o = at(occ, faces[a], 0, i, j, k, 0);
                        occlusion += w[a] * o;
                        rate += std::abs(dir[a]) * o;
                        shown += w[a] * at(bb, faces[a], 0, i, j, k, 3);  // the light's alpha: shown coverage
                        for (int c = 0; c < 3; ++c) premultiplied[c] += w[a] * at(bb, faces[a], 0, i, j, k, c);
                    }
                    if (std::abs(rate - occlusion) > 0.05) ++unlike_a_blend;
                    // The surfaces shown alone: a solid's inner faces (shown coverage 0) add
                    // nothing (cascade.glsl).
                    for (int c = 0; c < 4; ++c) {
                        const double want = c == 3 ? rate : (shown > 1e-4 ? premultiplied[c] / shown * rate : 0.0);
                        const double got = at(pre, d, 0, i, j, k, c);
                        max_err = std::max(max_err, std::abs(got - want) / std::max(1.0, std::abs(want)));
                        ++checked;
                    }
                }
    }
    EXPECT_LT(max_err, 3e-3) << "relative to max(1, value), over " << checked << " values (RGBA16F storage)";
    // The block's partly covered surface voxels are where the rule differs from a blend of the
    // faces' occlusion (which let the sky through roofs along diagonals).
    EXPECT_GT(unlike_a_blend, 1000) << "voxel-directions whose rate differs from the occlusion blend by > 0.05";
}

// P12 with premultiplied light: a lit one-voxel surface keeps its power in every level. A white
// quad facing down, lit from below by a point light: the power of its Direct Light leaving
// downwards (the -Y faces' radiance times the face area, summed) is the same in each level, and
// level 0's is what the quad reflects (albedo / pi * I cos / d^2 integrated over it). Averaging
// the 8 children instead of compositing them halved it per level (issue 12: the area light at
// 1/30 of exact).
TEST_F(CascadesTest, ReflectedPowerIsKeptUpTheLevels) {
    Scene s = empty_scene(glm::vec3(1.605f));
    s.materials[0].albedo = glm::vec3(1.0f);
    Mesh quad;
    quad.name = "ceiling";
    const float lo = 1.13f, hi = 2.07f, y = 2.05f;
    for (glm::vec2 c : {glm::vec2(lo, lo), glm::vec2(lo, hi), glm::vec2(hi, hi), glm::vec2(hi, lo)})
        quad.vertices.push_back({glm::vec3(c.x, y, c.y), glm::vec3(0, -1, 0), 0});
    quad.indices = {0, 1, 2, 0, 2, 3};
    s.meshes.push_back(quad);
    const glm::vec3 light(1.6f, 1.05f, 1.6f);
    s.point_lights.push_back({light, glm::vec3(10.0f), 0.05f});
    auto r = render(s, {"cascades.count=3", "cascades.voxel_size=0.1", "cascades.schedule=all"}, 3);
    const VolumeSnapshot direct = snapshot_volume(r->cascades()->textures().direct);
    const VolumeSnapshot normal = snapshot_volume(r->cascades()->textures().normal);
    // Exact: albedo / pi * I h / d^3 over the square (midpoint rule, 1 mm cells).
    double exact = 0.0;
    for (float x = lo + 0.0005f; x < hi; x += 0.001f)
        for (float z = lo + 0.0005f; z < hi; z += 0.001f) {
            const glm::vec3 d = glm::vec3(x, y, z) - light;
            exact += 1e-6 * 10.0 / 3.14159265 * double(y - light.y) / std::pow(double(glm::length(d)), 3.0);
        }
    double power[3] = {0, 0, 0};
    for (int l = 0; l < 3; ++l) {
        const double area = std::pow(0.1 * std::pow(2.0, l), 2.0);
        for (int k = 0; k < kR; ++k)
            for (int j = 0; j < kR; ++j)
                for (int i = 0; i < kR; ++i)
                    // Surface voxels only: the solid fill (P8) takes a lone quad facing down for
                    // the lid of a solid above it, and the first inner layer, which lends the
                    // surface's light (P8), is hidden behind the surface from below.
                    if (at(normal, 0, l, i, j, k, 3) == 1.0f) power[l] += area * at(direct, 3 /* -Y */, l, i, j, k, 0);
    }
    std::printf("reflected power downwards: exact %.4f, level 0 %.4f, level 1 %.4f, level 2 %.4f\n", exact, power[0],
                power[1], power[2]);
    // Each level the same within 2 %. Against the exact power 15 %: the solid fill makes the edge
    // voxels solid (opaque) where the quad covers 70 % of them, so level 0 counts 10 x 10
    // voxels of 0.1 m for a 0.94 m square, and the light is taken at voxel centres.
    for (int l = 1; l < 3; ++l) EXPECT_NEAR(power[l], power[0], 0.02 * power[0]) << "level " << l;
    EXPECT_NEAR(power[0], exact, 0.15 * exact);
}

// P8 for light: the first inner layer of a solid takes its surface neighbour's light (unpremultiplied,
// the solid is opaque), so a trilinear sample between them does not blend in black.
TEST_F(CascadesTest, TheFirstInnerLayerTakesTheSurfaceLight) {
    Scene s = empty_scene(glm::vec3(1.605f));
    s.materials[0].albedo = glm::vec3(0.5f);
    s.sky.radiance = glm::vec3(1.0f);
    add_box(s, "block", {1.03f, 0.43f, 1.03f}, {2.17f, 1.65f, 2.17f}, 0);  // top inside voxel row 16
    auto r = render(s, {"cascades.count=2", "cascades.voxel_size=0.1", "cascades.schedule=all"}, 2);
    auto& t = r->cascades()->textures();
    const VolumeSnapshot direct = snapshot_volume(t.direct), occ = snapshot_volume(t.occlusion),
                         normal = snapshot_volume(t.normal);
    int checked = 0;
    for (int k = 13; k <= 19; ++k)
        for (int i = 13; i <= 19; ++i) {
            ASSERT_EQ(at(normal, 0, 0, i, 16, k, 3), 1.0f) << "surface voxel";
            ASSERT_EQ(at(normal, 0, 0, i, 15, k, 3), 0.5f) << "solid interior below it";
            const float surface = at(direct, 2 /* +Y */, 0, i, 16, k, 1) / at(occ, 2, 0, i, 16, k, 0);
            const float inner = at(direct, 2, 0, i, 15, k, 1);
            EXPECT_GT(surface, 0.1f);
            EXPECT_NEAR(inner, surface, 0.01f * surface) << "voxel " << i << ", 15, " << k;
            ++checked;
        }
    EXPECT_EQ(checked, 49);
}

// Point lights light the voxels through shadow cones: one inside a sealed room lights its floor
// by I cos / d^2 (albedo / pi of it), one outside it lights nothing inside. Injected unshadowed
// (before issue 12) the outside one lit the room through its roof.
TEST_F(CascadesTest, PointLightsAreShadowedInTheVoxels) {
    auto floor_radiance = [&](glm::vec3 light, float* farthest_inside) {
        Scene s = empty_scene(glm::vec3(1.605f));
        add_room(s, 0);  // inner [0.4, 2.8]^3, walls 0.2 m
        s.point_lights.push_back({light, glm::vec3(10.0f), 0.05f});
        auto r = render(s, {"cascades.count=2", "cascades.voxel_size=0.1", "cascades.schedule=all"}, 2);
        const VolumeSnapshot direct = snapshot_volume(r->cascades()->textures().direct);
        // The brightest +Y face in the middle of the room's floor (the floor at 0.4 m lies on a
        // voxel boundary: row 3 or 4 holds it), and its voxel's centre height.
        float best = 0.0f, centre_y = 0.0f;
        for (int j = 2; j <= 5; ++j)
            if (at(direct, 2, 0, 16, j, 16, 0) > best) {
                best = at(direct, 2, 0, 16, j, 16, 0);
                centre_y = (float(j) + 0.5f) * 0.1f;
            }
        *farthest_inside = centre_y;
        return best;
    };
    float y = 0.0f;
    const float lit = floor_radiance({1.65f, 2.0f, 1.65f}, &y);
    const glm::vec3 to_light = glm::vec3(1.65f, 2.0f, 1.65f) - glm::vec3(1.65f, y, 1.65f);
    const float want = 0.8f / 3.14159265f * 10.0f / glm::dot(to_light, to_light);
    std::printf("point light inside: floor radiance %.4f, I / d^2 albedo / pi from the voxel centre %.4f\n", lit, want);
    EXPECT_NEAR(lit, want, 0.05f * want);
    const float dark = floor_radiance({1.65f, 3.12f, 1.65f}, &y);  // above the roof (3.0 m outside)
    std::printf("point light above the roof: floor radiance inside %.5f\n", dark);
    EXPECT_LT(dark, 0.01f * want);
}

Scene floor_scene(glm::vec3 eye) {
    Scene s = empty_scene(eye);
    s.sky.radiance = {0.4f, 0.6f, 1.0f};
    add_box(s, "floor", {-5.0f, 0.52f, -5.0f}, {10.0f, 0.58f, 10.0f}, 0);
    add_box(s, "block", {1.0f, 0.58f, 1.0f}, {1.6f, 1.2f, 1.6f}, 0);
    return s;
}

TEST_F(CascadesTest, MovingByWholeVoxelsAndBackMatchesNeverMoving) {
    const glm::vec3 c0(1.605f, 1.605f, 1.605f);
    const std::vector<std::string> sets = {"cascades.count=2", "cascades.voxel_size=0.1", "cascades.schedule=all"};
    Scene s = floor_scene(c0);
    auto still = render(s, sets, 10);
    const VolumeSnapshot still_bb = snapshot_volume(still->cascades()->textures().bounce_bounce);
    const VolumeSnapshot still_albedo = snapshot_volume(still->cascades()->textures().albedo);

    params_ = std::make_unique<ParamRegistry>();
    Renderer::declare_params(*params_);
    for (const auto& a : sets) ASSERT_TRUE(params_->set_assignment(a).ok());
    ASSERT_TRUE(params_->set("cascades.resolution", std::to_string(kR)).ok());
    Renderer moving(ctx(), s, *params_, 32, 32);
    int frame = 0;
    auto run = [&](glm::vec3 eye, int n) {
        moving.camera().eye = eye;
        for (int i = 0; i < n; ++i) moving.render_frame(frame++ / 30.0);
    };
    run(c0, 3);
    run(c0 + glm::vec3(0.6f, 0.0f, -0.4f), 3);  // 3 and 2 voxels of level 1, 6 and 4 of level 0
    run(c0, 4);
    moving.finish();
    // By name: P22's particle-volume now runs before the cascade passes.
    const auto& passes = moving.graph().passes();
    const auto scroll = std::find_if(passes.begin(), passes.end(), [](const PassDesc& p) { return p.name == "cascade-scroll"; });
    ASSERT_NE(scroll, passes.end());
    EXPECT_EQ(moving.graph().gpu_ms(uint32_t(scroll - passes.begin())).size(), 2u)
        << "cascade-scroll ran on the two frames the levels moved";
    const VolumeSnapshot moved_bb = snapshot_volume(moving.cascades()->textures().bounce_bounce);
    const VolumeSnapshot moved_albedo = snapshot_volume(moving.cascades()->textures().albedo);
    EXPECT_EQ(moved_albedo.texels, still_albedo.texels) << "voxelization after moving back differs";
    double max_err = 0.0;
    for (size_t i = 0; i < still_bb.texels.size(); ++i)
        max_err = std::max(max_err, double(std::abs(moved_bb.texels[i] - still_bb.texels[i])));
    EXPECT_LT(max_err, 2e-3) << "Bounce-Bounce light after moving and coming back (absolute, sky 0.4..1.0)";
}

TEST_F(CascadesTest, ScrolledInSlabsComeFromTheLevelAbove) {
    // Level 0 moves by one voxel in +x while level 1 stays: with light transport frozen (debug
    // switch), voxels that stay take the old data shifted by one, the slab at x = 31 takes
    // level 1's light at the same place.
    const glm::vec3 c0(1.605f, 1.605f, 1.605f), c1(1.705f, 1.605f, 1.605f);
    Scene s = floor_scene(c0);
    params_ = std::make_unique<ParamRegistry>();
    Renderer::declare_params(*params_);
    for (const char* a : {"cascades.count=2", "cascades.voxel_size=0.1", "cascades.schedule=all", "cascades.resolution=32"})
        ASSERT_TRUE(params_->set_assignment(a).ok());
    Renderer r(ctx(), s, *params_, 32, 32);
    for (int f = 0; f < 4; ++f) r.render_frame(f / 30.0);
    r.finish();
    const VolumeSnapshot before = snapshot_volume(r.cascades()->textures().direct);
    const glm::ivec4 l1_before = r.cascades()->constants().levels[1].min_index;
    ASSERT_TRUE(params_->set("cascades.debug_freeze_light", "true").ok());
    r.camera().eye = c1;
    r.render_frame(4 / 30.0);
    r.finish();
    ASSERT_EQ(r.cascades()->constants().levels[1].min_index, l1_before) << "level 1 must not move";
    ASSERT_EQ(r.cascades()->constants().levels[0].min_index.x, r.cascades()->constants().previous[0].min_index.x + 1);
    const VolumeSnapshot after = snapshot_volume(r.cascades()->textures().direct);

    int compared = 0, lit_slab = 0;
    for (int f = 0; f < 6; ++f)
        for (int k = 0; k < kR; ++k)
            for (int j = 0; j < kR; ++j) {
                for (int i = 0; i + 1 < kR; ++i)
                    for (int c = 0; c < 3; ++c) ASSERT_EQ(at(after, f, 0, i, j, k, c), at(before, f, 0, i + 1, j, k, c));
                // Slab voxel (31, j, k): level 0's origin is now x = 0.1 m, so its centre is at
                // x = 0.1 + 31.5 * 0.1 = 3.25 m; level 1 (origin -1.6 m, voxel 0.2 m) has it at 24.25.
                const float l1x = 24.25f, l1y = (j + 0.5f) * 0.5f + 8.0f, l1z = (k + 0.5f) * 0.5f + 8.0f;
                auto level1 = [&](float x, float y, float z, int c) {
                    // trilinear, as the GPU samples it (texel centres at n + 0.5)
                    const float fx = x - 0.5f, fy = y - 0.5f, fz = z - 0.5f;
                    const int x0 = int(std::floor(fx)), y0 = int(std::floor(fy)), z0 = int(std::floor(fz));
                    const float tx = fx - x0, ty = fy - y0, tz = fz - z0;
                    float sum = 0;
                    for (int dz = 0; dz < 2; ++dz)
                        for (int dy = 0; dy < 2; ++dy)
                            for (int dx = 0; dx < 2; ++dx) {
                                const int xi = std::clamp(x0 + dx, 0, kR - 1), yi = std::clamp(y0 + dy, 0, kR - 1),
                                          zi = std::clamp(z0 + dz, 0, kR - 1);
                                sum += (dx ? tx : 1 - tx) * (dy ? ty : 1 - ty) * (dz ? tz : 1 - tz) *
                                       at(before, f, 1, xi, yi, zi, c);
                            }
                    return sum;
                };
                for (int c = 0; c < 3; ++c) {
                    const float want = level1(l1x, l1y, l1z, c), got = at(after, f, 0, kR - 1, j, k, c);
                    ASSERT_NEAR(got, want, 0.02f * want + 2e-3f) << "slab voxel j=" << j << " k=" << k << " face " << f;
                    lit_slab += got > 0.01f;
                    ++compared;
                }
            }
    EXPECT_GT(lit_slab, 10) << "the slab crosses the lit floor; some of it must carry light";
}

}  // namespace
}  // namespace cs::test
