// glTF 2.0 loading (.gltf with an embedded buffer, and a .glb made from it here): node
// transforms, materials, default material, flat normals, and errors for bad files.
#include "core/scene/scene.h"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <cstring>
#include <functional>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

namespace cs {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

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
    std::string write(const std::string& name, const std::string& bytes) const {
        const fs::path p = path_ / name;
        std::ofstream(p, std::ios::binary) << bytes;
        return p.string();
    }

private:
    fs::path path_;
};

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

std::string read_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

std::string base64_decode(const std::string& in) {
    static const std::string chars = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    unsigned value = 0;
    int bits = -8;
    for (char c : in) {
        const size_t d = chars.find(c);
        if (d == std::string::npos) break;  // '=' padding
        value = (value << 6) | static_cast<unsigned>(d);
        bits += 6;
        if (bits >= 0) {
            out.push_back(static_cast<char>((value >> bits) & 0xff));
            bits -= 8;
        }
    }
    return out;
}

void put_u32(std::string& out, uint32_t v) {
    char b[4];
    std::memcpy(b, &v, 4);  // GLB is little-endian, as is every platform this builds on
    out.append(b, 4);
}

// Turns a .gltf whose only buffer is an embedded data: URI into GLB bytes: header, JSON chunk
// (space-padded to 4 bytes) and BIN chunk (zero-padded), as the glTF 2.0 spec lays them out.
std::string make_glb(const json& gltf) {
    json j = gltf;
    const std::string uri = j["buffers"][0]["uri"].get<std::string>();
    const std::string bin = base64_decode(uri.substr(uri.find(',') + 1));
    j["buffers"][0].erase("uri");
    j["buffers"][0]["byteLength"] = bin.size();
    std::string text = j.dump();
    while (text.size() % 4) text.push_back(' ');
    std::string padded = bin;
    while (padded.size() % 4) padded.push_back('\0');
    std::string out = "glTF";
    put_u32(out, 2);
    put_u32(out, static_cast<uint32_t>(12 + 8 + text.size() + 8 + padded.size()));
    put_u32(out, static_cast<uint32_t>(text.size()));
    put_u32(out, 0x4E4F534Au);  // "JSON"
    out += text;
    put_u32(out, static_cast<uint32_t>(padded.size()));
    put_u32(out, 0x004E4942u);  // "BIN\0"
    out += padded;
    return out;
}

json fixture() { return json::parse(read_file(data("quad.gltf"))); }

const Mesh* find_mesh(const Scene& s, const std::string& name) {
    for (const Mesh& m : s.meshes) {
        if (m.name == name) return &m;
    }
    return nullptr;
}

bool has_vertex(const Mesh& m, glm::vec3 p, float tol = 1e-5f) {
    for (const Vertex& v : m.vertices) {
        if (glm::length(v.position - p) < tol) return true;
    }
    return false;
}

void expect_near(glm::vec3 a, glm::vec3 b, float tol = 1e-5f) {
    EXPECT_NEAR(a.x, b.x, tol);
    EXPECT_NEAR(a.y, b.y, tol);
    EXPECT_NEAR(a.z, b.z, tol);
}

// quad.gltf: node "root" (translation 1 2 3) > node "child" (90 degrees about +Y, scale 2) with
// mesh "quad"; node "by-matrix" (matrix: translation 10 0 0) with the same mesh. Mesh "quad":
// primitive 0 a unit quad in z = 0 with normals +z and material "glowing-red"; primitive 1 the
// triangle (0,0,0) (1,0,0) (0,1,0) without normals or material.
void check_quad_scene(const Scene& s) {
    ASSERT_EQ(s.meshes.size(), 2u);
    const Mesh* quad = find_mesh(s, "quad");
    const Mesh* copy = find_mesh(s, "quad-2");
    ASSERT_TRUE(quad && copy);
    EXPECT_EQ(quad->triangle_count(), 3u);  // 2 (quad) + 1 (triangle)
    // world = T(1,2,3) * Ry(90) * S(2): local (1,0,0) -> (1,2,1), (0,1,0) -> (1,4,3), (1,1,0) -> (1,4,1).
    EXPECT_TRUE(has_vertex(*quad, {1, 2, 3}));
    EXPECT_TRUE(has_vertex(*quad, {1, 2, 1}));
    EXPECT_TRUE(has_vertex(*quad, {1, 4, 3}));
    EXPECT_TRUE(has_vertex(*quad, {1, 4, 1}));
    for (const Vertex& v : quad->vertices) {
        expect_near(v.normal, {1, 0, 0});  // +z turned by 90 degrees about +Y, also the flat one
        EXPECT_NEAR(v.position.x, 1.0f, 1e-5f);
    }
    // matrix node: translation only.
    EXPECT_TRUE(has_vertex(*copy, {11, 0, 0}));
    EXPECT_TRUE(has_vertex(*copy, {11, 1, 0}));
    for (const Vertex& v : copy->vertices) expect_near(v.normal, {0, 0, 1});

    // Materials: the quad primitive has glowing-red, the triangle the default material.
    int red = 0, grey = 0;
    for (const Vertex& v : quad->vertices) {
        const Material& m = s.materials.at(v.material);
        if (m.name == "glowing-red") {
            ++red;
            expect_near(m.albedo, {0.8f, 0.2f, 0.1f});
            expect_near(m.emission, {4.0f, 2.0f, 1.0f});  // emissiveFactor x emissiveStrength 4
        } else {
            ++grey;
            EXPECT_EQ(m.name, kDefaultMaterialName);
            EXPECT_EQ(m.albedo, glm::vec3(0.8f));
            EXPECT_EQ(m.emission, glm::vec3(0.0f));
        }
    }
    EXPECT_EQ(red, 4);
    EXPECT_EQ(grey, 3);
    // Winding agrees with the normals.
    for (const Mesh& m : s.meshes) {
        for (size_t t = 0; t < m.indices.size(); t += 3) {
            const Vertex& a = m.vertices[m.indices[t]];
            const Vertex& b = m.vertices[m.indices[t + 1]];
            const Vertex& c = m.vertices[m.indices[t + 2]];
            EXPECT_GT(glm::dot(glm::cross(b.position - a.position, c.position - a.position), a.normal), 0.0f);
        }
    }
    EXPECT_TRUE(validate_scene(s, "x").ok());
}

TEST(LoadGltfTest, GltfWithEmbeddedBuffer) {
    auto r = load_gltf_scene(data("quad.gltf"));
    ASSERT_TRUE(r.ok()) << r.error().message;
    check_quad_scene(r.value());
    EXPECT_EQ(r->name, data("quad.gltf"));
    EXPECT_EQ(r->sky.radiance, glm::vec3(0.3f));  // mesh-file defaults
    EXPECT_NEAR(r->camera.fov_y_deg, 50.0f, 1e-6f);
}

TEST(LoadGltfTest, GlbMadeFromTheGltf) {
    TempDir dir;
    const std::string path = dir.write("quad.glb", make_glb(fixture()));
    auto r = load_gltf_scene(path);
    ASSERT_TRUE(r.ok()) << r.error().message;
    check_quad_scene(r.value());
    // Through load_scene, and with an upper-case extension.
    const std::string upper = dir.write("QUAD.GLB", make_glb(fixture()));
    auto u = load_scene(upper);
    ASSERT_TRUE(u.ok()) << u.error().message;
    check_quad_scene(u.value());
}

TEST(LoadGltfTest, ExternalBufferIsFoundNextToTheFile) {
    TempDir dir;
    json j = fixture();
    const std::string uri = j["buffers"][0]["uri"].get<std::string>();
    dir.write("quad.bin", base64_decode(uri.substr(uri.find(',') + 1)));
    j["buffers"][0]["uri"] = "quad.bin";
    auto r = load_gltf_scene(dir.write("external.gltf", j.dump()));
    ASSERT_TRUE(r.ok()) << r.error().message;
    check_quad_scene(r.value());
    // And a missing one is an error naming it.
    j["buffers"][0]["uri"] = "missing.bin";
    const std::string path = dir.write("missing.gltf", j.dump());
    auto m = load_gltf_scene(path);
    ASSERT_FALSE(m.ok());
    EXPECT_EQ(m.error().message.rfind(path + ": ", 0), 0u) << m.error().message;
    EXPECT_TRUE(contains(m.error().message, "missing.bin")) << m.error().message;
}

TEST(LoadGltfTest, TruncatedGlb) {
    TempDir dir;
    const std::string glb = make_glb(fixture());
    const std::string path = dir.write("cut.glb", glb.substr(0, glb.size() - 40));
    auto r = load_gltf_scene(path);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().message, path + ": truncated GLB: header says " + std::to_string(glb.size()) +
                                     " bytes, file has " + std::to_string(glb.size() - 40));
    const std::string tiny = dir.write("tiny.glb", "glTF");
    auto t = load_gltf_scene(tiny);
    ASSERT_FALSE(t.ok());
    EXPECT_TRUE(contains(t.error().message, tiny + ": truncated GLB")) << t.error().message;
}

TEST(LoadGltfTest, GarbageGltf) {
    const std::string path = data("garbage.gltf");
    auto r = load_gltf_scene(path);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().message.rfind(path + ": ", 0), 0u) << r.error().message;
    EXPECT_GT(r.error().message.size(), path.size() + 10) << r.error().message;  // tinygltf's reason
    TempDir dir;
    auto g = load_gltf_scene(dir.write("garbage.glb", std::string(64, 'x')));
    ASSERT_FALSE(g.ok());
    EXPECT_TRUE(contains(g.error().message, "garbage.glb")) << g.error().message;
}

// Writes the fixture with `edit` applied and loads it.
Result<Scene> load_edited(const TempDir& dir, const std::function<void(json&)>& edit, std::string* path_out = nullptr) {
    json j = fixture();
    edit(j);
    const std::string path = dir.write("edited.gltf", j.dump());
    if (path_out) *path_out = path;
    return load_gltf_scene(path);
}

TEST(LoadGltfTest, BadContentIsAnErrorNotACrash) {
    TempDir dir;
    struct Case {
        std::function<void(json&)> edit;
        std::vector<std::string> expect;
    } cases[] = {
        {[](json& j) { j["meshes"][0]["primitives"][1]["mode"] = 1; }, {"mesh 'quad' primitive 1", "mode 1", "triangles"}},
        {[](json& j) { j["meshes"][0]["primitives"][0]["attributes"].erase("POSITION"); },
         {"mesh 'quad' primitive 0", "POSITION"}},
        {[](json& j) { j["accessors"][0]["count"] = 1000; }, {"mesh 'quad' primitive 0", "reads past the end"}},
        {[](json& j) { j["accessors"][0]["byteOffset"] = 4; }, {"mesh 'quad' primitive 0", "reads past the end"}},
        {[](json& j) { j["bufferViews"][1]["byteLength"] = 4000; }, {"reads past the end"}},
        {[](json& j) { j["accessors"][3]["count"] = 2; }, {"primitive 1", "index 2 out of range"}},
        {[](json& j) {
             j["accessors"][2]["componentType"] = 5126;  // float indices: 3 of them fit the 12 bytes
             j["accessors"][2]["count"] = 3;
         },
         {"integer component type"}},
        {[](json& j) { j["nodes"][1]["children"] = json::array({0}); }, {"own ancestor"}},
        {[](json& j) { j["meshes"][0]["primitives"][0]["material"] = 7; }, {"material 7"}},
        {[](json& j) { j["nodes"][0]["children"] = json::array({42}); }, {"node 42"}},
        {[](json& j) { j["extensionsRequired"] = json::array({"KHR_draco_mesh_compression"}); },
         {"KHR_draco_mesh_compression"}},
    };
    for (const Case& c : cases) {
        std::string path;
        auto r = load_edited(dir, c.edit, &path);
        ASSERT_FALSE(r.ok()) << c.expect[0];
        EXPECT_EQ(r.error().message.rfind(path + ": ", 0), 0u) << r.error().message;
        for (const std::string& e : c.expect) EXPECT_TRUE(contains(r.error().message, e)) << r.error().message;
    }
}

const Material* find_material(const Scene& s, const std::string& name) {
    for (const Material& m : s.materials)
        if (m.name == name) return &m;
    return nullptr;
}

// pbrMetallicRoughness: the fixture gives no roughnessFactor or metallicFactor, so glTF's
// defaults (1, 1) apply; specular is glTF's dielectric F0 0.04. The default material (the
// triangle) keeps the scene model's defaults: no specular lobe.
TEST(LoadGltfTest, MetallicRoughnessFactorsAndDefaults) {
    TempDir dir;
    auto plain = load_gltf_scene(data("quad.gltf"));
    ASSERT_TRUE(plain.ok()) << plain.error().message;
    const Material* red = find_material(*plain, "glowing-red");
    ASSERT_NE(red, nullptr);
    EXPECT_EQ(red->roughness, 1.0f);
    EXPECT_EQ(red->metalness, 1.0f);
    EXPECT_NEAR(red->specular, 0.04f, 1e-7f);
    const Material* grey = find_material(*plain, kDefaultMaterialName);
    ASSERT_NE(grey, nullptr);
    EXPECT_EQ(grey->roughness, 1.0f);
    EXPECT_EQ(grey->metalness, 0.0f);
    EXPECT_EQ(grey->specular, 0.0f);

    auto set = load_edited(dir, [](json& j) {
        j["materials"][0]["pbrMetallicRoughness"]["roughnessFactor"] = 0.25;
        j["materials"][0]["pbrMetallicRoughness"]["metallicFactor"] = 0.0;
        j["materials"][0]["extensions"]["KHR_materials_specular"] = {{"specularFactor", 0.5}};
    });
    ASSERT_TRUE(set.ok()) << set.error().message;
    red = find_material(*set, "glowing-red");
    ASSERT_NE(red, nullptr);
    EXPECT_EQ(red->roughness, 0.25f);
    EXPECT_EQ(red->metalness, 0.0f);
    EXPECT_NEAR(red->specular, 0.02f, 1e-7f);  // 0.04 x specularFactor 0.5
    EXPECT_EQ(red->translucency, 0.0f);  // no KHR_materials_transmission: opaque
}

// P23: KHR_materials_transmission's transmissionFactor is the translucency.
TEST(LoadGltfTest, TransmissionFactorIsTheTranslucency) {
    TempDir dir;
    auto set = load_edited(dir, [](json& j) {
        j["materials"][0]["extensions"]["KHR_materials_transmission"] = {{"transmissionFactor", 0.625}};
        j["materials"][0]["extensions"]["KHR_materials_volume"] = {{"thicknessFactor", 0.02}};  // not read
    });
    ASSERT_TRUE(set.ok()) << set.error().message;
    const Material* red = find_material(*set, "glowing-red");
    ASSERT_NE(red, nullptr);
    EXPECT_EQ(red->translucency, 0.625f);
}

TEST(LoadGltfTest, FactorsOutsideZeroToOneAreRefusedNamingTheMaterial) {
    TempDir dir;
    struct Case {
        std::function<void(json&)> edit;
        std::string expect;
    } cases[] = {
        {[](json& j) { j["materials"][0]["pbrMetallicRoughness"]["roughnessFactor"] = 1.5; }, "roughness 1.5"},
        {[](json& j) { j["materials"][0]["pbrMetallicRoughness"]["metallicFactor"] = -1; }, "metalness -1"},
        {[](json& j) { j["materials"][0]["extensions"]["KHR_materials_specular"] = {{"specularFactor", 40}}; },
         "specular 1.6"},
        {[](json& j) { j["materials"][0]["extensions"]["KHR_materials_specular"] = {{"specularFactor", "high"}}; },
         "specularFactor must be a number"},
        {[](json& j) { j["materials"][0]["extensions"]["KHR_materials_transmission"] = {{"transmissionFactor", 1.5}}; },
         "translucency 1.5"},
        {[](json& j) { j["materials"][0]["extensions"]["KHR_materials_transmission"] = {{"transmissionFactor", "clear"}}; },
         "transmissionFactor must be a number"},
    };
    for (const Case& c : cases) {
        std::string path;
        auto r = load_edited(dir, c.edit, &path);
        ASSERT_FALSE(r.ok()) << c.expect;
        EXPECT_TRUE(contains(r.error().message, path)) << r.error().message;
        EXPECT_TRUE(contains(r.error().message, "material 'glowing-red'")) << r.error().message;
        EXPECT_TRUE(contains(r.error().message, c.expect)) << r.error().message;
    }
}

TEST(LoadGltfTest, MirroringTransformKeepsWindingAndNormalsConsistent) {
    TempDir dir;
    auto r = load_edited(dir, [](json& j) { j["nodes"][2]["matrix"] = {-1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}; });
    ASSERT_TRUE(r.ok()) << r.error().message;
    const Mesh* copy = find_mesh(r.value(), "quad-2");
    ASSERT_TRUE(copy);
    EXPECT_TRUE(has_vertex(*copy, {-1, 0, 0}));
    for (size_t t = 0; t < copy->indices.size(); t += 3) {
        const Vertex& a = copy->vertices[copy->indices[t]];
        const Vertex& b = copy->vertices[copy->indices[t + 1]];
        const Vertex& c = copy->vertices[copy->indices[t + 2]];
        EXPECT_GT(glm::dot(glm::cross(b.position - a.position, c.position - a.position), a.normal), 0.0f);
        expect_near(a.normal, {0, 0, 1});  // a mirror in x leaves +z normals alone
    }
}

}  // namespace
}  // namespace cs
