// Path::transform_at, Capsule::endpoints_at, Scene::bounds and triangle_count.
#include "core/scene/scene.h"

#include <gtest/gtest.h>

#include <cmath>

namespace cs {
namespace {

glm::vec3 translation(const glm::mat4& m) { return glm::vec3(m[3]); }

void expect_near(glm::vec3 a, glm::vec3 b, float tol = 1e-4f) {
    EXPECT_NEAR(a.x, b.x, tol);
    EXPECT_NEAR(a.y, b.y, tol);
    EXPECT_NEAR(a.z, b.z, tol);
}

Path square_path(bool loop) {
    Path p;
    // Segments of 3, 4 and (back) 5 m: a 3-4-5 triangle, plus y variation on the way.
    p.waypoints = {{0, 0, 0}, {3, 0, 0}, {3, 1, 4}};
    p.speed_mps = 2.0f;
    p.loop = loop;
    return p;
}

TEST(PathTest, EmptyPathIsIdentity) {
    const Path p;
    EXPECT_TRUE(p.empty());
    EXPECT_EQ(p.transform_at(0.0), glm::mat4(1.0f));
    EXPECT_EQ(p.transform_at(12.5), glm::mat4(1.0f));
}

TEST(PathTest, StartsAtFirstWaypointAndReachesSecondAfterOneSegment) {
    const Path p = square_path(true);
    expect_near(translation(p.transform_at(0.0)), p.waypoints[0]);
    const double seg = 3.0;  // |w1 - w0|
    expect_near(translation(p.transform_at(seg / p.speed_mps)), p.waypoints[1]);
    // Half way along the first segment.
    expect_near(translation(p.transform_at(0.5 * seg / p.speed_mps)), {1.5f, 0.0f, 0.0f});
    // End of the second segment.
    const double seg2 = std::sqrt(1.0 + 16.0);
    expect_near(translation(p.transform_at((seg + seg2) / p.speed_mps)), p.waypoints[2]);
}

TEST(PathTest, LoopReturnsToStartAndRepeats) {
    const Path p = square_path(true);
    const double total = 3.0 + std::sqrt(17.0) + std::sqrt(1.0 + 9.0 + 16.0);
    const double period = total / p.speed_mps;
    expect_near(translation(p.transform_at(period)), p.waypoints[0]);
    // Half way along the closing segment (w2 -> w0).
    const double closing_mid = (3.0 + std::sqrt(17.0) + 0.5 * std::sqrt(26.0)) / p.speed_mps;
    expect_near(translation(p.transform_at(closing_mid)), 0.5f * (p.waypoints[2] + p.waypoints[0]));
    for (double t : {0.3, 1.7, 4.2}) {
        expect_near(translation(p.transform_at(t + 3.0 * period)), translation(p.transform_at(t)));
    }
    // Negative time wraps too.
    expect_near(translation(p.transform_at(-period + 0.5)), translation(p.transform_at(0.5)));
}

TEST(PathTest, OpenPathPingPongs) {
    const Path p = square_path(false);
    const double length = 3.0 + std::sqrt(17.0);
    const double t_end = length / p.speed_mps;
    expect_near(translation(p.transform_at(t_end)), p.waypoints[2]);
    // Coming back: 1 m before the end of the way out == 1 m after turning round.
    expect_near(translation(p.transform_at(t_end + 0.5)), translation(p.transform_at(t_end - 0.5)));
    expect_near(translation(p.transform_at(2.0 * t_end)), p.waypoints[0]);
    // Back on the first segment, 1 m from the start.
    expect_near(translation(p.transform_at(2.0 * t_end - 1.0 / p.speed_mps)), {1.0f, 0.0f, 0.0f});
}

TEST(PathTest, FaceTravelTurnsLocalZOntoTravelDirection) {
    Path p;
    p.waypoints = {{0, 0, 0}, {10, 0, 0}, {10, 0, 10}};
    p.loop = false;
    p.face_travel = true;
    p.speed_mps = 1.0f;
    // Travelling along +x: local +z maps to world +x.
    const glm::vec3 fwd = glm::vec3(p.transform_at(5.0) * glm::vec4(0, 0, 1, 0));
    expect_near(fwd, {1, 0, 0});
    // On the second segment, +z.
    expect_near(glm::vec3(p.transform_at(15.0) * glm::vec4(0, 0, 1, 0)), {0, 0, 1});
    // On the way back along the first segment: -x.
    expect_near(glm::vec3(p.transform_at(35.0) * glm::vec4(0, 0, 1, 0)), {-1, 0, 0});
    // Without face_travel there is no rotation.
    p.face_travel = false;
    expect_near(glm::vec3(p.transform_at(5.0) * glm::vec4(0, 0, 1, 0)), {0, 0, 1});
}

TEST(PathTest, BobIsAVerticalSine) {
    Path p;
    p.waypoints = {{1, 2, 3}};
    p.bob_height = 0.5f;
    p.bob_period_s = 4.0f;
    expect_near(translation(p.transform_at(0.0)), {1, 2, 3});
    expect_near(translation(p.transform_at(1.0)), {1, 2.5f, 3});
    expect_near(translation(p.transform_at(3.0)), {1, 1.5f, 3});
    expect_near(translation(p.transform_at(4.0)), {1, 2, 3});
}

TEST(CapsuleTest, EndpointsFollowPathTranslation) {
    Capsule c;
    c.base = {0.0f, 0.3f, 0.0f};
    c.height = 1.1f;
    c.path.waypoints = {{5, 1, 0}, {5, 1, 10}};
    c.path.speed_mps = 2.0f;
    c.path.face_travel = true;
    glm::vec3 a, b;
    c.endpoints_at(0.0, a, b);
    expect_near(a, {5, 1.3f, 0});
    expect_near(b, {5, 2.4f, 0});
    c.endpoints_at(2.5, a, b);
    expect_near(a, {5, 1.3f, 5});
    expect_near(b - a, {0, 1.1f, 0});
}

TEST(SceneTest, BoundsAndTriangleCount) {
    Scene s;
    s.materials.push_back({"m", glm::vec3(0.5f), glm::vec3(0.0f)});
    Mesh m;
    m.name = "tri";
    m.vertices = {{{0, 0, 0}, {0, 0, 1}, 0}, {{1, 0, 0}, {0, 0, 1}, 0}, {{0, 2, 0}, {0, 0, 1}, 0}};
    m.indices = {0, 1, 2};
    s.meshes.push_back(m);
    Mesh moving = m;
    moving.name = "moving";
    moving.dynamic = true;
    moving.path.waypoints = {{10, 0, 0}, {20, 0, 0}};
    s.meshes.push_back(moving);
    Capsule c;
    c.base = {0, 0.5f, -3};
    c.radius = 0.5f;
    c.height = 1.0f;
    s.capsules.push_back(c);

    EXPECT_EQ(s.triangle_count(), 2u);
    const Aabb b = s.bounds();
    // The moving mesh counts at t = 0 (translated to its first waypoint).
    expect_near(b.min, {-0.5f, 0.0f, -3.5f});
    expect_near(b.max, {11.0f, 2.0f, 0.0f});
    EXPECT_TRUE(Scene{}.bounds().empty());
    EXPECT_EQ(Scene{}.bounds().extent(), glm::vec3(0.0f));
}

TEST(SceneTest, CameraFramingSeesTheBounds) {
    Aabb b;
    b.extend({-1, 0, -2});
    b.extend({3, 2, 2});
    const Camera cam = camera_framing(b, 50.0f);
    expect_near(cam.target, {1, 1, 0});
    EXPECT_NEAR(cam.eye.x, 1.0f, 1e-5f);
    EXPECT_NEAR(cam.eye.y, 1.0f, 1e-5f);
    EXPECT_GT(cam.eye.z, b.max.z);  // in front, looking along -z
    const float radius = 0.5f * glm::length(b.extent());
    // The bounding sphere fits the vertical field of view.
    EXPECT_NEAR(std::asin(radius / (cam.eye.z - cam.target.z)), glm::radians(25.0f), 1e-4f);
    EXPECT_LT(cam.near_m, cam.eye.z - cam.target.z - radius);
    EXPECT_GT(cam.far_m, cam.eye.z - cam.target.z + radius);
}

}  // namespace
}  // namespace cs
