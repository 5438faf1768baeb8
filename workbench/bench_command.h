// `conescope bench cascades`: the amortized cascade update (P5) with the `ctz` schedule against
// `all`, measured side by side in one process on the same device, frames interleaved.
#pragma once

#include <string>

#include "workbench/session.h"

namespace cs {

struct BenchOptions {
    SessionOptions session;
    std::string json;  // also write the results here (refuses to overwrite without --force)
};

int bench_cascades_command(const BenchOptions& options);

// `conescope bench`: the screen-space trace's optimizations against what they replace (P13,
// P17, P18) and the cascade schedule (P5), side by side in one process: per variant the median
// GPU ms of the passes it affects, its speed ratio to the optimized path, and its image error
// (relative RMSE of linear radiance) against the reference with every optimization off. And the
// occlusion (P19-P21) on against off: its passes' GPU ms, the upscale-combine group's share of the
// GI frame beside the talk's 21 %, and the occlusion images' memory.
int bench_trace_command(const BenchOptions& options);

}  // namespace cs
