// Export of the voxel cascades for ParaView: one VTK ImageData file (.vti) per texture and
// level, its cells the level's voxels at their world position (origin = the level's min
// corner, spacing = its voxel size, metres), one cell array per face (+x -x +y -y +z -z) or
// per direction (dir-00 .. dir-15); the scene's meshes as PolyData (scene.vtp); and an index,
// cascades.json, naming every file with its level, origin and spacing.
#pragma once

#include <glm/glm.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "core/result.h"
#include "core/scene/scene.h"

namespace cs {

class Cascades;

// `only`: texture names to export (empty: all of albedo, normal, occlusion, input,
// direct, bounce, bounce-bounce, precombined, far). `time_s` places the dynamic meshes.
Status export_cascades(Cascades& cascades, const Scene& scene, double time_s, const std::string& dir,
                       const std::vector<std::string>& only, std::vector<std::string>& written);

// The scene's triangles at time t (dynamic meshes and capsules placed by their paths), world
// space, with each triangle's albedo: what the .vtp export and the workbench's views draw.
struct SceneTriangles {
    std::vector<glm::vec3> points;
    std::vector<uint32_t> triangles;  // 3 point indices each
    std::vector<glm::vec3> albedo;    // one per triangle
};
SceneTriangles scene_triangles(const Scene& scene, double time_s);

// The scene's triangles at time t (dynamic meshes and capsules placed by their paths) with
// per-triangle albedo, as .vtp.
Status export_scene_mesh(const Scene& scene, double time_s, const std::string& path);

}  // namespace cs
