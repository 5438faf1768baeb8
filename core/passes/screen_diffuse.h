// Phase B, per-pixel diffuse lighting by cone tracing the cascades (P17, P18, P25), as passes
// after the G-buffer:
//   screen-trace (group screen-trace): 16 cones per low-resolution pixel (1/trace.scale per axis)
//   fail-reset   (upscale-combine):    zeroes the fail-pixel count
//   upscale      (upscale-combine):    depth/normal-aware upscale; fail cases to an append buffer
//   fail-args    (upscale-combine):    the fail count as indirect dispatch arguments
//   fail-trace   (upscale-combine):    their own cone traces via vkCmdDispatchIndirect
//   fail-count-readback (upscale-combine): the count, for timings.json
//   combine      (upscale-combine):    albedo / pi * irradiance + emission
// Reference variants, each a parameter: trace.precombined=false (3-face blend per step),
// trace.near_far=false (full-length cones), trace.scale=1 (full resolution, no upscale).
#pragma once

#include <memory>
#include <vector>

#include "core/graph/fetch_counter.h"
#include "core/render/frame_resources.h"
#include "core/graph/pass_graph.h"
#include "core/vk/pipeline.h"

namespace cs {

class Cascades;
class ParamRegistry;
class ScreenOcclusion;
struct SpecularImages;

// The live trace parameters, read once a frame (ScreenDiffuse::set_settings).
struct ScreenTraceSettings {
    // What the cones gather (trace.debug_light); BounceBounce, Direct and Bounce in the order of
    // the binding-6 candidates; Lights gathers no light texture (the direct light alone).
    enum class Light { BounceBounce = 0, Direct = 1, Bounce = 2, Lights = 3 };
    float bias_voxels = 0.5f;
    bool precombined = true;
    bool near_far = true;
    Light light = Light::BounceBounce;
    float upscale_depth_tolerance = 0.05f, upscale_normal_tolerance = 0.9f;
    static ScreenTraceSettings read(const ParamRegistry& params);
};

class ScreenDiffuse {
public:
    static void declare_params(ParamRegistry& params);

    // trace.scale is read here (it sizes the images); the other trace parameters are live.
    // `occlusion`'s array (P19-P21) multiplies the cones where it is on.
    // `specular`: what the specular pass (P24) writes, which combine adds where it ran;
    // `subsurface`: what the subsurface pass (P23) writes, added alike.
    ScreenDiffuse(Context& ctx, const ParamRegistry& params, Cascades& cascades, ScreenOcclusion& occlusion,
                  GBuffer& gbuffer, FrameConstantsRing& frame_constants, Image& radiance, SpecularImages& specular,
                  Image& subsurface);
    ~ScreenDiffuse();

    // `enabled` says, each frame, whether the cone-traced shading is the one shown.
    // `before_combine` adds the passes whose results combine reads besides the trace's (specular).
    void add_passes(PassGraph& graph, std::function<bool()> enabled, const std::function<void(PassGraph&)>& before_combine);
    // This frame: whether the specular pass ran (combine then adds its images).
    void set_specular_on(bool on) { specular_on_ = on; }
    // This frame: whether the subsurface pass ran (combine then adds its image).
    void set_subsurface_on(bool on) { subsurface_on_ = on; }
    // This frame's live parameters.
    void set_settings(const ScreenTraceSettings& settings) { settings_ = settings; }
    const ScreenTraceSettings& settings() const { return settings_; }  // the latest frame's

    // Fail-case pixels of the frame that last used `slot` (valid once its fence has signalled).
    uint32_t fail_count(uint32_t slot) const;
    // The fail list's capacity (fail_list.glsl): a frame with more fail cases traces none of them.
    uint32_t fail_capacity() const { return fail_capacity_; }

    uint32_t scale() const { return scale_; }
    Image& low_irradiance() { return low_; }
    Image& irradiance() { return scale_ == 1 ? low_ : full_; }
    Image& fail_mask() { return fail_mask_; }

    // Issue 13's exact fetch count: while on, screen-trace records its counting variant
    // (shaders/shared/fetch_count.glsl: the same image, plus one atomic add per invocation),
    // which adds every 3D sample of the cascades it takes to a counter. Off for timed frames.
    void set_fetch_counting(bool on) { count_fetches_ = on; }
    // 3D samples screen-trace has counted so far (cumulative: take differences). Waits for the device.
    uint64_t read_fetch_count() { return trace_fetches_.read(); }

private:
    gpu::TracePush trace_push(uint32_t width, uint32_t height) const;
    // The light texture the cones gather, as an index into {Bounce-Bounce, Direct, Bounce}
    // (trace.debug_light).
    size_t gathered_light() const;
    // The bindings 0-7 the screen trace and the fail trace share (shaders/shared/screen_bindings.glsl).
    BindingTable screen_bindings();
    // The trace's push constants for `target`'s size (the upscale and the fail passes read them too).
    void push_trace_constants(PassContext& pc, const ComputePipeline& pipeline, const Image& target) const;
    // Each pass's binding table and pipeline, and its PassDesc: in the file named like its
    // shader (screen_trace.cpp, upscale.cpp, fail_args.cpp, fail_trace.cpp, combine.cpp).
    void make_screen_trace();
    void make_upscale();
    void make_fail_args();
    void make_fail_trace();
    void make_combine();
    PassDesc screen_trace_pass(std::function<bool()> enabled);
    PassDesc fail_reset_pass(std::function<bool()> enabled);
    PassDesc upscale_pass(std::function<bool()> enabled);
    PassDesc fail_args_pass(std::function<bool()> enabled);
    PassDesc fail_trace_pass(std::function<bool()> enabled);
    PassDesc fail_count_readback_pass(std::function<bool()> enabled);
    PassDesc combine_pass(std::function<bool()> enabled);

    Context& ctx_;
    Cascades& cascades_;
    ScreenOcclusion& occlusion_;
    GBuffer& gbuffer_;
    FrameConstantsRing& frame_constants_;
    Image& radiance_;
    SpecularImages& specular_;
    Image& subsurface_;
    bool specular_on_ = false;
    bool subsurface_on_ = false;
    uint32_t scale_;
    uint32_t fail_capacity_ = 1;  // fail-pixels entries (fail_list.glsl)
    ScreenTraceSettings settings_;
    // low_: the unoccluded irradiance; low_direct_ its direct part and low_cone_weights_ each
    // cone's luminance, for the upscale to apply the occlusion array (1x1 at trace.scale=1).
    Image low_, low_direct_, low_cone_weights_, full_, fail_mask_;
    Buffer fails_, args_;
    Buffer fail_count_readback_[kFramesInFlight];
    UniqueHandle<VkSampler> nearest_, linear_;
    BindingTable trace_bindings_, upscale_bindings_, fail_args_bindings_, fail_trace_bindings_, combine_bindings_;
    ComputePipeline trace_, upscale_, fail_args_, fail_trace_, combine_;
    ComputePipeline trace_counting_;
    FetchCounter trace_fetches_;
    bool count_fetches_ = false;
};

}  // namespace cs
