// JSON scene files: every key, paths relative to the JSON file, and an Error naming the file
// and the problem for each kind of bad input.
#include "core/scene/scene.h"

#include <gtest/gtest.h>

#include <filesystem>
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
    const fs::path& root() const { return path_; }
    std::string write(const std::string& name, const std::string& text) const {
        const fs::path p = path_ / name;
        std::ofstream(p, std::ios::binary) << text;
        return p.string();
    }

private:
    fs::path path_;
};

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

void expect_near(glm::vec3 a, glm::vec3 b, float tol = 1e-6f) {
    EXPECT_NEAR(a.x, b.x, tol);
    EXPECT_NEAR(a.y, b.y, tol);
    EXPECT_NEAR(a.z, b.z, tol);
}

TEST(LoadJsonTest, FullFileSetsEveryKey) {
    const std::string path = data("json/full.json");
    auto r = load_json_scene(path);
    ASSERT_TRUE(r.ok()) << r.error().message;
    const Scene& s = r.value();
    EXPECT_EQ(s.name, path);
    // "mesh": "../box.obj", relative to the JSON file's directory.
    EXPECT_EQ(s.triangle_count(), 12u);
    // "default_albedo" and "default_roughness" replaced the default material's only; "materials"
    // set what each entry names and left the rest as box.mtl gives it.
    int seen = 0;
    for (const Material& m : s.materials) {
        if (m.name == kDefaultMaterialName) {
            ++seen;
            expect_near(m.albedo, {0.5f, 0.6f, 0.7f});
            EXPECT_FLOAT_EQ(m.roughness, 0.3f);
            EXPECT_EQ(m.specular, 0.0f);
        } else if (m.name == "white") {
            ++seen;
            expect_near(m.albedo, glm::vec3(0.7f));
            EXPECT_FLOAT_EQ(m.roughness, 0.2f);  // not box.mtl's Ns 10 (0.639), nor default_roughness
            EXPECT_FLOAT_EQ(m.specular, 0.04f);
            EXPECT_EQ(m.metalness, 0.0f);
        } else if (m.name == "glow") {
            ++seen;
            expect_near(m.albedo, {0.1f, 0.2f, 0.3f});
            expect_near(m.emission, {5, 6, 7});
            EXPECT_EQ(m.metalness, 1.0f);
            EXPECT_EQ(m.roughness, 1.0f);  // box.mtl's glow has no Ns or Pr
            EXPECT_EQ(m.specular, 0.0f);
        }
    }
    EXPECT_EQ(seen, 3);
    expect_near(s.camera.eye, {3, 2, 5});
    expect_near(s.camera.target, {0.5f, 0.5f, 0.5f});
    EXPECT_FLOAT_EQ(s.camera.fov_y_deg, 45.0f);
    expect_near(s.sun.direction, {0, 1, 0});  // normalised from (0, 2, 0)
    expect_near(s.sun.irradiance, {1, 2, 3});
    EXPECT_FLOAT_EQ(s.sun.angular_diameter_deg, 1.5f);
    expect_near(s.sky.radiance, {0.1f, 0.2f, 0.3f});
    ASSERT_EQ(s.point_lights.size(), 2u);
    expect_near(s.point_lights[0].position, {0.5f, 0.9f, 0.5f});
    expect_near(s.point_lights[0].intensity, {10, 20, 30});
    EXPECT_FLOAT_EQ(s.point_lights[0].radius, 0.02f);
    expect_near(s.point_lights[1].position, {-1, 1, -1});
    expect_near(s.point_lights[1].intensity, {5, 5, 5});
    EXPECT_FLOAT_EQ(s.point_lights[1].radius, 0.05f);  // default
    // Params as text, in file order (not sorted).
    const std::vector<std::pair<std::string, ParamText>> expected = {
        {"gi.bounces", "2"}, {"exposure", "0.25"}, {"taa", "true"}, {"tonemap", "aces"}, {"tiny", "1e-07"}};
    EXPECT_EQ(s.params, expected);
    EXPECT_DOUBLE_EQ(std::stod(s.params[4].second), 1e-7);  // round-trips
}

TEST(LoadJsonTest, GltfMeshAndMeshFileDefaults) {
    auto r = load_json_scene(data("json/gltf_mesh.json"));
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_EQ(r->meshes.size(), 2u);
    EXPECT_EQ(r->sky.radiance, glm::vec3(0.0f));  // overridden
    EXPECT_GT(r->sun.irradiance.x, 0.0f);          // the mesh file's default sun stays
    EXPECT_NEAR(r->camera.fov_y_deg, 50.0f, 1e-6f);
    EXPECT_TRUE(r->params.empty());
}

TEST(LoadJsonTest, MeshPathIsRelativeToTheJsonFileNotTheWorkingDirectory) {
    TempDir dir;
    const fs::path root = dir.root();
    fs::create_directories(root / "sub" / "meshes");
    fs::copy_file(data("box.obj"), root / "sub" / "meshes" / "box.obj");
    fs::copy_file(data("box.mtl"), root / "sub" / "meshes" / "box.mtl");
    const std::string path = dir.write("sub/scene.json", R"({"mesh": "meshes/box.obj"})");
    auto r = load_json_scene(path);
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_EQ(r->triangle_count(), 12u);
    // An absolute mesh path works too.
    const std::string abs = dir.write("abs.json", "{\"mesh\": \"" + data("box.obj") + "\"}");
    auto a = load_json_scene(abs);
    ASSERT_TRUE(a.ok()) << a.error().message;
}

TEST(LoadJsonTest, TruncatedJsonHasALineNumber) {
    const std::string path = data("json/truncated.json");
    auto r = load_json_scene(path);
    ASSERT_FALSE(r.ok());
    // The file ends after line 4's newline: the parser runs out at line 5, column 1.
    EXPECT_EQ(r.error().message.rfind(path + ":5:1: ", 0), 0u) << r.error().message;
    EXPECT_TRUE(contains(r.error().message, "unexpected end of input")) << r.error().message;
}

TEST(LoadJsonTest, MalformedJsonHasLineAndColumn) {
    const std::string path = data("json/malformed.json");
    auto r = load_json_scene(path);
    ASSERT_FALSE(r.ok());
    // Line 3 is `  "sky": {"radiance": [0.1, 0.2 0.3]}`: nlohmann reports the last character it
    // read, the '3' of the unexpected 0.3 in column 35.
    EXPECT_EQ(r.error().message.rfind(path + ":3:35: ", 0), 0u) << r.error().message;
    EXPECT_TRUE(contains(r.error().message, "syntax error")) << r.error().message;
    EXPECT_FALSE(contains(r.error().message, "json.exception")) << r.error().message;
}

TEST(LoadJsonTest, UnknownKeyIsAnError) {
    const std::string path = data("json/unknown_key.json");
    auto r = load_json_scene(path);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().message,
              path + ": unknown key 'camra' (known: mesh, default_albedo, default_roughness, materials, camera, sun, sky, "
                     "point_lights, particles, params)");
}

TEST(LoadJsonTest, WrongTypeNamesTheKeyPath) {
    const std::string path = data("json/wrong_type.json");
    auto r = load_json_scene(path);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().message, path + ": 'sun.irradiance' must be an array of 3 numbers, got a string");
}

TEST(LoadJsonTest, ANonNumberInAVectorIsNamedByItsIndex) {
    const std::string path = data("json/eye_string.json");
    auto r = load_json_scene(path);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().message, path + ": 'camera.eye[2]' must be a number, got a string \"x\"");
}

TEST(LoadJsonTest, ANanVertexInTheMeshNamesBothFilesAndTheLine) {
    const std::string path = data("json/nan_mesh.json");
    auto r = load_json_scene(path);
    ASSERT_FALSE(r.ok());
    EXPECT_TRUE(contains(r.error().message, path + ": 'mesh': ")) << r.error().message;
    EXPECT_TRUE(contains(r.error().message, "nan_vertex.obj: vertex 3 (line 4): y coordinate 'nan' is not a finite number"))
        << r.error().message;
}

TEST(LoadJsonTest, ZeroSunDirectionIsAnError) {
    const std::string path = data("json/zero_sun.json");
    auto r = load_json_scene(path);
    ASSERT_FALSE(r.ok());
    EXPECT_TRUE(contains(r.error().message, path + ": 'sun.direction' must not be zero-length")) << r.error().message;
}

TEST(LoadJsonTest, OtherBadInputs) {
    TempDir dir;
    const std::string mesh = "\"mesh\": \"" + data("box.obj") + "\"";
    struct Case {
        std::string text;
        std::string expect;
    } cases[] = {
        {"{\"sky\": {}}", "missing required key 'mesh'"},
        {"{\"mesh\": 3}", "'mesh' must be a string, got a number"},
        {"{\"mesh\": \"box.fbx\"}", "'mesh' must name a .obj, .gltf or .glb file, got 'box.fbx'"},
        {"{\"mesh\": \"nothere.obj\"}", "nothere.obj: no such file"},
        {"[1, 2]", "the top level must be an object, got an array of 2"},
        {"{" + mesh + ", \"camera\": {\"eyee\": [1, 2, 3]}}", "unknown key 'camera.eyee' (known: eye, target, fov_y_deg)"},
        {"{" + mesh + ", \"camera\": {\"fov_y_deg\": 180}}", "'camera.fov_y_deg' must be in (0, 180)"},
        {"{" + mesh + ", \"camera\": {\"fov_y_deg\": 0}}", "'camera.fov_y_deg' must be in (0, 180)"},
        {"{" + mesh + ", \"camera\": {\"eye\": [1, 2]}}", "'camera.eye' must be an array of 3 numbers, got an array of 2"},
        {"{" + mesh + ", \"camera\": {\"eye\": [1, 1, 1], \"target\": [1, 1, 1]}}", "same point"},
        {"{" + mesh + ", \"camera\": [1]}", "'camera' must be an object, got an array of 1"},
        {"{" + mesh + ", \"sky\": {\"radiance\": [0.1, -0.2, 0.3]}}", "'sky.radiance' must not be negative"},
        {"{" + mesh + ", \"sun\": {\"irradiance\": [-1, 0, 0]}}", "'sun.irradiance' must not be negative"},
        {"{" + mesh + ", \"sun\": {\"direction\": [0, 1, \"up\"]}}", "'sun.direction[2]' must be a number, got a string \"up\""},
        {"{" + mesh + ", \"camera\": {\"target\": [null, 1, 2]}}", "'camera.target[0]' must be a number, got null"},
        {"{" + mesh + ", \"camera\": {\"eye\": [0, true, 2]}}", "'camera.eye[1]' must be a number, got a boolean true"},
        {"{" + mesh + ", \"point_lights\": [{\"position\": [0, [1], 0], \"intensity\": [1, 1, 1]}]}",
         "'point_lights[0].position[1]' must be a number, got an array of 1"},
        {"{" + mesh + ", \"default_albedo\": [1.2, 0.5, 0.5]}", "'default_albedo' must be in [0, 1]"},
        {"{" + mesh + ", \"default_albedo\": [-0.1, 0.5, 0.5]}", "'default_albedo' must be in [0, 1]"},
        {"{" + mesh + ", \"default_roughness\": 1.5}", "'default_roughness' must be in [0, 1], got 1.5"},
        {"{" + mesh + ", \"default_roughness\": \"low\"}", "'default_roughness' must be a number, got a string"},
        {"{" + mesh + ", \"materials\": [1]}", "'materials' must be an object, got an array of 1"},
        {"{" + mesh + ", \"materials\": {\"white\": 0.5}}", "'materials.white' must be an object, got a number"},
        {"{" + mesh + ", \"materials\": {\"white\": {\"roughness\": -0.1}}}",
         "'materials.white.roughness' must be in [0, 1], got -0.1"},
        {"{" + mesh + ", \"materials\": {\"white\": {\"metalness\": 2}}}", "'materials.white.metalness' must be in [0, 1], got 2"},
        {"{" + mesh + ", \"materials\": {\"white\": {\"specular\": 1.01}}}", "'materials.white.specular' must be in [0, 1]"},
        {"{" + mesh + ", \"materials\": {\"white\": {\"translucency\": 1.5}}}",
         "'materials.white.translucency' must be in [0, 1], got 1.5"},
        {"{" + mesh + ", \"materials\": {\"white\": {\"translucency\": \"half\"}}}",
         "'materials.white.translucency' must be a number, got a string"},
        {"{" + mesh + ", \"materials\": {\"white\": {\"albedo\": [2, 0, 0]}}}", "'materials.white.albedo' must be in [0, 1]"},
        {"{" + mesh + ", \"materials\": {\"white\": {\"emission\": [-1, 0, 0]}}}",
         "'materials.white.emission' must not be negative"},
        {"{" + mesh + ", \"materials\": {\"white\": {\"gloss\": 1}}}",
         "unknown key 'materials.white.gloss' (known: albedo, emission, roughness, metalness, specular, translucency)"},
        {"{" + mesh + ", \"materials\": {\"whit\": {\"roughness\": 0.5}}}",
         "'materials.whit': the mesh file '" + data("box.obj") + "' has no material 'whit' (its materials: 'white', 'glow', '(default)')"},
        {"{" + mesh + ", \"point_lights\": {}}", "'point_lights' must be an array, got an object"},
        {"{" + mesh + ", \"point_lights\": [{\"intensity\": [1, 1, 1]}]}", "'point_lights[0]' needs a 'position'"},
        {"{" + mesh + ", \"point_lights\": [{\"position\": [0, 1, 0], \"intensity\": [1, -1, 1]}]}",
         "'point_lights[0].intensity' must not be negative"},
        {"{" + mesh + ", \"point_lights\": [{\"position\": [0, 1, 0], \"intensity\": [1, 1, 1], \"colour\": 1}]}",
         "unknown key 'point_lights[0].colour'"},
        {"{" + mesh + ", \"params\": {\"a\": [1, 2]}}", "'params.a' must be a number, a boolean or a string, got an array of 2"},
        {"{" + mesh + ", \"params\": {\"a\": null}}", "'params.a' must be a number, a boolean or a string, got null"},
        {"{" + mesh + ", \"sun\": {\"irradiance\": [1, 1, 1]}, \"sun\": {}}", "duplicate key 'sun'"},
        {"", "1:1: "},
        {"{" + mesh + ",\n\n  \"sky\": {\"radiance\": [1e999, 0, 0]}}", ""},
    };
    int i = 0;
    for (const Case& c : cases) {
        const std::string path = dir.write("case" + std::to_string(i++) + ".json", c.text);
        auto r = load_json_scene(path);
        ASSERT_FALSE(r.ok()) << c.text;
        EXPECT_EQ(r.error().message.rfind(path + ":", 0), 0u) << r.error().message;
        EXPECT_TRUE(contains(r.error().message, c.expect)) << "'" << c.expect << "' not in: " << r.error().message;
    }
}

}  // namespace
}  // namespace cs
