// The G-buffer, preview-direct and tonemap passes, read back and checked against numbers
// worked out by hand from the scene.
#include <cmath>

#include "core/frame/renderer.h"
#include "core/snapshot.h"
#include "gpu/gpu_test.h"

namespace cs::test {
namespace {

constexpr float kPi = 3.14159265358979f;

glm::vec3 pixel_rgb(const ImageSnapshot& s, uint32_t x, uint32_t y) { return {s.at(x, y, 0), s.at(x, y, 1), s.at(x, y, 2)}; }

const Material& material_named(const Scene& scene, const std::string& name) {
    for (const auto& m : scene.materials)
        if (m.name == name) return m;
    ADD_FAILURE() << "no material " << name;
    return scene.materials.front();
}

// World point that pixel (x, y) sees, from the depth buffer and the frame's inverse view-projection.
glm::vec3 world_at(const Renderer& r, const ImageSnapshot& depth, uint32_t x, uint32_t y) {
    const gpu::FrameConstants c = r.frame_constants(0.0, 0);
    const glm::vec2 ndc = (glm::vec2(x, y) + 0.5f) / glm::vec2(depth.width, depth.height) * 2.0f - 1.0f;
    const glm::vec4 w = c.inv_view_proj * glm::vec4(ndc, depth.at(x, y, 0), 1.0f);
    return glm::vec3(w) / w.w;
}

void expect_near(const glm::vec3& got, const glm::vec3& want, float tol, const std::string& what) {
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(got[i], want[i], tol) << what << " channel " << i;
}

class GBufferTest : public GpuTest {
protected:
    // The preview-direct shading and the G-buffer alone: the cascades are not needed here.
    std::unique_ptr<Renderer> render(const Scene& scene, uint32_t w, uint32_t h, ParamRegistry& params, int frames = 1) {
        Renderer::declare_params(params);
        EXPECT_TRUE(params.set("cascades.enabled", "false").ok());
        auto r = std::make_unique<Renderer>(ctx(), scene, params, w, h);
        for (int f = 0; f < frames; ++f) r->render_frame(f / 30.0);
        r->finish();
        return r;
    }
};

TEST_F(GBufferTest, CornellHoldsTheWallsAlbedoNormalAndDepth) {
    const Scene scene = make_cornell_scene();
    ParamRegistry params;
    auto r = render(scene, 64, 64, params);
    const ImageSnapshot albedo = snapshot_image(r->gbuffer().albedo);
    const ImageSnapshot normal = snapshot_image(r->gbuffer().normal);
    const ImageSnapshot depth = snapshot_image(r->gbuffer().depth);
    const float half_tol = 2e-3f;  // RGBA16F storage

    // (32, 20): above the tall block, below the light: the back wall at z = 0.5592 m.
    expect_near(pixel_rgb(albedo, 32, 20), material_named(scene, "white").albedo, half_tol, "back wall albedo");
    expect_near(pixel_rgb(normal, 32, 20), {0, 0, -1}, 1e-2f, "back wall normal");
    EXPECT_NEAR(world_at(*r, depth, 32, 20).z, 0.5592f, 2e-3f) << "back wall depth";
    // Image-left is +x in Cornell's frame: the red wall; image-right the green wall at x = 0.
    expect_near(pixel_rgb(albedo, 2, 32), material_named(scene, "red").albedo, half_tol, "left (red) wall albedo");
    expect_near(pixel_rgb(normal, 2, 32), {-1, 0, 0}, 2e-2f, "red wall normal");
    expect_near(pixel_rgb(albedo, 61, 32), material_named(scene, "green").albedo, half_tol, "right (green) wall albedo");
    expect_near(pixel_rgb(normal, 61, 32), {1, 0, 0}, 2e-2f, "green wall normal");
    EXPECT_NEAR(world_at(*r, depth, 61, 32).x, 0.0f, 3e-3f) << "green wall is the plane x = 0";
    // Bottom middle: the floor, facing up.
    expect_near(pixel_rgb(normal, 32, 61), {0, 1, 0}, 1e-2f, "floor normal");
    EXPECT_NEAR(world_at(*r, depth, 32, 61).y, 0.0f, 2e-3f) << "floor is the plane y = 0";
    // Every pixel sees geometry (normal.w = 1) with a unit normal, but for the outermost ones:
    // at z = 0 the published camera's view (0.571 m) is wider than the box (0.556 m).
    for (uint32_t y = 3; y < 61; y += 3)
        for (uint32_t x = 3; x < 61; x += 3) {
            ASSERT_EQ(normal.at(x, y, 3), 1.0f) << x << "," << y;
            EXPECT_NEAR(glm::length(pixel_rgb(normal, x, y)), 1.0f, 5e-3f) << x << "," << y;
        }
    // The light: emission (17, 11.8, 4) where the camera sees the ceiling quad.
    const ImageSnapshot emission = snapshot_image(r->gbuffer().emission);
    float max_emission = 0.0f;
    for (uint32_t x = 0; x < 64; ++x)
        for (uint32_t y = 0; y < 12; ++y) max_emission = std::max(max_emission, emission.at(x, y, 0));
    EXPECT_NEAR(max_emission, 17.0f, 0.02f);
}

// The material attachment (RGBA8: roughness, metalness, dielectric F0, P23's translucency) of two
// quads of known terms in the plane z = 0, side by side (x in [-2, 0] and [0, 2], y in [-1, 1]),
// seen from (0, 0, 5) with a 60 degree field: the view spans +-2.89 m at z = 0, so the quads
// fill the middle rows and the top and bottom rows are empty. Tolerance: the 8-bit
// quantisation, 1/255 (rounding gives at most half of it).
TEST_F(GBufferTest, MaterialAttachmentHoldsRoughnessMetalnessF0AndTranslucency) {
    Scene s;
    s.name = "test-two-materials";
    s.materials = {{"brushed", glm::vec3(0.9f, 0.6f, 0.3f), glm::vec3(0.0f)}, {"plastic", glm::vec3(0.2f), glm::vec3(0.0f)}};
    s.materials[0].roughness = 0.25f, s.materials[0].metalness = 0.75f, s.materials[0].specular = 0.04f;
    s.materials[1].roughness = 0.8f, s.materials[1].metalness = 0.0f, s.materials[1].specular = 0.5f;
    s.materials[1].translucency = 0.6f;
    Mesh m;
    m.name = "quads";
    for (uint32_t q = 0; q < 2; ++q) {
        const float x0 = q == 0 ? -2.0f : 0.0f, x1 = x0 + 2.0f;
        const uint32_t base = uint32_t(m.vertices.size());
        for (glm::vec2 c : {glm::vec2(x0, -1), glm::vec2(x1, -1), glm::vec2(x1, 1), glm::vec2(x0, 1)})
            m.vertices.push_back({glm::vec3(c, 0.0f), glm::vec3(0, 0, 1), q});
        m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    }
    s.meshes.push_back(m);
    s.camera.eye = {0, 0, 5};
    s.camera.target = {0, 0, 0};
    s.camera.fov_y_deg = 60;
    ParamRegistry params;
    auto r = render(s, 64, 64, params);
    const ImageSnapshot material = snapshot_image(r->gbuffer().material);
    ASSERT_EQ(r->gbuffer().material.desc().format, VK_FORMAT_R8G8B8A8_UNORM);
    const float tol = 1.0f / 255.0f;
    // Image-left is -x (camera looks along -z, up +y): "brushed" at x = 20, "plastic" at x = 44.
    for (uint32_t y : {26u, 32u, 38u}) {
        EXPECT_NEAR(material.at(20, y, 0), 0.25f, tol) << "brushed roughness";
        EXPECT_NEAR(material.at(20, y, 1), 0.75f, tol) << "brushed metalness";
        EXPECT_NEAR(material.at(20, y, 2), 0.04f, tol) << "brushed F0";
        EXPECT_EQ(material.at(20, y, 3), 0.0f) << "brushed translucency (opaque)";
        EXPECT_NEAR(material.at(44, y, 0), 0.8f, tol) << "plastic roughness";
        EXPECT_NEAR(material.at(44, y, 1), 0.0f, tol) << "plastic metalness";
        EXPECT_NEAR(material.at(44, y, 2), 0.5f, tol) << "plastic F0";
        EXPECT_NEAR(material.at(44, y, 3), 0.6f, tol) << "plastic translucency";
    }
    // Rows 0..4 see no geometry: all cleared to 0.
    for (uint32_t x = 0; x < 64; x += 7)
        for (int c = 0; c < 4; ++c) EXPECT_EQ(material.at(x, 2, c), 0.0f) << x << " channel " << c;
    // The albedo attachment keeps the whole albedo (the metal's too).
    const ImageSnapshot albedo = snapshot_image(r->gbuffer().albedo);
    expect_near(pixel_rgb(albedo, 20, 32), {0.9f, 0.6f, 0.3f}, 2e-3f, "brushed albedo");
    expect_near(pixel_rgb(albedo, 44, 32), glm::vec3(0.2f), 2e-3f, "plastic albedo");
}

// A square of side 20 m in the plane z = 0 facing +z, albedo 0.5, seen from (0, 0, 5).
Scene plane_scene() {
    Scene s;
    s.name = "test-plane";
    s.materials = {{"grey", glm::vec3(0.5f), glm::vec3(0.0f)}};
    Mesh m;
    m.name = "plane";
    for (glm::vec2 c : {glm::vec2(-10, -10), glm::vec2(10, -10), glm::vec2(10, 10), glm::vec2(-10, 10)})
        m.vertices.push_back({glm::vec3(c, 0.0f), glm::vec3(0, 0, 1), 0});
    m.indices = {0, 1, 2, 0, 2, 3};
    s.meshes.push_back(m);
    s.camera.eye = {0, 0, 5};
    s.camera.target = {0, 0, 0};
    s.camera.fov_y_deg = 60;
    return s;
}

TEST_F(GBufferTest, PreviewDirectUnderUniformSkyIsAlbedoTimesRadiance) {
    Scene s = plane_scene();
    s.sky.radiance = {0.2f, 0.4f, 0.8f};
    ParamRegistry params;
    auto r = render(s, 48, 32, params);
    const ImageSnapshot radiance = snapshot_image(r->radiance());
    // An open hemisphere of radiance L gives irradiance pi L; a Lambertian surface returns
    // albedo / pi of it: albedo * L, at every pixel.
    for (uint32_t y = 0; y < 32; y += 5)
        for (uint32_t x = 0; x < 48; x += 5)
            expect_near(pixel_rgb(radiance, x, y), {0.1f, 0.2f, 0.4f}, 4e-4f, "albedo * L");
}

TEST_F(GBufferTest, PreviewDirectSunAndPointLightFollowCosineAndInverseSquare) {
    Scene s = plane_scene();
    s.sun.direction = glm::normalize(glm::vec3(0, 0.6f, 0.8f));
    s.sun.irradiance = glm::vec3(3.0f);
    s.point_lights.push_back({glm::vec3(1.0f, 0.0f, 2.0f), glm::vec3(10.0f, 5.0f, 0.0f), 0.05f});
    ParamRegistry params;
    auto r = render(s, 48, 32, params);
    const ImageSnapshot radiance = snapshot_image(r->radiance());
    const ImageSnapshot depth = snapshot_image(r->gbuffer().depth);
    for (auto [x, y] : {std::pair{24u, 16u}, std::pair{5u, 3u}, std::pair{40u, 28u}}) {
        const glm::vec3 p = world_at(*r, depth, x, y);
        EXPECT_NEAR(p.z, 0.0f, 1e-3f);
        const glm::vec3 to_light = s.point_lights[0].position - p;
        const float cos_light = glm::normalize(to_light).z;
        const glm::vec3 e = 3.0f * 0.8f + s.point_lights[0].intensity * cos_light / glm::dot(to_light, to_light);
        const glm::vec3 want = 0.5f / kPi * e;
        expect_near(pixel_rgb(radiance, x, y), want, 2e-3f * std::max(1.0f, want.x), "sun + point light");
    }
}

TEST_F(GBufferTest, TonemapClampIsSrgbEncodedRadiance) {
    Scene s = plane_scene();
    s.sky.radiance = glm::vec3(0.4f, 0.1f, 1.6f);  // radiance 0.2, 0.05, 0.8 after albedo 0.5
    ParamRegistry params;
    Renderer::declare_params(params);
    ASSERT_TRUE(params.set("cascades.enabled", "false").ok());
    ASSERT_TRUE(params.set("tonemap.operator", "clamp").ok());
    ASSERT_TRUE(params.set("tonemap.exposure", "1").ok());
    auto r = std::make_unique<Renderer>(ctx(), s, params, 32, 32);
    r->render_frame(0.0);
    r->finish();
    const ImageSnapshot ldr = snapshot_image(r->ldr());
    auto srgb = [](float c) { return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1 / 2.4f) - 0.055f; };
    expect_near(pixel_rgb(ldr, 16, 16), {srgb(0.2f), srgb(0.05f), srgb(0.8f)}, 1.5f / 255.0f, "sRGB of radiance");
    // Exposure 2 doubles radiance before the curve.
    ASSERT_TRUE(params.set("tonemap.exposure", "2").ok());
    r->render_frame(1 / 30.0);
    r->finish();
    const ImageSnapshot ldr2 = snapshot_image(r->ldr());
    expect_near(pixel_rgb(ldr2, 16, 16), {srgb(0.4f), srgb(0.1f), 1.0f}, 1.5f / 255.0f, "exposure 2");
}

TEST_F(GBufferTest, DemoFrameIsLitAndTimesEveryPass) {
    const Scene scene = make_demo_scene();
    ParamRegistry params;
    Renderer::declare_params(params);
    auto r = std::make_unique<Renderer>(ctx(), scene, params, 160, 90);
    for (int f = 0; f < 3; ++f) r->render_frame(f / 30.0);
    r->finish();
    for (uint32_t i = 0; i < r->graph().passes().size(); ++i) {
        const std::string& name = r->graph().passes()[i].name;
        // The scroll passes run only on frames where a level moves (the camera stands still),
        // preview-direct only as a debug view, the occlusion passes only when switched on. The
        // ssdo pass runs although its occlusion is off (the scene's params are not applied here):
        // the demo's lamp heads are translucent, so P23 needs its thickness.
        if (name == "cascade-scroll" || name == "cascade-scroll-commit" || name == "preview-direct" ||
            name == "capsule-occlusion" || name == "dynamic-occlusion") {
            EXPECT_EQ(r->graph().gpu_ms(i).size(), 0u) << name;
            continue;
        }
        EXPECT_EQ(r->graph().gpu_ms(i).size(), 3u) << name;
        EXPECT_GT(r->graph().gpu_ms(i).stats().min, 0.0) << name;
    }
    const ImageSnapshot ldr = snapshot_image(r->ldr());
    double sum = 0.0;
    for (float v : ldr.pixels) sum += v;
    EXPECT_GT(sum / double(ldr.pixels.size()), 0.1) << "demo frame is nearly black";
}

}  // namespace
}  // namespace cs::test
