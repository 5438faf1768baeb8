// OBJ + MTL loading: materials keyed on usemtl, Kd/Ke, default material, normals, triangulation,
// defaults for a bare OBJ, and the errors for bad files.
#include "core/scene/scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <fstream>
#include <unistd.h>

namespace cs {
namespace {

namespace fs = std::filesystem;

std::string data(const std::string& rel) { return std::string(CONESCOPE_TEST_DATA) + "/scenes/" + rel; }

class TempDir {
public:
    TempDir() {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        path_ = fs::temp_directory_path() /
                ("conescope-scene-" + std::to_string(::getpid()) + "-" + info->test_suite_name() + "-" + info->name());
        fs::remove_all(path_);
        fs::create_directories(path_);
    }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(path_, ec);
    }
    std::string write(const std::string& name, const std::string& text) const {
        const fs::path p = path_ / name;
        std::ofstream(p, std::ios::binary) << text;
        return p.string();
    }

private:
    fs::path path_;
};

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

const Material& material(const Scene& s, const Vertex& v) { return s.materials.at(v.material); }

// The material of every triangle whose face normal is `n`, checking they all agree.
std::string material_of_face(const Scene& s, glm::vec3 n) {
    std::string name;
    int found = 0;
    for (const Mesh& m : s.meshes) {
        for (size_t t = 0; t < m.indices.size(); t += 3) {
            const Vertex& a = m.vertices[m.indices[t]];
            const Vertex& b = m.vertices[m.indices[t + 1]];
            const Vertex& c = m.vertices[m.indices[t + 2]];
            const glm::vec3 g = glm::normalize(glm::cross(b.position - a.position, c.position - a.position));
            if (glm::dot(g, n) < 0.999f) continue;
            EXPECT_EQ(a.material, b.material);
            EXPECT_EQ(a.material, c.material);
            const std::string mat = s.materials[a.material].name;
            if (found++ == 0) name = mat;
            EXPECT_EQ(mat, name);
        }
    }
    EXPECT_EQ(found, 2) << "expected one quad (2 triangles) facing " << n.x << "," << n.y << "," << n.z;
    return name;
}

TEST(LoadObjTest, MaterialsFollowUsemtlNotGroups) {
    auto r = load_obj_scene(data("box.obj"));
    ASSERT_TRUE(r.ok()) << r.error().message;
    const Scene& s = r.value();
    EXPECT_EQ(s.triangle_count(), 12u);  // 6 quads, triangulated
    EXPECT_EQ(material_of_face(s, {0, -1, 0}), kDefaultMaterialName);  // before any usemtl
    EXPECT_EQ(material_of_face(s, {0, 0, -1}), "white");
    EXPECT_EQ(material_of_face(s, {0, 0, 1}), "white");
    EXPECT_EQ(material_of_face(s, {-1, 0, 0}), "white");  // in group "glowgroup"
    EXPECT_EQ(material_of_face(s, {1, 0, 0}), "glow");
    EXPECT_EQ(material_of_face(s, {0, 1, 0}), "glow");    // in group "whitegroup"
}

TEST(LoadObjTest, KdIsAlbedoKeIsEmissionAndDefaultIsGrey) {
    auto r = load_obj_scene(data("box.obj"));
    ASSERT_TRUE(r.ok()) << r.error().message;
    const Scene& s = r.value();
    bool saw_white = false, saw_glow = false, saw_default = false;
    for (const Material& m : s.materials) {
        if (m.name == "white") {
            saw_white = true;
            EXPECT_EQ(m.albedo, glm::vec3(0.7f));
            EXPECT_EQ(m.emission, glm::vec3(0.0f));
        } else if (m.name == "glow") {
            saw_glow = true;
            EXPECT_EQ(m.albedo, glm::vec3(0.5f, 0.4f, 0.3f));
            EXPECT_EQ(m.emission, glm::vec3(4.0f, 3.0f, 2.0f));
        } else if (m.name == kDefaultMaterialName) {
            saw_default = true;
            EXPECT_EQ(m.albedo, glm::vec3(0.8f));
            EXPECT_EQ(m.emission, glm::vec3(0.0f));
        }
    }
    EXPECT_TRUE(saw_white && saw_glow && saw_default);
}

// The specular terms (load_obj.cpp's header): box.mtl's "white" (Ks 0 0 0, Ns 10, no Pr) has no
// specular lobe and the roughness of Ns 10, sqrt(sqrt(2 / 12)) = 0.6389; "glow" (no Ns, Pr or
// Ks) and the default material keep the defaults (roughness 1, metalness 0, specular 0).
TEST(LoadObjTest, CornellLikeMtlHasNoSpecularAndRoughnessFromNs) {
    auto r = load_obj_scene(data("box.obj"));
    ASSERT_TRUE(r.ok()) << r.error().message;
    int seen = 0;
    for (const Material& m : r->materials) {
        EXPECT_EQ(m.specular, 0.0f) << m.name;
        EXPECT_EQ(m.metalness, 0.0f) << m.name;
        if (m.name == "white") {
            EXPECT_NEAR(m.roughness, std::sqrt(std::sqrt(2.0f / 12.0f)), 1e-6f);
            EXPECT_NEAR(m.roughness, 0.6389f, 1e-4f);
            ++seen;
        } else {
            EXPECT_EQ(m.roughness, 1.0f) << m.name;
            ++seen;
        }
    }
    EXPECT_EQ(seen, 3);
}

TEST(LoadObjTest, PrPmAndKsGiveRoughnessMetalnessAndF0) {
    TempDir dir;
    dir.write("pbr.mtl",
              "newmtl plastic\nKd 0.5 0.5 0.5\nKs 0.5 0.5 0.5\nNs 900\nPr 0.25\n"  // Pr wins over Ns
              "newmtl gold\nKd 1 0.78 0.34\nKs 0.2 0.9 0.1\nPm 1\nPr 0\n"        // max(Ks) = 0.9
              "newmtl shiny\nKd 0.2 0.2 0.2\nKs 2 2 2\nNs 1000\n"                  // Ks clamped to 1
              "newmtl dull\nKd 0.2 0.2 0.2\nNs 0\n");
    std::string obj = "mtllib pbr.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\n";
    for (const char* m : {"plastic", "gold", "shiny", "dull"}) obj += std::string("usemtl ") + m + "\nf 1 2 3\n";
    auto r = load_obj_scene(dir.write("pbr.obj", obj));
    ASSERT_TRUE(r.ok()) << r.error().message;
    std::map<std::string, Material> by_name;
    for (const Material& m : r->materials) by_name[m.name] = m;
    ASSERT_EQ(by_name.count("plastic") + by_name.count("gold") + by_name.count("shiny") + by_name.count("dull"), 4u);
    EXPECT_EQ(by_name["plastic"].roughness, 0.25f);
    EXPECT_EQ(by_name["plastic"].metalness, 0.0f);
    EXPECT_NEAR(by_name["plastic"].specular, 0.04f, 1e-7f);  // Blender's Specular 0.5 = F0 0.04
    EXPECT_EQ(by_name["gold"].roughness, 0.0f);              // Pr 0 is a mirror, not "no Pr"
    EXPECT_EQ(by_name["gold"].metalness, 1.0f);
    EXPECT_NEAR(by_name["gold"].specular, 0.9f * 0.08f, 1e-7f);
    // Ns 1000: alpha = sqrt(2 / 1002) = 0.04468, roughness = 0.2114.
    EXPECT_NEAR(by_name["shiny"].roughness, std::sqrt(std::sqrt(2.0f / 1002.0f)), 1e-6f);
    EXPECT_NEAR(by_name["shiny"].specular, 0.08f, 1e-7f);
    EXPECT_EQ(by_name["dull"].roughness, 1.0f);  // Ns 0: alpha 1
    EXPECT_EQ(by_name["dull"].specular, 0.0f);   // no Ks
}

TEST(LoadObjTest, PrOrPmOutsideZeroToOneIsRefusedNamingTheMaterial) {
    for (const char* line : {"Pr 1.5", "Pm -0.5"}) {
        TempDir dir;
        dir.write("bad.mtl", std::string("newmtl rough\nKd 0.5 0.5 0.5\n") + line + "\n");
        const std::string path = dir.write("bad.obj", "mtllib bad.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl rough\nf 1 2 3\n");
        auto r = load_obj_scene(path);
        ASSERT_FALSE(r.ok()) << line;
        EXPECT_TRUE(contains(r.error().message, path)) << r.error().message;
        EXPECT_TRUE(contains(r.error().message, "material 'rough'")) << r.error().message;
        EXPECT_TRUE(contains(r.error().message, line[1] == 'r' ? "roughness 1.5" : "metalness -0.5")) << r.error().message;
    }
}

TEST(LoadObjTest, FlatNormalsWithoutVn) {
    auto r = load_obj_scene(data("box.obj"));
    ASSERT_TRUE(r.ok()) << r.error().message;
    for (const Mesh& m : r->meshes) {
        for (size_t t = 0; t < m.indices.size(); t += 3) {
            const Vertex& a = m.vertices[m.indices[t]];
            const Vertex& b = m.vertices[m.indices[t + 1]];
            const Vertex& c = m.vertices[m.indices[t + 2]];
            const glm::vec3 g = glm::normalize(glm::cross(b.position - a.position, c.position - a.position));
            for (const Vertex* v : {&a, &b, &c}) EXPECT_NEAR(glm::dot(v->normal, g), 1.0f, 1e-6f) << m.name;
        }
    }
}

TEST(LoadObjTest, FileNormalsAndRelativeIndices) {
    auto r = load_obj_scene(data("smooth.obj"));
    ASSERT_TRUE(r.ok()) << r.error().message;
    const Scene& s = r.value();
    ASSERT_EQ(s.meshes.size(), 1u);
    const Mesh& m = s.meshes[0];
    EXPECT_EQ(m.triangle_count(), 2u);
    EXPECT_EQ(m.vertices.size(), 4u);  // corners with a file normal are shared
    for (const Vertex& v : m.vertices) {
        EXPECT_EQ(v.normal, glm::vec3(0, 0, 1));  // normalised from (0, 0, 2)
        EXPECT_EQ(material(s, v).name, kDefaultMaterialName);
    }
    const Aabb b = s.bounds();
    EXPECT_EQ(b.min, glm::vec3(0, 0, 0));
    EXPECT_EQ(b.max, glm::vec3(1, 1, 0));
}

TEST(LoadObjTest, BareObjGetsCameraSkyAndSunDefaults) {
    auto r = load_obj_scene(data("box.obj"));
    ASSERT_TRUE(r.ok()) << r.error().message;
    const Scene& s = r.value();
    EXPECT_EQ(s.name, data("box.obj"));
    EXPECT_NEAR(s.camera.fov_y_deg, 50.0f, 1e-6f);
    EXPECT_NEAR(s.camera.target.x, 0.5f, 1e-6f);
    EXPECT_NEAR(s.camera.target.y, 0.5f, 1e-6f);
    EXPECT_NEAR(s.camera.target.z, 0.5f, 1e-6f);
    EXPECT_GT(s.camera.eye.z, 1.0f);  // in front, looking along -z
    EXPECT_NEAR(s.camera.eye.x, 0.5f, 1e-6f);
    EXPECT_EQ(s.sky.radiance, glm::vec3(0.3f));
    EXPECT_GT(s.sun.irradiance.x, 0.0f);
    EXPECT_GT(s.sun.direction.y, 0.0f);
    EXPECT_TRUE(validate_scene(s, "x").ok());
}

TEST(LoadObjTest, FaceIndexOutOfRangeGivesFaceAndLine) {
    const std::string path = data("bad_index.obj");
    auto r = load_obj_scene(path);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().message, path + ": face 2 (line 7): vertex index 7 out of range (file has 3 vertices)");
}

TEST(LoadObjTest, OtherBadFaces) {
    TempDir dir;
    struct Case {
        const char* text;
        const char* expect;
    } cases[] = {
        // Negative indices are relative to the vertices read so far: -4 reaches before the first.
        {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n", "face 1 (line 4): vertex index -4 out of range (file has 3 vertices)"},
        {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", "face 1 (line 4): vertex index 0 out of range"},
        {"v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//2\n", "face 1 (line 5): normal index 2 out of range (file has 1 normals)"},
        {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/1 2/1 3/1\n", "texture coordinate index 1 out of range (file has 0 texture coordinates)"},
        {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n", "face 1 (line 4): has 2 vertices"},
        {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n", "face 1 (line 4): bad vertex reference 'x'"},
        {"v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nf 1 2 3\r\nf 3 2 9\r\n", "face 2 (line 5): vertex index 9 out of range"},
    };
    int i = 0;
    for (const Case& c : cases) {
        const std::string path = dir.write("case" + std::to_string(i++) + ".obj", c.text);
        auto r = load_obj_scene(path);
        ASSERT_FALSE(r.ok()) << c.text;
        EXPECT_TRUE(contains(r.error().message, path + ": ")) << r.error().message;
        EXPECT_TRUE(contains(r.error().message, c.expect)) << r.error().message;
    }
}

TEST(LoadObjTest, MissingMtlIsAnErrorNamingIt) {
    const std::string path = data("missing_mtl.obj");
    auto r = load_obj_scene(path);
    ASSERT_FALSE(r.ok());
    EXPECT_TRUE(contains(r.error().message, path)) << r.error().message;
    EXPECT_TRUE(contains(r.error().message, "nothere.mtl")) << r.error().message;
    EXPECT_TRUE(contains(r.error().message, "not found")) << r.error().message;
}

TEST(LoadObjTest, MtllibWithEscapedSpaceAndCrlf) {
    TempDir dir;
    dir.write("my box.mtl", "newmtl lamp\r\nKd 0.2 0.3 0.4\r\nKe 1 2 3\r\n");
    const std::string path =
        dir.write("lamp.obj", "mtllib my\\ box.mtl\r\nv 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nusemtl lamp\r\nf 1 2 3\r\n");
    auto r = load_obj_scene(path);
    ASSERT_TRUE(r.ok()) << r.error().message;
    ASSERT_EQ(r->meshes.size(), 1u);
    const Material& m = material(r.value(), r->meshes[0].vertices[0]);
    EXPECT_EQ(m.name, "lamp");
    EXPECT_EQ(m.albedo, glm::vec3(0.2f, 0.3f, 0.4f));
    EXPECT_EQ(m.emission, glm::vec3(1.0f, 2.0f, 3.0f));
}

TEST(LoadObjTest, UndefinedMaterialIsAnError) {
    const std::string path = data("undefined_material.obj");
    auto r = load_obj_scene(path);
    ASSERT_FALSE(r.ok());
    EXPECT_TRUE(contains(r.error().message, path + ":6:")) << r.error().message;
    EXPECT_TRUE(contains(r.error().message, "'nosuch'")) << r.error().message;
}

TEST(LoadObjTest, EmptyObjIsAnError) {
    const std::string path = data("empty.obj");
    auto r = load_obj_scene(path);
    ASSERT_FALSE(r.ok());
    EXPECT_TRUE(contains(r.error().message, path + ": no faces")) << r.error().message;
    TempDir dir;
    const std::string zero = dir.write("zero.obj", "");
    auto z = load_obj_scene(zero);
    ASSERT_FALSE(z.ok());
    EXPECT_TRUE(contains(z.error().message, "no faces")) << z.error().message;
}

TEST(LoadObjTest, BinaryGarbageDoesNotCrash) {
    TempDir dir;
    std::string junk;
    for (int i = 0; i < 4096; ++i) junk.push_back(static_cast<char>((i * 7919 + 13) & 0xff));
    auto r = load_obj_scene(dir.write("junk.obj", junk));
    EXPECT_FALSE(r.ok());
}

// tinyobjloader reads "nan" and "inf" as 0 and 1e30 as it is; the loader refuses each, naming the
// vertex and its line, before tinyobjloader sees the file.
TEST(LoadObjTest, NanVertexGivesVertexAndLine) {
    const std::string path = data("nan_vertex.obj");
    auto r = load_obj_scene(path);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().message, path + ": vertex 3 (line 4): y coordinate 'nan' is not a finite number");
}

TEST(LoadObjTest, HugeVertexNamesTheSceneBound) {
    const std::string path = data("huge_vertex.obj");
    auto r = load_obj_scene(path);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().message, path + ": vertex 2 (line 3): x coordinate 1e30 is beyond the scene bound (each "
                                        "coordinate must be within [-1e6, 1e6] m)");
}

TEST(LoadObjTest, OtherBadVertices) {
    TempDir dir;
    struct Case {
        const char* text;
        const char* expect;
    } cases[] = {
        {"v 0 0 0\nv inf 0 0\nv 0 1 0\nf 1 2 3\n", "vertex 2 (line 2): x coordinate 'inf' is not a finite number"},
        {"v 0 0 0\nv 1 0 0\nv 0 1 -Infinity\nf 1 2 3\n", "vertex 3 (line 3): z coordinate '-Infinity' is not a finite number"},
        {"v 0 0 0\nv 1 0 0\nv 0 NaN 0\nf 1 2 3\n", "vertex 3 (line 3): y coordinate 'NaN' is not a finite number"},
        // Too large for a float (and for a double): beyond the bound, not "not finite".
        {"v 0 0 0\nv 1 0 0\nv 0 1e39 0\nf 1 2 3\n", "vertex 3 (line 3): y coordinate 1e39 is beyond the scene bound"},
        {"v 0 0 0\nv 1 0 0\nv 0 -1e400 0\nf 1 2 3\n", "vertex 3 (line 3): y coordinate -1e400 is beyond the scene bound"},
        {"v 0 0 0\nv 1 0 1000001\nv 0 1 0\nf 1 2 3\n", "vertex 2 (line 2): z coordinate 1000001 is beyond"},
        {"# c\nv 0 0 0\r\nv 1 0 0\r\nv 0 1 x\r\nf 1 2 3\r\n", "vertex 3 (line 4): z coordinate 'x' is not a number"},
        {"v 0 0 0\nv 1 0 0\nv 0x1 1 0\nf 1 2 3\n", "vertex 3 (line 3): x coordinate '0x1' is not a number"},
        {"v 0 0 0\nv 1 0\nv 0 1 0\nf 1 2 3\n", "vertex 2 (line 2): has 2 coordinates; a vertex needs x, y and z"},
    };
    int i = 0;
    for (const Case& c : cases) {
        const std::string path = dir.write("case" + std::to_string(i++) + ".obj", c.text);
        auto r = load_obj_scene(path);
        ASSERT_FALSE(r.ok()) << c.text;
        EXPECT_TRUE(contains(r.error().message, path + ": " + c.expect)) << r.error().message;
    }
    // At the bound, a w coordinate and vertex colours after x y z: still loads.
    const std::string ok = dir.write("ok.obj", "v 0 0 0 1\nv 1e6 0 0 1 0.5 0.5 0.5\nv 0 -1e6 0\nf 1 2 3\n");
    auto r = load_obj_scene(ok);
    ASSERT_TRUE(r.ok()) << r.error().message;
}

}  // namespace
}  // namespace cs
