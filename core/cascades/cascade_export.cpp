#include "core/cascades/cascade_export.h"

#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>

#include "core/cascades/cascades.h"
#include "core/render/scene_gpu.h"
#include "core/output/image_writer.h"
#include "core/output/vtk_xml.h"
#include "core/snapshot.h"

namespace cs {

namespace {


// Components worth exporting per texture: occlusion is a scalar, normal keeps its flag in w,
// pre-combined and far keep their opacity in a; the rest are rgb.
int components_of(const std::string& name) {
    if (name == "occlusion") return 1;
    if (name == "normal" || name == "precombined" || name == "far" || name == "sh") return 4;
    if (name == "distance") return 2;  // geometry, lights
    return 3;
}

}  // namespace

SceneTriangles scene_triangles(const Scene& scene, double time_s) {
    SceneTriangles out;
    auto add = [&](const Mesh& mesh, const glm::mat4& transform, const glm::vec3* override_albedo) {
        const uint32_t base = uint32_t(out.points.size());
        for (const auto& v : mesh.vertices) out.points.push_back(glm::vec3(transform * glm::vec4(v.position, 1.0f)));
        for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
            for (int k = 0; k < 3; ++k) out.triangles.push_back(base + mesh.indices[t + size_t(k)]);
            out.albedo.push_back(override_albedo ? *override_albedo
                                                 : scene.materials[mesh.vertices[mesh.indices[t]].material].albedo);
        }
    };
    for (const auto& mesh : scene.meshes)
        add(mesh, mesh.dynamic ? mesh.path.transform_at(time_s) : glm::mat4(1.0f), nullptr);
    for (const auto& capsule : scene.capsules) {
        Mesh mesh = tessellate_capsule(capsule.radius, capsule.height, 0);
        const glm::mat4 transform = glm::translate(glm::mat4(1.0f), capsule.base) * capsule.path.transform_at(time_s);
        add(mesh, transform, &capsule.albedo);
    }
    return out;
}

Status export_scene_mesh(const Scene& scene, double time_s, const std::string& path) {
    const SceneTriangles mesh = scene_triangles(scene, time_s);
    VtkArray albedo{"albedo", 3, {}};
    albedo.values.reserve(mesh.albedo.size() * 3);
    for (const glm::vec3& a : mesh.albedo) albedo.values.insert(albedo.values.end(), {a.r, a.g, a.b});
    return write_vtp(path, mesh.points, mesh.triangles, {albedo});
}

Status export_cascades(Cascades& cascades, const Scene& scene, double time_s, const std::string& dir,
                       const std::vector<std::string>& only, std::vector<std::string>& written) {
    const CascadeConfig& config = cascades.config();
    const uint32_t r = uint32_t(config.resolution);
    const gpu::CascadeConstants& constants = cascades.constants();
    nlohmann::ordered_json index;
    index["schema"] = "conescope-cascades/1";
    index["resolution"] = r;
    index["levels"] = config.count;
    nlohmann::ordered_json files = nlohmann::ordered_json::array();
    for (auto& [name, image] : cascades.textures().inspectable()) {
        if (!only.empty() && std::find(only.begin(), only.end(), name) == only.end()) continue;
        const VolumeSnapshot volume = snapshot_volume(*image);
        const uint32_t slots = volume.width / r;
        const int components = components_of(name);
        for (int l = 0; l < config.count; ++l) {
            if (!cascades.levels()[size_t(l)].filled) continue;
            std::vector<VtkArray> arrays;
            for (uint32_t s = 0; s < slots; ++s) {
                VtkArray a;
                a.name = slots == 1 ? "geometry-lights" : cascade_slot_name(int(slots), int(s));
                a.components = components;
                a.values.reserve(size_t(r) * r * r * size_t(components));
                for (uint32_t k = 0; k < r; ++k)
                    for (uint32_t j = 0; j < r; ++j)
                        for (uint32_t i = 0; i < r; ++i)
                            for (int c = 0; c < components; ++c)
                                a.values.push_back(volume.at(s * r + i, uint32_t(l) * r + j, k, uint32_t(c)));
                arrays.push_back(std::move(a));
            }
            const glm::vec3 origin(constants.levels[l].origin_voxel);
            const float voxel = constants.levels[l].origin_voxel.w;
            const std::string file = name + "-level" + std::to_string(l) + ".vti";
            if (auto st = write_vti(dir + "/" + file, {int(r), int(r), int(r)}, origin, glm::vec3(voxel), arrays); !st)
                return st;
            written.push_back(dir + "/" + file);
            files.push_back({{"file", file},
                             {"texture", name},
                             {"level", l},
                             {"origin", {origin.x, origin.y, origin.z}},
                             {"spacing", voxel},
                             {"arrays", slots == 6 ? "faces" : slots == 16 ? "directions" : slots == 4 ? "sh-coefficients" : "fields"}});
        }
    }
    if (auto st = export_scene_mesh(scene, time_s, dir + "/scene.vtp"); !st) return st;
    written.push_back(dir + "/scene.vtp");
    index["files"] = files;
    index["scene_mesh"] = "scene.vtp";
    if (auto st = write_text_file(dir + "/cascades.json", index.dump(2) + "\n"); !st) return st;
    written.push_back(dir + "/cascades.json");
    return ok_status();
}

}  // namespace cs
