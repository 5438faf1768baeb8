#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "workbench/camera_path.h"

namespace cs::test {
namespace {

Camera base_camera() {
    Camera c;
    c.eye = {3.0f, 2.0f, 4.0f};
    c.target = {0.0f, 1.0f, 0.0f};
    return c;
}

TEST(CameraPath, StaticIsTheSceneCamera) {
    auto p = camera_path("static", base_camera(), 3, 1.0 / 30);
    ASSERT_TRUE(p.ok());
    ASSERT_EQ(p->size(), 3u);
    for (const auto& c : *p) EXPECT_EQ(c.eye, base_camera().eye);
}

TEST(CameraPath, OrbitKeepsRadiusAndHeightAndTurnsOncePer12Seconds) {
    const int frames = 361;
    auto p = camera_path("orbit", base_camera(), frames, 1.0 / 30);
    ASSERT_TRUE(p.ok());
    const Camera b = base_camera();
    for (const auto& c : *p) {
        EXPECT_NEAR(std::hypot(c.eye.x - b.target.x, c.eye.z - b.target.z), 5.0, 1e-4);
        EXPECT_FLOAT_EQ(c.eye.y, b.eye.y);
        EXPECT_EQ(c.target, b.target);
    }
    // Frame 360 is 12 s later: back where it started (within float rounding).
    EXPECT_NEAR(glm::length((*p)[360].eye - b.eye), 0.0, 1e-4);
    // Frame 90 is 3 s: a quarter turn.
    const glm::vec3 o0 = b.eye - b.target, o90 = (*p)[90].eye - b.target;
    EXPECT_NEAR(o0.x * o90.x + o0.z * o90.z, 0.0, 1e-3);
}

TEST(CameraPath, WalkMovesForwardAt1_4MetresPerSecond) {
    auto p = camera_path("walk", base_camera(), 31, 1.0 / 30);
    ASSERT_TRUE(p.ok());
    const glm::vec3 moved = (*p)[30].eye - base_camera().eye;
    EXPECT_NEAR(glm::length(moved), 1.4, 1e-4);
    EXPECT_FLOAT_EQ(moved.y, 0.0f);
    EXPECT_NEAR(glm::length(((*p)[30].target - base_camera().target) - moved), 0.0, 1e-5);  // target moves with it
}

TEST(CameraPath, FileGivesOneCameraPerFrameAndNamesWhatIsWrong) {
    const auto path = std::filesystem::temp_directory_path() / "cs-camera-path-test.json";
    auto write = [&](const std::string& text) { std::ofstream(path) << text; };
    write(R"({"frames": [{"eye": [1,2,3], "target": [0,0,0], "fov_y_deg": 40}, {"eye": [2,2,3], "target": [0,0,0]}]})");
    auto p = camera_path(path.string(), base_camera(), 2, 1.0 / 30);
    ASSERT_TRUE(p.ok()) << p.error().message;
    EXPECT_EQ((*p)[0].fov_y_deg, 40.0f);
    EXPECT_EQ((*p)[1].fov_y_deg, base_camera().fov_y_deg);
    EXPECT_EQ((*p)[1].eye, glm::vec3(2, 2, 3));

    auto expect_error = [&](const std::string& text, int frames, const std::string& fragment) {
        write(text);
        auto r = camera_path(path.string(), base_camera(), frames, 1.0 / 30);
        ASSERT_FALSE(r.ok()) << text;
        EXPECT_NE(r.error().message.find(fragment), std::string::npos) << r.error().message;
        EXPECT_NE(r.error().message.find("--camera-path"), std::string::npos);
    };
    expect_error(R"({"frames": [{"eye": [1,2,3], "target": [0,0,0]}]})", 2, "has 1 frames, the recording needs 2");
    expect_error(R"({"frames": [{"eye": [1,2], "target": [0,0,0]}]})", 1, "frames[0]: \"eye\" must be an array of 3 numbers");
    expect_error(R"({"frames": [{"target": [0,0,0]}]})", 1, "missing \"eye\"");
    expect_error(R"({"frames": [{"eye": [0,0,0], "target": [0,0,0]}]})", 1, "same point");
    expect_error(R"({"frames": [{"eye": [1,0,0], "target": [0,0,0], "fov_y_deg": 200}]})", 1, "fov_y_deg");
    expect_error("[1, 2", 1, "not valid JSON");
    expect_error("[]", 1, "\"frames\" array");
    std::filesystem::remove(path);
    auto missing = camera_path("/nonexistent/path.json", base_camera(), 1, 1.0 / 30);
    ASSERT_FALSE(missing.ok());
    EXPECT_NE(missing.error().message.find("cannot open"), std::string::npos);

    Camera down = base_camera();
    down.eye = {0, 5, 0};
    EXPECT_FALSE(camera_path("orbit", down, 1, 1.0 / 30).ok());
    EXPECT_FALSE(camera_path("walk", down, 1, 1.0 / 30).ok());
}

}  // namespace
}  // namespace cs::test
