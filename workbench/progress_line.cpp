#include "workbench/progress_line.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>

namespace cs {

namespace {
std::string about_seconds_left(double seconds) {
    char buf[64];
    std::snprintf(buf, sizeof buf, ", about %.0f s left", std::ceil(seconds));
    return buf;
}
}  // namespace

std::string time_left(std::chrono::steady_clock::time_point start, int64_t done, int64_t total) {
    if (done <= 0 || done >= total) return "";
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return about_seconds_left(s / double(done) * double(total - done));
}

ProgressLine::ProgressLine(std::string what, std::string unit, int64_t total, Mode mode, std::FILE* stream)
    : what_(std::move(what)), unit_(std::move(unit)), total_(std::max<int64_t>(total, 0)), stream_(stream),
      start_(std::chrono::steady_clock::now()) {
    if (mode == Mode::Auto) mode = stream_ && isatty(fileno(stream_)) ? Mode::Terminal : Mode::Lines;
    mode_ = stream_ ? mode : Mode::Off;
    interval_s_ = mode_ == Mode::Terminal ? 0.5 : 5.0;
    // A terminal shows the line at once; a log's first line comes after one interval.
    last_print_s_ = mode_ == Mode::Terminal ? -1e9 : 0.0;
}

ProgressLine::~ProgressLine() {
    if (open_line_) finish();
}

std::string ProgressLine::text(int64_t done, double seconds) const {
    char buf[256];
    int n = std::snprintf(buf, sizeof buf, "%s: %s %lld/%lld", what_.c_str(), unit_.c_str(),
                          static_cast<long long>(done), static_cast<long long>(total_));
    std::string line(buf, size_t(std::max(n, 0)));
    // Under a quarter of a second the rate says more about what is queued than what is done.
    const double rate = seconds >= 0.25 ? double(done) / seconds : 0.0;
    if (rate > 0.0) {
        std::snprintf(buf, sizeof buf, ", %.2f %ss/s", rate, unit_.c_str());
        line += buf;
    }
    std::snprintf(buf, sizeof buf, ", %.1f s", seconds);
    line += buf;
    if (done >= total_) {
        line += ", done";
    } else if (done > 0 && rate > 0.0) {
        line += about_seconds_left(double(total_ - done) / rate);
    }
    return line;
}

void ProgressLine::update(int64_t done) {
    if (mode_ == Mode::Off) return;
    const double now = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const bool last = done >= total_;
    if (!last && now - last_print_s_ < interval_s_) return;
    // A log gets no line for work that ends before the first interval: only long work shows.
    if (mode_ == Mode::Lines && last && !printed_any_ && now < interval_s_) return;
    printed_any_ = true;
    last_print_s_ = now;
    const std::string line = text(done, now);
    if (mode_ == Mode::Terminal) {
        // Pad over what a longer previous line left on screen.
        const size_t pad = last_length_ > line.size() ? last_length_ - line.size() : 0;
        std::fprintf(stream_, "\r%s%*s", line.c_str(), int(pad), "");
        last_length_ = line.size();
        open_line_ = true;
    } else {
        std::fprintf(stream_, "%s\n", line.c_str());
    }
    std::fflush(stream_);
}

void ProgressLine::finish() {
    if (mode_ == Mode::Terminal && open_line_) {
        std::fputc('\n', stream_);
        std::fflush(stream_);
    }
    open_line_ = false;
}

}  // namespace cs
