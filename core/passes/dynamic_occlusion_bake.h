// The bake behind pass dynamic-occlusion (P21): for a dynamic mesh, a 3D grid in its object
// space of 2-band SH visibility, each texel's visibility of the mesh over the whole sphere of
// directions, integrated by casting rays (Embree 3) against the mesh's own triangles only.
//
// Grid placement: the mesh's object-space bounds padded on every side by dynamic_grid_margin()
// = max(1 m, half the bounds' largest extent), `resolution` texels per axis (the texels are
// boxes, not cubes, when the bounds are not). Texel (i, j, k)'s centre is
// box.min + (i + 0.5, j + 0.5, k + 0.5) * box.extent() / resolution; texels are stored with x
// fastest, then y, then z.
//
// The SH basis is shaders/shared/sh_visibility.glsl's: (Y00, Y1-1, Y10, Y11) = (1, y, z, x) times
// the orthonormal constants; V = 1 where a ray leaves the mesh's grid without a hit. Directions:
// a Fibonacci lattice of `rays` points (the same set at every texel, so the bake is
// deterministic), each weighted 4 pi / rays. Interior texels: a texel whose rays mostly (half
// or more) hit a back face is inside the mesh and stores V = 0 everywhere, exactly (a closed
// mesh gives nearly that anyway; the rule removes the few rays that escape through gaps).
#pragma once

#include <glm/glm.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "core/result.h"
#include "core/scene/scene.h"

namespace cs {

struct DynamicBakeSettings {
    uint32_t resolution = 16;  // texels per axis, 4..64
    uint32_t rays = 128;       // directions per texel, 16..4096
};

struct DynamicVisibilityGrid {
    std::string mesh_name;
    Aabb box;                     // object space, metres: the padded bounds the texels span
    uint32_t resolution = 0;      // texels per axis
    std::vector<glm::vec4> sh;    // resolution^3 2-band SH visibility (1 = open), x fastest
    uint32_t interior_texels = 0; // texels the back-face rule marked inside (V = 0)
    double bake_ms = 0.0;         // wall time of this mesh's bake

    glm::vec3 texel_size() const { return box.extent() / float(resolution); }
    glm::vec3 texel_centre(uint32_t i, uint32_t j, uint32_t k) const {
        return box.min + (glm::vec3(float(i), float(j), float(k)) + 0.5f) * texel_size();
    }
    const glm::vec4& at(uint32_t i, uint32_t j, uint32_t k) const {
        return sh[(size_t(k) * resolution + j) * resolution + i];
    }
};

// max(1 m, half the largest extent of `bounds`): far enough that the occlusion has faded to a
// few percent of a cone at the border (a sphere of radius r seen from r + margin covers
// 2 pi (1 - cos asin(r / (r + margin))) sr: 0.36 sr for a 1 m sphere's margin of 1 m).
float dynamic_grid_margin(const Aabb& bounds);

// The object-space box the grid spans: the mesh's vertex bounds padded by dynamic_grid_margin.
Aabb dynamic_grid_box(const Mesh& mesh);

// `n` unit directions evenly over the sphere (Fibonacci lattice), deterministic.
std::vector<glm::vec3> fibonacci_directions(uint32_t n);

// Bakes one mesh (its vertices in object space, as Mesh stores them). Fails with a message when
// the mesh has no triangles or Embree cannot start. Uses up to two threads.
Result<DynamicVisibilityGrid> bake_dynamic_visibility(const Mesh& mesh, const DynamicBakeSettings& settings);

}  // namespace cs
