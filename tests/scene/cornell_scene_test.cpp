// The built-in Cornell box: Cornell's published geometry, camera and light, RGB albedos from the
// measured spectra, normals facing into the box (and out of the blocks).
#include "core/scene/scene.h"

#include <glm/gtc/matrix_transform.hpp>

#include <gtest/gtest.h>

namespace cs {
namespace {

const Scene& cornell() {
    static const Scene scene = make_cornell_scene();
    return scene;
}

const Mesh& mesh(const std::string& name) {
    for (const Mesh& m : cornell().meshes) {
        if (m.name == name) return m;
    }
    ADD_FAILURE() << "no mesh " << name;
    static const Mesh none;
    return none;
}

const Material& material_of(const Mesh& m) { return cornell().materials.at(m.vertices.at(0).material); }

glm::vec3 centroid(const Mesh& m) {
    glm::vec3 c(0.0f);
    for (const Vertex& v : m.vertices) c += v.position;
    return c / static_cast<float>(m.vertices.size());
}

void expect_near(glm::vec3 a, glm::vec3 b, float tol) {
    EXPECT_NEAR(a.x, b.x, tol);
    EXPECT_NEAR(a.y, b.y, tol);
    EXPECT_NEAR(a.z, b.z, tol);
}

bool has_vertex(const Mesh& m, glm::vec3 p) {
    for (const Vertex& v : m.vertices) {
        if (glm::length(v.position - p) < 1e-6f) return true;
    }
    return false;
}

TEST(CornellSceneTest, BoundsAreThePublishedBox) {
    const Aabb b = cornell().bounds();
    expect_near(b.min, {0.0f, 0.0f, 0.0f}, 1e-4f);
    expect_near(b.max, {0.556f, 0.5488f, 0.5592f}, 1e-4f);
    EXPECT_EQ(cornell().triangle_count(), 32u);  // 5 walls + light + 2 x 5 block faces, 2 each
    const Status st = validate_scene(cornell(), "cornell");
    EXPECT_TRUE(st.ok()) << st.error().message;
}

TEST(CornellSceneTest, VerticesAreAsPublished) {
    EXPECT_TRUE(has_vertex(mesh("floor"), {0.5528f, 0.0f, 0.0f}));
    EXPECT_TRUE(has_vertex(mesh("floor"), {0.5496f, 0.0f, 0.5592f}));
    EXPECT_TRUE(has_vertex(mesh("left-wall"), {0.556f, 0.5488f, 0.5592f}));
    EXPECT_TRUE(has_vertex(mesh("short-block"), {0.082f, 0.165f, 0.225f}));
    EXPECT_TRUE(has_vertex(mesh("tall-block"), {0.423f, 0.330f, 0.247f}));
    EXPECT_TRUE(has_vertex(mesh("tall-block"), {0.265f, 0.0f, 0.296f}));
    EXPECT_EQ(mesh("short-block").triangle_count(), 10u);
    EXPECT_EQ(mesh("tall-block").triangle_count(), 10u);
}

TEST(CornellSceneTest, LightIsBelowTheCeilingFacingDownWithPublishedEmission) {
    const Mesh& light = mesh("light");
    ASSERT_EQ(light.vertices.size(), 4u);
    for (const Vertex& v : light.vertices) {
        EXPECT_NEAR(v.position.y, 0.5487f, 1e-6f);
        expect_near(v.normal, {0, -1, 0}, 1e-6f);
        EXPECT_GE(v.position.x, 0.213f - 1e-6f);
        EXPECT_LE(v.position.x, 0.343f + 1e-6f);
        EXPECT_GE(v.position.z, 0.227f - 1e-6f);
        EXPECT_LE(v.position.z, 0.332f + 1e-6f);
    }
    expect_near(material_of(light).emission, {17.0f, 11.8f, 4.0f}, 1e-5f);
    // Nothing else emits, and there is no other light.
    for (const Mesh& m : cornell().meshes) {
        if (m.name != "light") {
            EXPECT_EQ(material_of(m).emission, glm::vec3(0.0f)) << m.name;
        }
    }
    EXPECT_EQ(cornell().sun.irradiance, glm::vec3(0.0f));
    EXPECT_EQ(cornell().sky.radiance, glm::vec3(0.0f));
    EXPECT_TRUE(cornell().point_lights.empty());
    EXPECT_TRUE(cornell().capsules.empty());
}

TEST(CornellSceneTest, AlbedosAreTheBandAveragedMeasuredSpectra) {
    // Means of the linearly interpolated spectra in cornell-reflectance.csv over 600-700 nm (R),
    // 500-600 nm (G) and 400-500 nm (B) (trapezoid rule over the 4 nm samples).
    expect_near(material_of(mesh("floor")).albedo, {0.73374f, 0.73566f, 0.70592f}, 1e-3f);
    expect_near(material_of(mesh("left-wall")).albedo, {0.58054f, 0.08778f, 0.05660f}, 1e-3f);
    expect_near(material_of(mesh("right-wall")).albedo, {0.13186f, 0.34834f, 0.11746f}, 1e-3f);
    for (const char* white : {"ceiling", "back-wall", "short-block", "tall-block"}) {
        EXPECT_EQ(material_of(mesh(white)).name, material_of(mesh("floor")).name) << white;
    }
}

TEST(CornellSceneTest, RedWallIsAtXMaxAndOnTheImageLeft) {
    const Mesh& red = mesh("left-wall");
    const glm::vec3 albedo = material_of(red).albedo;
    EXPECT_GT(albedo.r, albedo.g);
    EXPECT_GT(albedo.r, albedo.b);
    for (const Vertex& v : red.vertices) {
        EXPECT_GT(v.position.x, 0.549f);
        EXPECT_LT(v.position.x, 0.5561f);
    }
    const Mesh& green = mesh("right-wall");
    EXPECT_GT(material_of(green).albedo.g, material_of(green).albedo.r);
    for (const Vertex& v : green.vertices) EXPECT_EQ(v.position.x, 0.0f);

    const Camera& cam = cornell().camera;
    const glm::mat4 view = glm::lookAt(cam.eye, cam.target, cam.up);
    EXPECT_LT((view * glm::vec4(centroid(red), 1.0f)).x, 0.0f);   // left of the image centre
    EXPECT_GT((view * glm::vec4(centroid(green), 1.0f)).x, 0.0f);  // right
}

TEST(CornellSceneTest, CameraIsThePublishedOne) {
    const Camera& cam = cornell().camera;
    expect_near(cam.eye, {0.278f, 0.273f, -0.8f}, 1e-6f);
    expect_near(cam.target, {0.278f, 0.273f, 0.0f}, 1e-6f);
    expect_near(cam.up, {0, 1, 0}, 0.0f);
    EXPECT_NEAR(cam.fov_y_deg, 39.31f, 1e-3f);
}

TEST(CornellSceneTest, WallNormalsPointIntoTheBox) {
    const Aabb b = cornell().bounds();
    const glm::vec3 centre = 0.5f * (b.min + b.max);
    for (const char* name : {"floor", "ceiling", "back-wall", "left-wall", "right-wall", "light"}) {
        const Mesh& m = mesh(name);
        const glm::vec3 face_centre = centroid(m);
        for (const Vertex& v : m.vertices) {
            EXPECT_GT(glm::dot(v.normal, centre - face_centre), 0.0f) << name;
            EXPECT_NEAR(glm::length(v.normal), 1.0f, 1e-5f);
        }
    }
    for (const Vertex& v : mesh("floor").vertices) expect_near(v.normal, {0, 1, 0}, 1e-6f);
    for (const Vertex& v : mesh("back-wall").vertices) EXPECT_LT(v.normal.z, -0.99f);  // towards the viewer
}

TEST(CornellSceneTest, BlockNormalsPointOutwards) {
    for (const char* name : {"short-block", "tall-block"}) {
        const Mesh& m = mesh(name);
        const glm::vec3 block_centre = centroid(m);
        for (size_t q = 0; q < m.vertices.size(); q += 4) {
            glm::vec3 face_centre(0.0f);
            for (size_t i = q; i < q + 4; ++i) face_centre += 0.25f * m.vertices[i].position;
            EXPECT_GT(glm::dot(m.vertices[q].normal, face_centre - block_centre), 0.0f) << name << " face " << q / 4;
        }
        // The top faces up.
        EXPECT_GT(m.vertices[0].normal.y, 0.99f) << name;
    }
}

TEST(CornellSceneTest, WindingAgreesWithNormals) {
    for (const Mesh& m : cornell().meshes) {
        for (size_t t = 0; t < m.indices.size(); t += 3) {
            const Vertex& a = m.vertices[m.indices[t]];
            const Vertex& b = m.vertices[m.indices[t + 1]];
            const Vertex& c = m.vertices[m.indices[t + 2]];
            EXPECT_GT(glm::dot(glm::cross(b.position - a.position, c.position - a.position), a.normal), 0.0f)
                << m.name << " triangle " << t / 3;
        }
    }
}

// The published walls and blocks are diffuse: no specular lobe anywhere in "cornell".
TEST(CornellSceneTest, PublishedMaterialsHaveNoSpecularLobe) {
    for (const Material& m : cornell().materials) {
        EXPECT_EQ(m.specular, 0.0f) << m.name;
        EXPECT_EQ(m.metalness, 0.0f) << m.name;
        EXPECT_EQ(m.roughness, 1.0f) << m.name;
    }
}

// "cornell-mirror": the same box, bit for bit, but the tall block's faces use one more material,
// a silver-ish mirror (albedo 0.95, metalness 1, roughness 0.02).
TEST(CornellSceneTest, MirrorVariantMakesOnlyTheTallBlockAMirror) {
    const Scene mirror = make_cornell_mirror_scene();
    EXPECT_EQ(mirror.name, "cornell-mirror");
    ASSERT_EQ(mirror.materials.size(), cornell().materials.size() + 1);
    for (size_t i = 0; i < cornell().materials.size(); ++i) {
        EXPECT_EQ(mirror.materials[i].name, cornell().materials[i].name);
        EXPECT_EQ(mirror.materials[i].albedo, cornell().materials[i].albedo);
        EXPECT_EQ(mirror.materials[i].specular, 0.0f);
    }
    const Material& m = mirror.materials.back();
    EXPECT_EQ(m.name, "mirror");
    EXPECT_EQ(m.albedo, glm::vec3(0.95f));
    EXPECT_EQ(m.metalness, 1.0f);
    EXPECT_EQ(m.roughness, 0.02f);
    ASSERT_EQ(mirror.meshes.size(), cornell().meshes.size());
    for (size_t i = 0; i < mirror.meshes.size(); ++i) {
        const Mesh& a = cornell().meshes[i];
        const Mesh& b = mirror.meshes[i];
        ASSERT_EQ(a.name, b.name);
        ASSERT_EQ(a.vertices.size(), b.vertices.size());
        EXPECT_EQ(a.indices, b.indices);
        for (size_t v = 0; v < a.vertices.size(); ++v) {
            EXPECT_EQ(a.vertices[v].position, b.vertices[v].position);
            const uint32_t want = a.name == "tall-block" ? uint32_t(mirror.materials.size() - 1) : a.vertices[v].material;
            EXPECT_EQ(b.vertices[v].material, want) << a.name;
        }
    }
    EXPECT_EQ(mirror.params, cornell().params);
    EXPECT_TRUE(validate_scene(mirror, "cornell-mirror").ok());
}

TEST(CornellSceneTest, IsDeterministic) {
    const Scene a = make_cornell_scene();
    const Scene b = make_cornell_scene();
    ASSERT_EQ(a.meshes.size(), b.meshes.size());
    for (size_t i = 0; i < a.meshes.size(); ++i) {
        ASSERT_EQ(a.meshes[i].vertices.size(), b.meshes[i].vertices.size());
        for (size_t v = 0; v < a.meshes[i].vertices.size(); ++v) {
            EXPECT_EQ(a.meshes[i].vertices[v].position, b.meshes[i].vertices[v].position);
            EXPECT_EQ(a.meshes[i].vertices[v].normal, b.meshes[i].vertices[v].normal);
        }
    }
}

}  // namespace
}  // namespace cs
