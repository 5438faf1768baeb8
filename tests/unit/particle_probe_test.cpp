// The SH lobe view's particle pick (core/passes/particle_probe.h): which billboard a view ray
// meets in front, as shaders/particles.comp draws them (camera-facing, round puffs, back to
// front, behind the surface hidden, zero opacity skipped), and where its vertices lie.
#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include "core/passes/particle_probe.h"

namespace cs::test {
namespace {

gpu::GpuParticle particle(glm::vec3 centre, float half, float opacity = 0.5f) {
    gpu::GpuParticle p{};
    p.position_size = glm::vec4(centre, half);
    p.albedo_opacity = glm::vec4(0.6f, 0.6f, 0.6f, opacity);
    return p;
}

const glm::vec3 kEye(0.0f);
const glm::mat4 kView = glm::lookAt(kEye, glm::vec3(0, 0, -1), glm::vec3(0, 1, 0));

// Farthest first, as the host sorts them: A 10 m ahead, B 5 m ahead, C 3 m ahead but 5 m aside.
std::vector<gpu::GpuParticle> three() {
    return {particle({0, 0, -10}, 1.0f), particle({0, 0, -5}, 1.0f), particle({5, 0, -3}, 1.0f)};
}

TEST(ParticlePick, TheRayMeetsTheNearestPuffInFrontOfTheSurface) {
    const glm::vec3 ahead(0, 0, -1);
    std::optional<ParticleHit> hit = pick_particle(three(), kView, kEye, ahead, 1e30f);
    ASSERT_TRUE(hit.has_value());
    EXPECT_EQ(hit->index, 1);  // B, drawn over A
    EXPECT_NEAR(hit->t, 5.0f, 1e-5f);
    EXPECT_NEAR(hit->u, 0.0f, 1e-6f);
    EXPECT_NEAR(hit->v, 0.0f, 1e-6f);
    EXPECT_EQ(hit->vertex, PARTICLE_VERTICES / 2);

    EXPECT_FALSE(pick_particle(three(), kView, kEye, ahead, 4.0f).has_value()) << "both lie behind the surface";
    hit = pick_particle(three(), kView, kEye, ahead, 7.0f);
    ASSERT_TRUE(hit.has_value());
    EXPECT_EQ(hit->index, 1) << "A is hidden, B is not";

    std::vector<gpu::GpuParticle> faded = three();
    faded[1].albedo_opacity.a = 0.0f;
    hit = pick_particle(faded, kView, kEye, ahead, 1e30f);
    ASSERT_TRUE(hit.has_value());
    EXPECT_EQ(hit->index, 0) << "a particle of zero opacity draws nothing";
    EXPECT_FALSE(pick_particle(three(), kView, kEye, -ahead, 1e30f).has_value()) << "behind the eye";
}

TEST(ParticlePick, TheRoundPuffAndTheNearestVertex) {
    // Through B at (0.9, 0) of its half-width: inside the puff, nearest the right column's middle
    // vertex (row 1, column 2); at (0.8, 0.8), r^2 = 1.28: outside B, and outside A further on.
    std::optional<ParticleHit> hit = pick_particle(three(), kView, kEye, glm::normalize(glm::vec3(0.9f, 0, -5)), 1e30f);
    ASSERT_TRUE(hit.has_value());
    EXPECT_EQ(hit->index, 1);
    EXPECT_NEAR(hit->u, 0.9f, 1e-4f);
    EXPECT_EQ(hit->vertex, 1 * PARTICLE_GRID + 2);
    hit = pick_particle(three(), kView, kEye, glm::normalize(glm::vec3(0.0f, -0.6f, -5)), 1e30f);
    ASSERT_TRUE(hit.has_value());
    EXPECT_EQ(hit->vertex, 0 * PARTICLE_GRID + 1) << "below the centre: the bottom row";
    EXPECT_FALSE(pick_particle(three(), kView, kEye, glm::normalize(glm::vec3(0.8f, 0.8f, -5)), 1e30f).has_value());
}

TEST(ParticlePick, VerticesSitOnTheCameraFacingGrid) {
    const std::vector<gpu::GpuParticle> ps = three();
    std::array<gpu::GpuParticleVertexLight, PARTICLE_VERTICES> lights{};
    gpu::GpuParticleProbe probe{};
    for (int i = 0; i < PARTICLE_VERTICES; ++i) {
        lights[size_t(i)].irradiance = glm::vec4(float(i), 0, 0, 0.5f);
        probe.vertices[i].sh_g = glm::vec4(float(i));
    }
    ParticleHit hit;
    hit.index = 1;
    const ParticlePick pick = particle_pick_from(hit, ps[1], kView, lights.data(), probe);
    EXPECT_NEAR(pick.half_size, 1.0f, 1e-6f);
    for (int j = 0; j < PARTICLE_GRID; ++j)
        for (int i = 0; i < PARTICLE_GRID; ++i) {
            const ParticleVertexProbe& v = pick.vertices[size_t(j * PARTICLE_GRID + i)];
            const glm::vec3 want(-1.0f + float(i), -1.0f + float(j), -5.0f);  // right = +x, up = +y
            EXPECT_LT(glm::length(v.position - want), 1e-5f) << i << ", " << j;
            EXPECT_EQ(v.irradiance.r, float(j * PARTICLE_GRID + i));
            EXPECT_EQ(v.sh[1].x, float(j * PARTICLE_GRID + i));
            EXPECT_EQ(v.sun_visibility, 0.5f);
        }
}

}  // namespace
}  // namespace cs::test
