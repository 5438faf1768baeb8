// `conescope reference`: the Embree path-traced reference of a scene (core/reference/), written
// progressively to --out: reference.exr, reference-stderr.exr, reference.png, every stage under
// stages/, and reference.json (schema conescope-reference/1, README).
#pragma once

#include <nlohmann/json.hpp>

#include <optional>
#include <string>

#include "core/reference/path_tracer.h"
#include "core/result.h"

namespace CLI {
class App;
}

namespace cs {

struct ReferenceOptions {
    std::string scene = "demo";
    std::string size = "320x180";
    int spp = 64;
    int max_bounces = 32;
    double time_seconds = 0.0;
    uint64_t seed = 1;
    int threads = 0;
    std::optional<std::string> eye, target;
    std::optional<double> fov_deg;
    std::string out = "out/reference";
    bool force = false;
};

void add_reference_flags(CLI::App& command, ReferenceOptions& options);
int reference_command(const ReferenceOptions& options);

// Checks --spp, --max-bounces, --time and --threads (and --size into settings); errors name the flag.
Status check_reference_flags(int spp, int max_bounces, double time_seconds, int threads);

// Renders the reference of `scene` (its camera) with a progress line on the terminal: spp done,
// rays/s, time left. `on_pass` sees the image after each doubling of spp.
Result<ReferenceStats> render_reference_with_progress(
    const Scene& scene, const ReferenceSettings& settings, ReferenceAccumulator& out, const std::string& command,
    const std::function<void(const ReferenceAccumulator&, const ReferenceStats&)>& on_pass = {});

// The `reference` object of reference.json and of quality.json.
nlohmann::ordered_json reference_stats_json(const ReferenceSettings& settings, const ReferenceStats& stats,
                                            const ReferenceAccumulator& images);

}  // namespace cs
