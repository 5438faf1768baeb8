// Timing history: the last N samples of one quantity (a pass's GPU ms, its CPU ms) and their
// min / median / max.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace cs {

struct TimingStats {
    double min = 0.0, median = 0.0, max = 0.0;
    size_t count = 0;
};

class TimingHistory {
public:
    explicit TimingHistory(size_t capacity = 1024) : capacity_(capacity) {}
    void add(double value);
    void clear() { samples_.clear(); next_ = 0; }
    TimingStats stats() const;
    // Samples oldest first (for history plots).
    std::vector<double> ordered() const;
    size_t size() const { return samples_.size(); }

private:
    size_t capacity_;
    size_t next_ = 0;  // ring position once full
    std::vector<double> samples_;
};

// Median of values (mean of the two middle ones for an even count); 0 for none.
double median_of(std::vector<double> values);

// The talk's budget groups (pipeline.md "Budget groups ConeScope reports against").
enum class BudgetGroup { CascadeUpdate, ScreenTrace, Specular, UpscaleCombine, Other };
inline constexpr BudgetGroup kAllBudgetGroups[] = {BudgetGroup::CascadeUpdate, BudgetGroup::ScreenTrace,
                                                   BudgetGroup::Specular, BudgetGroup::UpscaleCombine,
                                                   BudgetGroup::Other};
const char* budget_group_name(BudgetGroup group);  // "cascade-update", ...
// The talk's PS4 budget in ms (3.0, 3.0, 3.5, 2.5); 0 for `other`, which has none.
double budget_group_ms(BudgetGroup group);
// The talk's share of the 12 ms GI frame (25 / 25 / 29 / 21 %); 0 for `other`.
double budget_group_share(BudgetGroup group);

}  // namespace cs
