// `conescope quality`: ConeScope's stages against the Embree reference on the same camera and
// scene time. Per stage: mean luminance ratio, relative RMSE, exposure-matched relative RMSE
// and the reference's own noise floor; error maps; on the probe scenes the exact answer, on
// the sealed boxes the fraction of outside light that leaks in, and on the courtyard the
// figures per image region (core/reference/probe_regions.h). Schema conescope-quality/1.
#pragma once

#include <string>

#include "workbench/session.h"

namespace CLI {
class App;
}

namespace cs {

struct QualityOptions {
    SessionOptions session;
    int spp = 64;
    int max_bounces = 32;
    uint64_t seed = 1;
    std::string json;  // also write the results here
    bool flicker = false;  // also run the flicker probe: a slow pan over kFlickerFrames frames
};

// The flicker probe's pan: frames, and degrees of yaw per frame.
inline constexpr int kFlickerFrames = 64;
inline constexpr double kFlickerDegreesPerFrame = 0.25;

void add_quality_flags(CLI::App& command, QualityOptions& options);
// Exit codes: 0 done (the figures are reported, never judged), 1 validation errors or no
// device, 2 bad input.
int quality_command(const QualityOptions& options);

}  // namespace cs
