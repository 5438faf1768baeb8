// load_scene: built-in names, dispatch by (case-insensitive) extension, and its errors.
#include "core/scene/scene.h"

#include <gtest/gtest.h>

#include <filesystem>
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
    fs::path operator/(const std::string& name) const { return path_ / name; }

private:
    fs::path path_;
};

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST(LoadSceneTest, BuiltIns) {
    auto demo = load_scene("demo");
    ASSERT_TRUE(demo.ok()) << demo.error().message;
    EXPECT_EQ(demo->name, "demo");
    auto cornell = load_scene("cornell");
    ASSERT_TRUE(cornell.ok()) << cornell.error().message;
    EXPECT_EQ(cornell->name, "cornell");
    EXPECT_EQ(cornell->triangle_count(), 32u);
    auto mirror = load_scene("cornell-mirror");
    ASSERT_TRUE(mirror.ok()) << mirror.error().message;
    EXPECT_EQ(mirror->name, "cornell-mirror");
    EXPECT_EQ(mirror->triangle_count(), 32u);
    for (const char* name : {"demo", "cornell", "cornell-mirror"}) {
        EXPECT_TRUE(is_builtin_scene_name(name)) << name;
        auto made = make_builtin_scene(name);
        ASSERT_TRUE(made.ok()) << name;
        EXPECT_EQ(made->name, name);
    }
    EXPECT_FALSE(is_builtin_scene_name("probe:sun"));
    EXPECT_FALSE(make_builtin_scene("cornel").ok());
}

TEST(LoadSceneTest, DispatchesOnExtension) {
    for (const char* f : {"box.obj", "quad.gltf", "json/full.json"}) {
        auto s = load_scene(data(f));
        ASSERT_TRUE(s.ok()) << f << ": " << s.error().message;
        EXPECT_EQ(s->name, data(f));
    }
}

TEST(LoadSceneTest, ExtensionIsCaseInsensitive) {
    TempDir dir;
    fs::copy_file(data("box.obj"), dir / "BOX.OBJ");
    fs::copy_file(data("box.mtl"), dir / "box.mtl");
    auto s = load_scene((dir / "BOX.OBJ").string());
    ASSERT_TRUE(s.ok()) << s.error().message;
    EXPECT_EQ(s->triangle_count(), 12u);
}

TEST(LoadSceneTest, UnknownExtensionNamesPathAndListsAccepted) {
    auto s = load_scene("town.fbx");
    ASSERT_FALSE(s.ok());
    const std::string& msg = s.error().message;
    EXPECT_TRUE(contains(msg, "town.fbx")) << msg;
    EXPECT_TRUE(contains(msg, ".fbx")) << msg;
    for (const char* accepted : {"demo", "'cornell'", "'cornell-mirror'", ".obj", ".gltf", ".glb", ".json"}) {
        EXPECT_TRUE(contains(msg, accepted)) << accepted << " not in: " << msg;
    }
    auto no_ext = load_scene("demoo");
    ASSERT_FALSE(no_ext.ok());
    EXPECT_TRUE(contains(no_ext.error().message, "demoo")) << no_ext.error().message;
    EXPECT_TRUE(contains(no_ext.error().message, "cornell")) << no_ext.error().message;
    EXPECT_FALSE(load_scene("").ok());
}

TEST(LoadSceneTest, MissingFile) {
    const std::string path = data("does-not-exist.obj");
    auto s = load_scene(path);
    ASSERT_FALSE(s.ok());
    EXPECT_EQ(s.error().message, path + ": no such file");
    // The loaders themselves say the same.
    EXPECT_EQ(load_obj_scene(path).error().message, path + ": no such file");
    EXPECT_EQ(load_gltf_scene(data("nope.glb")).error().message, data("nope.glb") + ": no such file");
    EXPECT_EQ(load_json_scene(data("nope.json")).error().message, data("nope.json") + ": no such file");
}

TEST(LoadSceneTest, DirectoryIsAnError) {
    TempDir dir;
    fs::create_directories(dir / "scene.json");
    auto s = load_scene((dir / "scene.json").string());
    ASSERT_FALSE(s.ok());
    EXPECT_TRUE(contains(s.error().message, "scene.json")) << s.error().message;
}

}  // namespace
}  // namespace cs
