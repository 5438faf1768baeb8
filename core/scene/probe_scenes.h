// Analytic probe scenes: `--scene probe:NAME` for every command. Each is small, lit by one
// kind of light, and comes with the exact radiance of the surface at the image centre (the
// camera's target), so the reference path tracer and ConeScope can be measured against it.
//
//   probe:sun             white floor (albedo 1), sun straight above, irradiance 3: 3 / pi
//   probe:sky             white floor under a uniform sky of radiance 1: 1
//   probe:area-light      white floor, black 1 x 1 m square of radiance 10 at 2 m, facing down: 0.7348
//   probe:point-light     white floor, point light of 10 W/sr (radius 0.05 m) at 2 m: 10 / 4 / pi
//   probe:furnace         closed sphere, albedo 0.5, emission 1, camera inside: 2 everywhere
//   probe:sealed-box-N    a room sealed by walls N level-0 voxels thick (0.4 m voxels), sun
//                         and sky outside: 0 everywhere inside (the leak probe)
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/result.h"
#include "core/scene/scene.h"

namespace cs {

// The level-0 voxel size the sealed boxes' wall thickness is counted in (cascades.voxel_size's default).
inline constexpr float kDefaultVoxelSizeForProbes = 0.4f;

struct ProbeScene {
    Scene scene;
    double exact_radiance = 0.0;  // of the surface at the image centre (every channel)
    std::string exact_formula;    // how the exact value follows, for reports
    std::optional<double> sealed_wall_voxels;  // sealed boxes: wall thickness in level-0 voxels
    double outside_irradiance = 0.0;  // sealed boxes: irradiance of an open, upward-facing surface outside
};

std::vector<std::string> probe_scene_names();
// True for names of the form "probe:..." (load_scene sends them here).
inline bool is_probe_scene_name(const std::string& name) { return name.rfind("probe:", 0) == 0; }
// Builds a probe scene; an unknown name or a bad wall thickness is an error naming it.
Result<ProbeScene> make_probe_scene(const std::string& name);
// The area-light probe's exact floor radiance from the closed-form form factor.
double area_light_probe_exact_radiance();

}  // namespace cs
