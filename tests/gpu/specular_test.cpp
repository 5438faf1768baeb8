// P24, specular (issue 15): the SH cascades and the jump-flood distance fields read back from the
// GPU and checked against what they are defined to be, worked out here on the CPU from the same
// frame's face textures (the projection of shaders/shared/sh_cascade.glsl; a brute-force exact
// distance transform of the occupancy of shaders/shared/jump_flood.glsl).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <vector>

#include "core/cascades/cascades.h"
#include "core/cascades/cone_footprint.h"
#include "core/frame/renderer.h"
#include "core/passes/specular.h"
#include "core/snapshot.h"
#include "gpu/gpu_test.h"
#include "gpu/test_scenes.h"

// The shared GLSL, compiled as C++ (outside the anonymous namespace: it defines more than this
// file uses).
namespace cs::test::specular_shared {
using namespace cs::glsl;
#include "shaders/shared/jump_flood.glsl"
#include "shaders/shared/sh_cascade.glsl"
using glm::cos;
using glm::sin;
#include "shaders/shared/specular_brdf.glsl"
}  // namespace cs::test::specular_shared

namespace cs::test {
namespace {

namespace shared = specular_shared;

constexpr int kR = 32;

// Every render at cascade resolution kR.
class SpecularTest : public RendererTest {
public:
    std::unique_ptr<Renderer> render(const Scene& scene, std::vector<std::string> sets, int frames, uint32_t w = 32,
                                     uint32_t h = 32) {
        sets.push_back("cascades.resolution=" + std::to_string(kR));
        return RendererTest::render(scene, sets, frames, w, h);
    }
};

float at(const VolumeSnapshot& v, int slot, int l, int i, int j, int k, int c) {
    return v.at(uint32_t(slot * kR + i), uint32_t(l * kR + j), uint32_t(k), uint32_t(c));
}

// A room with a block, a small emitter and a point light: walls, solids, thin surfaces, and
// both kinds of light seed.
Scene lit_room() {
    Scene s;
    s.name = "test";
    s.materials = {{"white", glm::vec3(0.8f), glm::vec3(0.0f)}, {"lamp", glm::vec3(0.5f), glm::vec3(4.0f)}};
    s.camera.eye = glm::vec3(1.6f, 1.2f, 2.4f);
    s.camera.target = glm::vec3(1.6f, 1.0f, 0.0f);
    add_box(s, "room-outer", glm::vec3(0.2f), glm::vec3(3.0f), 0);
    add_box(s, "room-inner", glm::vec3(0.4f), glm::vec3(2.8f), 0, true);
    add_box(s, "block", {1.03f, 0.4f, 1.11f}, {1.77f, 1.52f, 1.98f}, 0);
    add_box(s, "lamp", {2.2f, 2.3f, 2.2f}, {2.5f, 2.5f, 2.5f}, 1);
    s.point_lights.push_back({glm::vec3(0.9f, 2.0f, 0.8f), glm::vec3(2.0f), 0.05f});
    s.sky.radiance = glm::vec3(0.2f);
    return s;
}

// Jump flooding (R/2 .. 1 and one more step of 1) against the exact Euclidean distance
// transform of the same seeds, brute force, per field and filled level.
TEST_F(SpecularTest, JumpFloodingMatchesTheExactDistanceTransform) {
    auto r = render(lit_room(), {"cascades.count=2", "cascades.voxel_size=0.1", "cascades.schedule=all"}, 2);
    auto& t = r->cascades()->textures();
    const VolumeSnapshot occ = snapshot_volume(t.occlusion), input = snapshot_volume(t.input),
                         dist = snapshot_volume(t.distance);
    const auto& constants = r->cascades()->constants();
    for (int l = 0; l < 2; ++l) {
        const glm::vec3 origin(constants.levels[l].origin_voxel);
        const float voxel = constants.levels[l].origin_voxel.w;
        std::vector<glm::ivec3> seeds[2];
        for (int k = 0; k < kR; ++k)
            for (int j = 0; j < kR; ++j)
                for (int i = 0; i < kR; ++i) {
                    bool occupied = false, emits = false;
                    for (int f = 0; f < 6; ++f) {
                        occupied = occupied || at(occ, f, l, i, j, k, 0) >= JFA_OCCUPIED;
                        for (int c = 0; c < 3; ++c) emits = emits || at(input, f, l, i, j, k, c) > 0.0f;
                    }
                    for (const PointLight& p : lit_room().point_lights)
                        emits = emits || glm::ivec3(glm::floor((p.position - origin) / voxel)) == glm::ivec3(i, j, k);
                    if (occupied) seeds[0].push_back({i, j, k});
                    if (emits) seeds[1].push_back({i, j, k});
                }
        for (int field = 0; field < 2; ++field) {
            ASSERT_GT(seeds[field].size(), 0u) << "level " << l << " field " << field;
            int within_one = 0, exact = 0, total = 0;
            double worst = 0.0;
            for (int k = 0; k < kR; ++k)
                for (int j = 0; j < kR; ++j)
                    for (int i = 0; i < kR; ++i) {
                        int best = 1 << 30;
                        for (const glm::ivec3& s : seeds[field]) {
                            const glm::ivec3 d = s - glm::ivec3(i, j, k);
                            best = std::min(best, d.x * d.x + d.y * d.y + d.z * d.z);
                        }
                        const double want = std::sqrt(double(best));
                        const double got = at(dist, 0, l, i, j, k, field);
                        const double err = std::abs(got - want);
                        worst = std::max(worst, err);
                        // RGBA16F keeps distances up to 64 voxels to 1/32 of a voxel.
                        exact += err <= 0.02 * std::max(1.0, want) ? 1 : 0;
                        within_one += err <= 1.0 ? 1 : 0;
                        ++total;
                    }
            std::printf("level %d %s field (%zu seeds): %.4f %% exact, %.4f %% within 1 voxel, worst error %.3f voxels\n",
                        l, field == 0 ? "geometry" : "lights", seeds[field].size(), 100.0 * exact / total,
                        100.0 * within_one / total, worst);
            EXPECT_GE(double(within_one) / total, 0.999) << "level " << l << " field " << field;
            EXPECT_GE(double(exact) / total, 0.99) << "level " << l << " field " << field;
            EXPECT_LT(worst, 2.0) << "level " << l << " field " << field;
        }
    }
}

// cascade-sh against its definition: per voxel, sum over faces of the face's rgba (Bounce-Bounce,
// plus Input's emission where emitters are lights) times the L1 projection of its cos^2 lobe.
TEST_F(SpecularTest, ShCascadeIsTheProjectionOfTheFaces) {
    auto r = render(lit_room(), {"cascades.count=2", "cascades.voxel_size=0.1", "cascades.schedule=all"}, 3);
    auto& t = r->cascades()->textures();
    const VolumeSnapshot bb = snapshot_volume(t.bounce_bounce), input = snapshot_volume(t.input),
                         sh = snapshot_volume(t.sh);
    double max_err = 0.0, largest = 0.0;
    for (int l = 0; l < 2; ++l)
        for (int k = 0; k < kR; ++k)
            for (int j = 0; j < kR; ++j)
                for (int i = 0; i < kR; ++i)
                    for (int c = 0; c < 4; ++c) {
                        glm::dvec4 want(0.0);
                        for (int f = 0; f < 6; ++f) {
                            double s = at(bb, f, l, i, j, k, c);
                            if (c < 3) s += at(input, f, l, i, j, k, c);  // the emitters are lights here
                            const glm::vec4 lobe = shared::sh_cascade_face_lobe(f);
                            for (int q = 0; q < 4; ++q) want[q] += lobe[q] * s;
                        }
                        for (int q = 0; q < 4; ++q) {
                            const double got = at(sh, q, l, i, j, k, c);
                            largest = std::max(largest, std::abs(want[q]));
                            max_err = std::max(max_err, std::abs(got - want[q]) / std::max(1.0, std::abs(want[q])));
                        }
                    }
    EXPECT_GT(largest, 0.1) << "the room should hold light";
    EXPECT_LT(max_err, 3e-3) << "relative to max(1, value) (RGBA16F storage)";
}


// --- The march and the combine, in the final image ------------------------------------------

Material mirror_material(glm::vec3 albedo, float roughness, float metalness, float specular) {
    Material m{"mirror", albedo, glm::vec3(0.0f)};
    m.roughness = roughness;
    m.metalness = metalness;
    m.specular = specular;
    return m;
}

// An 8 x 8 m floor slab (top at y = 0) of `floor`, seen from above at an angle, under a
// uniform sky of radiance 1.
Scene mirror_floor(const Material& floor) {
    Scene s;
    s.name = "test";
    s.materials = {floor, {"lamp", glm::vec3(0.0f), glm::vec3(5.0f)}};
    s.camera.eye = glm::vec3(0.0f, 1.2f, 2.0f);
    s.camera.target = glm::vec3(0.0f, 0.0f, -0.5f);
    add_box(s, "floor", glm::vec3(-4.0f, -0.3f, -4.0f), glm::vec3(4.0f, 0.0f, 4.0f), 0);
    s.sky.radiance = glm::vec3(1.0f);
    return s;
}

const std::vector<std::string> kFloorSets = {"cascades.count=3", "cascades.voxel_size=0.1", "cascades.schedule=all",
                                             "specular.march_image=true"};
constexpr uint32_t kW = 64, kH = 48;

// The floor's pixels: radiance (channel 0) and n.v, from each pixel's view ray against y = 0.
struct FloorPixel {
    uint32_t x, y;
    float radiance, n_dot_v;
};

std::vector<FloorPixel> floor_pixels(Renderer& r) {
    const ImageSnapshot radiance = snapshot_image(r.radiance()), normal = snapshot_image(r.gbuffer().normal);
    const glm::mat4 inv = r.frame_constants(0.0, 0).inv_view_proj;
    const glm::vec3 eye = r.camera().eye;
    std::vector<FloorPixel> pixels;
    for (uint32_t y = 0; y < kH; ++y)
        for (uint32_t x = 0; x < kW; ++x) {
            if (normal.at(x, y, 3) == 0.0f || normal.at(x, y, 1) < 0.99f) continue;
            const glm::vec2 ndc((x + 0.5f) / kW * 2.0f - 1.0f, (y + 0.5f) / kH * 2.0f - 1.0f);
            glm::vec4 far = inv * glm::vec4(ndc, 1.0f, 1.0f);
            const glm::vec3 dir = glm::normalize(glm::vec3(far) / far.w - eye);
            const glm::vec3 p = eye + dir * (-eye.y / dir.y);
            if (std::abs(p.x) > 3.0f || std::abs(p.z) > 3.0f) continue;  // off the slab's edges
            pixels.push_back({x, y, radiance.at(x, y, 0), glm::normalize(eye - p).y});
        }
    return pixels;
}

float schlick(float f0, float cos_theta) { return f0 + (1.0f - f0) * std::pow(1.0f - cos_theta, 5.0f); }

// Under a uniform sky L, a mirror floor reflects L times Schlick's Fresnel at each pixel's n.v
// (exact for a perfect mirror: the table's roughness-0 row); a dielectric one adds its diffuse,
// (1 - F) albedo L (the floor's irradiance is pi L). A metal mirror of F0 0.9 and a glass-like
// one of F0 0.04 over albedo 0.5.
TEST_F(SpecularTest, AMirrorUnderAUniformSkyReflectsTheSkyTimesFresnel) {
    struct Case {
        const char* name;
        Material m;
        float f0, diffuse_albedo;
    };
    const Case cases[] = {{"metal F0 0.9", mirror_material(glm::vec3(0.9f), 0.0f, 1.0f, 0.0f), 0.9f, 0.0f},
                          {"dielectric F0 0.04", mirror_material(glm::vec3(0.5f), 0.0f, 0.0f, 0.04f), 0.04f, 0.5f}};
    for (const Case& c : cases) {
        auto r = render(mirror_floor(c.m), kFloorSets, 2, kW, kH);
        const auto pixels = floor_pixels(*r);
        ASSERT_GT(pixels.size(), 500u);
        double worst = 0.0, mean = 0.0;
        for (const FloorPixel& p : pixels) {
            const float f = schlick(c.f0, p.n_dot_v);
            const float want = f + (1.0f - f) * c.diffuse_albedo;
            const double err = std::abs(p.radiance - want) / want;
            worst = std::max(worst, err);
            mean += err / double(pixels.size());
        }
        std::printf("%s: %zu floor pixels, relative error mean %.4f, worst %.4f\n", c.name, pixels.size(), mean, worst);
        EXPECT_LT(mean, 0.01) << c.name;
        EXPECT_LT(worst, 0.03) << c.name;
    }
}

// Energy: with albedo 1, diffuse plus specular return no more than arrives, for any F0 and
// roughness (under the uniform sky, at most the sky's radiance).
TEST_F(SpecularTest, DiffusePlusSpecularNeverReturnMoreThanArrives) {
    // One cone, several cones, and the cutoff's stand-in (roughness 0.9).
    for (auto [f0, roughness] : {std::pair{0.04f, 0.0f}, {1.0f, 0.0f}, {0.5f, 0.5f}, {1.0f, 0.9f}}) {
            auto r = render(mirror_floor(mirror_material(glm::vec3(1.0f), roughness, 0.0f, f0)), kFloorSets, 2, kW, kH);
            float brightest = 0.0f;
            for (const FloorPixel& p : floor_pixels(*r)) brightest = std::max(brightest, p.radiance);
            std::printf("albedo 1, F0 %.2f, roughness %.1f: brightest floor pixel %.4f (sky 1)\n", f0, roughness, brightest);
            EXPECT_LT(brightest, 1.02f) << "F0 " << f0 << " roughness " << roughness;
            EXPECT_GT(brightest, 0.9f) << "F0 " << f0 << " roughness " << roughness;
    }
}

// Rays that miss everything end in the sky within a bounded number of steps, and no cone ever
// takes more than specular.steps.
TEST_F(SpecularTest, TheMarchEndsForRaysThatMissEverything) {
    auto r = render(mirror_floor(mirror_material(glm::vec3(0.9f), 0.0f, 1.0f, 0.0f)), kFloorSets, 2, kW, kH);
    const ImageSnapshot march = snapshot_image(r->specular_images()->march);
    int sky = 0, most = 0;
    for (const FloorPixel& p : floor_pixels(*r)) {
        sky += march.at(p.x, p.y, 1) == -1.0f ? 1 : 0;
        most = std::max(most, int(march.at(p.x, p.y, 0)));
    }
    std::printf("mirror floor under an empty sky: %d floor pixels see the sky, most steps %d (limit 64)\n", sky, most);
    EXPECT_EQ(sky, int(floor_pixels(*r).size()));
    EXPECT_LE(most, 40);
    auto capped = render(mirror_floor(mirror_material(glm::vec3(0.9f), 0.0f, 1.0f, 0.0f)),
                         {"cascades.count=3", "cascades.voxel_size=0.1", "cascades.schedule=all", "specular.steps=4",
                          "specular.march_image=true"},
                         2, kW, kH);
    const ImageSnapshot few = snapshot_image(capped->specular_images()->march);
    for (uint32_t y = 0; y < kH; ++y)
        for (uint32_t x = 0; x < kW; ++x) ASSERT_LE(few.at(x, y, 0), 4.0f) << x << "," << y;
}

// A mirror floor with an emissive box standing 0.6 m above it: the box's mirror image lies where
// the reflected box projects, with the box's radiance times F0; around it, the sky's.
Scene mirror_and_lamp(float roughness) {
    Scene s = mirror_floor(mirror_material(glm::vec3(0.9f), roughness, 1.0f, 0.0f));
    s.sky.radiance = glm::vec3(0.0f);
    add_box(s, "lamp", glm::vec3(-0.3f, 0.6f, -1.3f), glm::vec3(0.3f, 1.2f, -0.7f), 1);
    return s;
}

TEST_F(SpecularTest, AMirrorShowsAnEmissiveBoxWhereItsReflectionProjects) {
    auto r = render(mirror_and_lamp(0.0f), kFloorSets, 2, kW, kH);
    const ImageSnapshot radiance = snapshot_image(r->radiance()), normal = snapshot_image(r->gbuffer().normal);
    const glm::mat4 view_proj = r->frame_constants(0.0, 0).view_proj;
    // The reflected box: y -> -y. Its projected bounding rectangle in pixels.
    glm::vec2 lo(1e9f), hi(-1e9f);
    for (int k = 0; k < 8; ++k) {
        const glm::vec3 p((k & 1) ? 0.3f : -0.3f, (k & 2) ? -1.2f : -0.6f, (k & 4) ? -0.7f : -1.3f);
        const glm::vec4 clip = view_proj * glm::vec4(p, 1.0f);
        const glm::vec2 px = (glm::vec2(clip) / clip.w * 0.5f + 0.5f) * glm::vec2(kW, kH);
        lo = glm::min(lo, px), hi = glm::max(hi, px);
    }
    int inside = 0, inside_lit = 0, outside = 0, outside_dark = 0;
    double inside_sum = 0.0;
    for (uint32_t y = 0; y < kH; ++y)
        for (uint32_t x = 0; x < kW; ++x) {
            if (normal.at(x, y, 3) == 0.0f || normal.at(x, y, 1) < 0.99f) continue;  // floor pixels only
            const glm::vec2 c(x + 0.5f, y + 0.5f);
            const float margin = 1.5f;  // pixels: the voxels' 0.1 m edges
            const float value = radiance.at(x, y, 0);
            if (c.x > lo.x + margin && c.x < hi.x - margin && c.y > lo.y + margin && c.y < hi.y - margin) {
                ++inside;
                inside_sum += value;
                inside_lit += value > 0.5f * 0.9f * 5.0f ? 1 : 0;
            } else if (c.x < lo.x - margin || c.x > hi.x + margin || c.y < lo.y - margin || c.y > hi.y + margin) {
                ++outside;
                outside_dark += value < 0.1f * 0.9f * 5.0f ? 1 : 0;
            }
        }
    const double ratio = inside / std::max(1, inside) > 0 ? inside_sum / inside / (0.9 * 5.0) : 0.0;
    std::printf("reflection rectangle x %.1f-%.1f y %.1f-%.1f: %d/%d pixels lit, mean / (F0 Le) = %.3f; %d/%d outside dark\n",
                lo.x, hi.x, lo.y, hi.y, inside_lit, inside, ratio, outside_dark, outside);
    ASSERT_GT(inside, 10);
    EXPECT_GE(inside_lit, int(0.9 * inside));
    EXPECT_NEAR(ratio, 1.0, 0.15) << "the reflection's radiance against F0 times the box's";
    EXPECT_GE(outside_dark, int(0.95 * outside));
}

// The march probe (the distance tab's spheres) records the GPU's own march at the probed texel:
// its steps and hit agree with the march image of the same frame, every step lies on the
// recorded ray with t growing, and the distance each step read is the distance texture's,
// sampled trilinearly on the CPU at the step's point (within 0.05 voxel: fp16 storage and
// lavapipe's 8-bit filter weights). Probing a floor pixel whose reflection meets the lamp, one
// that sees the sky, the lamp itself (no lobe), and no probe.
TEST_F(SpecularTest, TheMarchProbeRecordsTheGpusOwnMarch) {
    auto r = render(mirror_and_lamp(0.0f), kFloorSets, 2, kW, kH);
    SpecularPass& specular = *r->specular();
    EXPECT_FALSE(specular.read_probe().has_value()) << "no probe was set";
    const ImageSnapshot before = snapshot_image(r->specular_images()->march);
    // A floor pixel that meets the lamp (nearest the middle of those), one that sees the sky.
    std::optional<glm::uvec2> hits, sky;
    for (const FloorPixel& p : floor_pixels(*r)) {
        const float g = before.at(p.x, p.y, 1);
        if (g > 0.0f && (!hits || std::abs(int(p.x) - int(kW / 2)) < std::abs(int(hits->x) - int(kW / 2)))) hits = glm::uvec2(p.x, p.y);
        if (g == -1.0f && !sky) sky = glm::uvec2(p.x, p.y);
    }
    ASSERT_TRUE(hits && sky) << "the mirror shows no lamp, or no sky";

    Cascades& cascades = *r->cascades();
    int frame = 2;
    auto probe_at = [&](glm::uvec2 pixel) {
        specular.set_probe(pixel);
        r->render_frame(frame++ / 30.0);
        r->finish();
        return specular.read_probe();
    };
    const std::optional<MarchTrace> m = probe_at(*hits);
    ASSERT_TRUE(m.has_value());
    const ImageSnapshot march = snapshot_image(r->specular_images()->march);
    const VolumeSnapshot distance = snapshot_volume(cascades.textures().distance);
    const CascadePlacement pl = CascadePlacement::from(cascades.constants());
    std::printf("probe at (%u, %u): %zu steps, end %s, hit %.3f m (image: %g steps, hit %.3f m)\n", hits->x, hits->y,
                m->steps.size(), march_end_name(m->end), double(m->hit_distance), double(march.at(hits->x, hits->y, 0)),
                double(march.at(hits->x, hits->y, 1)));
    EXPECT_EQ(m->texel, *hits);
    EXPECT_EQ(m->cones, 1);
    EXPECT_EQ(m->end, MarchEnd::Covered) << march_end_name(m->end);
    EXPECT_EQ(float(m->steps.size()), march.at(hits->x, hits->y, 0));
    EXPECT_NEAR(m->hit_distance, march.at(hits->x, hits->y, 1), 2e-3f * std::max(1.0f, m->hit_distance));  // fp16
    EXPECT_GT(m->direction.y, 0.0f) << "a floor's reflection goes up";
    ASSERT_GE(m->steps.size(), 2u);
    float t_before = -1.0f, worst = 0.0f;
    int covers = 0;
    for (const MarchStep& st : m->steps) {
        EXPECT_GT(st.t, t_before);
        t_before = st.t;
        EXPECT_LT(glm::length(st.point - (m->origin + m->direction * st.t)), 1e-4f);
        ASSERT_GE(st.level, 0);
        ASSERT_LT(st.level, pl.count);
        const float voxel = pl.voxel[size_t(st.level)];
        const glm::vec4 field = sample_cascade(distance, pl.resolution, 0, st.level, (st.point - pl.level_min(st.level)) / voxel);
        worst = std::max(worst, std::abs(st.distance_m / voxel - std::min(field.r, field.g)));
        covers += st.action == MarchStepAction::Cover ? 1 : 0;
    }
    std::printf("probe steps against the distance texture: worst %.4f voxel; %d covering steps\n", double(worst), covers);
    EXPECT_LT(worst, 0.05f);
    EXPECT_GE(covers, 1);
    EXPECT_NEAR(m->steps.back().t, m->hit_distance, 0.5f) << "the march covered the lamp near where it first met it";

    const std::optional<MarchTrace> open = probe_at(*sky);
    ASSERT_TRUE(open.has_value());
    EXPECT_EQ(open->end, MarchEnd::Sky) << march_end_name(open->end);
    EXPECT_EQ(open->hit_distance, -1.0f);
    // The lamp itself: its material has no lobe, so nothing is marched.
    const glm::vec4 clip = r->frame_constants(0.0, 0).view_proj * glm::vec4(0.0f, 0.9f, -0.7f, 1.0f);
    const glm::uvec2 lamp = glm::uvec2((glm::vec2(clip) / clip.w * 0.5f + 0.5f) * glm::vec2(kW, kH));
    const std::optional<MarchTrace> none = probe_at(lamp);
    ASSERT_TRUE(none.has_value());
    EXPECT_EQ(none->end, MarchEnd::NoLobe) << march_end_name(none->end);
    EXPECT_TRUE(none->steps.empty());
    specular.set_probe(std::nullopt);
    r->render_frame(frame / 30.0);
    r->finish();
    EXPECT_FALSE(specular.read_probe().has_value());
}

// specular.march_image (off by default, set by the two march views) keeps the per-pixel march
// image; without it the image is 1 x 1 and never written, and the final image is bit for bit
// the same (the march image feeds nothing but views).
TEST_F(SpecularTest, WithoutTheMarchImageTheFinalImageIsTheSame) {
    auto kept = render(mirror_and_lamp(0.0f), kFloorSets, 2, kW, kH);
    ASSERT_TRUE(kept->specular_images()->march_kept);
    EXPECT_EQ(kept->specular_images()->march.desc().width, kW);
    const ImageSnapshot with = snapshot_image(kept->radiance());
    kept.reset();
    std::vector<std::string> sets = kFloorSets;
    sets.pop_back();  // specular.march_image at its default
    auto lean = render(mirror_and_lamp(0.0f), sets, 2, kW, kH);
    EXPECT_FALSE(lean->specular_images()->march_kept);
    EXPECT_EQ(lean->specular_images()->march.desc().width, 1u);
    EXPECT_EQ(lean->specular_images()->march.desc().height, 1u);
    EXPECT_EQ(snapshot_image(lean->radiance()).pixels, with.pixels);
}

// Raising roughness blurs the reflection: the contrast of the reflected box (standard deviation
// over the floor's pixels, relative to their mean) goes down at each step, through the one-cone
// range into the several-cone one. Measured at the defaults (8 cones): 3.117, 3.113, 2.055,
// 1.736; with 4 cones 0.7 came out at 2.37 against 2.32 at 0.5 (the few fixed cones part on a
// wide lobe into displaced copies rather than a blur), which is why the default is 8.
TEST_F(SpecularTest, RougherMirrorsBlurTheReflection) {
    double previous = 1e9;
    for (float roughness : {0.0f, 0.3f, 0.5f, 0.7f}) {
        auto r = render(mirror_and_lamp(roughness), kFloorSets, 2, kW, kH);
        const auto pixels = floor_pixels(*r);
        double mean = 0.0, var = 0.0;
        for (const FloorPixel& p : pixels) mean += p.radiance / double(pixels.size());
        for (const FloorPixel& p : pixels) var += (p.radiance - mean) * (p.radiance - mean) / double(pixels.size());
        const double contrast = std::sqrt(var) / std::max(mean, 1e-6);
        std::printf("roughness %.1f: reflection contrast (std / mean over the floor) %.3f\n", roughness, contrast);
        EXPECT_LT(contrast, previous) << "roughness " << roughness;
        previous = contrast;
    }
}

// specular.enabled=false gives the image as it was before specular existed: bit for bit on a
// scene with gloss, against the same scene with every material's specular terms at zero.
TEST_F(SpecularTest, SpecularOffIsTheDiffuseImage) {
    Scene glossy = lit_room();
    glossy.materials[0].roughness = 0.2f;
    glossy.materials[0].specular = 0.04f;
    auto off = render(glossy, {"cascades.count=2", "cascades.voxel_size=0.1", "specular.enabled=false"}, 3, kW, kH);
    const ImageSnapshot a = snapshot_image(off->radiance());
    auto plain = render(lit_room(), {"cascades.count=2", "cascades.voxel_size=0.1"}, 3, kW, kH);
    const ImageSnapshot b = snapshot_image(plain->radiance());
    auto on = render(glossy, {"cascades.count=2", "cascades.voxel_size=0.1"}, 3, kW, kH);
    const ImageSnapshot c = snapshot_image(on->radiance());
    double differ = 0.0, gloss = 0.0;
    for (size_t i = 0; i < a.pixels.size(); ++i) {
        differ = std::max(differ, double(std::abs(a.pixels[i] - b.pixels[i])));
        gloss = std::max(gloss, double(std::abs(c.pixels[i] - b.pixels[i])));
    }
    EXPECT_EQ(differ, 0.0) << "specular off against no specular material";
    EXPECT_GT(gloss, 0.01) << "specular on must change a glossy scene";
}

// A point light's highlight on a rough metal floor (F0 0.9, roughness 0.3, no sky: the floor's
// radiance is the highlight alone, its diffuse factor 0) against GGX worked out here from the
// shared BRDF (shaders/shared/specular_brdf.glsl) at every floor pixel; and a slab between the
// light and the floor shadows it (through the distance field, field_visibility).
TEST_F(SpecularTest, APointLightsHighlightIsGgxAndTheFieldShadowsIt) {
    namespace b = shared;
    const glm::vec3 light(0.0f, 1.0f, -1.0f);
    const float intensity = 10.0f;
    auto scene = [&](bool blocked) {
        Scene s = mirror_floor(mirror_material(glm::vec3(0.9f), 0.3f, 1.0f, 0.0f));
        s.sky.radiance = glm::vec3(0.0f);
        s.point_lights.push_back({light, glm::vec3(intensity), 0.02f});
        // A black slab: its underside, which the floor reflects, sends nothing back.
        s.materials.push_back({"black", glm::vec3(0.0f), glm::vec3(0.0f)});
        if (blocked) add_box(s, "slab", glm::vec3(-0.2f, 0.6f, -1.2f), glm::vec3(0.2f, 0.7f, -0.8f), 2);
        return s;
    };
    auto open_r = render(scene(false), kFloorSets, 2, kW, kH);
    // The roughness the pass reads: the G-buffer's RGBA8 holds 0.3 as 76/255.
    const ImageSnapshot material = snapshot_image(open_r->gbuffer().material);
    const glm::vec3 eye = open_r->camera().eye;
    const glm::mat4 inv = open_r->frame_constants(0.0, 0).inv_view_proj;
    const ImageSnapshot open_img = snapshot_image(open_r->radiance());
    const ImageSnapshot open_depth = snapshot_image(open_r->gbuffer().depth);
    const std::vector<FloorPixel> pixels = floor_pixels(*open_r);
    open_r.reset();  // its parameters go with the next render
    auto blocked_r = render(scene(true), kFloorSets, 2, kW, kH);
    const ImageSnapshot blocked_img = snapshot_image(blocked_r->radiance());
    const ImageSnapshot blocked_depth = snapshot_image(blocked_r->gbuffer().depth);
    double worst = 0.0, peak = 0.0;
    int compared = 0, shadowed = 0, shadowed_dark = 0, beside = 0, beside_kept = 0;
    for (const FloorPixel& px : pixels) {
        const glm::vec2 ndc((px.x + 0.5f) / kW * 2.0f - 1.0f, (px.y + 0.5f) / kH * 2.0f - 1.0f);
        glm::vec4 far = inv * glm::vec4(ndc, 1.0f, 1.0f);
        const glm::vec3 dir = glm::normalize(glm::vec3(far) / far.w - eye);
        const glm::vec3 p = eye + dir * (-eye.y / dir.y);
        const glm::vec3 n(0, 1, 0), v = glm::normalize(eye - p), to = light - p;
        const float d = glm::length(to);
        const glm::vec3 l = to / d, h = glm::normalize(v + l);
        const float alpha = b::specular_alpha(material.at(px.x, px.y, 0));
        const float want = b::fresnel_schlick(glm::vec3(0.9f), glm::dot(v, h)).x *
                           b::ggx_distribution(h.y, alpha) * b::smith_visibility(v.y, l.y, alpha) * intensity / (d * d) * l.y;
        const float got = open_img.at(px.x, px.y, 0);
        peak = std::max(peak, double(want));
        if (want > 0.05f) {
            worst = std::max(worst, std::abs(got - want) / double(want));
            ++compared;
        }
        // The slab's shadow: where the segment to the light crosses the slab's plane y = 0.65.
        const glm::vec3 c = p + to * ((0.65f - p.y) / to.y);
        const float inside = std::max(std::abs(c.x) - 0.2f, std::abs(c.z + 1.0f) - 0.2f);  // < 0: under it
        const float blocked = blocked_img.at(px.x, px.y, 0);
        // Only the floor seen past the slab (its top faces up too).
        if (want < 0.05f || blocked_depth.at(px.x, px.y, 0) != open_depth.at(px.x, px.y, 0)) continue;
        if (inside < -0.08f) {
            ++shadowed;
            shadowed_dark += blocked < 0.05f * want ? 1 : 0;
        } else if (inside > 0.15f) {
            ++beside;
            beside_kept += std::abs(blocked - got) < 0.05f * got ? 1 : 0;
        }
    }
    std::printf("point light highlight: %d pixels compared, peak %.3f, worst relative error %.4f; slab: %d/%d shadowed "
                "pixels dark, %d/%d beside it unchanged\n",
                compared, peak, worst, shadowed_dark, shadowed, beside_kept, beside);
    ASSERT_GT(compared, 200);
    EXPECT_LT(worst, 0.02);
    ASSERT_GT(shadowed, 5);
    EXPECT_GE(shadowed_dark, int(0.9 * shadowed));
    EXPECT_GE(beside_kept, int(0.95 * beside));
}

}  // namespace
}  // namespace cs::test
