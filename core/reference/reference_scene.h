// The very Scene the passes render, as an Embree 3 scene at one moment: every static and
// dynamic mesh, the capsules as finely tessellated geometry, in world space at time T, with
// per-triangle materials, shading normals, and the lights the path tracer samples directly
// (emissive triangles by power, point lights as spheres, the sun as a disc).
#pragma once

#include <embree3/rtcore.h>

#include <glm/glm.hpp>

#include <memory>
#include <string>
#include <vector>

#include "core/result.h"
#include "core/scene/scene.h"

namespace cs {

struct ReferenceHit {
    bool hit = false;
    float t = 0.0f;
    glm::vec3 position{0.0f};
    glm::vec3 geometric_normal{0.0f};  // unit, on the side the triangle's vertex normals point
    glm::vec3 shading_normal{0.0f};    // interpolated vertex normal, unit
    uint32_t material = 0;
    uint32_t triangle = 0;
};

// An emissive triangle, in world space.
struct EmissiveTriangle {
    glm::vec3 a, b, c;
    glm::vec3 normal;    // unit, the emitting side (agrees with the vertex normals)
    float area = 0.0f;   // m^2
    glm::vec3 radiance;  // emitted radiance, W / (sr m^2)
};

class ReferenceScene {
public:
    // Builds the scene at `t_seconds`. Fails (with Embree's message) if Embree cannot start.
    static Result<std::unique_ptr<ReferenceScene>> build(const Scene& scene, double t_seconds);
    ~ReferenceScene();
    ReferenceScene(const ReferenceScene&) = delete;
    ReferenceScene& operator=(const ReferenceScene&) = delete;

    ReferenceHit intersect(glm::vec3 origin, glm::vec3 dir, float t_near, float t_far) const;
    // True if anything lies between origin + t_near * dir and origin + t_far * dir.
    bool occluded(glm::vec3 origin, glm::vec3 dir, float t_near, float t_far) const;

    // Materials: the scene's, then one per capsule (its albedo).
    const std::vector<Material>& materials() const { return materials_; }
    const std::vector<EmissiveTriangle>& emissive_triangles() const { return emissive_; }
    // Cumulative power of the emissive triangles (area * sum of radiance channels), normalised to 1 at the end.
    const std::vector<float>& emissive_cdf() const { return emissive_cdf_; }
    const Scene& scene() const { return scene_; }
    size_t triangle_count() const { return triangle_material_.size(); }
    // Length scale for ray offsets: the largest coordinate magnitude in the scene (at least 1).
    float extent() const { return extent_; }

private:
    ReferenceScene() = default;
    Scene scene_;
    RTCDevice device_ = nullptr;
    RTCScene rtc_scene_ = nullptr;
    std::vector<glm::vec3> positions_;        // world space, 3 per triangle
    std::vector<glm::vec3> normals_;          // world-space vertex normals, 3 per triangle
    std::vector<uint32_t> triangle_material_;
    std::vector<Material> materials_;
    std::vector<EmissiveTriangle> emissive_;
    std::vector<float> emissive_cdf_;
    float extent_ = 1.0f;
};

}  // namespace cs
