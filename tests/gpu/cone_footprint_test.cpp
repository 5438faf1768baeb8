// The cone view's CPU re-evaluation of the screen trace (core/cascades/cone_footprint) against
// the GPU: the irradiance it gives a pixel from the same cascade state, pi sum(w L) / sum(w),
// must match what the screen-trace pass wrote for that pixel. The march itself is one code
// (shaders/shared/cone_trace.glsl, compiled as C++ too), so this checks what each side still
// has of its own: the GPU's fetches and screen_trace.glsl's per-pixel frame against the CPU
// sampler and trace_cones(); a change to one side alone fails it.
#include <cmath>

#include "core/cascades/cascades.h"
#include "core/cascades/cone_footprint.h"
#include "core/frame/renderer.h"
#include "core/passes/screen_diffuse.h"
#include "core/scene/scene.h"
#include "core/snapshot.h"
#include "gpu/gpu_test.h"
#include "views/cascade_view.h"

namespace cs::test {
namespace {

class ConeFootprintGpuTest : public GpuTest {};

TEST_F(ConeFootprintGpuTest, CpuConesGiveTheScreenTracesIrradiance) {
    auto loaded = load_scene("cornell");
    ASSERT_TRUE(loaded.ok()) << loaded.error().message;
    const Scene scene = std::move(loaded).value();  // no sun, no sky: the 16 cones are the whole irradiance
    ASSERT_EQ(glm::length(scene.sun.irradiance), 0.0f);
    ParamRegistry params;
    Renderer::declare_params(params);
    for (const auto& [name, value] : scene.params) ASSERT_TRUE(params.set(name, value).ok());
    // Full resolution, so the screen trace's pixel is the picked pixel (no upscale).
    // lights.emitters=false: the Cornell light lights through the voxels, so the 16 cones are the
    // whole irradiance (the cone view shows cones, not the emitters' own shadow cones).
    for (const char* s : {"trace.scale=1", "cascades.schedule=all", "cascades.count=4", "cascades.resolution=16", "lights.emitters=false"})
        ASSERT_TRUE(params.set_assignment(s).ok());
    const uint32_t w = 64, h = 48;
    Renderer renderer(ctx(), scene, params, w, h);
    for (int f = 0; f < 3; ++f) renderer.render_frame(f / 30.0);
    renderer.finish();

    // The GUI's list of texture names is the cascades' own.
    std::vector<std::string> inspectable;
    for (const auto& [name, image] : renderer.cascades()->textures().inspectable()) inspectable.push_back(name);
    EXPECT_EQ(inspectable, cascade_texture_names());

    const CascadePlacement placement = CascadePlacement::from(renderer.cascades()->constants());
    const VolumeSnapshot precombined = snapshot_volume(renderer.cascades()->textures().precombined);
    const VolumeSnapshot far = snapshot_volume(renderer.cascades()->textures().far);
    const ImageSnapshot depth = snapshot_image(renderer.gbuffer().depth);
    const ImageSnapshot normal = snapshot_image(renderer.gbuffer().normal);
    const ImageSnapshot gpu = snapshot_image(renderer.screen_diffuse()->irradiance());
    const glm::mat4 inv_view_proj = renderer.frame_constants(0.0, 0).inv_view_proj;
    ConeTraceSettings settings;
    settings.bias_voxels = float(params.get_float("trace.bias"));
    settings.near_far = params.get_bool("trace.near_far");

    int compared = 0;
    double worst = 0.0;
    for (uint32_t y = 4; y < h; y += 7)
        for (uint32_t x = 4; x < w; x += 7) {
            const PixelCones pc = pick_pixel_cones(placement, settings, depth, normal, inv_view_proj, x, y, &precombined,
                                                   &far, scene.sky.radiance);
            if (!pc.hit) continue;
            // Skip pixels where the GPU blends in the next level (within 4 voxels of the start
            // level's border): the CPU view shows the start level's cones only.
            const glm::vec3 c = (pc.position - placement.origin[size_t(pc.start_level)]) / placement.voxel[size_t(pc.start_level)];
            const float r = float(placement.resolution);
            const float border = std::min({c.x, c.y, c.z, r - c.x, r - c.y, r - c.z});
            if (pc.start_level + 1 < placement.count && border < 4.0f) continue;
            glm::vec3 sum(0.0f);
            for (const ConeFootprint& cone : pc.cones) sum += cone.weight * cone.radiance;
            const glm::vec3 cpu = 3.14159265f * sum / pc.weight_sum;
            const glm::vec3 want(gpu.at(x, y, 0), gpu.at(x, y, 1), gpu.at(x, y, 2));
            const float scale = std::max(glm::length(want), 1e-3f);
            const double error = glm::length(cpu - want) / scale;
            worst = std::max(worst, error);
            // 2 %: half-float storage and the device's filtering precision.
            EXPECT_LT(error, 0.02) << "pixel " << x << "," << y << " cpu " << cpu.r << " " << cpu.g << " " << cpu.b
                                   << " gpu " << want.r << " " << want.g << " " << want.b;
            ++compared;
        }
    EXPECT_GT(compared, 20) << "too few pixels to compare";
    std::printf("compared %d pixels, worst relative error %.4f\n", compared, worst);
}

}  // namespace
}  // namespace cs::test
