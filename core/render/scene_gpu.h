// The scene on the GPU: vertex and index buffers per mesh (capsules tessellated once into
// meshes of their own), the material table and the point lights; and, per frame, the
// object-to-world transform of every instance at the frame's time.
#pragma once

#include <glm/glm.hpp>

#include <string>
#include <vector>

#include "core/scene/scene.h"
#include "shaders/shared/gpu_types.h"
#include "core/vk/resources.h"

namespace cs {

struct GpuMesh {
    std::string name;
    Buffer vertices;  // cs::Vertex, tightly packed
    Buffer indices;   // uint32 triangle list
    uint32_t index_count = 0;
    bool dynamic = false;
    const Path* path = nullptr;  // animation (null: identity); points into the Scene
    glm::mat4 rest_transform{1.0f};
};

class SceneGpu {
public:
    // `emitters_as_lights` false: no emitter clusters (emission lights through the voxels only).
    SceneGpu(Context& ctx, const Scene& scene, bool emitters_as_lights = true);

    const std::vector<GpuMesh>& meshes() const { return meshes_; }
    Buffer& materials() { return materials_; }
    Buffer& lights() { return lights_; }
    uint32_t light_count() const { return light_count_; }
    // The emissive surfaces as lights: a uvec4 header (x: cluster count, 0 when emission lights
    // the scene through the voxels only) then GpuEmitterCluster[]; and their GpuEmitterTriangle[].
    Buffer& emitter_clusters() { return emitter_clusters_; }
    Buffer& emitter_triangles() { return emitter_triangles_; }
    uint32_t emitter_cluster_count() const { return emitter_cluster_count_; }
    // Object-to-world transform of mesh i at time t (seconds).
    glm::mat4 transform(size_t mesh, double t_seconds) const;

private:
    std::vector<GpuMesh> meshes_;
    Buffer materials_;
    Buffer lights_;
    uint32_t light_count_ = 0;
    Buffer emitter_clusters_, emitter_triangles_;
    uint32_t emitter_cluster_count_ = 0;
};

// The scene's emissive triangles as light clusters (per mesh, material and 2 m cell), for the
// direct light of emissive surfaces at pixels and voxels (direct_light.glsl). Empty when the
// scene has none, or when they cannot all be lights: more than kMaxEmitterClusters clusters or
// kMaxEmitterTriangles triangles, or emission on a moving mesh; then emission lights the scene
// through the voxels alone (P9), as in the talk.
inline constexpr size_t kMaxEmitterClusters = 64;
inline constexpr size_t kMaxEmitterTriangles = 4096;
struct EmitterLights {
    std::vector<gpu::GpuEmitterCluster> clusters;
    std::vector<gpu::GpuEmitterTriangle> triangles;
};
EmitterLights emitter_lights(const Scene& scene);

// A capsule as a triangle mesh in its own space: bottom sphere centre at the origin, top at
// (0, height, 0). `rings` and `segments` set the tessellation.
Mesh tessellate_capsule(float radius, float height, uint32_t material, uint32_t segments = 16, uint32_t rings = 8);

}  // namespace cs
