#include "core/render/scene_gpu.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <tuple>

#include "core/check.h"
#include "shaders/shared/gpu_types.h"

namespace cs {

Mesh tessellate_capsule(float radius, float height, uint32_t material, uint32_t segments, uint32_t rings) {
    // A UV sphere split at its equator, the top half lifted by `height`: rings per hemisphere.
    Mesh mesh;
    mesh.name = "capsule";
    const float pi = 3.14159265358979f;
    const uint32_t rows = 2 * rings + 1;  // latitude rows, equator duplicated for the cylinder
    for (uint32_t r = 0; r <= rows; ++r) {
        const uint32_t lat_index = r <= rings ? r : r - 1;  // rows rings and rings+1 share a latitude
        const float lat = pi * (float(lat_index) / float(2 * rings)) - pi / 2;  // -pi/2 .. pi/2
        const float y_offset = r <= rings ? 0.0f : height;
        for (uint32_t s = 0; s <= segments; ++s) {
            const float lon = 2 * pi * float(s) / float(segments);
            glm::vec3 n{std::cos(lat) * std::cos(lon), std::sin(lat), std::cos(lat) * std::sin(lon)};
            Vertex v;
            v.normal = n;
            v.position = n * radius + glm::vec3(0, y_offset, 0);
            v.material = material;
            mesh.vertices.push_back(v);
        }
    }
    const uint32_t stride = segments + 1;
    for (uint32_t r = 0; r < rows; ++r)
        for (uint32_t s = 0; s < segments; ++s) {
            const uint32_t a = r * stride + s, b = a + 1, c = a + stride, d = c + 1;
            mesh.indices.insert(mesh.indices.end(), {a, c, b, b, c, d});
        }
    return mesh;
}

SceneGpu::SceneGpu(Context& ctx, const Scene& scene, bool emitters_as_lights) {
    std::vector<gpu::GpuMaterial> materials;
    for (const auto& m : scene.materials)
        materials.push_back({glm::vec4(m.albedo, m.roughness), glm::vec4(m.emission, 0.0f),
                             glm::vec4(m.metalness, m.specular, m.translucency, 0.0f)});

    auto upload_mesh = [&](const Mesh& mesh, const Path* path, glm::mat4 rest) {
        if (mesh.indices.empty()) return;
        GpuMesh g;
        g.name = mesh.name;
        const VkDeviceSize vbytes = mesh.vertices.size() * sizeof(Vertex);
        const VkDeviceSize ibytes = mesh.indices.size() * sizeof(uint32_t);
        g.vertices = Buffer(ctx, "mesh-vertices/" + mesh.name, vbytes,
                            VK_BUFFER_USAGE_VERTEX_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                            MemoryKind::DeviceLocal);
        g.vertices.upload(mesh.vertices.data(), vbytes);
        g.indices = Buffer(ctx, "mesh-indices/" + mesh.name, ibytes,
                           VK_BUFFER_USAGE_INDEX_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                           MemoryKind::DeviceLocal);
        g.indices.upload(mesh.indices.data(), ibytes);
        g.index_count = uint32_t(mesh.indices.size());
        g.dynamic = path != nullptr;
        g.path = path && !path->empty() ? path : nullptr;
        g.rest_transform = rest;
        meshes_.push_back(std::move(g));
    };

    for (const auto& mesh : scene.meshes) upload_mesh(mesh, mesh.dynamic ? &mesh.path : nullptr, glm::mat4(1.0f));
    for (const auto& capsule : scene.capsules) {
        const uint32_t material = uint32_t(materials.size());
        materials.push_back({glm::vec4(capsule.albedo, 0.0f), glm::vec4(0.0f)});
        Mesh mesh = tessellate_capsule(capsule.radius, capsule.height, material);
        mesh.name = capsule.name.empty() ? "capsule" : capsule.name;
        upload_mesh(mesh, &capsule.path, glm::translate(glm::mat4(1.0f), capsule.base));
    }
    if (materials.empty()) materials.push_back({glm::vec4(0.8f), glm::vec4(0.0f)});
    materials_ = Buffer(ctx, "scene-materials", materials.size() * sizeof(gpu::GpuMaterial),
                        VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryKind::DeviceLocal);
    materials_.upload(materials.data(), materials.size() * sizeof(gpu::GpuMaterial));

    std::vector<gpu::GpuPointLight> lights;
    for (const auto& l : scene.point_lights)
        lights.push_back({glm::vec4(l.position, l.radius), glm::vec4(l.intensity, 0.0f)});
    light_count_ = uint32_t(lights.size());
    if (lights.empty()) lights.push_back({});  // a storage buffer may not be empty
    lights_ = Buffer(ctx, "scene-point-lights", lights.size() * sizeof(gpu::GpuPointLight),
                     VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryKind::DeviceLocal);
    lights_.upload(lights.data(), lights.size() * sizeof(gpu::GpuPointLight));

    EmitterLights emitters = emitters_as_lights ? emitter_lights(scene) : EmitterLights{};
    emitter_cluster_count_ = uint32_t(emitters.clusters.size());
    // The header (uvec4: x = cluster count, y = triangle count) and the clusters, in one buffer
    // (std430: the array starts 16 bytes in).
    const glm::uvec4 header(emitter_cluster_count_, uint32_t(emitters.triangles.size()), 0u, 0u);
    if (emitters.clusters.empty()) emitters.clusters.push_back({});
    std::vector<uint8_t> header_and_clusters(sizeof(header) + emitters.clusters.size() * sizeof(gpu::GpuEmitterCluster));
    std::memcpy(header_and_clusters.data(), &header, sizeof(header));
    std::memcpy(header_and_clusters.data() + sizeof(header), emitters.clusters.data(),
                emitters.clusters.size() * sizeof(gpu::GpuEmitterCluster));
    if (emitters.triangles.empty()) emitters.triangles.push_back({});
    const VkDeviceSize cluster_bytes = header_and_clusters.size();
    emitter_clusters_ = Buffer(ctx, "scene-emitter-clusters", cluster_bytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                               MemoryKind::DeviceLocal);
    emitter_clusters_.upload(header_and_clusters.data(), cluster_bytes);
    const VkDeviceSize triangle_bytes = emitters.triangles.size() * sizeof(gpu::GpuEmitterTriangle);
    emitter_triangles_ = Buffer(ctx, "scene-emitter-triangles", triangle_bytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                MemoryKind::DeviceLocal);
    emitter_triangles_.upload(emitters.triangles.data(), triangle_bytes);
}

EmitterLights emitter_lights(const Scene& scene) {
    EmitterLights out;
    // Cluster key: mesh, material, 2 m cell of the triangle's centroid.
    constexpr float kCell = 2.0f;
    std::map<std::tuple<size_t, uint32_t, int, int, int>, std::vector<gpu::GpuEmitterTriangle>> clusters;
    for (size_t m = 0; m < scene.meshes.size(); ++m) {
        const Mesh& mesh = scene.meshes[m];
        for (size_t i = 0; i + 2 < mesh.indices.size(); i += 3) {
            const Vertex& a = mesh.vertices[mesh.indices[i]];
            const Vertex& b = mesh.vertices[mesh.indices[i + 1]];
            const Vertex& c = mesh.vertices[mesh.indices[i + 2]];
            if (a.material >= scene.materials.size()) continue;
            const glm::vec3 emission = scene.materials[a.material].emission;
            if (glm::max(emission.x, glm::max(emission.y, emission.z)) <= 0.0f) continue;
            if (mesh.dynamic) return {};  // moving emitters: the voxels carry their light
            glm::vec3 n = glm::cross(b.position - a.position, c.position - a.position);
            if (glm::length(n) < 1e-12f) continue;
            n = glm::normalize(n);
            // The emitting side is the side the shading normals face (as the voxelizer weighs faces).
            if (glm::dot(n, a.normal + b.normal + c.normal) < 0.0f) n = -n;
            const glm::vec3 centroid = (a.position + b.position + c.position) / 3.0f;
            const glm::ivec3 cell(glm::floor(centroid / kCell));
            clusters[{m, a.material, cell.x, cell.y, cell.z}].push_back(
                {glm::vec4(a.position, 0.0f), glm::vec4(b.position, 0.0f), glm::vec4(c.position, 0.0f), glm::vec4(n, 0.0f)});
        }
    }
    for (auto& [key, tris] : clusters) {
        glm::vec3 lo(1e30f), hi(-1e30f);
        for (const auto& t : tris)
            for (const glm::vec4& p : {t.a, t.b, t.c}) {
                lo = glm::min(lo, glm::vec3(p));
                hi = glm::max(hi, glm::vec3(p));
            }
        const glm::vec3 centre = 0.5f * (lo + hi);
        float radius = 0.0f;
        for (const auto& t : tris)
            for (const glm::vec4& p : {t.a, t.b, t.c}) radius = std::max(radius, glm::length(glm::vec3(p) - centre));
        const glm::vec3 emission = scene.materials[std::get<1>(key)].emission;
        out.clusters.push_back({glm::vec4(centre, radius), glm::vec4(emission, 0.0f),
                                glm::uvec4(uint32_t(out.triangles.size()), uint32_t(tris.size()), 0u, 0u)});
        out.triangles.insert(out.triangles.end(), tris.begin(), tris.end());
    }
    if (out.clusters.size() > kMaxEmitterClusters || out.triangles.size() > kMaxEmitterTriangles) return {};
    return out;
}

glm::mat4 SceneGpu::transform(size_t mesh, double t_seconds) const {
    const GpuMesh& m = meshes_[mesh];
    if (!m.path) return m.rest_transform;
    // Path offsets and yaw apply in the object's rest frame, so a capsule turns about its own base.
    return m.rest_transform * m.path->transform_at(t_seconds);
}

}  // namespace cs
