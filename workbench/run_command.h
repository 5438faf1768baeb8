// `conescope run`: renders frames of a scene headless and writes final.exr, final.png,
// timings.json, trace.json (and with --dump-passes every pass's output images) to --out.
// `conescope export cascades`: renders frames, then writes the voxel cascades as VTK files.
#pragma once

#include <string>
#include <vector>

#include "workbench/session.h"

namespace cs {

struct RunOptions {
    SessionOptions session;
    bool dump_passes = false;
    // Every this many frames (0: never) a line on stderr: frame, seconds since the first frame,
    // resident memory. For long runs such as tests/soak/soak.py.
    int progress_every = 0;
};

struct ExportOptions {
    SessionOptions session;
    std::vector<std::string> only;  // texture names; empty: all
};

// Exit codes: 0 success, 1 the run worked but found a problem (validation errors, no device),
// 2 bad input (flags, values, scene file, output directory).
int run_command(const RunOptions& options);
int export_cascades_command(const ExportOptions& options);

}  // namespace cs
