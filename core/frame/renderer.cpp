#include "core/frame/renderer.h"

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>

#include "core/cascades/cascades.h"
#include "core/passes/gbuffer_pass.h"
#include "core/passes/particles.h"
#include "core/passes/preview_direct_pass.h"
#include "core/passes/screen_diffuse.h"
#include "core/passes/screen_occlusion.h"
#include "core/passes/specular.h"
#include "core/passes/subsurface.h"
#include "core/passes/tonemap_pass.h"

namespace cs {

namespace {

const BoolParam kCascadesEnabled{"cascades.enabled", true,
                                 "run Phase A, the voxel cascade update (P1-P16), every frame"};
const BoolParam kEmittersAsLights{"lights.emitters", true,
                                  "emissive surfaces are lights, each cluster seen through a shadow cone at pixels and "
                                  "voxels (false: they light the scene through the voxels only, as in the talk's P9)"};
// The order of the choices is cone_traced()'s test.
const ChoiceParam kShading{"view.shading", "cone-traced", {"cone-traced", "preview-direct"},
                           "final image: cone-traced diffuse (P17), or the preview-direct debug view "
                           "(unshadowed direct light only)",
                           Liveness::Live};

}  // namespace

void Renderer::declare_params(ParamRegistry& params) {
    kCascadesEnabled.declare(params);
    kEmittersAsLights.declare(params);
    declare_cascade_params(params);
    ScreenDiffuse::declare_params(params);
    ScreenOcclusion::declare_params(params);
    SpecularPass::declare_params(params);
    SubsurfacePass::declare_params(params);
    Particles::declare_params(params);
    kShading.declare(params);
    TonemapPass::declare_params(params);
}

Renderer::Renderer(Context& ctx, Scene scene, const ParamRegistry& params, uint32_t width, uint32_t height)
    : ctx_(ctx), scene_(std::move(scene)), params_(params), width_(width), height_(height), camera_(scene_.camera),
      scene_gpu_(ctx, scene_, kEmittersAsLights.read(params)) {
    for (uint32_t i = 0; i < kFramesInFlight; ++i)
        constants_.slots[i] = Buffer(ctx, "frame-constants", sizeof(gpu::FrameConstants),
                                     VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, MemoryKind::Upload);
    const auto color = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT;
    gbuffer_.depth = create_image_2d(ctx, "gbuffer-depth", VK_FORMAT_D32_SFLOAT, width, height,
                                 VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT);
    gbuffer_.normal = create_image_2d(ctx, "gbuffer-normal", VK_FORMAT_R16G16B16A16_SFLOAT, width, height, color);
    gbuffer_.albedo = create_image_2d(ctx, "gbuffer-albedo", VK_FORMAT_R16G16B16A16_SFLOAT, width, height, color);
    gbuffer_.emission = create_image_2d(ctx, "gbuffer-emission", VK_FORMAT_R16G16B16A16_SFLOAT, width, height, color);
    gbuffer_.material = create_image_2d(ctx, "gbuffer-material", VK_FORMAT_R8G8B8A8_UNORM, width, height, color);
    radiance_ = create_image_2d(ctx, "final-radiance", VK_FORMAT_R16G16B16A16_SFLOAT, width, height,
                            VK_IMAGE_USAGE_STORAGE_BIT);
    ldr_ = create_image_2d(ctx, "final-ldr", VK_FORMAT_R8G8B8A8_UNORM, width, height, VK_IMAGE_USAGE_STORAGE_BIT);

    cone_traced_view_ = kShading.read(params) == 0;
    graph_ = std::make_unique<PassGraph>(ctx);
    particles_ = std::make_unique<Particles>(ctx, params, scene_);
    if (kCascadesEnabled.read(params)) {
        // The particles' occlusion volume first: the cascades' light pass reads it this frame.
        graph_->add_pass(particles_->volume_pass());
        cascades_ = std::make_unique<Cascades>(ctx, cascade_config_from(params), scene_gpu_, scene_, constants_,
                                               particles_->volume());
        cascades_->add_passes(*graph_);
    }
    gbuffer_pass_ = std::make_unique<GBufferPass>(ctx, scene_gpu_, gbuffer_, constants_);
    preview_pass_ = std::make_unique<PreviewDirectPass>(ctx, scene_gpu_, gbuffer_, constants_, radiance_);
    tonemap_pass_ = std::make_unique<TonemapPass>(ctx, constants_, radiance_, ldr_);
    gbuffer_pass_->add_to(*graph_);
    if (cascades_) {
        screen_occlusion_ = std::make_unique<ScreenOcclusion>(ctx, params, scene_, *cascades_, gbuffer_, constants_);
        screen_occlusion_->add_passes(*graph_, [this] { return cone_traced(); });
        specular_images_ = std::make_unique<SpecularImages>(SpecularImages::create(ctx, params, width, height));
        subsurface_ = std::make_unique<SubsurfacePass>(ctx, params, scene_, *cascades_, gbuffer_, constants_,
                                                       *screen_occlusion_);
        screen_diffuse_ = std::make_unique<ScreenDiffuse>(ctx, params, *cascades_, *screen_occlusion_, gbuffer_,
                                                          constants_, radiance_, *specular_images_,
                                                          subsurface_->radiance());
        specular_ = std::make_unique<SpecularPass>(ctx, params, *cascades_, gbuffer_, constants_,
                                                   screen_diffuse_->irradiance(), *specular_images_);
        screen_diffuse_->add_passes(*graph_, [this] { return cone_traced(); }, [this](PassGraph& graph) {
            graph.add_pass(specular_->pass([this] { return cone_traced(); }));
            graph.add_pass(subsurface_->pass([this] { return cone_traced(); }));
        });
        // P22: lit from the SH cascades, blended into the combined image before tonemapping.
        particles_->add_draw_passes(*graph_, *cascades_, gbuffer_, constants_, radiance_, [this] { return cone_traced(); });
    }
    preview_pass_->add_to(*graph_, [this] { return !cone_traced(); });
    tonemap_pass_->add_to(*graph_);
}

Renderer::~Renderer() { graph_->wait_idle(); }

bool Renderer::cone_traced() const { return screen_diffuse_ && cone_traced_view_; }

void Renderer::collect_fail_count(uint32_t slot) {
    if (slot_frame_[slot] < 0) return;
    const size_t frame = size_t(slot_frame_[slot]);
    if (fail_counts_.size() <= frame) fail_counts_.resize(frame + 1, 0);
    if (screen_diffuse_ && screen_diffuse_->scale() > 1) fail_counts_[frame] = screen_diffuse_->fail_count(slot);
    slot_frame_[slot] = -1;
}

gpu::FrameConstants Renderer::frame_constants(double t_seconds, uint64_t frame) const {
    gpu::FrameConstants c{};
    c.view = glm::lookAt(camera_.eye, camera_.target, camera_.up);
    c.proj = glm::perspectiveRH_ZO(glm::radians(camera_.fov_y_deg), float(width_) / float(height_), camera_.near_m,
                                   camera_.far_m);
    c.proj[1][1] *= -1.0f;  // Vulkan clip space has +y down
    c.view_proj = c.proj * c.view;
    c.inv_view_proj = glm::inverse(c.view_proj);
    c.camera_position = glm::vec4(camera_.eye, float(t_seconds));
    const glm::vec3 sun_dir = glm::length(scene_.sun.direction) > 0 ? glm::normalize(scene_.sun.direction)
                                                                    : glm::vec3(0, 1, 0);
    c.sun_direction = glm::vec4(sun_dir, std::cos(glm::radians(scene_.sun.angular_diameter_deg * 0.5f)));
    c.sun_irradiance = glm::vec4(scene_.sun.irradiance, 0.0f);
    c.sky_radiance = glm::vec4(scene_.sky.radiance, 0.0f);
    c.frame_info = glm::uvec4(width_, height_, scene_gpu_.light_count(), uint32_t(frame));
    const TonemapSettings tonemap = TonemapSettings::read(params_);
    c.tonemap = glm::vec4(tonemap.exposure, float(tonemap.operator_id), 0, 0);
    return c;
}

void Renderer::render_frame(double t_seconds) {
    const uint32_t slot = graph_->begin_frame();
    collect_fail_count(slot);  // the slot's previous frame has finished
    const uint64_t frame = graph_->frames_submitted();
    slot_frame_[slot] = int64_t(frame);
    // The live parameters, read once for the whole frame.
    constants_.write(slot, frame_constants(t_seconds, frame));
    cone_traced_view_ = kShading.read(params_) == 0;
    if (screen_diffuse_) screen_diffuse_->set_settings(ScreenTraceSettings::read(params_));
    if (specular_) {
        specular_->set_settings(SpecularSettings::read(params_));
        screen_diffuse_->set_specular_on(specular_->settings().enabled);
    }
    if (subsurface_) {
        subsurface_->set_settings(SubsurfaceSettings::read(params_));
        screen_diffuse_->set_subsurface_on(subsurface_->runs() && cone_traced());
    }
    particles_->prepare_frame(slot, t_seconds, camera_.eye, ParticleSettings::read(params_));
    if (screen_occlusion_) {
        ScreenOcclusionSettings occlusion = ScreenOcclusionSettings::read(params_);
        // P23 frosts by the SSDO's thickness: measured whenever the subsurface pass runs.
        if (subsurface_ && subsurface_->runs()) occlusion.thickness = true;
        screen_occlusion_->prepare_frame(slot, t_seconds, camera_.eye, occlusion);
    }
    if (cascades_) {
        const CascadeLiveSettings live = CascadeLiveSettings::read(params_);
        cascades_->set_debug_freeze_light(live.freeze_light);
        cascades_->set_paused(live.paused);
        cascades_->prepare_frame(slot, frame,
                                 cascade_centre(cascades_->config(), camera_.eye, camera_.target - camera_.eye));
        cascade_levels_per_frame_.push_back(cascades_->updated_levels());
    }
    gbuffer_pass_->set_time(t_seconds);
    graph_->execute();
}

void Renderer::finish() {
    graph_->wait_idle();
    for (uint32_t slot = 0; slot < kFramesInFlight; ++slot) collect_fail_count(slot);
}

void Renderer::set_fetch_counting(bool on) {
    if (cascades_) cascades_->set_fetch_counting(on);
    if (screen_diffuse_) screen_diffuse_->set_fetch_counting(on);
}

std::map<std::string, uint64_t> Renderer::read_fetch_counts() {
    std::map<std::string, uint64_t> counts;
    if (cascades_) counts = cascades_->read_fetch_counts();
    if (screen_diffuse_) counts["screen-trace"] = screen_diffuse_->read_fetch_count();
    return counts;
}

}  // namespace cs
