// P24, specular (issue 15): the SH cascades and the jump-flood distance fields read back from the
// GPU and checked against what they are defined to be, worked out here on the CPU from the same
// frame's face textures (the projection of shaders/shared/sh_cascade.glsl; a brute-force exact
// distance transform of the occupancy of shaders/shared/jump_flood.glsl).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "core/cascades/cascades.h"
#include "core/frame/renderer.h"
#include "core/snapshot.h"
#include "gpu/gpu_test.h"
#include "gpu/test_scenes.h"

// The shared GLSL, compiled as C++ (outside the anonymous namespace: it defines more than this
// file uses).
namespace cs::test::specular_shared {
using namespace cs::glsl;
#include "shaders/shared/jump_flood.glsl"
#include "shaders/shared/sh_cascade.glsl"
}  // namespace cs::test::specular_shared

namespace cs::test {
namespace {

namespace shared = specular_shared;

constexpr int kR = 32;

class SpecularTest : public GpuTest {
public:
    std::unique_ptr<Renderer> render(const Scene& scene, std::vector<std::string> sets, int frames, uint32_t w = 32,
                                     uint32_t h = 32) {
        params_ = std::make_unique<ParamRegistry>();
        Renderer::declare_params(*params_);
        sets.push_back("cascades.resolution=" + std::to_string(kR));
        for (const auto& s : sets) EXPECT_TRUE(params_->set_assignment(s).ok()) << s;
        auto r = std::make_unique<Renderer>(ctx(), scene, *params_, w, h);
        for (int f = 0; f < frames; ++f) r->render_frame(f / 30.0);
        r->finish();
        return r;
    }

protected:
    std::unique_ptr<ParamRegistry> params_;
};

float at(const VolumeSnapshot& v, int slot, int l, int i, int j, int k, int c) {
    return v.at(uint32_t(slot * kR + i), uint32_t(l * kR + j), uint32_t(k), uint32_t(c));
}

// A room with a block, a small emitter and a point light: walls, solids, thin surfaces, and
// both kinds of light seed.
Scene lit_room() {
    Scene s;
    s.name = "test";
    s.materials = {{"white", glm::vec3(0.8f), glm::vec3(0.0f)}, {"lamp", glm::vec3(0.5f), glm::vec3(4.0f)}};
    s.camera.eye = glm::vec3(1.6f, 1.2f, 2.4f);
    s.camera.target = glm::vec3(1.6f, 1.0f, 0.0f);
    add_box(s, "room-outer", glm::vec3(0.2f), glm::vec3(3.0f), 0);
    add_box(s, "room-inner", glm::vec3(0.4f), glm::vec3(2.8f), 0, true);
    add_box(s, "block", {1.03f, 0.4f, 1.11f}, {1.77f, 1.52f, 1.98f}, 0);
    add_box(s, "lamp", {2.2f, 2.3f, 2.2f}, {2.5f, 2.5f, 2.5f}, 1);
    s.point_lights.push_back({glm::vec3(0.9f, 2.0f, 0.8f), glm::vec3(2.0f), 0.05f});
    s.sky.radiance = glm::vec3(0.2f);
    return s;
}

// Jump flooding (R/2 .. 1 and one more step of 1) against the exact Euclidean distance
// transform of the same seeds, brute force, per field and filled level.
TEST_F(SpecularTest, JumpFloodingMatchesTheExactDistanceTransform) {
    auto r = render(lit_room(), {"cascades.count=2", "cascades.voxel_size=0.1", "cascades.schedule=all"}, 2);
    auto& t = r->cascades()->textures();
    const VolumeSnapshot occ = snapshot_volume(t.occlusion), input = snapshot_volume(t.input),
                         dist = snapshot_volume(t.distance);
    const auto& constants = r->cascades()->constants();
    for (int l = 0; l < 2; ++l) {
        const glm::vec3 origin(constants.levels[l].origin_voxel);
        const float voxel = constants.levels[l].origin_voxel.w;
        std::vector<glm::ivec3> seeds[2];
        for (int k = 0; k < kR; ++k)
            for (int j = 0; j < kR; ++j)
                for (int i = 0; i < kR; ++i) {
                    bool occupied = false, emits = false;
                    for (int f = 0; f < 6; ++f) {
                        occupied = occupied || at(occ, f, l, i, j, k, 0) >= JFA_OCCUPIED;
                        for (int c = 0; c < 3; ++c) emits = emits || at(input, f, l, i, j, k, c) > 0.0f;
                    }
                    for (const PointLight& p : lit_room().point_lights)
                        emits = emits || glm::ivec3(glm::floor((p.position - origin) / voxel)) == glm::ivec3(i, j, k);
                    if (occupied) seeds[0].push_back({i, j, k});
                    if (emits) seeds[1].push_back({i, j, k});
                }
        for (int field = 0; field < 2; ++field) {
            ASSERT_GT(seeds[field].size(), 0u) << "level " << l << " field " << field;
            int within_one = 0, exact = 0, total = 0;
            double worst = 0.0;
            for (int k = 0; k < kR; ++k)
                for (int j = 0; j < kR; ++j)
                    for (int i = 0; i < kR; ++i) {
                        int best = 1 << 30;
                        for (const glm::ivec3& s : seeds[field]) {
                            const glm::ivec3 d = s - glm::ivec3(i, j, k);
                            best = std::min(best, d.x * d.x + d.y * d.y + d.z * d.z);
                        }
                        const double want = std::sqrt(double(best));
                        const double got = at(dist, 0, l, i, j, k, field);
                        const double err = std::abs(got - want);
                        worst = std::max(worst, err);
                        // RGBA16F keeps distances up to 64 voxels to 1/32 of a voxel.
                        exact += err <= 0.02 * std::max(1.0, want) ? 1 : 0;
                        within_one += err <= 1.0 ? 1 : 0;
                        ++total;
                    }
            std::printf("level %d %s field (%zu seeds): %.4f %% exact, %.4f %% within 1 voxel, worst error %.3f voxels\n",
                        l, field == 0 ? "geometry" : "lights", seeds[field].size(), 100.0 * exact / total,
                        100.0 * within_one / total, worst);
            EXPECT_GE(double(within_one) / total, 0.999) << "level " << l << " field " << field;
            EXPECT_GE(double(exact) / total, 0.99) << "level " << l << " field " << field;
            EXPECT_LT(worst, 2.0) << "level " << l << " field " << field;
        }
    }
}

// cascade-sh against its definition: per voxel, sum over faces of the face's rgba (Bounce-Bounce,
// plus Input's emission where emitters are lights) times the L1 projection of its cos^2 lobe.
TEST_F(SpecularTest, ShCascadeIsTheProjectionOfTheFaces) {
    auto r = render(lit_room(), {"cascades.count=2", "cascades.voxel_size=0.1", "cascades.schedule=all"}, 3);
    auto& t = r->cascades()->textures();
    const VolumeSnapshot bb = snapshot_volume(t.bounce_bounce), input = snapshot_volume(t.input),
                         sh = snapshot_volume(t.sh);
    double max_err = 0.0, largest = 0.0;
    for (int l = 0; l < 2; ++l)
        for (int k = 0; k < kR; ++k)
            for (int j = 0; j < kR; ++j)
                for (int i = 0; i < kR; ++i)
                    for (int c = 0; c < 4; ++c) {
                        glm::dvec4 want(0.0);
                        for (int f = 0; f < 6; ++f) {
                            double s = at(bb, f, l, i, j, k, c);
                            if (c < 3) s += at(input, f, l, i, j, k, c);  // the emitters are lights here
                            const glm::vec4 lobe = shared::sh_cascade_face_lobe(f);
                            for (int q = 0; q < 4; ++q) want[q] += lobe[q] * s;
                        }
                        for (int q = 0; q < 4; ++q) {
                            const double got = at(sh, q, l, i, j, k, c);
                            largest = std::max(largest, std::abs(want[q]));
                            max_err = std::max(max_err, std::abs(got - want[q]) / std::max(1.0, std::abs(want[q])));
                        }
                    }
    EXPECT_GT(largest, 0.1) << "the room should hold light";
    EXPECT_LT(max_err, 3e-3) << "relative to max(1, value) (RGBA16F storage)";
}

}  // namespace
}  // namespace cs::test
