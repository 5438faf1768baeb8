// The visibility algebra of P19-P21 (shaders/shared/sh_visibility.glsl, compiled here as C++)
// against numerical integration over the sphere: SH projection of caps, the exact cap-cap
// intersection, SH -> cap round trips, and the capsule occlusion of each of the 16 trace cones
// against a brute-force ray-traced count.
#include <gtest/gtest.h>

#include <glm/glm.hpp>

#include <cmath>
#include <vector>

#include "core/cascades/cascade_config.h"
#include "shaders/shared/sh_visibility_cpp.h"

namespace cs {
namespace {

using shv::VisibilityCap;

constexpr double kPi = 3.14159265358979323846;

// N points evenly over the unit sphere (Fibonacci lattice): each stands for 4 pi / N sr. A
// deterministic quadrature whose error on a cap's indicator falls as ~ 1 / sqrt(N) of the cap's
// rim length, far below the tolerances here for N = 400 000.
std::vector<glm::vec3> fibonacci_sphere(int n) {
    std::vector<glm::vec3> out;
    out.reserve(size_t(n));
    const double golden = kPi * (3.0 - std::sqrt(5.0));
    for (int i = 0; i < n; ++i) {
        const double z = 1.0 - (i + 0.5) * 2.0 / n;
        const double r = std::sqrt(1.0 - z * z);
        const double phi = golden * i;
        out.push_back(glm::vec3(float(r * std::cos(phi)), float(r * std::sin(phi)), float(z)));
    }
    return out;
}

const std::vector<glm::vec3>& sphere() {
    static const std::vector<glm::vec3> points = fibonacci_sphere(400000);
    return points;
}

glm::vec3 direction_at(double polar_deg, double azimuth_deg) {
    const double t = polar_deg * kPi / 180.0, p = azimuth_deg * kPi / 180.0;
    return glm::vec3(float(std::sin(t) * std::cos(p)), float(std::cos(t)), float(std::sin(t) * std::sin(p)));
}

TEST(ShVisibility, CapProjectionMatchesNumericalProjection) {
    const double dw = 4.0 * kPi / double(sphere().size());
    for (double aperture : {15.0, 45.0, 90.0, 135.0})
        for (glm::vec3 axis : {direction_at(0, 0), direction_at(70, 30), direction_at(160, 250)}) {
            const float c = float(std::cos(aperture * kPi / 180.0));
            glm::dvec4 numeric(0.0);
            for (const glm::vec3& d : sphere())
                if (glm::dot(d, axis) >= c) numeric += glm::dvec4(shv::sh2_basis(d)) * dw;
            const glm::vec4 exact = shv::sh2_cap(axis, c);
            for (int k = 0; k < 4; ++k)
                EXPECT_NEAR(exact[k], numeric[k], 2e-3) << "aperture " << aperture << " coefficient " << k;
        }
}

// The exact formula against quadrature over a sweep of apertures and separations. Tolerance:
// 2e-3 sr absolute (the quadrature's own error is below 5e-4 sr here). The worst error is printed.
TEST(ShVisibility, CapIntersectionMatchesNumericalIntegration) {
    const double dw = 4.0 * kPi / double(sphere().size());
    double worst = 0.0;
    const glm::vec3 a_axis(0.0f, 1.0f, 0.0f);
    for (double a_deg : {5.0, 28.96, 60.0, 90.0})
        for (double b_deg : {10.0, 28.96, 75.0, 90.0})
            for (double d_deg = 0.0; d_deg <= 180.0; d_deg += 15.0) {
                const glm::vec3 b_axis = direction_at(d_deg, 40.0);
                const float ca = float(std::cos(a_deg * kPi / 180.0)), cb = float(std::cos(b_deg * kPi / 180.0));
                double numeric = 0.0;
                for (const glm::vec3& d : sphere())
                    if (glm::dot(d, a_axis) >= ca && glm::dot(d, b_axis) >= cb) numeric += dw;
                const double exact = shv::cap_intersection_solid_angle(ca, cb, glm::dot(a_axis, b_axis));
                worst = std::max(worst, std::abs(exact - numeric));
                EXPECT_NEAR(exact, numeric, 2e-3) << "caps " << a_deg << " and " << b_deg << " deg, " << d_deg << " apart";
            }
    std::printf("cap-cap intersection: worst error %.2e sr over the sweep\n", worst);
}

TEST(ShVisibility, CapSurvivesTheRoundTripThroughSh) {
    for (double aperture : {20.0, 60.0, 90.0}) {
        const glm::vec3 axis = direction_at(35, 120);
        const float c = float(std::cos(aperture * kPi / 180.0));
        const VisibilityCap cap = shv::sh2_visibility_cap(shv::sh2_cap(axis, c), glm::vec3(0, 1, 0));
        EXPECT_NEAR(cap.cos_half, c, 1e-5) << aperture;
        EXPECT_GT(glm::dot(cap.axis, axis), 0.99999f) << aperture;
    }
    // Nothing visible: a closed cap (cos 1), whatever the axis.
    EXPECT_NEAR(shv::sh2_visibility_cap(glm::vec4(0.0f), glm::vec3(0, 1, 0)).cos_half, 1.0f, 1e-6);
}

TEST(ShVisibility, AnOpenHemisphereLeavesEveryTraceConeOpen) {
    const glm::vec3 n = glm::normalize(glm::vec3(0.3f, 1.0f, -0.2f));
    const VisibilityCap open = shv::sh2_visibility_cap(shv::sh2_cap(n, 0.0f), n);
    for (const glm::vec3& axis : cascade_directions()) {
        if (glm::dot(axis, n) <= -kConeCosHalf) continue;  // wholly below the horizon: weight 0
        EXPECT_NEAR(shv::cone_visibility_from_cap(open, n, axis, kConeCosHalf), 1.0f, 1e-4);
    }
    // Half the hemisphere's solid angle, bent sideways: the cones on the open side stay more open.
    const VisibilityCap half{glm::normalize(glm::vec3(1.0f, 1.0f, 0.0f)), 0.5f};
    const glm::vec3 up(0, 1, 0);
    EXPECT_GT(shv::cone_visibility_from_cap(half, up, glm::normalize(glm::vec3(1, 1, 0)), kConeCosHalf), 0.95f);
    EXPECT_LT(shv::cone_visibility_from_cap(half, up, glm::normalize(glm::vec3(-1, 0.3f, 0)), kConeCosHalf), 0.05f);
}

bool ray_hits_sphere(glm::vec3 p, glm::vec3 d, glm::vec3 c, float r) {
    const glm::vec3 w = p - c;
    const float b = glm::dot(w, d), cc = glm::dot(w, w) - r * r;
    const float disc = b * b - cc;
    return disc >= 0.0f && -b + std::sqrt(disc) >= 0.0f;
}

// Ray (from p along unit d, t >= 0) against a capsule: its two end spheres and its cylinder.
bool ray_hits_capsule(glm::vec3 p, glm::vec3 d, glm::vec3 a, glm::vec3 b, float r) {
    if (ray_hits_sphere(p, d, a, r) || ray_hits_sphere(p, d, b, r)) return true;
    const float length = glm::length(b - a);
    const glm::vec3 v = (b - a) / length, w = p - a;
    const glm::vec3 dp = d - glm::dot(d, v) * v, wp = w - glm::dot(w, v) * v;
    const float qa = glm::dot(dp, dp), qb = 2.0f * glm::dot(wp, dp), qc = glm::dot(wp, wp) - r * r;
    const float disc = qb * qb - 4.0f * qa * qc;
    if (qa < 1e-12f || disc < 0.0f) return false;
    for (float sign : {-1.0f, 1.0f}) {
        const float t = (-qb + sign * std::sqrt(disc)) / (2.0f * qa);
        const float s = glm::dot(w + t * d, v);
        if (t >= 0.0f && s >= 0.0f && s <= length) return true;
    }
    return false;
}

// Brute force: the fraction of the cone's directions (quadrature points inside it) whose ray
// from p hits the capsule (segment a-b, radius r).
double ray_traced_capsule_occlusion(glm::vec3 p, glm::vec3 axis, float cos_cone, glm::vec3 a, glm::vec3 b, float r) {
    int inside = 0, hit = 0;
    for (const glm::vec3& d : sphere()) {
        if (glm::dot(d, axis) < cos_cone) continue;
        ++inside;
        hit += ray_hits_capsule(p, d, a, b, r);
    }
    return inside ? double(hit) / inside : 0.0;
}

// A standing capsule (1.2 m between sphere centres, 0.3 m radius) beside a point on the ground,
// at 0.6, 1.0 and 2.0 m; each of the 16 cones above the ground against the ray-traced count.
// The nearest-sphere model misses the rest of the capsule's length inside a cone, so it
// under-estimates; tolerance: 0.15 absolute per cone, 0.06 mean (measured worst is printed).
TEST(ShVisibility, CapsuleOcclusionOfAConeMatchesRayTracedCount) {
    const glm::vec3 p(0.0f, 0.0f, 0.0f);
    double worst = 0.0, sum = 0.0;
    int count = 0;
    for (float distance : {0.6f, 1.0f, 2.0f}) {
        const glm::vec3 a(distance, 0.3f, 0.0f), b(distance, 1.5f, 0.0f);
        for (const glm::vec3& axis : cascade_directions()) {
            if (axis.y <= 0.0f) continue;
            const double model = shv::capsule_cone_occlusion(p, axis, kConeCosHalf, a, b, 0.3f);
            const double traced = ray_traced_capsule_occlusion(p, axis, kConeCosHalf, a, b, 0.3f);
            worst = std::max(worst, std::abs(model - traced));
            sum += std::abs(model - traced);
            ++count;
            EXPECT_NEAR(model, traced, 0.15) << "capsule at " << distance << " m, cone (" << axis.x << ", " << axis.y
                                             << ", " << axis.z << ")";
        }
    }
    std::printf("capsule occlusion per cone: mean error %.3f, worst %.3f over %d cones\n", sum / count, worst, count);
    EXPECT_LT(sum / count, 0.06);
}

}  // namespace
}  // namespace cs
