// validate_scene: each broken invariant gives an Error naming the source, the mesh (or other
// object) and the problem.
#include "core/scene/scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

namespace cs {
namespace {

Scene good_scene() {
    Scene s;
    s.name = "unit";
    s.materials.push_back({"grey", glm::vec3(0.5f), glm::vec3(0.0f)});
    Mesh m;
    m.name = "tri";
    m.vertices = {{{0, 0, 0}, {0, 0, 1}, 0}, {{1, 0, 0}, {0, 0, 1}, 0}, {{0, 1, 0}, {0, 0, 1}, 0}};
    m.indices = {0, 1, 2};
    s.meshes.push_back(m);
    Capsule c;
    c.name = "walker";
    s.capsules.push_back(c);
    s.camera.eye = {0, 0, 5};
    s.camera.target = {0, 0, 0};
    return s;
}

void expect_error(const std::function<void(Scene&)>& breakit, const std::vector<std::string>& parts) {
    Scene s = good_scene();
    breakit(s);
    const Status st = validate_scene(s, "src.json");
    ASSERT_FALSE(st.ok());
    EXPECT_NE(st.error().message.find("src.json"), std::string::npos) << st.error().message;
    for (const std::string& p : parts) {
        EXPECT_NE(st.error().message.find(p), std::string::npos) << "'" << p << "' not in: " << st.error().message;
    }
}

TEST(ValidateTest, GoodSceneAndBuiltInsPass) {
    EXPECT_TRUE(validate_scene(good_scene(), "src").ok());
    const Status demo = validate_scene(make_demo_scene(), "demo");
    EXPECT_TRUE(demo.ok()) << demo.error().message;
    const Status cornell = validate_scene(make_cornell_scene(), "cornell");
    EXPECT_TRUE(cornell.ok()) << cornell.error().message;
    const Status mirror = validate_scene(make_cornell_mirror_scene(), "cornell-mirror");
    EXPECT_TRUE(mirror.ok()) << mirror.error().message;
}

// The specular terms are factors in [0, 1]; outside it, or NaN, the error names the material
// and the field. The ends of the range pass.
TEST(ValidateTest, RefusesSpecularTermsOutsideZeroToOne) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    expect_error([](Scene& s) { s.materials[0].roughness = 1.5f; }, {"material 'grey'", "roughness 1.5", "[0, 1]"});
    expect_error([](Scene& s) { s.materials[0].roughness = -0.01f; }, {"material 'grey'", "roughness"});
    expect_error([=](Scene& s) { s.materials[0].roughness = nan; }, {"material 'grey'", "roughness nan"});
    expect_error([](Scene& s) { s.materials[0].metalness = 2.0f; }, {"material 'grey'", "metalness 2"});
    expect_error([=](Scene& s) { s.materials[0].metalness = nan; }, {"material 'grey'", "metalness"});
    expect_error([](Scene& s) { s.materials[0].specular = -1.0f; }, {"material 'grey'", "specular -1"});
    expect_error([=](Scene& s) { s.materials[0].specular = nan; }, {"material 'grey'", "specular"});
    expect_error([](Scene& s) { s.materials[0].translucency = 1.25f; }, {"material 'grey'", "translucency 1.25", "[0, 1]"});
    expect_error([](Scene& s) { s.materials[0].translucency = -0.5f; }, {"material 'grey'", "translucency -0.5"});
    expect_error([=](Scene& s) { s.materials[0].translucency = nan; }, {"material 'grey'", "translucency nan"});
    Scene ends = good_scene();
    ends.materials[0].roughness = 0.0f, ends.materials[0].metalness = 1.0f, ends.materials[0].specular = 1.0f;
    ends.materials[0].translucency = 1.0f;
    EXPECT_TRUE(validate_scene(ends, "src").ok());
    ends.materials[0].roughness = 1.0f, ends.materials[0].metalness = 0.0f, ends.materials[0].specular = 0.0f;
    EXPECT_TRUE(validate_scene(ends, "src").ok());
}

TEST(ValidateTest, CatchesBrokenInvariants) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    expect_error([](Scene& s) { s.meshes[0].indices = {0, 1, 3}; }, {"mesh 'tri'", "vertex 3 out of range"});
    expect_error([](Scene& s) { s.meshes[0].indices = {0, 1}; }, {"mesh 'tri'", "multiple of 3"});
    expect_error([](Scene& s) { s.meshes[0].vertices[1].material = 1; }, {"mesh 'tri'", "material 1 out of range"});
    expect_error([=](Scene& s) { s.meshes[0].vertices[2].position.y = nan; }, {"mesh 'tri'", "vertex 2", "not finite"});
    expect_error([=](Scene& s) { s.meshes[0].vertices[0].normal.x = inf; }, {"mesh 'tri'", "normal"});
    // Positions beyond kMaxSceneCoordinate (1e6 m), e.g. from a glTF, where no line is known.
    expect_error([](Scene& s) { s.meshes[0].vertices[1].position.x = 1e30f; },
                 {"mesh 'tri'", "vertex 1", "beyond the scene bound", "[-1e6, 1e6] m"});
    expect_error([](Scene& s) { s.capsules[0].base.z = -2e6f; }, {"capsule 'walker'", "base", "beyond the scene bound"});
    expect_error([](Scene& s) { s.point_lights.push_back({{0, 1e7f, 0}, {1, 1, 1}, 0.1f}); },
                 {"point light 0", "position", "beyond the scene bound"});
    expect_error([](Scene& s) { s.meshes[0].vertices[0].normal = glm::vec3(0.0f); }, {"mesh 'tri'", "normal is zero"});
    expect_error([](Scene& s) { s.meshes[0].vertices[0].normal = {0, 0, 3}; }, {"mesh 'tri'", "not unit length"});
    expect_error([](Scene& s) { s.capsules[0].radius = 0.0f; }, {"capsule 'walker'", "radius"});
    expect_error([](Scene& s) { s.camera.target = s.camera.eye; }, {"camera", "same point"});
    expect_error([](Scene& s) { s.camera.fov_y_deg = 0.0f; }, {"fov_y_deg"});
    expect_error([](Scene& s) { s.camera.fov_y_deg = 180.0f; }, {"fov_y_deg"});
    expect_error([=](Scene& s) { s.camera.eye.x = nan; }, {"camera", "finite"});
    expect_error([](Scene& s) { s.materials[0].albedo = {1.5f, 0, 0}; }, {"material 'grey'", "albedo"});
    expect_error([](Scene& s) { s.materials[0].emission = {-1, 0, 0}; }, {"material 'grey'", "emission"});
    expect_error([=](Scene& s) { s.sky.radiance.z = nan; }, {"sky"});
    expect_error([](Scene& s) { s.sun.direction = glm::vec3(0.0f); }, {"sun direction"});
    expect_error([](Scene& s) { s.point_lights.push_back({{0, 0, 0}, {-1, 1, 1}, 0.1f}); }, {"point light 0", "negative"});
    expect_error([](Scene& s) {
        s.meshes[0].dynamic = true;
        s.meshes[0].path.waypoints = {{0, 0, 0}, {1, 0, 0}};
        s.meshes[0].path.speed_mps = 0.0f;
    }, {"mesh 'tri'", "speed"});
}

TEST(ValidateTest, UsesSceneNameWhenSourceIsEmpty) {
    Scene s = good_scene();
    s.meshes[0].indices = {0, 1, 7};
    const Status st = validate_scene(s, "");
    ASSERT_FALSE(st.ok());
    EXPECT_EQ(st.error().message.rfind("unit: ", 0), 0u) << st.error().message;
}

}  // namespace
}  // namespace cs
