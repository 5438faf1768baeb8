// The distance-field view's data without rendering (no X server), on a hand-made snapshot of the
// texture "distance" whose distances are exact: level 1 has one geometry seed and one light seed,
// every voxel holding its Euclidean distance (voxels, centre to centre) to each; level 0 has no
// seed (2R everywhere, as the pass writes).
#include <gtest/gtest.h>

#include <vtkDataArray.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include <cmath>
#include <limits>

#include "views/distance_field_view.h"

namespace cs::test {
namespace {

constexpr int kR = 16;
const glm::ivec3 kGeometrySeed(5, 7, 8), kLightSeed(12, 3, 4);

CascadeVolume make_distances() {
    CascadeVolume v;
    v.texture = "distance";
    v.resolution = kR;
    v.slots = 1;
    v.levels = {{glm::vec3(0.0f), 0.1f, true}, {glm::vec3(-0.8f), 0.2f, true}};
    VolumeSnapshot& s = v.volume;
    s.name = "distance";
    s.width = kR;
    s.height = 2 * kR;
    s.depth = kR;
    s.channels = 4;
    s.texels.assign(size_t(s.width) * s.height * s.depth * s.channels, 0.0f);
    for (int l = 0; l < 2; ++l)
        for (int k = 0; k < kR; ++k)
            for (int j = 0; j < kR; ++j)
                for (int i = 0; i < kR; ++i) {
                    const glm::vec3 p(i, j, k);
                    const size_t t = ((size_t(k) * s.height + size_t(l * kR + j)) * s.width + size_t(i)) * 4;
                    s.texels[t + 0] = l == 0 ? 2.0f * kR : glm::length(p - glm::vec3(kGeometrySeed));
                    s.texels[t + 1] = l == 0 ? 2.0f * kR : glm::length(p - glm::vec3(kLightSeed));
                }
    return v;
}

glm::vec3 centre_of(const CascadeVolume& v, int level, const glm::ivec3& voxel) {
    return v.levels[size_t(level)].min + (glm::vec3(voxel) + 0.5f) * v.levels[size_t(level)].voxel;
}

// The isosurface at d (linear along each voxel edge) lies d voxels from the seed: the chord of a
// distance function of curvature 1/d across one voxel errs by at most about 1/(8d) voxel (0.0625
// at d = 2); tolerance 0.1 voxel, which a half-voxel slip of the image's origin (points at
// corners, not centres) would break. Measured: worst 0.029 voxel.
TEST(DistanceFieldView, IsosurfaceLiesAtItsDistanceFromTheSeed) {
    const CascadeVolume v = make_distances();
    const glm::vec3 seed = centre_of(v, 1, kGeometrySeed);
    for (float d : {2.0f, 3.5f, 5.0f}) {
        vtkSmartPointer<vtkPolyData> iso = make_distance_isosurface(v, 1, DistanceField::Geometry, d);
        ASSERT_GT(iso->GetNumberOfPoints(), 50) << d;
        double worst = 0.0;
        for (vtkIdType p = 0; p < iso->GetNumberOfPoints(); ++p) {
            double x[3];
            iso->GetPoint(p, x);
            const double r = glm::length(glm::vec3(x[0], x[1], x[2]) - seed) / v.levels[1].voxel;
            worst = std::max(worst, std::abs(r - d));
        }
        EXPECT_LT(worst, 0.1) << "iso " << d;
        std::printf("iso %.1f voxels: %lld points, worst %.3f voxel off\n", double(d), (long long)iso->GetNumberOfPoints(), worst);
    }
    // The light field's surface is round its own seed.
    vtkSmartPointer<vtkPolyData> lights = make_distance_isosurface(v, 1, DistanceField::Lights, 3.0f);
    ASSERT_GT(lights->GetNumberOfPoints(), 0);
    double x[3];
    lights->GetPoint(0, x);
    EXPECT_NEAR(glm::length(glm::vec3(x[0], x[1], x[2]) - centre_of(v, 1, kLightSeed)) / 0.2f, 3.0f, 0.1f);
    // A level without a seed (2R everywhere) has no surface below 2R.
    EXPECT_EQ(make_distance_isosurface(v, 0, DistanceField::Geometry, 3.0f)->GetNumberOfPoints(), 0);
}

TEST(DistanceFieldView, SliceHoldsTheTexturesValuesAtVoxelCentres) {
    const CascadeVolume v = make_distances();
    for (int axis = 0; axis < 3; ++axis) {
        const int index = 7;
        vtkSmartPointer<vtkPolyData> slice = make_distance_slice(v, 1, DistanceField::Geometry, axis, index);
        ASSERT_EQ(slice->GetNumberOfPoints(), kR * kR);
        EXPECT_EQ(slice->GetNumberOfPolys(), (kR - 1) * (kR - 1));
        vtkDataArray* d = slice->GetPointData()->GetScalars();
        ASSERT_NE(d, nullptr);
        for (vtkIdType p = 0; p < slice->GetNumberOfPoints(); ++p) {
            double x[3];
            slice->GetPoint(p, x);
            // The voxel whose centre the point is.
            const glm::vec3 c = (glm::vec3(x[0], x[1], x[2]) - v.levels[1].min) / v.levels[1].voxel - 0.5f;
            const glm::ivec3 voxel = glm::ivec3(glm::round(c));
            ASSERT_LT(glm::length(c - glm::vec3(voxel)), 1e-3f);
            ASSERT_EQ(voxel[axis], index);
            EXPECT_EQ(float(d->GetTuple1(p)), v.volume.at(uint32_t(voxel.x), uint32_t(kR + voxel.y), uint32_t(voxel.z), 0));
        }
    }
}

// Every third voxel of the slice from the second: 1, 4, 7, 10, 13 on each axis, 25 arrows, none on
// the seed (where central differences cancel).
TEST(DistanceFieldView, GradientGlyphsAreSubsampledAndPointAwayFromTheSeed) {
    const CascadeVolume v = make_distances();
    int drawn = 0;
    vtkSmartPointer<vtkPolyData> glyphs = make_gradient_glyphs(v, 1, DistanceField::Geometry, 1, kGeometrySeed.y, 3, &drawn);
    EXPECT_EQ(drawn, 25);
    EXPECT_GT(glyphs->GetNumberOfPoints(), 25);
    // Stride 1 draws every voxel of the slice but the seed's.
    make_gradient_glyphs(v, 1, DistanceField::Geometry, 1, kGeometrySeed.y, 1, &drawn);
    EXPECT_EQ(drawn, kR * kR - 1);
    // Each points away from the seed: along (p - seed) within 5 degrees at 2 voxels or more from it
    // (central differences of an exact distance field; nearer, the one-voxel stencil bends it).
    const glm::vec3 seed = centre_of(v, 1, kGeometrySeed);
    int checked = 0;
    for (const GradientSample& s : gradient_samples(v, 1, DistanceField::Geometry, 1, kGeometrySeed.y, 3)) {
        const glm::vec3 away = s.position - seed;
        if (glm::length(away) < 2.0f * v.levels[1].voxel) continue;
        EXPECT_GT(glm::dot(s.direction, glm::normalize(away)), std::cos(glm::radians(5.0f)));
        ++checked;
    }
    EXPECT_GE(checked, 20);
    // A level without a seed is flat: no arrows.
    make_gradient_glyphs(v, 0, DistanceField::Geometry, 1, 7, 3, &drawn);
    EXPECT_EQ(drawn, 0);
}

TEST(DistanceFieldView, PickReadsBothFieldsAtTheVoxel) {
    const CascadeVolume v = make_distances();
    const glm::vec3 inside = centre_of(v, 1, kGeometrySeed) + glm::vec3(0.09f, -0.09f, 0.05f);  // within its 0.2 m voxel
    auto pick = distance_pick_at(v, 1, inside);
    ASSERT_TRUE(pick.has_value());
    EXPECT_EQ(pick->voxel, kGeometrySeed);
    EXPECT_EQ(pick->level, 1);
    EXPECT_FLOAT_EQ(pick->geometry, 0.0f);
    EXPECT_FLOAT_EQ(pick->lights, glm::length(glm::vec3(kGeometrySeed - kLightSeed)));
    EXPECT_LT(glm::length(pick->centre - centre_of(v, 1, kGeometrySeed)), 1e-5f);
    EXPECT_FALSE(distance_pick_at(v, 1, glm::vec3(10.0f)).has_value());
    EXPECT_FALSE(distance_pick_at(v, 5, inside).has_value());  // no such level
}

// The march's spheres: one per step of the action asked for, centred on the step's point with
// the distance it read as radius (the glyphs' bounds are the spheres', within the tessellation's
// inset: latitudes every 20 degrees, so the equator's nearest ring is at sin 80 = 0.985 of the
// radius; tolerance 2 %), at least `min_radius`; the path runs origin, then each step.
TEST(DistanceFieldView, MarchSpheresSitAtTheStepsSizedByTheDistanceRead) {
    MarchTrace m;
    m.origin = glm::vec3(0.0f, 0.1f, 0.0f);
    m.direction = glm::vec3(0.0f, 1.0f, 0.0f);
    const float distances[] = {0.3f, 0.5f, 0.2f, 0.0f};
    float t = 0.0f;
    for (int i = 0; i < 4; ++i) {
        MarchStep st;
        st.t = t;
        st.point = m.origin + m.direction * t;
        st.distance_m = distances[i];
        st.action = i == 3 ? MarchStepAction::Cover : MarchStepAction::Advance;
        m.steps.push_back(st);
        t += std::max(distances[i], 0.05f);
    }
    int drawn = 0;
    vtkSmartPointer<vtkPolyData> advance = make_march_spheres(m, MarchStepAction::Advance, 0.01f, &drawn);
    EXPECT_EQ(drawn, 3);
    double b[6];
    advance->GetBounds(b);
    // The largest sphere (0.5 m, at y 0.4) sets the x extent; y runs from the first's bottom to the third's top.
    EXPECT_NEAR(b[1], 0.5, 0.5 * 0.02 + 1e-4);
    EXPECT_NEAR(b[0], -0.5, 0.5 * 0.02 + 1e-4);
    EXPECT_NEAR(b[2], 0.1 - 0.3, 0.3 * 0.02);
    EXPECT_NEAR(b[3], 0.1 + 0.3 + 0.5 + 0.2, 0.2 * 0.02);
    vtkSmartPointer<vtkPolyData> cover = make_march_spheres(m, MarchStepAction::Cover, 0.01f, &drawn);
    EXPECT_EQ(drawn, 1);
    cover->GetBounds(b);
    EXPECT_NEAR(b[5] - b[4], 2 * 0.01, 1e-6) << "a step on a surface draws the least radius (its poles lie on z)";
    make_march_spheres(m, MarchStepAction::Pass, 0.01f, &drawn);
    EXPECT_EQ(drawn, 0);
    vtkSmartPointer<vtkPolyData> path = make_march_path(m);
    ASSERT_EQ(path->GetNumberOfPoints(), 5);
    EXPECT_EQ(path->GetNumberOfLines(), 1);
    double p[3];
    path->GetPoint(4, p);
    EXPECT_NEAR(p[1], m.steps.back().point.y, 1e-6);
}

}  // namespace
}  // namespace cs::test
