// `conescope run`: renders frames of a scene headless and writes final.exr, final.png,
// timings.json, trace.json (and with --dump-passes every pass's output images) to --out.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace cs {

struct RunOptions {
    std::string scene = "demo";
    int frames = 16;
    std::string size = "640x360";
    std::optional<std::string> eye, target;
    std::optional<double> fov_deg;
    std::vector<std::string> sets;  // name=value
    std::string out = "out/run";
    int device = -1;
    bool validate = false;
    bool dump_passes = false;
    bool force = false;
};

// Exit codes: 0 success, 1 the run worked but found a problem (validation errors, no device),
// 2 bad input (flags, values, scene file, output directory).
int run_command(const RunOptions& options);

// Seconds of scene time between two frames: runs are on a fixed 30 Hz timeline so the same
// flags give the same frames whatever the device's speed.
inline constexpr double kFrameSeconds = 1.0 / 30.0;

}  // namespace cs
