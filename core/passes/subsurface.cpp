// Pass subsurface (P23; shaders/subsurface.comp): per translucent pixel, the light falling on the
// object's back, gathered by marching away from the eye through the SH cascades and frosted by
// the SSDO's screen-space thickness.
#include "core/passes/subsurface.h"

#include <cstring>
#include <vector>

#include "core/cascades/cascades.h"
#include "core/params.h"
#include "core/passes/screen_occlusion.h"
#include "core/scene/scene.h"

namespace cs {

namespace {

const BoolParam kEnabled{"subsurface.enabled", true,
                         "P23: light through translucent materials from their back (runs only for scenes with a "
                         "material of translucency > 0); false: every material opaque, the image of before P23",
                         Liveness::Live};
const IntParam kSteps{"subsurface.steps", 4, 1, 32,
                      "P23: samples of the SH cascades along the view ray through the object, the last at its back",
                      Liveness::Live};
const FloatParam kMfp{"subsurface.mfp", 0.15, 0.005, 10.0,
                      "P23: mean free path in metres; what comes through is frosted by exp(-thickness / mfp)",
                      Liveness::Live};
const FloatParam kStrength{"subsurface.strength", 1.0, 0.0, 4.0, "P23: multiplies the light that comes through",
                           Liveness::Live};
const FloatParam kSpread{"subsurface.spread", 1.0, 0.0, 8.0,
                         "P23: footprint diameter gained per metre marched (m/m): deeper samples read coarser levels, "
                         "the average over a wider area",
                         Liveness::Live};

}  // namespace

void SubsurfacePass::declare_params(ParamRegistry& p) {
    kEnabled.declare(p);
    kSteps.declare(p);
    kMfp.declare(p);
    kStrength.declare(p);
    kSpread.declare(p);
}

SubsurfaceSettings SubsurfaceSettings::read(const ParamRegistry& p) {
    SubsurfaceSettings s;
    s.enabled = kEnabled.read(p);
    s.steps = kSteps.read(p);
    s.mfp_m = kMfp.read(p);
    s.strength = kStrength.read(p);
    s.spread = kSpread.read(p);
    return s;
}

bool SubsurfacePass::scene_is_translucent(const Scene& scene) {
    for (const Material& m : scene.materials)
        if (m.translucency > 0.0f) return true;
    return false;
}

SubsurfacePass::SubsurfacePass(Context& ctx, const ParamRegistry& params, const Scene& scene, Cascades& cascades,
                               GBuffer& gbuffer, FrameConstantsRing& frame_constants, ScreenOcclusion& occlusion)
    : occlusion_(occlusion), translucent_scene_(scene_is_translucent(scene)), settings_(SubsurfaceSettings::read(params)) {
    // A scene with no translucent material never runs the pass: 1 x 1 (the combine still binds
    // it), not 8 bytes a pixel.
    radiance_ = create_image_2d(ctx, "subsurface-radiance", kAddedRadianceFormat,
                                translucent_scene_ ? gbuffer.depth.desc().width : 1u,
                                translucent_scene_ ? gbuffer.depth.desc().height : 1u, VK_IMAGE_USAGE_STORAGE_BIT);
    probe_ = Buffer(ctx, "subsurface-probe", sizeof(gpu::GpuSubsurfaceProbe),
                    VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                    MemoryKind::DeviceLocal);
    const std::vector<std::byte> zeros(sizeof(gpu::GpuSubsurfaceProbe));  // serial 0: no frame wrote it
    probe_.upload(zeros.data(), zeros.size());
    nearest_ = create_sampler(ctx, VK_FILTER_NEAREST, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE);
    linear_ = create_sampler(ctx, VK_FILTER_LINEAR, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE);
    bindings_.uniform(0, frame_constants.slots)
        .uniform(1, cascades.constants_ring())
        .sampled_image(2, gbuffer.depth, nearest_)
        .sampled_image(3, gbuffer.normal, nearest_)
        .sampled_image(4, gbuffer.material, nearest_)
        .sampled_image(5, occlusion.thickness(), nearest_)
        .sampled_image(6, cascades.textures().sh, linear_)
        .storage_image(7, radiance_, ImageAccess::StorageWrite)
        .storage_buffer(8, probe_, BufferAccess::StorageWrite);
    pipeline_ = create_pass_pipeline(ctx, "subsurface", "subsurface.comp", bindings_, sizeof(gpu::SubsurfacePush));
}

SubsurfacePass::~SubsurfacePass() = default;

PassDesc SubsurfacePass::pass(std::function<bool()> enabled) {
    PassDesc desc{"subsurface", BudgetGroup::UpscaleCombine, "P23", PassKind::Compute, bindings_};
    desc.record = [this](PassContext& pc) {
        const SubsurfaceSettings& s = settings_;
        gpu::SubsurfacePush push;
        push.size = glm::uvec4(radiance_.desc().width, radiance_.desc().height, occlusion_.scale(), uint32_t(s.steps));
        push.params = glm::vec4(s.mfp_m, s.strength, s.spread, 0.0f);
        ++serial_;
        probe_recorded_ = probe_pixel_.has_value();
        push.probe = probe_pixel_ ? glm::ivec4(glm::ivec2(*probe_pixel_), int(serial_), 0) : glm::ivec4(-1, -1, int(serial_), 0);
        vkCmdBindPipeline(pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_.pipeline);
        pc.push_bindings(VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_.layout.layout);
        vkCmdPushConstants(pc.cmd, pipeline_.layout.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
        vkCmdDispatch(pc.cmd, group_count(push.size.x, 8), group_count(push.size.y, 8), 1);
    };
    desc.enabled = [this, enabled] {
        const bool on = runs() && enabled();
        if (!on) probe_recorded_ = false;  // this frame writes no probe
        return on;
    };
    return desc;
}

void SubsurfacePass::set_probe(std::optional<glm::uvec2> pixel) { probe_pixel_ = pixel; }

std::optional<SubsurfaceTrace> SubsurfacePass::read_probe() {
    if (!probe_pixel_ || !probe_recorded_) return std::nullopt;
    const std::vector<std::byte> bytes = probe_.read_back();
    gpu::GpuSubsurfaceProbe probe;
    std::memcpy(&probe, bytes.data(), sizeof probe);
    if (probe.header.y != serial_) return std::nullopt;  // the pixel lies outside the image
    return subsurface_trace_from(probe, *probe_pixel_);
}

}  // namespace cs
