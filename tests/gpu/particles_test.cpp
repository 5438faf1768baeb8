// P22, particles (issue 16): the SH probe at a particle vertex against its definition (pi L under
// a uniform sky), the smoke's shadow on the ground below it (not beside it) and on itself, the
// same particles (hash) and image for the same frame time in two runs and through the capture
// codec's replay path, no particles = the image bit for bit as without P22, and the tile-binned
// draw = the brute-force walk bit for bit (overflowing tiles, screen edges, near the camera).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "captures/scene_codec.h"
#include "core/frame/renderer.h"
#include "core/passes/particles.h"
#include "core/passes/screen_diffuse.h"
#include "core/scene/particles.h"
#include "core/snapshot.h"
#include "gpu/gpu_test.h"
#include "shaders/shared/sh_visibility_cpp.h"
#include "gpu/test_scenes.h"

namespace cs::test {
namespace {

constexpr float kPi = 3.14159265f;

std::vector<gpu::GpuParticleVertexLight> vertex_light(Renderer& r) {
    const std::vector<std::byte> bytes = r.particles().vertex_light().read_back();
    std::vector<gpu::GpuParticleVertexLight> v(size_t(r.particles().count()) * PARTICLE_VERTICES);
    std::memcpy(v.data(), bytes.data(), v.size() * sizeof(v[0]));
    return v;
}

// A 16 m floor slab (top at y = 0) under the sun straight overhead (3 W/m^2) and a sky of 0.2.
Scene floor_scene() {
    Scene s;
    s.name = "test";
    s.materials = {{"grey", glm::vec3(0.5f), glm::vec3(0.0f)}};
    add_box(s, "floor", glm::vec3(-8.0f, -0.4f, -8.0f), glm::vec3(8.0f, 0.0f, 8.0f), 0);
    s.camera.eye = glm::vec3(0.0f, 7.0f, 9.0f);
    s.camera.target = glm::vec3(1.5f, 0.0f, 0.0f);
    s.sun.direction = glm::vec3(0.0f, 1.0f, 0.0f);
    s.sun.irradiance = glm::vec3(3.0f);
    s.sky.radiance = glm::vec3(0.2f);
    return s;
}

// A smoke column over (0, 0, 0), 1 to 5 m up: five balls of 0.4 m, each keeping 1000 particles
// a second for 2 s at rest, so the column stands within the first frames (the fixture renders
// at t = f / 30 s: 100 particles a ball by the fourth frame).
std::vector<ParticleEmitter> column() {
    std::vector<ParticleEmitter> balls;
    for (int i = 0; i < 5; ++i) {
        ParticleEmitter e;
        e.name = "column-" + std::to_string(i);
        e.position = glm::vec3(0.0f, 1.0f + float(i), 0.0f);
        e.radius = 0.4f;
        e.rate_per_s = 1000.0f;
        e.lifetime_s = 2.0f;
        e.velocity = glm::vec3(0.0f);
        e.spread_mps = 0.0f;
        e.size_start_m = 0.4f;
        e.size_end_m = 0.6f;
        e.albedo = glm::vec3(0.6f);
        e.opacity = 0.6f;
        balls.push_back(e);
    }
    return balls;
}

// Coarse cascades (16^3 of 0.5 m, 3 levels: 8, 16, 32 m) and small images keep these tests a few
// seconds a render on lavapipe.
const std::vector<std::string> kSets = {"cascades.count=3", "cascades.voxel_size=0.5", "cascades.resolution=16",
                                        "cascades.schedule=all", "trace.scale=1"};
constexpr uint32_t kW = 96, kH = 54;

// Mean of channel 0 over the 3 x 3 pixels around where world point p projects.
float at_world(const ImageSnapshot& image, const glm::mat4& view_proj, glm::vec3 p) {
    glm::vec4 c = view_proj * glm::vec4(p, 1.0f);
    const glm::vec2 ndc = glm::vec2(c) / c.w;
    const int x = int((ndc.x * 0.5f + 0.5f) * float(image.width)), y = int((ndc.y * 0.5f + 0.5f) * float(image.height));
    float sum = 0.0f;
    for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) sum += image.at(uint32_t(x + dx), uint32_t(y + dy), 0);
    return sum / 9.0f;
}

// Under a uniform sky of radiance L (no sun, nothing near), every vertex's isotropic irradiance
// is pi L: the six gathered directions each see the sky, c0 = 4 pi L Y0 and pi Y0 c0 = pi L.
// Float arithmetic only (no texture stores the sky): within 0.1 %.
TEST_F(RendererTest, AnUnoccludedShProbeGivesPiTimesTheSkyRadiance) {
    Scene s = floor_scene();
    s.meshes.clear();
    add_box(s, "pebble", glm::vec3(-0.1f), glm::vec3(0.1f), 0);  // 6 m away: nothing near the probe
    s.sun.irradiance = glm::vec3(0.0f);
    s.sky.radiance = glm::vec3(0.7f, 0.5f, 0.3f);
    ParticleEmitter e = column()[0];
    e.position = glm::vec3(4.0f, 4.0f, 4.0f);
    e.radius = 0.0f, e.rate_per_s = 10.0f;
    s.particles = {e};
    auto r = render(s, kSets, 2, kW, kH);
    ASSERT_GT(r->particles().count(), 0u);
    const auto light = vertex_light(*r);
    double worst = 0.0;
    for (const auto& v : light)
        for (int c = 0; c < 3; ++c) {
            const double want = kPi * s.sky.radiance[c];
            worst = std::max(worst, std::abs(v.irradiance[c] - want) / want);
        }
    std::printf("%zu vertices: worst relative error of the isotropic irradiance against pi L: %.2e\n", light.size(), worst);
    EXPECT_LT(worst, 1e-3);
}

// The probe behind the SH lobe view's particle mode: a view ray through a particle's centre
// picks it (the one drawn in front), and the probe records its vertices' SH from the same
// computation as their irradiance: pi Y0 c0 equals the vertex's isotropic irradiance (no sun) to
// float rounding (1e-5 relative). A particle 1 m over a sunlit floor (radiance 0.5 x 3 / pi =
// 0.48 from below, a sky of 0.2 above) must lean towards the floor: E(-y) > 1.3 E(+y) at every
// vertex (measured about 1.9). A ray beside every particle and a probe cleared give nothing.
TEST_F(RendererTest, TheProbeRecordsTheShOfTheParticleInFront) {
    Scene s = floor_scene();
    ParticleEmitter e = column()[0];
    e.position = glm::vec3(1.5f, 1.0f, 0.0f);
    e.radius = 0.0f, e.rate_per_s = 10.0f;
    s.particles = {e};
    s.sun.irradiance = glm::vec3(3.0f);
    auto r = render(s, kSets, 2, kW, kH);
    Particles& particles = r->particles();
    ASSERT_GT(particles.count(), 0u);
    const gpu::FrameConstants f = r->frame_constants(1 / 30.0, 0);
    ParticleRay ray;
    ray.view = f.view;
    ray.eye = glm::vec3(f.camera_position);
    ray.direction = glm::normalize(e.position - ray.eye);
    ray.scene_t = 1e30f;
    particles.set_probe(ray);
    r->render_frame(1 / 30.0);  // the same time: the same particles
    r->finish();
    const std::optional<ParticlePick> pick = particles.read_probe();
    ASSERT_TRUE(pick.has_value());
    const std::optional<ParticleHit> want = pick_particle(particles.uploaded(), f.view, ray.eye, ray.direction, 1e30f);
    ASSERT_TRUE(want.has_value());
    EXPECT_EQ(pick->hit.index, want->index);
    EXPECT_EQ(pick->hit.vertex, PARTICLE_VERTICES / 2) << "the ray through the centre is nearest the middle vertex";
    EXPECT_LT(glm::length(pick->centre - e.position), 0.05f);
    const auto light = vertex_light(*r);
    double worst_iso = 0.0, least_lean = 1e9;
    for (int v = 0; v < PARTICLE_VERTICES; ++v) {
        const ParticleVertexProbe& pv = pick->vertices[size_t(v)];
        const gpu::GpuParticleVertexLight& l = light[size_t(pick->hit.index) * PARTICLE_VERTICES + size_t(v)];
        const float sun_quarter = 0.25f * 3.0f * l.irradiance.a;  // the isotropic irradiance holds E_sun vis / 4
        for (int c = 0; c < 3; ++c) {
            const double iso = kPi * shv::SH_Y0 * pv.sh[size_t(c)].x + sun_quarter;
            worst_iso = std::max(worst_iso, std::abs(iso - l.irradiance[c]) / l.irradiance[c]);
        }
        EXPECT_LT(glm::length(pv.position - glm::vec3(pick->centre)), 1.5f * pick->half_size);
        const glm::vec4 lum = sh_luminance(pv.sh);
        const double below = shv::sh2_irradiance(lum, glm::vec3(0, -1, 0)), above = shv::sh2_irradiance(lum, glm::vec3(0, 1, 0));
        least_lean = std::min(least_lean, below / above);
    }
    std::printf("particle %d: worst relative gap between pi Y0 c0 (+ sun / 4) and the vertex's irradiance %.2e; "
                "least E(-y) / E(+y) %.2f\n", pick->hit.index, worst_iso, least_lean);
    EXPECT_LT(worst_iso, 1e-5);
    EXPECT_GT(least_lean, 1.3);

    ray.direction = glm::normalize(glm::vec3(-4.0f, 0.0f, 0.0f) - ray.eye);  // 5.5 m beside the particle
    particles.set_probe(ray);
    r->render_frame(1 / 30.0);
    r->finish();
    EXPECT_FALSE(particles.read_probe().has_value());
    particles.set_probe(std::nullopt);
    r->render_frame(1 / 30.0);
    r->finish();
    EXPECT_FALSE(particles.read_probe().has_value());
}

// The column between the sun (overhead) and the floor: the floor's irradiance (the screen
// trace's, which holds the shadowed sun) under the column falls below 0.5 of what it is 3 m to
// the side; the side's is within 3 % of the same floor without particles. Self shadowing: the
// lowest particles see less than half the sun the highest do (particle-light's sun visibility;
// measured 0.000 and 0.22 on this dense column).
TEST_F(RendererTest, AParticleColumnShadowsTheGroundBelowItAndNotBesideIt) {
    Scene with = floor_scene();
    with.particles = column();
    auto lit = render(floor_scene(), kSets, 4, kW, kH);
    const glm::mat4 vp = lit->frame_constants(0.0, 0).view_proj;
    const ImageSnapshot plain = snapshot_image(lit->screen_diffuse()->irradiance());
    auto smoky = render(with, kSets, 4, kW, kH);
    ASSERT_GE(smoky->particles().count(), 500u);
    const ImageSnapshot shadowed = snapshot_image(smoky->screen_diffuse()->irradiance());
    const glm::vec3 under(0.0f, 0.0f, 0.0f), beside(3.0f, 0.0f, 0.0f);
    const float ratio_under = at_world(shadowed, vp, under) / at_world(shadowed, vp, beside);
    const float ratio_beside = at_world(shadowed, vp, beside) / at_world(plain, vp, beside);
    const float ratio_under_plain = at_world(plain, vp, under) / at_world(plain, vp, beside);
    std::printf("under / beside: %.3f with the column, %.3f without; beside with / without: %.4f\n", ratio_under,
                ratio_under_plain, ratio_beside);
    EXPECT_LT(ratio_under, 0.5f);
    EXPECT_NEAR(ratio_under_plain, 1.0f, 0.03f);
    EXPECT_NEAR(ratio_beside, 1.0f, 0.03f);

    const auto light = vertex_light(*smoky);
    const auto& particles = smoky->particles().uploaded();
    std::vector<std::pair<float, float>> height_sun;  // (height, the centre vertex's sun visibility)
    for (size_t i = 0; i < particles.size(); ++i)
        height_sun.push_back({particles[i].position_size.y, light[i * PARTICLE_VERTICES + PARTICLE_VERTICES / 2].irradiance.w});
    std::sort(height_sun.begin(), height_sun.end());
    const size_t tenth = height_sun.size() / 10;
    double low = 0.0, high = 0.0;
    for (size_t i = 0; i < tenth; ++i) low += height_sun[i].second / double(tenth);
    for (size_t i = height_sun.size() - tenth; i < height_sun.size(); ++i) high += height_sun[i].second / double(tenth);
    std::printf("sun visibility: lowest tenth %.3f, highest tenth %.3f\n", low, high);
    EXPECT_LT(low, 0.5 * high);
    EXPECT_GT(high, 0.1);  // the top ball shades its own lower half: measured 0.22
}

// The same frame time gives the same particles, hash for hash, and the same final image, bit
// for bit: in two renderers, and in a renderer of the scene as a capture replays it (encoded
// into the capture's scene blob, layout 4, and decoded).
TEST_F(RendererTest, TheSameFrameTimeGivesTheSameParticlesAndImage) {
    Scene s = floor_scene();
    s.particles = column();
    s.particles[0].spread_mps = 0.8f;  // random spread: the counter-based hash must agree
    s.particles[0].velocity = glm::vec3(0.3f, 1.0f, 0.0f);
    auto first = render(s, kSets, 3, kW, kH);
    const std::string hash = first->particles().hash();
    const ImageSnapshot image = snapshot_image(first->radiance());
    EXPECT_EQ(first->particles().count(), simulate_particles(s, 2.0 / 30.0).size());  // the last frame's, all kept
    auto decoded = decode_scene(encode_scene(s), "replay");
    ASSERT_TRUE(decoded.ok()) << decoded.error().message;
    for (const Scene* scene : {&s, &decoded.value()}) {
        auto again = render(*scene, kSets, 3, kW, kH);
        EXPECT_EQ(again->particles().hash(), hash);
        EXPECT_EQ(again->particles().count(), first->particles().count());
        EXPECT_TRUE(snapshot_image(again->radiance()).pixels == image.pixels) << "final image differs";
    }
    // (A different time gives different particles: scene test Particles.SameTimeSameParticlesInAnyOrder.)
}

// The occlusion volume read back (Particles::volume_snapshot, what the cascades view draws) is
// the CPU particles splatted as particle_volume.comp does, restated here: each particle of
// half-width s and opacity a deposits tau (2/3) pi s^2 of extinction times volume (m^2, tau =
// -ln(1 - min(a, 0.99))), shared trilinearly by the 8 voxels around its centre, each share
// rounded to the R32UI's unit (1/4096 1/m). Asserted: the placement is the particles' bounds'
// cube (origin and voxel within 1e-5 m); every voxel within 1e-4 relative + 1 unit per
// particle touching it of the restated splat (float order and log differ in the last bits);
// the volume's integral within 0.1 % of the sum of the deposits (the column stands more than
// half a voxel inside the cube, so no share falls outside; rounding is < 1e-5 of it); the voxel
// holding each particle's centre non-zero, and every voxel whose centre is 2 voxels or more
// from every particle exactly 0. A scene without particles gives an empty snapshot.
TEST_F(RendererTest, TheOcclusionVolumeSnapshotIsTheParticlesSplatted) {
    Scene s = floor_scene();
    s.particles = column();
    auto r = render(s, kSets, 3, kW, kH);
    const auto& particles = r->particles().uploaded();
    ASSERT_GE(particles.size(), 300u);
    const ParticleVolumeSnapshot v = r->particles().volume_snapshot(3);
    ASSERT_FALSE(v.empty);
    EXPECT_EQ(v.particles, particles.size());
    const int res = v.resolution;
    ASSERT_EQ(res, 32);
    ASSERT_EQ(v.extinction.texels.size(), size_t(res) * res * res);

    glm::vec3 lo(1e30f), hi(-1e30f);
    for (const auto& p : particles) {
        lo = glm::min(lo, glm::vec3(p.position_size) - p.position_size.w);
        hi = glm::max(hi, glm::vec3(p.position_size) + p.position_size.w);
    }
    const float edge = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
    EXPECT_NEAR(v.voxel, edge / float(res), 1e-5f);
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(v.origin[a], 0.5f * (lo[a] + hi[a]) - 0.5f * edge, 1e-5f) << "axis " << a;

    // The splat, restated (in stored units, as the shader adds them).
    const float unit = v.extinction_unit, voxel = v.voxel;
    std::vector<double> want(v.extinction.texels.size(), 0.0);
    std::vector<int> touches(want.size(), 0);
    double deposited = 0.0;  // m^2
    for (const auto& p : particles) {
        const float size = p.position_size.w;
        const float tau = -std::log(1.0f - std::min(p.albedo_opacity.a, 0.99f));
        deposited += double(tau) * (2.0 / 3.0) * kPi * size * size;
        const float per_voxel = tau * (2.0f / 3.0f) * kPi * size * size / (voxel * voxel * voxel) / unit;
        const glm::vec3 c = (glm::vec3(p.position_size) - v.origin) / voxel - 0.5f;
        const glm::ivec3 base = glm::ivec3(glm::floor(c));
        const glm::vec3 f = c - glm::vec3(base);
        for (int k = 0; k < 8; ++k) {
            const glm::ivec3 o(k & 1, (k >> 1) & 1, k >> 2);
            const glm::ivec3 at = base + o;
            ASSERT_TRUE(glm::all(glm::greaterThanEqual(at, glm::ivec3(0))) && glm::all(glm::lessThan(at, glm::ivec3(res))))
                << "a share falls outside the cube";
            const glm::vec3 w3 = glm::mix(1.0f - f, f, glm::vec3(o));
            const size_t i = (size_t(at.z) * res + size_t(at.y)) * res + size_t(at.x);
            want[i] += std::floor(double(per_voxel * w3.x * w3.y * w3.z) + 0.5);
            ++touches[i];
        }
    }
    double total = 0.0, worst = 0.0;
    for (size_t i = 0; i < want.size(); ++i) {
        const double got = double(v.extinction.texels[i]) / unit;  // back to stored units
        total += double(v.extinction.texels[i]) * voxel * voxel * voxel;
        const double off = std::abs(got - want[i]);
        worst = std::max(worst, off / std::max(want[i], 1.0));
        EXPECT_LE(off, 1e-4 * want[i] + touches[i]) << "voxel " << i << ": " << got << " units, the splat " << want[i];
    }
    std::printf("%zu particles in %d^3 voxels of %.3f m: integral %.4f m^2 against %.4f deposited (%.2e off), worst voxel "
                "%.2e relative\n",
                particles.size(), res, double(voxel), total, deposited, std::abs(total / deposited - 1.0), worst);
    EXPECT_NEAR(total / deposited, 1.0, 1e-3);

    int far_voxels = 0;
    for (int z = 0; z < res; ++z)
        for (int y = 0; y < res; ++y)
            for (int x = 0; x < res; ++x) {
                const glm::vec3 centre = v.origin + (glm::vec3(x, y, z) + 0.5f) * voxel;
                float nearest = 1e30f;
                for (const auto& p : particles) nearest = std::min(nearest, glm::length(glm::vec3(p.position_size) - centre));
                if (nearest < 2.0f * voxel) continue;
                ++far_voxels;
                EXPECT_EQ(v.extinction.at(uint32_t(x), uint32_t(y), uint32_t(z), 0), 0.0f) << x << "," << y << "," << z;
            }
    EXPECT_GT(far_voxels, res * res * res / 2);  // the column is thin in its cube: most of it is far
    for (const auto& p : particles) {
        const glm::ivec3 at = glm::ivec3(glm::floor((glm::vec3(p.position_size) - v.origin) / voxel));
        EXPECT_GT(v.extinction.at(uint32_t(at.x), uint32_t(at.y), uint32_t(at.z), 0), 0.0f);
    }

    auto plain = render(floor_scene(), kSets, 2, kW, kH);
    const ParticleVolumeSnapshot none = plain->particles().volume_snapshot(2);
    EXPECT_TRUE(none.empty);
    EXPECT_TRUE(none.extinction.texels.empty());
}

// Without particles the frame runs none of P22's passes and its volume says "empty": the image
// is bit for bit the scene without emitters, and with particles.enabled=false the same. (That
// this is also the image of before P22 is what the committed sample capture demo-orbit guards:
// recorded before P22, replayed without particles, hash for hash; a volume that let 0.999 of
// the sun through when empty failed it and passed this test.)
TEST_F(RendererTest, NoParticlesIsTheImageBitForBitAsWithoutThem) {
    Scene s = floor_scene();
    auto plain = render(s, kSets, 3, kW, kH);
    const ImageSnapshot want = snapshot_image(plain->radiance());
    for (const auto* pass : {"particle-volume", "particle-light", "particle-bin", "particles"})
        ASSERT_NE(plain->graph().find_pass(pass), nullptr) << pass;
    s.particles = column();
    std::vector<std::string> off = kSets;
    off.push_back("particles.enabled=false");
    auto disabled = render(s, off, 3, kW, kH);
    EXPECT_EQ(disabled->particles().count(), 0u);
    EXPECT_TRUE(snapshot_image(disabled->radiance()).pixels == want.pixels) << "particles.enabled=false changed the image";
    auto on = render(s, kSets, 3, kW, kH);
    EXPECT_FALSE(snapshot_image(on->radiance()).pixels == want.pixels) << "the particles should show";
}

// Channel 0..2 non-zero anywhere in the pixel.
bool lit(const ImageSnapshot& image, uint32_t x, uint32_t y) {
    return image.at(x, y, 0) != 0.0f || image.at(x, y, 1) != 0.0f || image.at(x, y, 2) != 0.0f;
}

// The tile-binned draw (particle-bin) blends the same particles in the same order through the
// same code as the brute-force walk (particles.binning=false), so the images must be equal bit
// for bit, with the tiles' lists as sized by default and with a capacity between the least and
// the most particles a non-empty tile has, so that some tiles overflow (and walk the whole
// list) and others draw from a full list. The bins must also cull: some tile empty, none holds
// every particle (else a bin that lists everything everywhere would pass). The camera is close,
// so the column covers many tiles, some with a few of its particles, some with hundreds.
TEST_F(RendererTest, TheBinnedDrawIsTheBruteForceDrawBitForBit) {
    Scene s = floor_scene();
    s.particles = column();
    s.camera.eye = glm::vec3(0.5f, 3.0f, 3.5f);  // the column fills the image's height, a third of its width
    s.camera.target = glm::vec3(0.0f, 3.0f, 0.0f);
    auto binned = render(s, kSets, 4, kW, kH);
    const uint32_t count = binned->particles().count();
    ASSERT_GE(count, 500u);
    const ImageSnapshot want_binned = snapshot_image(binned->radiance());
    const ParticleBinStats stats = binned->particles().read_bin_stats();
    const std::vector<std::byte> bytes = binned->particles().bin_counts().read_back();
    std::vector<uint32_t> touching(stats.tiles);
    std::memcpy(touching.data(), bytes.data(), touching.size() * sizeof(uint32_t));
    uint32_t least = count;
    for (uint32_t c : touching)
        if (c > 0) least = std::min(least, c);
    std::printf("%u particles, %u tiles of %d px: %u empty, %u overflowed (capacity %u), the most a tile %u, the "
                "least of a non-empty tile %u\n", count, stats.tiles, PARTICLE_TILE, stats.empty, stats.overflowed,
                stats.capacity, stats.max_touching, least);
    EXPECT_EQ(stats.tiles, ((kW + 15) / 16) * ((kH + 15) / 16));
    EXPECT_GT(stats.empty, 0u);
    EXPECT_LT(stats.max_touching, count);
    ASSERT_LT(least + 1, stats.max_touching) << "no capacity between the least and the most";

    std::vector<std::string> brute = kSets;
    brute.push_back("particles.binning=false");
    auto reference = render(s, brute, 4, kW, kH);
    EXPECT_EQ(reference->particles().hash(), binned->particles().hash());
    const ImageSnapshot want = snapshot_image(reference->radiance());
    EXPECT_TRUE(want_binned.pixels == want.pixels) << "the binned draw differs from the brute-force walk";

    // The most a tile holds: no tile overflows; between the least and the most: some do.
    for (const uint32_t capacity : {stats.max_touching, (least + stats.max_touching) / 2}) {
        std::vector<std::string> sized = kSets;
        sized.push_back("particles.bin_capacity=" + std::to_string(capacity));
        auto r = render(s, sized, 4, kW, kH);
        const ParticleBinStats bins = r->particles().read_bin_stats();
        const uint32_t from_lists = bins.tiles - bins.empty - bins.overflowed;
        std::printf("capacity %u: %u tiles overflowed, %u drawn from their list (%llu particles listed)\n", capacity,
                    bins.overflowed, from_lists, static_cast<unsigned long long>(bins.listed));
        if (capacity == stats.max_touching) {
            EXPECT_EQ(bins.overflowed, 0u);
        } else {
            EXPECT_GT(bins.overflowed, 0u);
            EXPECT_GT(from_lists, 0u) << "no tile drew from its list";
        }
        EXPECT_TRUE(snapshot_image(r->radiance()).pixels == want.pixels)
            << "capacity " << capacity << ": the binned draw differs from the brute-force walk";
    }
}

// Billboards whose puff only reaches into the image from beyond its edges, one whose centre is
// nearer than the near plane (0.05 m, half-width 2 cm), one near and off screen to the left, and
// two centred behind the camera (which the draw skips): the binned image (the particles alone
// over black) equals the brute-force one bit for bit, and the particles do show where placed
// (every border row and column lit in the first scene; part of the image in the second).
TEST_F(RendererTest, TheBinnedDrawKeepsParticlesAtTheEdgesAndNearTheCamera) {
    const Scene base = floor_scene();
    const float tan_half = std::tan(glm::radians(base.camera.fov_y_deg) * 0.5f), aspect = float(kW) / float(kH);
    const glm::mat4 to_world = glm::inverse(glm::lookAt(base.camera.eye, base.camera.target, base.camera.up));
    // An emitter of a few particles at rest at NDC (x, y) (y down, as Vulkan's), `d` m along the view axis.
    auto puff = [&](const std::string& name, float x, float y, float d, float half_width) {
        ParticleEmitter e = column()[0];
        e.name = name;
        e.position = glm::vec3(to_world * glm::vec4(x * d * tan_half * aspect, -y * d * tan_half, -d, 1.0f));
        e.radius = 0.0f, e.rate_per_s = 10.0f;
        e.size_start_m = e.size_end_m = half_width;
        return e;
    };
    std::vector<std::string> alone = kSets;
    alone.push_back("particles.view=alone");
    std::vector<std::string> brute = alone;
    brute.push_back("particles.binning=false");
    auto compare = [&](const Scene& s, const char* what) {
        auto binned = render(s, alone, 2, kW, kH);
        EXPECT_GE(binned->particles().count(), uint32_t(s.particles.size()));
        const ImageSnapshot image = snapshot_image(binned->radiance());
        const ParticleBinStats stats = binned->particles().read_bin_stats();
        const ImageSnapshot want = snapshot_image(render(s, brute, 2, kW, kH)->radiance());
        EXPECT_TRUE(image.pixels == want.pixels) << what << ": the binned draw differs from the brute-force walk";
        std::printf("%s: %u particles, %u of %u tiles empty, the most a tile %u\n", what,
                    binned->particles().count(), stats.empty, stats.tiles, stats.max_touching);
        return image;
    };

    Scene edges = base;
    for (float x : {-1.05f, 1.05f})
        for (float y : {-1.1f, 0.0f, 1.1f}) edges.particles.push_back(puff("edge", x, y, 4.0f, 0.4f));
    for (float x : {-0.5f, 0.5f})
        for (float y : {-1.1f, 1.1f}) edges.particles.push_back(puff("edge", x, y, 4.0f, 0.4f));
    for (size_t i = 0; i < edges.particles.size(); ++i) edges.particles[i].name += std::to_string(i);
    const ImageSnapshot at_edges = compare(edges, "edges");
    bool left = false, right = false, top = false, bottom = false, centre = false;
    for (uint32_t y = 0; y < kH; ++y) left |= lit(at_edges, 0, y), right |= lit(at_edges, kW - 1, y);
    for (uint32_t x = 0; x < kW; ++x) top |= lit(at_edges, x, 0), bottom |= lit(at_edges, x, kH - 1);
    centre = lit(at_edges, kW / 2, kH / 2);
    EXPECT_TRUE(left && right && top && bottom) << left << right << top << bottom;
    EXPECT_FALSE(centre) << "the edge puffs should not reach the middle";

    Scene near = base;
    near.particles = {puff("inside-near-plane", 0.5f, 0.5f, 0.05f, 0.02f), puff("near-left", -1.2f, -0.3f, 0.4f, 0.3f),
                      puff("behind", 0.0f, 0.0f, -0.05f, 0.5f), puff("far-behind", 0.2f, 0.1f, -1.0f, 3.0f)};
    const ImageSnapshot at_near = compare(near, "near and behind the camera");
    uint32_t covered = 0;
    for (uint32_t y = 0; y < kH; ++y)
        for (uint32_t x = 0; x < kW; ++x) covered += lit(at_near, x, y) ? 1u : 0u;
    const float fraction = float(covered) / float(kW * kH);
    std::printf("near and behind: %.3f of the pixels lit\n", fraction);
    EXPECT_GT(fraction, 0.05f);
    EXPECT_LT(fraction, 0.95f);
    EXPECT_TRUE(lit(at_near, kW * 3 / 4, kH * 3 / 4)) << "the puff inside the near plane should show";
    EXPECT_TRUE(lit(at_near, 0, kH / 2)) << "the near puff off screen to the left should reach in";
}

}  // namespace
}  // namespace cs::test
