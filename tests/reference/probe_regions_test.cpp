// The courtyard probe (issue 12's enclosed space with sun and sky) and the classification of
// its image into regions (core/reference/probe_regions.h), CPU only: the scene is what the
// issue asks for, every region is there at quality's default 160 x 90, and the regions agree
// with what the path tracer itself finds (the sun wholly seen on the sunlit floor, not at all
// on the shadowed floor and the covered walls).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/reference/path_tracer.h"
#include "core/reference/probe_regions.h"
#include "core/scene/scene.h"
#include "core/scene/probe_scenes.h"

namespace cs {
namespace {

constexpr uint32_t kWidth = 160, kHeight = 90;  // conescope quality's default size

ReferenceSettings courtyard_settings(const ProbeScene& probe) {
    ReferenceSettings settings;
    settings.width = kWidth;
    settings.height = kHeight;
    settings.camera = probe.scene.camera;
    return settings;
}

TEST(ProbeCourtyard, IsTheIssuesScene) {
    auto loaded = load_scene("probe:courtyard");
    ASSERT_TRUE(loaded) << loaded.error().message;
    auto probe = make_probe_scene("probe:courtyard");
    ASSERT_TRUE(probe) << probe.error().message;
    const Scene& s = probe->scene;
    EXPECT_FALSE(probe->exact_radiance) << "the courtyard has no exact answer";
    ASSERT_EQ(probe->regions.size(), 3u);
    const std::pair<const char*, double> expected[] = {{"sunlit-floor", 0.10}, {"shadowed-floor", 0.25}, {"covered-walls", 0.25}};
    for (size_t r = 0; r < 3; ++r) {
        EXPECT_EQ(probe->regions[r].name, expected[r].first);
        EXPECT_DOUBLE_EQ(probe->regions[r].tolerance, expected[r].second);
    }
    // Sun 60 to 65 degrees high, not overhead in azimuth either; irradiance 3, sky 0.5.
    const double elevation = glm::degrees(std::asin(double(glm::normalize(s.sun.direction).y)));
    EXPECT_GE(elevation, 60.0);
    EXPECT_LE(elevation, 65.0);
    EXPECT_FLOAT_EQ(s.sun.irradiance.x, 3.0f);
    EXPECT_FLOAT_EQ(s.sky.radiance.x, 0.5f);
    for (const Material& m : s.materials) {
        EXPECT_GE(m.albedo.x, 0.7f) << m.name;
        EXPECT_LE(m.albedo.x, 0.8f) << m.name;
    }
    // Within 20 m of the origin every way: the default cascades (level 5 about 200 m) hold it.
    for (const Mesh& mesh : s.meshes)
        for (const Vertex& v : mesh.vertices)
            for (int a = 0; a < 3; ++a) EXPECT_LE(std::abs(v.position[a]), 20.0f);
}

TEST(ProbeCourtyard, EveryRegionHasPixelsAtQualitysSize) {
    auto probe = make_probe_scene("probe:courtyard");
    ASSERT_TRUE(probe);
    auto scene = ReferenceScene::build(probe->scene, 0.0);
    ASSERT_TRUE(scene) << scene.error().message;
    const ProbeRegionMask mask = classify_probe_regions(**scene, courtyard_settings(*probe), *probe);
    ASSERT_EQ(mask.pixels.size(), 3u);
    size_t total = 0;
    for (size_t r = 0; r < 3; ++r) {
        std::printf("%s: %zu pixels\n", probe->regions[r].name.c_str(), mask.pixels[r]);
        // At least 100 pixels each (of 14,400): enough that a region's mean is not a few pixels' noise.
        EXPECT_GE(mask.pixels[r], 100u) << probe->regions[r].name;
        EXPECT_EQ(size_t(std::count(mask.region.begin(), mask.region.end(), int(r))), mask.pixels[r]);
        total += mask.pixels[r];
    }
    EXPECT_LT(total, size_t(kWidth) * kHeight);
    // The margins leave pixels out: without them (one point a pixel, no neighbours, no
    // shadow-edge ring) every region is larger.
    const ProbeRegionMask loose = classify_probe_regions(**scene, courtyard_settings(*probe), *probe, {1, 0, 0.0f});
    for (size_t r = 0; r < 3; ++r) EXPECT_GT(loose.pixels[r], mask.pixels[r]) << probe->regions[r].name;
}

TEST(ProbeCourtyard, RegionsAgreeWithThePathTracersSun) {
    // Direct light only (max_bounces 0: no bounce rays, so no sky either): E_1 is the sun alone,
    // irradiance 3 * cos(zenith) on the floor where the whole disc is seen, and exactly 0 where
    // none of it is, over every sample of each pixel's footprint.
    auto probe = make_probe_scene("probe:courtyard");
    ASSERT_TRUE(probe);
    auto scene = ReferenceScene::build(probe->scene, 0.0);
    ASSERT_TRUE(scene);
    ReferenceSettings settings = courtyard_settings(*probe);
    settings.spp = 8;
    settings.max_bounces = 0;
    const ProbeRegionMask mask = classify_probe_regions(**scene, settings, *probe);
    ReferenceAccumulator acc(kWidth, kHeight);
    ReferenceRenderer(**scene, settings).render(acc);
    const ImageSnapshot sun = acc.mean(ReferenceStage::IrradianceDirect);
    const double floor_sun = 3.0 * double(glm::normalize(probe->scene.sun.direction).y);
    for (size_t p = 0; p < mask.region.size(); ++p) {
        const int r = mask.region[p];
        if (r < 0) continue;
        const float e = sun.pixels[4 * p];
        if (probe->regions[size_t(r)].surface == ProbeSurface::SunlitOpenFloor)
            // A sample's cosine is its point of the disc's (0.27 degrees in radius): within
            // tan(28 degrees) * 0.0046 = 0.25 % of the centre's, 28 degrees from the zenith.
            EXPECT_NEAR(e, floor_sun, 3e-3 * floor_sun) << "pixel " << p % kWidth << "," << p / kWidth;
        else
            EXPECT_EQ(e, 0.0f) << probe->regions[size_t(r)].name << " pixel " << p % kWidth << "," << p / kWidth;
    }
}

}  // namespace
}  // namespace cs
