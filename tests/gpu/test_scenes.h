// Scenes the GPU tests build from boxes with known extents.
#pragma once

#include <string>

#include "core/scene/scene.h"

namespace cs::test {

// A closed box from `lo` to `hi`, its normals out (or in, for the inner shell of a room).
inline void add_box(Scene& scene, const std::string& name, glm::vec3 lo, glm::vec3 hi, uint32_t material,
                    bool inward = false) {
    Mesh m;
    m.name = name;
    for (int axis = 0; axis < 3; ++axis)
        for (int side = 0; side < 2; ++side) {
            glm::vec3 n(0.0f);
            n[axis] = (side ? 1.0f : -1.0f) * (inward ? -1.0f : 1.0f);
            const int u = (axis + 1) % 3, v = (axis + 2) % 3;
            const uint32_t base = uint32_t(m.vertices.size());
            for (int k = 0; k < 4; ++k) {
                glm::vec3 p;
                p[axis] = side ? hi[axis] : lo[axis];
                p[u] = (k == 1 || k == 2) ? hi[u] : lo[u];
                p[v] = (k >= 2) ? hi[v] : lo[v];
                m.vertices.push_back({p, n, material});
            }
            m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
        }
    scene.meshes.push_back(std::move(m));
}

}  // namespace cs::test
