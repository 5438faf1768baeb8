// The scene on the GPU: vertex and index buffers per mesh (capsules tessellated once into
// meshes of their own), the material table and the point lights; and, per frame, the
// object-to-world transform of every instance at the frame's time.
#pragma once

#include <glm/glm.hpp>

#include <string>
#include <vector>

#include "core/scene/scene.h"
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
    SceneGpu(Context& ctx, const Scene& scene);

    const std::vector<GpuMesh>& meshes() const { return meshes_; }
    Buffer& materials() { return materials_; }
    Buffer& lights() { return lights_; }
    uint32_t light_count() const { return light_count_; }
    // Object-to-world transform of mesh i at time t (seconds).
    glm::mat4 transform(size_t mesh, double t_seconds) const;

private:
    std::vector<GpuMesh> meshes_;
    Buffer materials_;
    Buffer lights_;
    uint32_t light_count_ = 0;
};

// A capsule as a triangle mesh in its own space: bottom sphere centre at the origin, top at
// (0, height, 0). `rings` and `segments` set the tessellation.
Mesh tessellate_capsule(float radius, float height, uint32_t material, uint32_t segments = 16, uint32_t rings = 8);

}  // namespace cs
