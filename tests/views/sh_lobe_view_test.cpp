// The SH lobe view's data without rendering (no X server): the lobe surface against the analytic
// 2-band SH of a cap, the 16 cones' colours against their visibilities, the visibility cone
// against the shipped conversion, the object grid's subsample; and the CPU re-evaluation of the
// cone factors (core/passes/occlusion_factors.h) on hand-made snapshots.
#include <gtest/gtest.h>

#include <vtkDataArray.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>

#include <glm/gtc/matrix_transform.hpp>

#include "core/cascades/cascade_config.h"
#include "core/passes/occlusion_factors.h"
#include "shaders/shared/sh_visibility_cpp.h"
#include "views/sh_lobe_view.h"

namespace cs::test {
namespace {

constexpr float kPi = 3.14159265f;

// A cap of cosine c along unit axis a, projected on the 2-band basis (Y00, Y1-1, Y10, Y11):
// zonal coefficients 2 pi Y0 (1 - c) and pi Y1 (1 - c^2), written out here rather than taken
// from sh2_cap, so the test does not check the helper with itself. Evaluated at d it is
// (1 - c) / 2 + 3/4 (1 - c^2) dot(a, d).
glm::vec4 cap_sh(const glm::vec3& a, float c) {
    const float y0 = 0.5f / std::sqrt(kPi), y1 = std::sqrt(3.0f / (4.0f * kPi));
    const float z0 = 2.0f * kPi * y0 * (1.0f - c), z1 = kPi * y1 * (1.0f - c * c);
    return {z0, z1 * a.y, z1 * a.z, z1 * a.x};
}
float cap_sh_at(const glm::vec3& a, float c, const glm::vec3& d) {
    return 0.5f * (1.0f - c) + 0.75f * (1.0f - c * c) * glm::dot(a, d);
}

// The lobe's vertex whose direction is nearest `want`, its radius from the centre and direction.
void nearest_vertex(vtkPolyData* lobe, const glm::vec3& centre, const glm::vec3& want, float scale, float& radius,
                    glm::vec3& direction) {
    vtkDataArray* dirs = lobe->GetPointData()->GetArray("direction");
    ASSERT_NE(dirs, nullptr);
    float best = -2.0f;
    for (vtkIdType i = 0; i < lobe->GetNumberOfPoints(); ++i) {
        double d[3], p[3];
        dirs->GetTuple(i, d);
        const glm::vec3 dv{float(d[0]), float(d[1]), float(d[2])};
        if (glm::dot(dv, want) > best) {
            best = glm::dot(dv, want);
            lobe->GetPoint(i, p);
            radius = glm::length(glm::vec3{float(p[0]), float(p[1]), float(p[2])} - centre) / scale;
            direction = dv;
        }
    }
}

// r(d) = max(0, SH(d)) within 1e-4 at the cap's axis, across it, obliquely and opposite it (where
// the SH is negative and the radius 0), for a hemisphere and a 60-degree cap off every axis, at
// a centre off the origin and a scale of 2.
TEST(ShLobeView, LobeRadiusIsClampedShOfACap) {
    const glm::vec3 centre(1.0f, -2.0f, 0.5f);
    const float scale = 2.0f;
    const glm::vec3 axes[] = {glm::vec3(0, 1, 0), glm::normalize(glm::vec3(0.3f, 0.8f, -0.5f))};
    const float cosines[] = {0.0f, 0.5f};
    for (const glm::vec3& a : axes)
        for (float c : cosines) {
            vtkSmartPointer<vtkPolyData> lobe = make_sh_lobe(cap_sh(a, c), centre, scale, 48, 36);
            glm::vec3 t1, t2;
            tangent_frame(a, t1, t2);
            int negative = 0;
            for (const glm::vec3& want : {a, t1, glm::normalize(a + t2), -a, glm::normalize(-a + 0.3f * t1)}) {
                float radius = 0.0f;
                glm::vec3 d;
                nearest_vertex(lobe, centre, want, scale, radius, d);
                const float expected = std::max(0.0f, cap_sh_at(a, c, d));
                EXPECT_NEAR(radius, expected, 1e-4f) << "cap cos " << c << " at direction (" << d.x << "," << d.y << "," << d.z << ")";
                negative += cap_sh_at(a, c, d) < 0.0f ? 1 : 0;
            }
            // The hemisphere's SH dips below 0 opposite its axis (-0.25): the clamp is exercised.
            if (c == 0.0f) {
                EXPECT_GE(negative, 1);
            }
        }
    // The hemisphere's peak along its axis: 1/2 + 3/4.
    float radius = 0.0f;
    glm::vec3 d;
    nearest_vertex(make_sh_lobe(cap_sh({0, 0, 1}, 0.0f), {}, 1.0f), {}, {0, 0, 1}, 1.0f, radius, d);
    EXPECT_NEAR(radius, 1.25f, 1e-4f);
}

// A pixel on a floor (normal +y) with hand-set array values and SH.
PixelOcclusion floor_pixel(const std::array<float, 16>& array, float cap_cos) {
    PixelOcclusion p;
    p.hit = true;
    p.normal = {0, 1, 0};
    p.ssdo_sh = cap_sh(glm::normalize(glm::vec3(0.2f, 1.0f, 0.0f)), cap_cos);
    const shv::VisibilityCap cap = shv::sh2_visibility_cap(p.ssdo_sh, p.normal);
    p.cap_axis = cap.axis;
    p.cap_cos_half = cap.cos_half;
    p.array_applied = true;
    p.settings.ssdo = true;
    const auto& dirs = cascade_directions();
    std::copy(dirs.begin(), dirs.end(), p.directions.begin());
    p.cos_cone = kConeCosHalf;
    for (size_t i = 0; i < 16; ++i) p.cones[i].array = array[i];
    return p;
}

// The 16 cones are drawn at cascade_directions() and each is coloured by its own visibility in
// the array (viridis), exactly; the visibility cone has the shipped conversion's aperture.
TEST(ShLobeView, ConesAreColouredByTheirArrayVisibility) {
    std::array<float, 16> array;
    for (size_t i = 0; i < 16; ++i) array[i] = float(i) / 15.0f;
    ShLobeView view;
    view.set_pixel(floor_pixel(array, 0.3f));
    ASSERT_EQ(view.cones().size(), 16u);
    int compared = 0;
    for (const ShLobeView::LobeCone& c : view.cones()) {
        const glm::vec3 want = cascade_directions()[size_t(c.direction)];
        EXPECT_NEAR(glm::length(c.axis - want), 0.0f, 1e-6f);
        EXPECT_FLOAT_EQ(c.visibility, array[size_t(c.direction)]);
        if (glm::dot(want, glm::vec3(0, 1, 0)) <= -kConeCosHalf) continue;  // below the horizon: drawn grey
        const std::array<double, 3> rgb = ramp_colour(kViridis, array[size_t(c.direction)]);
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(c.rgb[size_t(k)], rgb[size_t(k)], 1e-9) << "cone " << c.direction;
        ++compared;
    }
    EXPECT_GE(compared, 12);
    // The colours tell a closed cone from an open one.
    const std::array<double, 3> closed = ramp_colour(kViridis, 0.0), open = ramp_colour(kViridis, 1.0);
    EXPECT_GT(std::abs(closed[1] - open[1]) + std::abs(closed[2] - open[2]), 0.5);
    // The SH of a cap of cosine 0.3 (0.7 of a hemisphere) converts to a cap of that solid angle.
    EXPECT_NEAR(view.cap_half_angle(), std::acos(shv::sh2_visibility_cap(view.pixel().ssdo_sh, {0, 1, 0}).cos_half), 1e-6f);
    EXPECT_NEAR(std::cos(view.cap_half_angle()), 0.3f, 1e-3f);
}

// The object mode draws every stride-th texel: 16 texels at stride 3 are 1, 4, 7, 10, 13 (5 per
// axis, 125); an open texel's lobe is a sphere of 0.3 of the gap, an interior texel's (V = 0)
// nothing.
TEST(ShLobeView, GridLobesSubsampleTheBake) {
    DynamicVisibilityGrid grid;
    grid.mesh_name = "box";
    grid.box = {glm::vec3(-1.6f), glm::vec3(1.6f)};  // texels 0.2 m
    grid.resolution = 16;
    const glm::vec4 open(4.0f * kPi * 0.5f / std::sqrt(kPi), 0, 0, 0);  // V = 1 everywhere: 4 pi Y0
    grid.sh.assign(16 * 16 * 16, open);
    grid.sh[(size_t(7) * 16 + 7) * 16 + 7] = glm::vec4(0.0f);  // interior texel (7, 7, 7)
    int drawn = 0;
    vtkSmartPointer<vtkPolyData> lobes = make_grid_lobes(grid, 3, &drawn);
    EXPECT_EQ(drawn, 125);
    // Around texel (1, 1, 1)'s centre every vertex is 0.3 x 3 x 0.2 m away (SH = 1).
    const glm::vec3 c = grid.texel_centre(1, 1, 1);
    int near_first = 0, at_interior = 0;
    for (vtkIdType i = 0; i < lobes->GetNumberOfPoints(); ++i) {
        double p[3];
        lobes->GetPoint(i, p);
        const glm::vec3 q{float(p[0]), float(p[1]), float(p[2])};
        if (glm::length(q - c) < 0.3f) {  // its own vertices (0.18 m); the next drawn lobe's start at 0.42 m
            EXPECT_NEAR(glm::length(q - c), 0.3f * 3.0f * 0.2f, 1e-4f);
            ++near_first;
        }
        if (glm::length(q - grid.texel_centre(7, 7, 7)) < 1e-5f) ++at_interior;
    }
    EXPECT_GT(near_first, 0);
    EXPECT_GT(at_interior, 0);  // the interior texel's lobe collapses onto its centre
}

// The factor re-evaluation: a floor pixel under a capsule standing beside it gets capsule
// factors below 1 for the cones towards the capsule and 1 away from it; with SSDO on, the SSDO
// factor is the shipped cap-cone overlap of the SH read back; the array value is read from the
// texel the pixel falls in (pixel / scale).
// Every point of an appended lobe polydata (`lobes` lobes of equal size, in order) lies at
// centre_k + d scale max(0, value) from its own lobe's centre, and its value is want(k, d); the
// worst error of each, relative to the scale and absolute.
void check_lobes(vtkPolyData* poly, int lobes, const std::function<glm::vec3(int)>& centre, float scale,
                 const std::function<float(int, const glm::vec3&)>& want, float& worst_radius, float& worst_value) {
    worst_radius = worst_value = 0.0f;
    ASSERT_GT(lobes, 0);
    vtkDataArray* dirs = poly->GetPointData()->GetArray("direction");
    vtkDataArray* values = poly->GetPointData()->GetArray("value");
    ASSERT_NE(dirs, nullptr);
    ASSERT_NE(values, nullptr);
    const vtkIdType per = poly->GetNumberOfPoints() / lobes;
    ASSERT_EQ(per * lobes, poly->GetNumberOfPoints());
    for (vtkIdType i = 0; i < poly->GetNumberOfPoints(); ++i) {
        const int k = int(i / per);
        double d[3], p[3];
        dirs->GetTuple(i, d);
        poly->GetPoint(i, p);
        const glm::vec3 dv{float(d[0]), float(d[1]), float(d[2])};
        const float v = float(values->GetTuple1(i));
        const float r = glm::length(glm::vec3{float(p[0]), float(p[1]), float(p[2])} - centre(k));
        worst_radius = std::max(worst_radius, std::abs(r - scale * std::max(v, 0.0f)) / scale);
        worst_value = std::max(worst_value, std::abs(v - want(k, dv)));
    }
}

// The particle mode: at each of the 9 vertices the lobe E(n) / E_ref, E the irradiance of the
// vertex's radiance L(d) = L + a d.y (luminance), written out: pi L + 2 pi / 3 a n.y (not through
// sh2_irradiance), E_ref = pi L the brightest isotropic irradiance; an even vertex's lobe is a
// sphere of kParticleLobeScale of the gap between vertices. Radii and values within 1e-4.
TEST(ShLobeView, ParticleLobesAreEachVertexsIrradianceRelativeToTheBrightest) {
    const float y0 = 0.5f / std::sqrt(kPi), y1 = std::sqrt(3.0f / (4.0f * kPi));
    const float L = 0.5f;
    gpu::GpuParticle particle{};
    particle.position_size = glm::vec4(1.0f, 2.0f, 3.0f, 0.5f);
    particle.albedo_opacity = glm::vec4(0.6f, 0.6f, 0.6f, 0.4f);
    std::array<gpu::GpuParticleVertexLight, PARTICLE_VERTICES> lights{};
    gpu::GpuParticleProbe probe{};
    std::array<float, PARTICLE_VERTICES> a{};
    for (int i = 0; i < PARTICLE_VERTICES; ++i) {
        a[size_t(i)] = i == 4 ? 0.3f : (i == 0 ? -0.2f : 0.0f);  // the centre brighter above, a corner below
        const glm::vec4 sh(L / y0, a[size_t(i)] / y1, 0.0f, 0.0f);  // grey: every channel the same
        probe.vertices[i].sh_r = probe.vertices[i].sh_g = probe.vertices[i].sh_b = sh;
    }
    ParticleHit hit;
    hit.index = 0;
    hit.vertex = 4;
    const glm::mat4 view = glm::lookAt(glm::vec3(1, 2, 8), glm::vec3(1, 2, 3), glm::vec3(0, 1, 0));
    const ParticlePick pick = particle_pick_from(hit, particle, view, lights.data(), probe);
    float reference = 0.0f;
    vtkSmartPointer<vtkPolyData> lobes = make_particle_lobes(pick, &reference);
    EXPECT_NEAR(reference, kPi * L, 1e-5f);
    const float scale = kParticleLobeScale * 2.0f * 0.5f / float(PARTICLE_GRID - 1);
    float worst_radius, worst_value;
    check_lobes(
        lobes, PARTICLE_VERTICES, [&](int k) { return pick.vertices[size_t(k)].position; }, scale,
        [&](int k, const glm::vec3& n) { return (kPi * L + 2.0f * kPi / 3.0f * a[size_t(k)] * n.y) / (kPi * L); },
        worst_radius, worst_value);
    std::printf("particle lobes: worst radius error %.2e of the scale, worst value error %.2e\n", worst_radius, worst_value);
    EXPECT_LT(worst_radius, 1e-4f);
    EXPECT_LT(worst_value, 1e-4f);
}

// The subsurface mode: a lobe per sample that shows light to the far side (coverage > 0; the
// second sample shows none and draws none), each lum(P(w)) / P_ref with P the recorded SH
// (premultiplied rgb) and P_ref the largest Y0 lum(c0) over the shown samples; kSubsurfaceLobeScale
// of the gap between samples (thickness / samples). Radii and values within 1e-4.
TEST(ShLobeView, SubsurfaceLobesDrawTheShownSamplesRelativeToTheBrightest) {
    const float y0 = 0.5f / std::sqrt(kPi), y1 = std::sqrt(3.0f / (4.0f * kPi));
    SubsurfaceTrace t;
    t.marched = true;
    t.origin = glm::vec3(0.0f, 1.0f, 0.0f);
    t.direction = glm::vec3(0.0f, 0.0f, -1.0f);
    t.thickness_m = 0.4f;
    const float coverage[4] = {0.5f, 0.0f, 0.25f, 0.1f};
    const float radiance[4] = {0.2f, 0.0f, 0.6f, 0.3f};  // of the shown surfaces, grey
    for (int k = 0; k < 4; ++k) {
        SubsurfaceSample sm;
        sm.t = t.thickness_m * float(k + 1) / 4.0f;
        sm.point = t.origin + t.direction * sm.t;
        sm.coverage = coverage[k];
        const float pre = radiance[k] * coverage[k];  // premultiplied, sent mostly towards +z
        sm.sh[0] = glm::vec4(glm::vec3(pre / y0), coverage[k] / y0);
        sm.sh[2] = glm::vec4(glm::vec3(0.5f * pre / y1), 0.5f * coverage[k] / y1);
        t.samples.push_back(sm);
    }
    int drawn = 0;
    vtkSmartPointer<vtkPolyData> lobes = make_subsurface_lobes(t, &drawn);
    EXPECT_EQ(drawn, 3);
    const float p_ref = 0.6f * 0.25f;  // the third sample's mean luminance, the largest
    const int shown[3] = {0, 2, 3};
    const float scale = kSubsurfaceLobeScale * t.thickness_m / 4.0f;
    float worst_radius, worst_value;
    check_lobes(
        lobes, 3, [&](int k) { return t.samples[size_t(shown[k])].point; }, scale,
        [&](int k, const glm::vec3& w) {
            const int s = shown[k];
            return radiance[s] * coverage[s] * (1.0f + 0.5f * w.z) / p_ref;
        },
        worst_radius, worst_value);
    std::printf("subsurface lobes: worst radius error %.2e of the scale, worst value error %.2e\n", worst_radius, worst_value);
    EXPECT_LT(worst_radius, 1e-4f);
    EXPECT_LT(worst_value, 1e-4f);
}

TEST(OcclusionFactors, ReEvaluatesEachFactorAtTheArrayTexel) {
    const uint32_t w = 8, h = 8;
    ImageSnapshot depth, normal, sh, layers;
    depth.width = normal.width = w;
    depth.height = normal.height = h;
    depth.channels = 1;
    normal.channels = 4;
    depth.pixels.assign(w * h, 0.5f);
    normal.pixels.assign(w * h * 4, 0.0f);
    for (size_t i = 0; i < w * h; ++i) normal.pixels[i * 4 + 1] = normal.pixels[i * 4 + 3] = 1.0f;  // +y, geometry
    sh.width = layers.width = w / 2;
    sh.height = layers.height = h / 2;
    sh.channels = 4;
    layers.channels = 16;
    const glm::vec4 stored = cap_sh(glm::normalize(glm::vec3(0.5f, 1.0f, 0.0f)), 0.4f);
    for (size_t i = 0; i < sh.width * sh.height; ++i)
        for (int k = 0; k < 4; ++k) sh.pixels.push_back(stored[k]);
    layers.pixels.assign(sh.width * sh.height * 16, 1.0f);
    layers.pixels[(size_t(1) * layers.width + 2) * 16 + 5] = 0.25f;  // texel (2, 1), cone 5

    OcclusionFrame f;
    f.depth = &depth;
    f.normal = &normal;
    f.ssdo_sh = &sh;
    f.occlusion = &layers;
    // Identity inverse view-projection: pixel (x, y) at depth 0.5 is NDC (x, y, 0.5), the world.
    f.scale = 2;
    f.settings.ssdo = true;
    f.settings.capsules = true;
    f.settings.capsule_range = 50.0f;
    const auto& dirs = cascade_directions();
    std::copy(dirs.begin(), dirs.end(), f.directions.begin());
    f.cos_cone = kConeCosHalf;
    PixelOcclusion first = pick_pixel_occlusion(f, 5, 3);
    ASSERT_TRUE(first.hit);
    EXPECT_EQ(first.texel_x, 2u);
    EXPECT_EQ(first.texel_y, 1u);
    EXPECT_EQ(first.sample_x, 5u);
    EXPECT_EQ(first.sample_y, 3u);
    EXPECT_FLOAT_EQ(first.cones[5].array, 0.25f);
    EXPECT_FLOAT_EQ(first.cones[4].array, 1.0f);
    // A capsule 1 m from the sample along +x, 2 m tall.
    const glm::vec3 p = first.position;
    f.capsules.push_back({p + glm::vec3(1.0f, 0.0f, 0.0f), p + glm::vec3(1.0f, 2.0f, 0.0f), 0.3f});
    const PixelOcclusion o = pick_pixel_occlusion(f, 5, 3);
    EXPECT_EQ(o.capsules_near, 1);
    const shv::VisibilityCap cap = shv::sh2_visibility_cap(stored, {0, 1, 0});
    // The cone best aligned with the capsule's middle is occluded; every cone facing -x is not.
    size_t towards = 0;
    for (size_t i = 1; i < 16; ++i)
        if (glm::dot(dirs[i], glm::normalize(glm::vec3(1, 1, 0))) > glm::dot(dirs[towards], glm::normalize(glm::vec3(1, 1, 0))))
            towards = i;
    EXPECT_LT(o.cones[towards].capsule, 0.95f) << "cone " << towards << " looks at the capsule";
    int away = 0;
    for (size_t i = 0; i < 16; ++i) {
        EXPECT_NEAR(o.cones[i].ssdo, shv::cone_visibility_from_cap(cap, {0, 1, 0}, dirs[i], kConeCosHalf), 1e-6f);
        EXPECT_FLOAT_EQ(o.cones[i].dynamic, 1.0f);
        // The shared sphere-nearest-the-axis occlusion (checked against ray casting in
        // tests/unit/sh_visibility_test.cpp) for the one capsule, at the sample point.
        const CapsuleAt& c = f.capsules[0];
        EXPECT_NEAR(o.cones[i].capsule, 1.0f - shv::capsule_cone_occlusion(p, dirs[i], kConeCosHalf, c.a, c.b, c.radius), 1e-6f);
        if (dirs[i].x < -0.3f) {
            EXPECT_FLOAT_EQ(o.cones[i].capsule, 1.0f) << "cone " << i << " looks away";
            ++away;
        }
    }
    EXPECT_GE(away, 1);
    // Every factor off: the array is not applied and every cone is open.
    f.settings = {};
    const PixelOcclusion off = pick_pixel_occlusion(f, 5, 3);
    EXPECT_FALSE(off.array_applied);
    for (const ConeOcclusionFactors& c : off.cones) EXPECT_FLOAT_EQ(c.product(), 1.0f);
}

// Picking a pixel picks the dynamic object it shows: of the grids that hold the sample, the one
// whose centre is nearest, even with another object's (smaller) grid centred nearer outside it;
// with no grid holding the sample, the nearest centre.
TEST(OcclusionFactors, PickedPixelPicksTheObjectWhoseGridHoldsIt) {
    ImageSnapshot depth, normal;
    depth.width = normal.width = depth.height = normal.height = 8;
    depth.channels = 1;
    normal.channels = 4;
    depth.pixels.assign(64, 0.5f);
    normal.pixels.assign(64 * 4, 0.0f);
    for (size_t i = 0; i < 64; ++i) normal.pixels[i * 4 + 1] = normal.pixels[i * 4 + 3] = 1.0f;
    OcclusionFrame f;
    f.depth = &depth;
    f.normal = &normal;
    f.scale = 1;
    const glm::vec3 p = pick_pixel_occlusion(f, 5, 3).position;  // identity view-projection
    DynamicVisibilityGrid big, small;
    big.box = {glm::vec3(-5.0f), glm::vec3(5.0f)};
    small.box = {glm::vec3(-0.5f), glm::vec3(0.5f)};
    big.resolution = small.resolution = 4;
    auto centred_at = [](glm::vec3 c) { return glm::translate(glm::mat4(1.0f), -c); };  // world -> object
    f.objects = {{&small, centred_at(p + glm::vec3(0.0f, 2.0f, 0.0f))}, {&big, centred_at(p + glm::vec3(4.0f, 0.0f, 0.0f))}};
    EXPECT_EQ(pick_pixel_occlusion(f, 5, 3).nearest_object, 1) << "the big grid holds the pixel";
    f.objects[1].world_to_object = centred_at(p + glm::vec3(6.0f, 0.0f, 0.0f));  // now it does not
    EXPECT_EQ(pick_pixel_occlusion(f, 5, 3).nearest_object, 0) << "no grid holds it: the nearest centre";
    f.objects.clear();
    EXPECT_EQ(pick_pixel_occlusion(f, 5, 3).nearest_object, -1);
}

}  // namespace
}  // namespace cs::test
