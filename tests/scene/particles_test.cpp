// P22's particle simulation and its scene-file entries: a pure function of (scene, t), particles
// born on the fixed timeline, and each bad emitter field refused with a message naming it.
#include "core/scene/particles.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace cs {
namespace {

namespace fs = std::filesystem;

std::string data(const std::string& rel) { return std::string(CONESCOPE_TEST_DATA) + "/scenes/" + rel; }
bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

Scene one_emitter(float rate, float life) {
    Scene s;
    s.name = "particles-test";
    ParticleEmitter e;
    e.name = "e";
    e.position = glm::vec3(1.0f, 2.0f, 3.0f);
    e.rate_per_s = rate;
    e.lifetime_s = life;
    e.spread_mps = 0.5f;
    e.acceleration = glm::vec3(0.0f, -1.0f, 0.0f);
    s.particles.push_back(e);
    return s;
}

TEST(Particles, SameTimeSameParticlesInAnyOrder) {
    const Scene demo = make_demo_scene();
    ASSERT_GE(demo.particles.size(), 4u);  // smoke and the three walkers' dust
    // Frames visited in a different order, with other times in between, give the same bytes:
    // nothing carries over between calls.
    const std::string at_7 = particle_hash(simulate_particles(demo, 7.25));
    const std::string at_3 = particle_hash(simulate_particles(demo, 3.0));
    EXPECT_EQ(particle_hash(simulate_particles(demo, 7.25)), at_7);
    EXPECT_EQ(particle_hash(simulate_particles(make_demo_scene(), 3.0)), at_3);
    EXPECT_NE(at_7, at_3);
    EXPECT_NE(particle_hash(simulate_particles(demo, 7.25 + 1.0 / 120.0)), at_7);  // particles move
}

TEST(Particles, BornOnTheFixedTimeline) {
    // rate 10/s, life 2 s: at t = 5.05 the particles k = 31..50 are alive (born at 3.1 .. 5.0 s;
    // k = 30, born at 3.0, is exactly 2.05 s old and gone), 20 in all = rate * life.
    const Scene s = one_emitter(10.0f, 2.0f);
    EXPECT_EQ(simulate_particles(s, 5.05).size(), 20u);
    EXPECT_EQ(simulate_particles(s, 0.05).size(), 1u);  // only k = 0 before the first 0.1 s
    EXPECT_TRUE(simulate_particles(s, -1.0).empty());
    // Closed form: particle k keeps its own random spawn; the newest particle is at its source
    // with age 0.05 s: within spread * age + 0.5 g age^2 of the emitter's position.
    const auto p = simulate_particles(s, 5.05);
    const glm::vec3 newest = glm::vec3(p.back().position_size);
    const float age = 0.05f;
    EXPECT_LE(glm::length(newest - glm::vec3(1.0f, 2.0f, 3.0f) - glm::vec3(0.0f, 1.0f, 0.0f) * age),
              0.5f * age + 0.5f * age * age + 1e-5f);
    // Opacity fades: the oldest is nearly out (age 1.95 of 2: envelope (1 - 0.975) / 0.3).
    EXPECT_NEAR(p.front().albedo_opacity.w, 0.5f * (1.0f - 0.975f) / 0.3f, 1e-4f);
}

TEST(Particles, NoTimeHasMoreThanTheBoundTheBuffersAreSizedBy) {
    // max_live_particles sizes the GPU buffers (issue 13): no time may exceed it, and it stays
    // within one particle an emitter of the true peak (ceil(rate x life) + 1).
    const Scene s = one_emitter(10.0f, 2.0f);
    EXPECT_EQ(max_live_particles(s), 21u);
    const Scene demo = make_demo_scene();
    const uint64_t bound = max_live_particles(demo);
    size_t peak = 0;
    for (int i = 0; i < 400; ++i) peak = std::max(peak, simulate_particles(demo, 0.0371 * i).size());
    std::printf("demo: peak %zu live particles over 14.8 s, bound %llu\n", peak, (unsigned long long)bound);
    EXPECT_LE(peak, bound);
    EXPECT_GE(peak + demo.particles.size() * 2, bound);
    EXPECT_EQ(max_live_particles(Scene{}), 0u);
}

TEST(Particles, MeshSurfaceSourceSpawnsOnTheMesh) {
    Scene s = one_emitter(50.0f, 1.0f);
    Mesh quad;
    quad.name = "floor";
    quad.vertices = {{{-1, 0, -1}}, {{1, 0, -1}}, {{1, 0, 1}}, {{-1, 0, 1}}};
    quad.indices = {0, 1, 2, 0, 2, 3};
    s.materials.push_back(Material{});
    s.meshes.push_back(quad);
    s.particles[0].mesh = "floor";
    s.particles[0].velocity = glm::vec3(0.0f);
    s.particles[0].spread_mps = 0.0f;
    s.particles[0].acceleration = glm::vec3(0.0f);
    ASSERT_TRUE(validate_scene(s, "test").ok());
    const auto p = simulate_particles(s, 0.99);
    ASSERT_EQ(p.size(), 50u);
    glm::vec3 lo(1e9f), hi(-1e9f);
    for (const auto& q : p) lo = glm::min(lo, glm::vec3(q.position_size)), hi = glm::max(hi, glm::vec3(q.position_size));
    EXPECT_EQ(lo.y, 0.0f);
    EXPECT_EQ(hi.y, 0.0f);
    EXPECT_GE(lo.x, -1.0f);
    EXPECT_LE(hi.x, 1.0f);
    EXPECT_GE(lo.z, -1.0f);
    EXPECT_LE(hi.z, 1.0f);
    EXPECT_GT(hi.x - lo.x, 1.0f);  // spread over the quad, not one point
    s.particles[0].mesh = "flor";
    auto st = validate_scene(s, "test");
    ASSERT_FALSE(st.ok());
    EXPECT_TRUE(contains(st.error().message, "particle emitter 'e': 'mesh' names no mesh of the scene ('flor')"))
        << st.error().message;
}

TEST(Particles, TooManyLiveParticlesIsRefused) {
    auto st = validate_scene(one_emitter(1e7f, 1.0f), "test");
    ASSERT_FALSE(st.ok());
    EXPECT_TRUE(contains(st.error().message, "'rate' times 'lifetime'")) << st.error().message;
}

TEST(Particles, JsonFileSetsEveryField) {
    auto r = load_json_scene(data("json/particles.json"));
    ASSERT_TRUE(r.ok()) << r.error().message;
    ASSERT_EQ(r->particles.size(), 1u);
    const ParticleEmitter& e = r->particles[0];
    EXPECT_EQ(e.name, "smoke");
    EXPECT_EQ(e.position, glm::vec3(0, 1, 0));
    EXPECT_EQ(e.radius, 0.2f);
    EXPECT_EQ(e.rate_per_s, 20.0f);
    EXPECT_EQ(e.lifetime_s, 3.0f);
    EXPECT_EQ(e.start_s, -0.5f);  // pre-warmed: running half a second at t = 0
    EXPECT_EQ(e.velocity, glm::vec3(0, 1, 0));
    EXPECT_EQ(e.spread_mps, 0.1f);
    EXPECT_EQ(e.acceleration, glm::vec3(0.1f, 0, 0));
    EXPECT_EQ(e.size_start_m, 0.1f);
    EXPECT_EQ(e.size_end_m, 0.5f);
    EXPECT_EQ(e.albedo, glm::vec3(0.5f, 0.5f, 0.6f));
    EXPECT_EQ(e.opacity, 0.4f);
    EXPECT_TRUE(simulate_particles(*r, -0.6).empty());  // before "start"
    EXPECT_EQ(simulate_particles(*r, 0.0).size(), 11u);  // k = 0 .. 10, born at -0.5 .. 0 s
}

TEST(Particles, JsonBadEmittersNameTheEmitterAndTheField) {
    const fs::path dir = fs::temp_directory_path() / ("conescope-particles-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    const std::string mesh = "\"mesh\": \"" + data("box.obj") + "\"";
    const std::string ok = "\"name\": \"smoke\", \"position\": [0, 1, 0]";
    struct Case {
        std::string particles, expect;
    } cases[] = {
        {"[{}]", "'particles[0]' needs a 'name'"},
        {"{}", "'particles' must be an array of emitters, got an object"},
        {"[{" + ok + ", \"rate\": 0}]", "'particles.smoke.rate' must be > 0 particles per second, got 0"},
        {"[{" + ok + ", \"lifetime\": -1}]", "'particles.smoke.lifetime' must be > 0 seconds, got -1"},
        {"[{" + ok + ", \"size_end\": 0}]", "'particles.smoke.size_end' must be > 0 metres"},
        {"[{" + ok + ", \"spread\": -0.1}]", "'particles.smoke.spread' must be >= 0 m/s"},
        {"[{" + ok + ", \"opacity\": 1.5}]", "'particles.smoke.opacity' must be in [0, 1], got 1.5"},
        {"[{" + ok + ", \"albedo\": [1, 2, 0]}]", "'particles.smoke.albedo' must be in [0, 1]"},
        {"[{" + ok + ", \"velocity\": [0, \"up\", 0]}]", "'particles.smoke.velocity[1]' must be a number"},
        {"[{" + ok + ", \"colour\": 1}]", "unknown key 'particles[0].colour'"},
        {"[{\"name\": \"smoke\"}]", "'particles.smoke' needs exactly one source"},
        {"[{" + ok + ", \"mesh\": \"x\"}]", "'particles.smoke' needs exactly one source"},
        {"[{" + ok + "}, {" + ok + "}]", "'particles[1]': the name 'smoke' is already used"},
        {"[{\"name\": \"s\", \"mesh\": \"nothere\"}]", "particle emitter 's': 'mesh' names no mesh of the scene"},
        {"[{" + ok + ", \"rate\": 1e6, \"lifetime\": 10}]", "'rate' times 'lifetime' is 1e+07 live particles"},
    };
    int i = 0;
    for (const Case& c : cases) {
        const std::string path = (dir / ("p" + std::to_string(i++) + ".json")).string();
        std::ofstream(path) << "{" + mesh + ", \"particles\": " + c.particles + "}";
        auto r = load_json_scene(path);
        ASSERT_FALSE(r.ok()) << c.particles;
        EXPECT_EQ(r.error().message.rfind(path + ":", 0), 0u) << r.error().message;
        EXPECT_TRUE(contains(r.error().message, c.expect)) << "'" << c.expect << "' not in: " << r.error().message;
    }
    fs::remove_all(dir);
}

}  // namespace
}  // namespace cs
