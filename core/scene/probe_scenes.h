// Probe scenes: `--scene probe:NAME` for every command. Each is small, lit by one kind of
// light, and comes with the exact radiance of the surface at the image centre (the camera's
// target), so the reference path tracer and ConeScope can be measured against it; the
// courtyard has no exact answer and is measured per image region against the reference.
//
//   probe:sun             white floor (albedo 1), sun straight above, irradiance 3: 3 / pi
//   probe:sky             white floor under a uniform sky of radiance 1: 1
//   probe:area-light      white floor, black 1 x 1 m square of radiance 10 at 2 m, facing down: 0.7348
//   probe:point-light     white floor, point light of 10 W/sr (radius 0.05 m) at 2 m: 10 / 4 / pi
//   probe:furnace         closed sphere, albedo 0.5, emission 1, camera inside: 2 everywhere
//   probe:sealed-box-N    a room sealed by walls N level-0 voxels thick (0.4 m voxels), sun
//                         and sky outside: 0 everywhere inside (the leak probe)
//   probe:courtyard       a 12 x 12 m court between two arcades (covered walkways), sun 62
//                         degrees high from the side, sky 0.5: no exact answer; the regions
//                         sunlit-floor, shadowed-floor and covered-walls against the reference
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/result.h"
#include "core/scene/scene.h"

namespace cs {

// The level-0 voxel size the sealed boxes' wall thickness is counted in (cascades.voxel_size's default).
inline constexpr float kDefaultVoxelSizeForProbes = 0.4f;

// What the pixels of a probe region see (core/reference/probe_regions.h classifies them).
// "Open": nothing above the point (a ray straight up escapes); "covered": something above.
enum class ProbeSurface {
    SunlitOpenFloor,    // the floor (up-facing, at floor_height), open, the whole sun disc visible
    ShadowedOpenFloor,  // the floor, open, none of the sun visible
    CoveredShadedWall,  // a vertical surface, covered, none of the sun visible
};

// A part of a probe scene's image measured on its own against the reference.
struct ProbeRegion {
    std::string name;     // kebab-case, the JSON and report key
    ProbeSurface surface;
    double tolerance;     // the target: |ConeScope / reference - 1| within this (issue 12)
    std::string description;
};

struct ProbeScene {
    Scene scene;
    // Of the surface at the image centre (every channel); none where there is no exact answer
    // (the courtyard: it is measured by `regions` against the reference instead).
    std::optional<double> exact_radiance;
    std::string exact_formula;    // how the exact value follows (or why there is none), for reports
    std::optional<double> sealed_wall_voxels;  // sealed boxes: wall thickness in level-0 voxels
    double outside_irradiance = 0.0;  // sealed boxes: irradiance of an open, upward-facing surface outside
    std::vector<ProbeRegion> regions;  // measured per region (the courtyard); empty elsewhere
    float floor_height = 0.0f;         // regions: the y of the floor, m
};

std::vector<std::string> probe_scene_names();
// True for names of the form "probe:..." (load_scene sends them here).
inline bool is_probe_scene_name(const std::string& name) { return name.rfind("probe:", 0) == 0; }
// Builds a probe scene; an unknown name or a bad wall thickness is an error naming it.
Result<ProbeScene> make_probe_scene(const std::string& name);
// The area-light probe's exact floor radiance from the closed-form form factor.
double area_light_probe_exact_radiance();

}  // namespace cs
