// Progress of long work (frames rendered, passes done) for a person at a terminal: what is done,
// the rate and the time left, e.g. "run: frame 12/64, 3.4 frames/s, 3.5 s, about 15 s left".
// On a terminal it is one line rewritten in place (at most every half second); into a file or a
// pipe (a CI log, a test) a plain line every 5 s, so a log shows that long work moves without
// filling up; `Off` prints nothing. Written to stderr by default, so stdout keeps the tables and
// the list of files a command writes.
#pragma once

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

namespace cs {

// ", about N s left" after `done` of `total` steps begun at `start` (empty when done or before
// the first step): for commands that already print a line per step (record, replay).
std::string time_left(std::chrono::steady_clock::time_point start, int64_t done, int64_t total);

class ProgressLine {
public:
    enum class Mode { Auto, Terminal, Lines, Off };  // Auto: Terminal if the stream is a tty, else Lines

    // `what` leads the line ("run", "bench: warm-up"); `unit` names one step ("frame").
    ProgressLine(std::string what, std::string unit, int64_t total, Mode mode = Mode::Auto, std::FILE* stream = stderr);
    ~ProgressLine();  // ends a terminal line that is still open
    ProgressLine(const ProgressLine&) = delete;
    ProgressLine& operator=(const ProgressLine&) = delete;

    // `done` of `total` steps are done; prints if the interval has passed (always at the last).
    void update(int64_t done);
    // Ends the line: on a terminal the last state stays on screen with a newline after it.
    void finish();

    // The line as it would print after `done` steps in `seconds` (no \r, no newline).
    std::string text(int64_t done, double seconds) const;
    // Seconds between two printed lines (0: every update; for tests).
    void set_interval(double seconds) {
        interval_s_ = seconds;
        if (mode_ == Mode::Lines) last_print_s_ = -1e9;  // tests: from the first update on
    }
    Mode mode() const { return mode_; }

private:
    std::string what_, unit_;
    int64_t total_ = 0;
    Mode mode_ = Mode::Off;
    std::FILE* stream_ = nullptr;
    double interval_s_ = 0.5;
    std::chrono::steady_clock::time_point start_;
    double last_print_s_ = -1e9;
    bool printed_any_ = false;
    bool open_line_ = false;  // a terminal line printed without its newline
    size_t last_length_ = 0;
};

}  // namespace cs
