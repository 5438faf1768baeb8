#include <gtest/gtest.h>

#include <cmath>

#include "core/cascades/cascade_config.h"

namespace cs::test {
namespace {

double legendre(int l, double x) {
    double p0 = 1.0, p1 = x;
    if (l == 0) return p0;
    for (int k = 2; k <= l; ++k) {
        const double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
    }
    return p1;
}

TEST(CascadeDirections, AreASpherical5Design) {
    const auto& d = cascade_directions();
    for (const auto& v : d) EXPECT_NEAR(glm::length(v), 1.0f, 1e-6f);
    // A point set is a t-design iff sum_{i,j} P_l(x_i . x_j) = 0 for l = 1..t (Delsarte et al.).
    for (int l = 1; l <= 5; ++l) {
        double sum = 0.0;
        for (const auto& a : d)
            for (const auto& b : d) sum += legendre(l, std::clamp(double(glm::dot(a, b)), -1.0, 1.0));
        EXPECT_NEAR(sum / (16.0 * 16.0), 0.0, 1e-6) << "degree " << l;
    }
    // And so it integrates low-degree monomials exactly: mean x^2 = 1/3, mean x^4 = 1/5, mean x^2 y^2 = 1/15.
    double x2 = 0, x4 = 0, x2y2 = 0, x3 = 0;
    for (const auto& v : d) {
        x2 += v.x * v.x;
        x4 += std::pow(v.x, 4);
        x2y2 += v.x * v.x * v.y * v.y;
        x3 += v.x * v.x * v.z;
    }
    EXPECT_NEAR(x2 / 16, 1.0 / 3.0, 1e-6);
    EXPECT_NEAR(x4 / 16, 1.0 / 5.0, 1e-6);
    EXPECT_NEAR(x2y2 / 16, 1.0 / 15.0, 1e-6);
    EXPECT_NEAR(x3 / 16, 0.0, 1e-6);
    // Not a 6-design (16 points cannot be), so the check above is not vacuous.
    double sum6 = 0.0;
    for (const auto& a : d)
        for (const auto& b : d) sum6 += legendre(6, glm::dot(a, b));
    EXPECT_GT(std::abs(sum6) / 256.0, 1e-3);
}

TEST(CascadeSchedule, CtzMatchesP5For64Frames) {
    // P5 with 6 levels: level = ctz(frame | ~31).
    std::vector<int> counts(6, 0);
    for (uint64_t f = 0; f < 64; ++f) {
        const auto levels = levels_for_frame("ctz", f, 6);
        ASSERT_EQ(levels.size(), 1u);
        int expect = 0;
        uint32_t v = uint32_t(f) | ~31u;
        while (!(v & 1u)) {
            v >>= 1;
            ++expect;
        }
        EXPECT_EQ(levels[0], expect) << "frame " << f;
        counts[levels[0]]++;
    }
    // Levels 0..5 update on 1/2, 1/4, 1/8, 1/16, 1/32, 1/32 of frames.
    EXPECT_EQ(counts, (std::vector<int>{32, 16, 8, 4, 2, 2}));
    // Spot values: frame 0 -> 5, 1 -> 0, 2 -> 1, 4 -> 2, 8 -> 3, 16 -> 4, 32 -> 5.
    EXPECT_EQ(levels_for_frame("ctz", 0, 6)[0], 5);
    EXPECT_EQ(levels_for_frame("ctz", 1, 6)[0], 0);
    EXPECT_EQ(levels_for_frame("ctz", 2, 6)[0], 1);
    EXPECT_EQ(levels_for_frame("ctz", 16, 6)[0], 4);
    EXPECT_EQ(levels_for_frame("ctz", 48, 6)[0], 4);
}

TEST(CascadeSchedule, RoundRobinAndAll) {
    for (uint64_t f = 0; f < 12; ++f) EXPECT_EQ(levels_for_frame("round-robin", f, 6), std::vector<int>{int(f % 6)});
    EXPECT_EQ(levels_for_frame("all", 3, 4), (std::vector<int>{0, 1, 2, 3}));
}

TEST(CascadeSchedule, MaxLevelsPerFrameBoundsEverySchedule) {
    // The `*_next` light scratch holds max_levels_per_frame tiles: it must cover every frame.
    for (const char* schedule : {"ctz", "round-robin", "all"})
        for (int count : {1, 2, 6})
            for (uint64_t f = 0; f < 70; ++f)
                EXPECT_LE(int(levels_for_frame(schedule, f, count).size()), max_levels_per_frame(schedule, count))
                    << schedule << " count " << count << " frame " << f;
    EXPECT_EQ(max_levels_per_frame("ctz", 6), 1);
    EXPECT_EQ(max_levels_per_frame("round-robin", 6), 1);
    EXPECT_EQ(max_levels_per_frame("all", 6), 6);
}

TEST(CascadeLevels, SizesAndSnapping) {
    CascadeConfig c;
    EXPECT_FLOAT_EQ(c.level_voxel_size(0), 0.4f);
    EXPECT_FLOAT_EQ(c.level_voxel_size(5), 12.8f);
    EXPECT_FLOAT_EQ(c.level_extent(0), 12.8f);
    // The camera sits inside the centre voxel pair; moving within a voxel does not move the level.
    EXPECT_EQ(level_min_index(c, 0, {0.1f, 0.1f, 0.1f}), glm::ivec3(-16));
    EXPECT_EQ(level_min_index(c, 0, {0.39f, 0.0f, 0.0f}), glm::ivec3(-16));
    EXPECT_EQ(level_min_index(c, 0, {0.41f, 0.0f, 0.0f}), glm::ivec3(-15, -16, -16));
    EXPECT_EQ(level_min_index(c, 1, {0.41f, 0.0f, 0.0f}), glm::ivec3(-16));
}

TEST(CascadeLevels, CentredOnTheEyeOrAheadOfIt) {
    CascadeConfig c;
    const glm::vec3 eye(1.0f, 2.0f, 3.0f);
    // The talk's placement: on the eye, whatever the view direction.
    EXPECT_EQ(cascade_centre(c, eye, {0.0f, 0.0f, -5.0f}), eye);
    // cascades.centre_ahead metres along the view direction, whatever its length.
    c.centre_ahead = 1.5f;
    const glm::vec3 ahead = cascade_centre(c, eye, {0.0f, 0.0f, -5.0f});
    EXPECT_FLOAT_EQ(ahead.x, 1.0f);
    EXPECT_FLOAT_EQ(ahead.y, 2.0f);
    EXPECT_FLOAT_EQ(ahead.z, 1.5f);
    const glm::vec3 diagonal = cascade_centre(c, eye, {3.0f, 4.0f, 0.0f});
    EXPECT_FLOAT_EQ(diagonal.x, 1.9f);
    EXPECT_FLOAT_EQ(diagonal.y, 3.2f);
    // A camera whose target is its eye has no direction: the levels stay on the eye.
    EXPECT_EQ(cascade_centre(c, eye, glm::vec3(0.0f)), eye);
}

}  // namespace
}  // namespace cs::test
