// The built-in demo scene: deterministic, > 100 m across, the content the brief asks for, and
// everything standing on (or walking over) the terrain.
#include "core/scene/scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <optional>
#include <set>

namespace cs {
namespace {

const Scene& demo() {
    static const Scene scene = make_demo_scene();
    return scene;
}

bool starts_with(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

int count_prefix(const Scene& s, const char* prefix) {
    int n = 0;
    for (const Mesh& m : s.meshes) n += starts_with(m.name, prefix);
    return n;
}

const Mesh* find_mesh(const Scene& s, const std::string& name) {
    for (const Mesh& m : s.meshes) {
        if (m.name == name) return &m;
    }
    return nullptr;
}

// Height of the ground meshes ("terrain" and "street") under (x, z), by barycentric
// interpolation in the triangle that contains the point.
std::optional<float> ground_height(const Scene& s, float x, float z) {
    for (const char* name : {"terrain", "street"}) {
        const Mesh* m = find_mesh(s, name);
        if (!m) continue;
        for (size_t t = 0; t + 2 < m->indices.size(); t += 3) {
            const glm::vec3 a = m->vertices[m->indices[t]].position;
            const glm::vec3 b = m->vertices[m->indices[t + 1]].position;
            const glm::vec3 c = m->vertices[m->indices[t + 2]].position;
            const float det = (b.x - a.x) * (c.z - a.z) - (c.x - a.x) * (b.z - a.z);
            if (std::abs(det) < 1e-12f) continue;
            const float u = ((x - a.x) * (c.z - a.z) - (c.x - a.x) * (z - a.z)) / det;
            const float v = ((b.x - a.x) * (z - a.z) - (x - a.x) * (b.z - a.z)) / det;
            const float eps = 1e-5f;
            if (u >= -eps && v >= -eps && u + v <= 1.0f + eps) return a.y + u * (b.y - a.y) + v * (c.y - a.y);
        }
    }
    return std::nullopt;
}

float max_component(glm::vec3 v) { return std::max(v.x, std::max(v.y, v.z)); }

// Bit-for-bit equality of two vectors' contents. Not memcmp on data() alone: an empty vector's
// data() may be null, and memcmp of a null pointer is undefined even for 0 bytes (UBSan).
template <typename T>
bool same_bytes(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

TEST(DemoSceneTest, IsDeterministicBitForBit) {
    const Scene a = make_demo_scene();
    const Scene b = make_demo_scene();
    ASSERT_EQ(a.meshes.size(), b.meshes.size());
    for (size_t i = 0; i < a.meshes.size(); ++i) {
        const Mesh& ma = a.meshes[i];
        const Mesh& mb = b.meshes[i];
        EXPECT_EQ(ma.name, mb.name);
        ASSERT_EQ(ma.vertices.size(), mb.vertices.size()) << ma.name;
        EXPECT_TRUE(same_bytes(ma.vertices, mb.vertices)) << ma.name;
        EXPECT_EQ(ma.indices, mb.indices) << ma.name;
        ASSERT_EQ(ma.path.waypoints.size(), mb.path.waypoints.size());
        EXPECT_TRUE(same_bytes(ma.path.waypoints, mb.path.waypoints)) << ma.name;
    }
    ASSERT_EQ(a.capsules.size(), b.capsules.size());
    for (size_t i = 0; i < a.capsules.size(); ++i) {
        EXPECT_EQ(a.capsules[i].path.waypoints, b.capsules[i].path.waypoints);
    }
    ASSERT_EQ(a.point_lights.size(), b.point_lights.size());
    for (size_t i = 0; i < a.point_lights.size(); ++i) {
        EXPECT_EQ(a.point_lights[i].position, b.point_lights[i].position);
        EXPECT_EQ(a.point_lights[i].intensity, b.point_lights[i].intensity);
    }
    EXPECT_EQ(a.camera.eye, b.camera.eye);
}

TEST(DemoSceneTest, SpansMoreThan100MetresAndStaysUnder100kTriangles) {
    const Aabb bounds = demo().bounds();
    EXPECT_GT(bounds.extent().x, 100.0f);
    EXPECT_GT(bounds.extent().z, 100.0f);
    EXPECT_LT(bounds.extent().y, 60.0f);
    EXPECT_LT(demo().triangle_count(), 100000u);
    EXPECT_GT(demo().triangle_count(), 10000u);
    const Status st = validate_scene(demo(), "demo");
    EXPECT_TRUE(st.ok()) << st.error().message;
}

TEST(DemoSceneTest, HasTheRequestedContent) {
    const Scene& s = demo();
    EXPECT_EQ(s.name, "demo");
    EXPECT_NE(find_mesh(s, "terrain"), nullptr);
    const int houses = count_prefix(s, "house-");
    EXPECT_GE(houses, 10);
    EXPECT_LE(houses, 20);
    EXPECT_GE(count_prefix(s, "arch-"), 2);
    EXPECT_GE(count_prefix(s, "wall-"), 3);

    ASSERT_GE(s.point_lights.size(), 3u);
    ASSERT_LE(s.point_lights.size(), 5u);
    for (const PointLight& l : s.point_lights) {
        EXPECT_GE(max_component(l.intensity), 50.0f);
        EXPECT_LE(max_component(l.intensity), 200.0f);
        EXPECT_GT(l.intensity.r, l.intensity.b);  // warm
        EXPECT_GT(l.radius, 0.0f);
        EXPECT_LT(l.radius, 0.5f);
    }

    ASSERT_EQ(s.capsules.size(), 3u);
    for (const Capsule& c : s.capsules) {
        EXPECT_NEAR(c.radius, 0.3f, 0.1f);
        EXPECT_NEAR(c.height, 1.1f, 0.3f);
        EXPECT_GE(c.path.waypoints.size(), 3u) << c.name;
        EXPECT_TRUE(c.path.loop) << c.name;
        glm::vec3 a0, b0, a1, b1;
        c.endpoints_at(0.0, a0, b0);
        c.endpoints_at(5.0, a1, b1);
        EXPECT_GT(glm::length(a1 - a0), 1.0f) << c.name << " does not walk";
    }

    int dynamic = 0;
    for (const Mesh& m : s.meshes) {
        if (!m.dynamic) continue;
        ++dynamic;
        EXPECT_FALSE(m.path.empty()) << m.name;
        const glm::vec3 p0(m.path.transform_at(0.0)[3]);
        const glm::vec3 p1(m.path.transform_at(1.3)[3]);
        EXPECT_GT(glm::length(p1 - p0), 0.05f) << m.name << " does not move";
    }
    EXPECT_GE(dynamic, 2);

    EXPECT_GT(max_component(s.sun.irradiance), 1.0f);
    EXPECT_GT(max_component(s.sky.radiance), 0.1f);
    EXPECT_NEAR(glm::length(s.sun.direction), 1.0f, 1e-5f);
    EXPECT_GT(s.sun.direction.y, 0.0f);

    // Lamp heads are emissive.
    bool emissive_lamp = false;
    for (const Mesh& m : s.meshes) {
        if (!starts_with(m.name, "lamp-")) continue;
        for (const Vertex& v : m.vertices) {
            const float e = max_component(s.materials[v.material].emission);
            if (e > 0.0f) {
                emissive_lamp = true;
                EXPECT_GE(e, 5.0f);
                EXPECT_LE(e, 20.0f);
            }
        }
    }
    EXPECT_TRUE(emissive_lamp);
}

TEST(DemoSceneTest, NamesAreUniqueAndColoursVaried) {
    std::set<std::string> mats, meshes;
    for (const Material& m : demo().materials) EXPECT_TRUE(mats.insert(m.name).second) << m.name;
    for (const Mesh& m : demo().meshes) EXPECT_TRUE(meshes.insert(m.name).second) << m.name;
    // Buildings use more than two wall colours, and materials are shared between houses.
    std::set<uint32_t> house_materials;
    size_t house_count = 0;
    for (const Mesh& m : demo().meshes) {
        if (!starts_with(m.name, "house-")) continue;
        ++house_count;
        for (const Vertex& v : m.vertices) house_materials.insert(v.material);
    }
    EXPECT_GT(house_materials.size(), 3u);
    EXPECT_LT(house_materials.size(), 2 * house_count);
}

// P24's material: some glossy surfaces, a metal and rough ones, all with valid terms.
TEST(DemoSceneTest, HasGlossyMetalAndRoughMaterials) {
    const Scene& s = demo();
    auto find = [&](const std::string& name) -> const Material* {
        for (const Material& m : s.materials)
            if (m.name == name) return &m;
        return nullptr;
    };
    const Material* cobble = find("cobble");
    ASSERT_NE(cobble, nullptr);
    EXPECT_EQ(cobble->roughness, 0.15f);
    EXPECT_EQ(cobble->specular, 0.04f);
    EXPECT_EQ(cobble->metalness, 0.0f);
    const Material* block = find("float-block");
    ASSERT_NE(block, nullptr);
    EXPECT_EQ(block->metalness, 1.0f);
    EXPECT_EQ(block->roughness, 0.3f);
    int glossy = 0, rough = 0, lambertian = 0;
    for (const Material& m : s.materials) {
        if (m.roughness <= 0.3f) ++glossy;
        if (m.roughness >= 0.8f) ++rough;
        if (m.specular == 0.0f && m.metalness == 0.0f) ++lambertian;
    }
    EXPECT_GE(glossy, 2);
    EXPECT_GE(rough, 5);
    EXPECT_GE(lambertian, 1);
}

TEST(DemoSceneTest, WindingAgreesWithNormals) {
    for (const Mesh& m : demo().meshes) {
        for (size_t t = 0; t < m.indices.size(); t += 3) {
            const Vertex& a = m.vertices[m.indices[t]];
            const Vertex& b = m.vertices[m.indices[t + 1]];
            const Vertex& c = m.vertices[m.indices[t + 2]];
            const glm::vec3 g = glm::cross(b.position - a.position, c.position - a.position);
            ASSERT_GT(glm::dot(g, a.normal), 0.0f) << m.name << " triangle " << t / 3;
        }
    }
}

TEST(DemoSceneTest, CharactersWalkOnTheTerrain) {
    for (const Capsule& c : demo().capsules) {
        for (const glm::vec3& w : c.path.waypoints) {
            const auto h = ground_height(demo(), w.x, w.z);
            ASSERT_TRUE(h.has_value()) << c.name << " waypoint off the terrain";
            EXPECT_NEAR(w.y, *h, 0.05f) << c.name;
        }
        // The bottom sphere rests on the ground: its centre is one radius above the waypoint.
        glm::vec3 a, b;
        c.endpoints_at(0.0, a, b);
        EXPECT_NEAR(a.y - c.path.waypoints[0].y, c.radius, 1e-4f);
    }
}

TEST(DemoSceneTest, BuildingsArchesAndWallsStandOnTheGround) {
    // Boxes are 24 vertices each. A house's first box is its body, an arch's first two are its
    // pillars, and a wall is nothing but boxes standing on the ground.
    int checked = 0;
    for (const Mesh& m : demo().meshes) {
        size_t boxes = 0;
        if (starts_with(m.name, "house-")) boxes = 1;
        else if (starts_with(m.name, "arch-")) boxes = 2;
        else if (starts_with(m.name, "wall-")) boxes = m.vertices.size() / 24;
        for (size_t b = 0; b < boxes; ++b) {
            Aabb box;
            for (size_t i = 24 * b; i < 24 * (b + 1); ++i) box.extend(m.vertices[i].position);
            const glm::vec3 c = 0.5f * (box.min + box.max);
            const auto h = ground_height(demo(), c.x, c.z);
            ASSERT_TRUE(h.has_value()) << m.name;
            EXPECT_LT(box.min.y, *h) << m.name << " box " << b << " floats";
            EXPECT_GT(box.min.y, *h - 3.0f) << m.name << " box " << b << " is buried";
            EXPECT_GT(box.max.y, *h + 2.0f) << m.name << " box " << b << " is too low";
            ++checked;
        }
    }
    EXPECT_GT(checked, 30);
}

TEST(DemoSceneTest, CameraOverlooksTheTown) {
    const Camera& cam = demo().camera;
    const auto h = ground_height(demo(), cam.eye.x, cam.eye.z);
    ASSERT_TRUE(h.has_value());
    EXPECT_GE(cam.eye.y - *h, 2.0f);
    EXPECT_LE(cam.eye.y - *h, 20.0f);
    EXPECT_LT(glm::length(glm::vec2(cam.target.x, cam.target.z)), 20.0f);
    EXPECT_NEAR(cam.fov_y_deg, 60.0f, 15.0f);
}

}  // namespace
}  // namespace cs
