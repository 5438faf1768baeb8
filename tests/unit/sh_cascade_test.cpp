// The SH cascades' projection and lookup (shaders/shared/sh_cascade.glsl, P24) against direct
// numerical integration: the L1 coefficients of the cos^2 face blend, and what a ray sees.
#include <gtest/gtest.h>

#include <cmath>

#include "shaders/shared/prelude.h"

// The shared GLSL, compiled as C++ (outside the anonymous namespace: it defines more than this
// file uses).
namespace cs::test::sh_cascade_shared {
using namespace cs::glsl;
#include "shaders/shared/sh_cascade.glsl"
}  // namespace cs::test::sh_cascade_shared

namespace cs::test {
namespace {
namespace shared = sh_cascade_shared;

using shared::ShVoxel;

glm::vec3 face_normal(int f) {
    glm::vec3 n(0.0f);
    n[f / 2] = f % 2 == 0 ? 1.0f : -1.0f;
    return n;
}

// Integrates g(w) * basis(w) over the sphere on a fine latitude-longitude grid.
template <class F>
glm::dvec4 project(F g) {
    glm::dvec4 c(0.0);
    const int n = 400;
    for (int a = 0; a < n; ++a)
        for (int b = 0; b < 2 * n; ++b) {
            const double theta = (a + 0.5) * M_PI / n, phi = (b + 0.5) * M_PI / n;
            const glm::vec3 w(std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi));
            const double dw = std::sin(theta) * (M_PI / n) * (M_PI / n);
            const glm::vec4 basis = shared::sh2_basis(w);
            c += g(w) * dw * glm::dvec4(basis);
        }
    return c;
}

TEST(ShCascade, FaceLobesAreTheProjectionOfTheSquaredCosineBlend) {
    for (int f = 0; f < 6; ++f) {
        const glm::vec3 n = face_normal(f);
        const glm::dvec4 want = project([&](glm::vec3 w) { return std::pow(std::max(0.0f, glm::dot(w, n)), 2.0f); });
        const glm::vec4 got = shared::sh_cascade_face_lobe(f);
        for (int q = 0; q < 4; ++q) EXPECT_NEAR(got[q], want[q], 2e-4) << "face " << f << " coefficient " << q;
    }
    // The six blend weights sum to 1 for every direction: the constant's coefficient is Y0 * 4 pi.
    double c0 = 0.0;
    for (int f = 0; f < 6; ++f) c0 += shared::sh_cascade_face_lobe(f).x;
    EXPECT_NEAR(c0, shared::SH_Y0 * 4.0 * M_PI, 1e-5);
}

ShVoxel voxel_of(const glm::vec4 faces[6]) {
    ShVoxel s{glm::vec4(0.0f), glm::vec4(0.0f), glm::vec4(0.0f), glm::vec4(0.0f)};
    for (int f = 0; f < 6; ++f) {
        const glm::vec4 lobe = shared::sh_cascade_face_lobe(f);
        s.c0 += lobe.x * faces[f], s.c1 += lobe.y * faces[f], s.c2 += lobe.z * faces[f], s.c3 += lobe.w * faces[f];
    }
    return s;
}

TEST(ShCascade, ARaySeesTheShownFaceRadianceAndNothingFromBehind) {
    // A floor voxel: only +Y shows, half covered, radiance (2, 1, 0.5) premultiplied.
    glm::vec4 faces[6] = {};
    faces[2] = glm::vec4(glm::vec3(2.0f, 1.0f, 0.5f) * 0.5f, 0.5f);
    const ShVoxel s = voxel_of(faces);
    for (float down : {1.0f, 0.7f, 0.3f}) {  // rays coming down onto it, steep to grazing
        const glm::vec3 ray = glm::normalize(glm::vec3(std::sqrt(1.0f - down * down), -down, 0.0f));
        const glm::vec4 seen = shared::sh_cascade_seen(s, ray);
        EXPECT_NEAR(seen.x, 2.0f, 1e-4) << "ray y " << ray.y;
        EXPECT_NEAR(seen.y, 1.0f, 1e-4);
        EXPECT_NEAR(seen.z, 0.5f, 1e-4);
    }
    // A ray leaving it upwards at 30 degrees (a reflection off it) or coming from below: nothing.
    EXPECT_EQ(shared::sh_cascade_seen(s, glm::normalize(glm::vec3(0.87f, 0.5f, 0.0f))).w, 0.0f);
    EXPECT_EQ(shared::sh_cascade_seen(s, glm::vec3(0.0f, 1.0f, 0.0f)).w, 0.0f);
    // An empty voxel shows nothing.
    glm::vec4 none[6] = {};
    EXPECT_EQ(shared::sh_cascade_seen(voxel_of(none), glm::vec3(0.0f, -1.0f, 0.0f)).w, 0.0f);
    // A thin wall lit alike on both sides (opposite faces, whose coverage bands cancel): seen
    // from either side. (Lit unlike, two opposite lobes are more than two bands hold: the
    // brighter side reads brighter than it is and the darker black; docs/pipeline-decisions.md.)
    glm::vec4 wall[6] = {};
    wall[0] = glm::vec4(2.0f, 2.0f, 2.0f, 1.0f);
    wall[1] = glm::vec4(2.0f, 2.0f, 2.0f, 1.0f);
    EXPECT_NEAR(shared::sh_cascade_seen(voxel_of(wall), glm::vec3(1.0f, 0.0f, 0.0f)).x, 2.0f, 1e-4);
    EXPECT_NEAR(shared::sh_cascade_seen(voxel_of(wall), glm::vec3(-1.0f, 0.0f, 0.0f)).x, 2.0f, 1e-4);
}

}  // namespace
}  // namespace cs::test
