// The frame: the scene on the GPU, the pass graph and every pass, in pipeline order.
// Phase A, the cascade-update passes (core/cascades), then gbuffer, Phase B (screen-trace,
// upscale, fail-trace, combine; core/passes/screen_diffuse.h) or the preview-direct debug view,
// then tonemap; all in one graph so timings, barriers and labels come for free.
#pragma once

#include <map>
#include <memory>
#include <utility>

#include "core/render/frame_resources.h"
#include "core/render/scene_gpu.h"
#include "core/graph/pass_graph.h"
#include "core/params.h"
#include "core/scene/scene.h"

namespace cs {

class Cascades;
class GBufferPass;
class Particles;
class PreviewDirectPass;
class ScreenDiffuse;
class ScreenOcclusion;
class SpecularPass;
class SubsurfacePass;
struct SpecularImages;
class TonemapPass;

class Renderer {
public:
    // Declares every pipeline parameter of every pass.
    static void declare_params(ParamRegistry& params);

    // The renderer keeps its own copy of `scene` (move one in to save the copy), so no caller's
    // Scene has to outlive it: a temporary once dangled here. `params` must outlive the renderer;
    // changes to it take effect on the next frame.
    Renderer(Context& ctx, Scene scene, const ParamRegistry& params, uint32_t width, uint32_t height);
    ~Renderer();

    // Records and submits one frame of the scene at time `t_seconds`. Returns at once unless
    // the frame slot is still busy (kFramesInFlight frames may be on the GPU).
    void render_frame(double t_seconds);
    // Waits for the GPU and collects every outstanding timing.
    void finish();

    Camera& camera() { return camera_; }
    PassGraph& graph() { return *graph_; }
    GBuffer& gbuffer() { return gbuffer_; }
    Image& radiance() { return radiance_; }  // final linear radiance, RGBA16F
    Image& ldr() { return ldr_; }            // tonemapped sRGB, RGBA8
    uint32_t width() const { return width_; }
    uint32_t height() const { return height_; }
    const Scene& scene() const { return scene_; }

    // The voxel cascades (null when `cascades.enabled` is false).
    Cascades* cascades() { return cascades_.get(); }
    // Phase B (null without cascades).
    ScreenDiffuse* screen_diffuse() { return screen_diffuse_.get(); }
    const ScreenDiffuse* screen_diffuse() const { return screen_diffuse_.get(); }
    // The occlusion of the 16 cones, P19-P21 (null without cascades).
    ScreenOcclusion* screen_occlusion() { return screen_occlusion_.get(); }
    const ScreenOcclusion* screen_occlusion() const { return screen_occlusion_.get(); }
    // P24's specular march and its images (null without cascades).
    SpecularPass* specular() { return specular_.get(); }
    SpecularImages* specular_images() { return specular_images_.get(); }
    // P23's subsurface pass and its image (null without cascades).
    SubsurfacePass* subsurface() { return subsurface_.get(); }
    // P22's particles: this frame's simulated, sorted particles and their passes (never null).
    Particles& particles() { return *particles_; }
    // Issue 13: the counting variants of screen-trace, cascade-light and cascade-far (exact 3D
    // sample counts, shaders/shared/fetch_count.glsl) for the coming frames; off for timed ones.
    void set_fetch_counting(bool on);
    // Samples counted so far by those passes, by pass name (cumulative: take the difference
    // around the counted frames); empty without cascades. Waits for the device.
    std::map<std::string, uint64_t> read_fetch_counts();
    // True when this frame shows the cone-traced shading (else the preview-direct debug view).
    bool cone_traced() const;
    // Fail-case pixels of the upscale per frame whose GPU work has finished (0 when no upscale).
    const std::vector<uint32_t>& fail_counts_per_frame() const { return fail_counts_; }
    // The cascade levels each submitted frame updated, by frame number.
    const std::vector<std::vector<int>>& cascade_levels_per_frame() const { return cascade_levels_per_frame_; }

    // The constants a frame at time t with the current camera and parameters gets.
    gpu::FrameConstants frame_constants(double t_seconds, uint64_t frame) const;

private:
    Context& ctx_;
    const Scene scene_;  // before scene_gpu_ and cascades_, which are built from it
    const ParamRegistry& params_;
    uint32_t width_, height_;
    Camera camera_;
    SceneGpu scene_gpu_;
    FrameConstantsRing constants_;
    GBuffer gbuffer_;
    Image radiance_;
    Image ldr_;
    std::unique_ptr<PassGraph> graph_;
    std::unique_ptr<Particles> particles_;  // before cascades_, which read its occlusion volume
    std::unique_ptr<Cascades> cascades_;
    std::unique_ptr<ScreenOcclusion> screen_occlusion_;
    std::unique_ptr<ScreenDiffuse> screen_diffuse_;
    std::unique_ptr<SpecularImages> specular_images_;
    std::unique_ptr<SpecularPass> specular_;
    std::unique_ptr<SubsurfacePass> subsurface_;
    std::vector<uint32_t> fail_counts_;
    bool cone_traced_view_ = true;  // view.shading, read once a frame
    int64_t slot_frame_[kFramesInFlight] = {-1, -1};  // the frame each slot last carried
    void collect_fail_count(uint32_t slot);
    std::vector<std::vector<int>> cascade_levels_per_frame_;
    std::unique_ptr<GBufferPass> gbuffer_pass_;
    std::unique_ptr<PreviewDirectPass> preview_pass_;
    std::unique_ptr<TonemapPass> tonemap_pass_;
};

}  // namespace cs
