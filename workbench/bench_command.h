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

}  // namespace cs
