#include <gtest/gtest.h>

#include "core/graph/timing.h"

namespace cs::test {
namespace {

TEST(TimingHistory, KeepsMinMedianMaxOfTheLastSamples) {
    TimingHistory h(4);
    for (double v : {5.0, 1.0, 3.0, 2.0, 4.0}) h.add(v);  // 5.0 falls out of the ring
    const TimingStats s = h.stats();
    EXPECT_EQ(s.count, 4u);
    EXPECT_EQ(s.min, 1.0);
    EXPECT_EQ(s.max, 4.0);
    EXPECT_DOUBLE_EQ(s.median, 2.5);
    EXPECT_EQ(h.ordered(), (std::vector<double>{1.0, 3.0, 2.0, 4.0}));
}

TEST(TimingHistory, MedianOfOddAndEmpty) {
    EXPECT_EQ(median_of({}), 0.0);
    EXPECT_EQ(median_of({7.0}), 7.0);
    EXPECT_EQ(median_of({9.0, 1.0, 5.0}), 5.0);
    TimingHistory h;
    EXPECT_EQ(h.stats().count, 0u);
}

TEST(BudgetGroups, TalkNumbers) {
    EXPECT_STREQ(budget_group_name(BudgetGroup::CascadeUpdate), "cascade-update");
    EXPECT_STREQ(budget_group_name(BudgetGroup::ScreenTrace), "screen-trace");
    EXPECT_STREQ(budget_group_name(BudgetGroup::Specular), "specular");
    EXPECT_STREQ(budget_group_name(BudgetGroup::UpscaleCombine), "upscale-combine");
    EXPECT_STREQ(budget_group_name(BudgetGroup::Other), "other");
    EXPECT_EQ(budget_group_ms(BudgetGroup::CascadeUpdate), 3.0);
    EXPECT_EQ(budget_group_ms(BudgetGroup::ScreenTrace), 3.0);
    EXPECT_EQ(budget_group_ms(BudgetGroup::Specular), 3.5);
    EXPECT_EQ(budget_group_ms(BudgetGroup::UpscaleCombine), 2.5);
    // The talk's shares of the GI frame, rounded: 25 / 25 / 29 / 21 %.
    EXPECT_NEAR(budget_group_share(BudgetGroup::CascadeUpdate), 0.25, 0.005);
    EXPECT_NEAR(budget_group_share(BudgetGroup::ScreenTrace), 0.25, 0.005);
    EXPECT_NEAR(budget_group_share(BudgetGroup::Specular), 0.29, 0.005);
    EXPECT_NEAR(budget_group_share(BudgetGroup::UpscaleCombine), 0.21, 0.005);
}

}  // namespace
}  // namespace cs::test
