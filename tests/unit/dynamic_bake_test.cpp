// The visibility bake of P21 (core/passes/dynamic_occlusion_bake.h) against the analytic answer:
// around a sphere of radius r, a texel at distance d from its centre has the sphere's silhouette,
// a cap of half-angle asin(r / d) about the direction to the centre, occluded; everything else
// open. Its SH is then the whole sphere's less sh2_cap (shaders/shared/sh_visibility.glsl).
#include <gtest/gtest.h>

#include <glm/glm.hpp>

#include <cmath>
#include <cstdio>

#include "core/passes/dynamic_occlusion_bake.h"
#include "core/render/scene_gpu.h"
#include "shaders/shared/sh_visibility_cpp.h"

namespace cs {
namespace {

constexpr double kPi = 3.14159265358979323846;

Mesh sphere_mesh(float radius) {
    Mesh m = tessellate_capsule(radius, 0.0f, 0, 96, 48);
    m.name = "sphere";
    m.dynamic = true;
    return m;
}

glm::vec4 open_sphere_sh() { return glm::vec4(float(4.0 * kPi * shv::SH_Y0), 0.0f, 0.0f, 0.0f); }

// Tolerance 0.02 per coefficient (the whole sphere's Y00 is 3.545): the 4096-direction Fibonacci
// quadrature of a cap's indicator and the facets of the tessellated sphere (measured worst 0.008;
// the axis within 0.9 deg, tolerance 2).
TEST(DynamicBake, SphereTexelsSeeTheAnalyticCap) {
    const float r = 0.5f;
    const Mesh sphere = sphere_mesh(r);
    auto baked = bake_dynamic_visibility(sphere, {16, 4096});
    ASSERT_TRUE(baked.ok()) << baked.error().message;
    const DynamicVisibilityGrid& g = baked.value();
    // Margin max(1 m, half of 1 m): the grid spans [-1.5, 1.5] m on every axis.
    EXPECT_NEAR(g.box.min.x, -1.5f, 1e-3f);
    EXPECT_NEAR(g.box.max.y, 1.5f, 1e-3f);
    double worst = 0.0, worst_angle_deg = 0.0;
    int checked = 0;
    for (uint32_t k = 0; k < g.resolution; ++k)
        for (uint32_t j = 0; j < g.resolution; ++j)
            for (uint32_t i = 0; i < g.resolution; ++i) {
                const glm::vec3 p = g.texel_centre(i, j, k);
                const float d = glm::length(p);
                if (d < r + 0.1f) continue;  // inside, or so near the surface that facets matter
                const glm::vec3 to_centre = -p / d;
                const float cos_half = std::sqrt(1.0f - (r / d) * (r / d));
                const glm::vec4 expected = open_sphere_sh() - shv::sh2_cap(to_centre, cos_half);
                const glm::vec4 got = g.at(i, j, k);
                for (int c = 0; c < 4; ++c) worst = std::max(worst, double(std::abs(got[c] - expected[c])));
                // The occluded part as the pass turns it into a cap: axis towards the centre.
                const glm::vec4 occluded = open_sphere_sh() - got;
                const glm::vec3 axis = glm::normalize(glm::vec3(occluded.w, occluded.y, occluded.z));
                worst_angle_deg = std::max(
                    worst_angle_deg, std::acos(std::min(1.0, double(glm::dot(axis, to_centre)))) * 180.0 / kPi);
                ++checked;
            }
    std::printf("sphere r=%.1f: %d texels, worst SH coefficient error %.4f, worst axis error %.2f deg, bake %.0f ms\n",
                r, checked, worst, worst_angle_deg, g.bake_ms);
    EXPECT_GT(checked, 3000);
    EXPECT_LT(worst, 0.02);
    EXPECT_LT(worst_angle_deg, 2.0);
}

// Texels inside the closed sphere store V = 0 exactly; the grid's corners (2.6 m from the centre,
// the cap 0.15 sr) are nearly open: Y00 within 5 % of the whole sphere's.
TEST(DynamicBake, InteriorTexelsAreOccludedAndFarTexelsOpen) {
    const Mesh sphere = sphere_mesh(0.5f);
    auto baked = bake_dynamic_visibility(sphere, {16, 256});
    ASSERT_TRUE(baked.ok()) << baked.error().message;
    const DynamicVisibilityGrid& g = baked.value();
    uint32_t inside = 0;
    for (uint32_t k = 0; k < g.resolution; ++k)
        for (uint32_t j = 0; j < g.resolution; ++j)
            for (uint32_t i = 0; i < g.resolution; ++i)
                if (glm::length(g.texel_centre(i, j, k)) < 0.45f) {
                    ++inside;
                    EXPECT_EQ(g.at(i, j, k), glm::vec4(0.0f)) << i << " " << j << " " << k;
                }
    EXPECT_GT(inside, 30u);
    EXPECT_GE(g.interior_texels, inside);
    const float open = open_sphere_sh().x;
    EXPECT_NEAR(g.at(0, 0, 0).x, open, 0.05f * open);
    EXPECT_NEAR(g.at(15, 15, 15).x, open, 0.05f * open);
}

// A mesh without triangles is refused with its name.
TEST(DynamicBake, EmptyMeshIsRefused) {
    Mesh empty;
    empty.name = "nothing";
    auto baked = bake_dynamic_visibility(empty, {});
    ASSERT_FALSE(baked.ok());
    EXPECT_NE(baked.error().message.find("nothing"), std::string::npos);
}

// What a load costs: a sphere as wide as the demo's floating block (1.6 m) at the default
// 16^3 texels x 128 rays.
TEST(DynamicBake, DefaultBakeIsQuick) {
    Mesh box = tessellate_capsule(0.8f, 0.0f, 0, 16, 8);
    box.name = "ball";
    auto baked = bake_dynamic_visibility(box, {});
    ASSERT_TRUE(baked.ok());
    std::printf("default bake (16^3 texels x 128 rays, %zu triangles): %.1f ms\n", box.triangle_count(),
                baked->bake_ms);
    EXPECT_LT(baked->bake_ms, 5000.0);
}

}  // namespace
}  // namespace cs
