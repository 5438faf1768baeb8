// workbench/progress_line: what long work prints, on a terminal and into a log.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "workbench/progress_line.h"

namespace cs {
namespace {

// What `write` prints into a temporary file, ProgressLine destroyed (its line ended) first.
template <class Write>
std::string printed(Write write) {
    std::FILE* f = std::tmpfile();
    if (!f) return "(no temporary file)";
    write(f);
    std::fflush(f);
    std::rewind(f);
    std::string s;
    for (int c; (c = std::fgetc(f)) != EOF;) s += char(c);
    std::fclose(f);
    return s;
}

TEST(ProgressLine, TextSaysDoneRateAndTimeLeft) {
    ProgressLine p("run", "frame", 64, ProgressLine::Mode::Off);
    EXPECT_EQ(p.text(16, 4.0), "run: frame 16/64, 4.00 frames/s, 4.0 s, about 12 s left");
    EXPECT_EQ(p.text(64, 16.0), "run: frame 64/64, 4.00 frames/s, 16.0 s, done");
    EXPECT_EQ(p.text(0, 0.0), "run: frame 0/64, 0.0 s");  // no rate yet: no estimate
    EXPECT_EQ(p.text(1, 0.1), "run: frame 1/64, 0.1 s");  // too soon for a rate
}

TEST(ProgressLine, LogGetsPlainLines) {
    const std::string out = printed([](std::FILE* f) {
        ProgressLine p("bench: warm-up", "frame", 3, ProgressLine::Mode::Lines, f);
        p.set_interval(0.0);
        for (int i = 1; i <= 3; ++i) p.update(i);
    });
    EXPECT_EQ(out.find('\r'), std::string::npos);
    EXPECT_NE(out.find("bench: warm-up: frame 1/3"), std::string::npos) << out;
    EXPECT_NE(out.find("frame 3/3"), std::string::npos) << out;
    EXPECT_NE(out.find(", done\n"), std::string::npos) << out;
    size_t lines = 0;
    for (char c : out) lines += c == '\n';
    EXPECT_EQ(lines, 3u);
}

TEST(ProgressLine, ShortWorkLeavesALogEmpty) {
    EXPECT_EQ(printed([](std::FILE* f) {
                  ProgressLine p("run", "frame", 2, ProgressLine::Mode::Lines, f);  // 5 s between lines
                  p.update(1);
                  p.update(2);
              }),
              "");
}

TEST(ProgressLine, TerminalRewritesOneLineAndEndsIt) {
    const std::string out = printed([](std::FILE* f) {
        ProgressLine p("record", "frame", 10, ProgressLine::Mode::Terminal, f);
        p.set_interval(0.0);
        for (int i = 1; i <= 10; ++i) p.update(i);
    });  // the destructor ends the line
    size_t returns = 0, newlines = 0;
    for (char c : out) {
        returns += c == '\r';
        newlines += c == '\n';
    }
    EXPECT_EQ(returns, 10u);
    EXPECT_EQ(newlines, 1u);
    EXPECT_EQ(out.back(), '\n');
    EXPECT_NE(out.find("record: frame 10/10"), std::string::npos) << out;
}

TEST(ProgressLine, OffPrintsNothing) {
    EXPECT_EQ(printed([](std::FILE* f) {
                  ProgressLine p("run", "frame", 3, ProgressLine::Mode::Off, f);
                  p.set_interval(0.0);
                  for (int i = 1; i <= 3; ++i) p.update(i);
                  p.finish();
              }),
              "");
}

}  // namespace
}  // namespace cs
