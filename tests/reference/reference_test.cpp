// The reference path tracer against what is known exactly (CPU only, no GPU): the probe
// scenes' floors, the white furnace, a sealed room; and its determinism and progressive passes.
//
// Each exact case estimates the radiance through the image centre (the camera's target) from
// N independent paths of a 1001 x 1001 image (a pixel footprint of 0.06 degrees, so the
// radiance varies by under 1e-5 across it) and asserts |mean - exact| <= 4 standard errors
// + 1e-4 relative (a 4-sigma bound: a correct tracer fails it about once in 16,000 runs;
// the relative term covers float rounding).
#include <gtest/gtest.h>

#include <cmath>

#include "core/reference/path_tracer.h"
#include "core/reference/image_error.h"
#include "core/scene/probe_scenes.h"

namespace cs {
namespace {

struct Estimate {
    double mean = 0, standard_error = 0;
};

// The centre pixel's final radiance (mean of rgb) from `paths` paths.
Estimate centre_radiance(const std::string& probe_name, uint32_t paths, int max_bounces = 32,
                         ReferenceStage stage = ReferenceStage::Final) {
    auto probe = make_probe_scene(probe_name);
    EXPECT_TRUE(probe) << (probe ? "" : probe.error().message);
    auto scene = ReferenceScene::build(probe->scene, 0.0);
    EXPECT_TRUE(scene) << (scene ? "" : scene.error().message);
    ReferenceSettings settings;
    settings.width = settings.height = 1001;
    settings.max_bounces = max_bounces;
    settings.camera = probe->scene.camera;
    ReferenceRenderer renderer(**scene, settings);
    std::vector<float> estimate(kReferenceStageCount * 3);
    ReferenceRenderer::RayCounts counts;
    double sum = 0, sum_sq = 0;
    for (uint32_t i = 0; i < paths; ++i) {
        EXPECT_TRUE(renderer.trace_sample(500, 500, i, estimate.data(), counts)) << "the centre ray must hit the floor";
        const float* v = &estimate[size_t(stage) * 3];
        const double x = (double(v[0]) + v[1] + v[2]) / 3.0;
        sum += x;
        sum_sq += x * x;
    }
    Estimate e;
    e.mean = sum / paths;
    e.standard_error = std::sqrt(std::max(0.0, sum_sq / paths - e.mean * e.mean) / (paths - 1));
    return e;
}

void expect_exact(const std::string& probe_name, uint32_t paths) {
    const double exact = *make_probe_scene(probe_name)->exact_radiance;
    const Estimate e = centre_radiance(probe_name, paths);
    const double bound = 4.0 * e.standard_error + 1e-4 * exact;
    EXPECT_NEAR(e.mean, exact, bound) << probe_name << ": " << paths << " paths, standard error " << e.standard_error;
    std::printf("%s: exact %.6f, reference %.6f +- %.6f (%u paths)\n", probe_name.c_str(), exact, e.mean,
                e.standard_error, paths);
}

TEST(ReferenceExact, SunStraightAboveAWhiteFloor) { expect_exact("probe:sun", 2000); }
TEST(ReferenceExact, UniformSkyOverAWhiteFloor) { expect_exact("probe:sky", 4000); }
TEST(ReferenceExact, EmissiveSquareAboveAWhiteFloor) { expect_exact("probe:area-light", 20000); }
TEST(ReferenceExact, PointLightAboveAWhiteFloor) { expect_exact("probe:point-light", 2000); }
TEST(ReferenceExact, WhiteFurnace) { expect_exact("probe:furnace", 40000); }

TEST(ReferenceExact, AreaLightProbeFormFactorIsTheClosedForm) {
    // 4 corner rectangles X = Y = 0.25 (Howell B-3); the table gives 0.735.
    EXPECT_NEAR(area_light_probe_exact_radiance(), 0.7348, 5e-4);
}

TEST(ReferenceExact, FurnaceStagesSumTheGeometricSeries) {
    // Direct light only: 1 + 0.5 / pi * pi * 1 = 1.5; one bounce adds 0.25, two 0.125.
    const Estimate direct = centre_radiance("probe:furnace", 20000, 32, ReferenceStage::Direct);
    EXPECT_NEAR(direct.mean, 1.5, 4 * direct.standard_error + 1e-4);
    const Estimate one = centre_radiance("probe:furnace", 20000, 32, ReferenceStage::OneBounce);
    EXPECT_NEAR(one.mean, 1.75, 4 * one.standard_error + 1e-4);
    const Estimate two = centre_radiance("probe:furnace", 20000, 32, ReferenceStage::TwoBounce);
    EXPECT_NEAR(two.mean, 1.875, 4 * two.standard_error + 1e-4);
    // --max-bounces 0 is the direct stage.
    const Estimate capped = centre_radiance("probe:furnace", 20000, 0);
    EXPECT_NEAR(capped.mean, 1.5, 4 * capped.standard_error + 1e-4);
}

ReferenceAccumulator render_small(const std::string& scene_name, uint32_t spp, uint64_t seed, unsigned threads,
                                  std::vector<uint32_t>* passes = nullptr) {
    auto probe = make_probe_scene(scene_name);
    auto scene = ReferenceScene::build(probe->scene, 0.0);
    ReferenceSettings settings;
    settings.width = 40;
    settings.height = 24;
    settings.spp = spp;
    settings.seed = seed;
    settings.threads = threads;
    settings.camera = probe->scene.camera;
    ReferenceAccumulator acc(settings.width, settings.height);
    ReferenceRenderer(**scene, settings).render(acc, [&](const ReferenceAccumulator& a, const ReferenceStats& s) {
        EXPECT_EQ(a.samples(), s.spp);
        if (passes) passes->push_back(s.spp);
    });
    return acc;
}

TEST(ReferenceRender, SealedRoomIsBlackInside) {
    const ReferenceAccumulator acc = render_small("probe:sealed-box-1", 16, 1, 0);
    for (const auto& info : reference_stages()) {
        const ImageSnapshot img = acc.mean(info.stage);
        double max = 0, coverage = 0;
        for (size_t p = 0; p < size_t(img.width) * img.height; ++p) {
            for (int c = 0; c < 3; ++c) max = std::max(max, double(img.pixels[4 * p + c]));
            coverage += img.pixels[4 * p + 3];
        }
        EXPECT_EQ(max, 0.0) << info.name << ": light inside a sealed room";
        EXPECT_EQ(coverage, double(img.width) * img.height) << "every camera ray inside the room hits a wall";
    }
}

TEST(ReferenceRender, SameSeedSameBitsWhateverTheThreads) {
    const ReferenceAccumulator a = render_small("probe:area-light", 8, 7, 1);
    const ReferenceAccumulator b = render_small("probe:area-light", 8, 7, 2);
    const ReferenceAccumulator c = render_small("probe:area-light", 8, 8, 2);
    EXPECT_EQ(a.mean(ReferenceStage::Final).pixels, b.mean(ReferenceStage::Final).pixels);
    EXPECT_NE(a.mean(ReferenceStage::Final).pixels, c.mean(ReferenceStage::Final).pixels);
}

TEST(ReferenceRender, ProgressivePassesDoubleTheSamples) {
    std::vector<uint32_t> passes;
    render_small("probe:sun", 12, 1, 0, &passes);
    EXPECT_EQ(passes, (std::vector<uint32_t>{1, 2, 4, 8, 12}));
}

TEST(ReferenceRender, StandardErrorShrinksWithSamples) {
    auto rms = [](const ImageSnapshot& se) {
        double s = 0;
        for (size_t p = 0; p < size_t(se.width) * se.height; ++p) s += double(se.pixels[4 * p]) * se.pixels[4 * p];
        return std::sqrt(s / (double(se.width) * se.height));
    };
    const double se16 = rms(render_small("probe:area-light", 16, 1, 0).standard_error(ReferenceStage::Final));
    const double se64 = rms(render_small("probe:area-light", 64, 1, 0).standard_error(ReferenceStage::Final));
    EXPECT_GT(se16, 0.0);
    EXPECT_NEAR(se64 / se16, 0.5, 0.1) << "standard error goes as 1 / sqrt(n)";
}

TEST(ImageError, ComparisonFigures) {
    ImageSnapshot ref, test, se;
    for (ImageSnapshot* img : {&ref, &test, &se}) {
        img->width = 2;
        img->height = 1;
        img->channels = 4;
        img->pixels.assign(8, 0.0f);
    }
    for (int c = 0; c < 3; ++c) {
        ref.pixels[c] = 1.0f;
        ref.pixels[4 + c] = 2.0f;
        test.pixels[c] = 0.5f;  // half as bright everywhere
        test.pixels[4 + c] = 1.0f;
        se.pixels[c] = se.pixels[4 + c] = 0.1f;
    }
    const ImageComparison c = compare_to_reference(test, ref, se, {});
    EXPECT_EQ(c.pixels, 2u);
    EXPECT_NEAR(c.mean_ratio, 0.5, 1e-9);
    EXPECT_NEAR(c.relative_rmse, 0.5, 1e-9);
    EXPECT_NEAR(c.exposure_scale, 2.0, 1e-9);
    EXPECT_NEAR(c.matched_relative_rmse, 0.0, 1e-9);
    EXPECT_NEAR(c.noise_floor, std::sqrt(0.06 / 15.0), 1e-9);
    const ImageComparison masked = compare_to_reference(test, ref, se, {0, 1});
    EXPECT_EQ(masked.pixels, 1u);
    const ImageSnapshot e = signed_relative_error(test, ref, {});
    EXPECT_NEAR(e.pixels[0], -0.5, 1e-6);
}

TEST(ImageError, CoverageMaskLeavesOutPartlyCoveredPixels) {
    ImageSnapshot ref;
    ref.width = 3;
    ref.height = 1;
    ref.channels = 4;
    ref.pixels = {0, 0, 0, 0.0f, 0, 0, 0, 0.5f, 0, 0, 0, 1.0f};  // sky, an edge, geometry
    EXPECT_EQ(coverage_mask(ref, false), (std::vector<uint8_t>{1, 0, 1}));
    EXPECT_EQ(coverage_mask(ref, true), (std::vector<uint8_t>{0, 0, 1}));
}

TEST(ProbeScenes, EveryNameBuildsAndValidates) {
    for (const auto& name : probe_scene_names()) {
        auto probe = make_probe_scene(name);
        ASSERT_TRUE(probe) << name << ": " << probe.error().message;
        EXPECT_EQ(probe->scene.name, name);
        auto loaded = load_scene(name);
        ASSERT_TRUE(loaded) << name;
    }
}

TEST(ProbeScenes, BadNamesAreRefusedWithTheKnownOnes) {
    for (const char* bad : {"probe:nope", "probe:sealed-box-0", "probe:sealed-box-x", "probe:sealed-box-", "probe:sealed-box-99"}) {
        auto probe = load_scene(bad);
        ASSERT_FALSE(probe) << bad;
        EXPECT_NE(probe.error().message.find(bad), std::string::npos) << probe.error().message;
    }
    EXPECT_NE(load_scene("probe:nope").error().message.find("probe:area-light"), std::string::npos);
}

}  // namespace
}  // namespace cs
