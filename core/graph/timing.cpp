#include "core/graph/timing.h"

#include <algorithm>

namespace cs {

void TimingHistory::add(double value) {
    if (samples_.size() < capacity_) {
        samples_.push_back(value);
    } else {
        samples_[next_] = value;
        next_ = (next_ + 1) % capacity_;
    }
}

std::vector<double> TimingHistory::ordered() const {
    std::vector<double> out;
    out.reserve(samples_.size());
    for (size_t i = 0; i < samples_.size(); ++i) out.push_back(samples_[(next_ + i) % samples_.size()]);
    return out;
}

double median_of(std::vector<double> values) {
    if (values.empty()) return 0.0;
    const size_t mid = values.size() / 2;
    std::nth_element(values.begin(), values.begin() + mid, values.end());
    double m = values[mid];
    if (values.size() % 2 == 0) m = (m + *std::max_element(values.begin(), values.begin() + mid)) / 2.0;
    return m;
}

TimingStats TimingHistory::stats() const {
    TimingStats s;
    s.count = samples_.size();
    if (samples_.empty()) return s;
    s.min = *std::min_element(samples_.begin(), samples_.end());
    s.max = *std::max_element(samples_.begin(), samples_.end());
    s.median = median_of(samples_);
    return s;
}

const char* budget_group_name(BudgetGroup group) {
    switch (group) {
        case BudgetGroup::CascadeUpdate: return "cascade-update";
        case BudgetGroup::ScreenTrace: return "screen-trace";
        case BudgetGroup::Specular: return "specular";
        case BudgetGroup::UpscaleCombine: return "upscale-combine";
        case BudgetGroup::Other: return "other";
    }
    return "other";
}

double budget_group_ms(BudgetGroup group) {
    switch (group) {
        case BudgetGroup::CascadeUpdate: return 3.0;
        case BudgetGroup::ScreenTrace: return 3.0;
        case BudgetGroup::Specular: return 3.5;
        case BudgetGroup::UpscaleCombine: return 2.5;
        case BudgetGroup::Other: return 0.0;
    }
    return 0.0;
}

double budget_group_share(BudgetGroup group) {
    const double gi_total = 3.0 + 3.0 + 3.5 + 2.5;
    return budget_group_ms(group) / gi_total;
}

}  // namespace cs
