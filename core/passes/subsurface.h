// P23, the subsurface look (issue 16), as the pass `subsurface` (group upscale-combine) after the
// SSDO (whose screen-space thickness frosts it) and the SH cascades, before combine, which adds
// what it writes. shaders/subsurface.comp says what it computes; it runs only for scenes with a
// translucent material (Material::translucency > 0), so every other scene renders as before P23.
#pragma once

#include <functional>
#include <optional>

#include <glm/glm.hpp>

#include "core/graph/pass_graph.h"
#include "core/render/frame_resources.h"
#include "core/passes/subsurface_probe.h"
#include "core/vk/pipeline.h"

namespace cs {

class Cascades;
class ParamRegistry;
class ScreenOcclusion;
struct Scene;

// The live parameters, read once a frame.
struct SubsurfaceSettings {
    bool enabled = true;
    int steps = 4;           // samples along the view ray, through the object
    float mfp_m = 0.15f;     // mean free path: the transmittance is exp(-thickness / mfp)
    float strength = 1.0f;   // multiplies what comes through
    float spread = 1.0f;     // footprint diameter (m) gained per metre marched: coarser levels further along
    static SubsurfaceSettings read(const ParamRegistry& params);
};

class SubsurfacePass {
public:
    static void declare_params(ParamRegistry& params);
    // True when any material of the scene is translucent: only then does the pass run.
    static bool scene_is_translucent(const Scene& scene);

    SubsurfacePass(Context& ctx, const ParamRegistry& params, const Scene& scene, Cascades& cascades, GBuffer& gbuffer,
                   FrameConstantsRing& frame_constants, ScreenOcclusion& occlusion);
    ~SubsurfacePass();

    // `enabled`: whether the cone-traced shading is shown this frame.
    PassDesc pass(std::function<bool()> enabled);
    void set_settings(const SubsurfaceSettings& settings) { settings_ = settings; }
    const SubsurfaceSettings& settings() const { return settings_; }
    // True when the pass runs this frame (subsurface.enabled and a translucent scene): the SSDO
    // must measure the thickness and the combine add the image.
    bool runs() const { return settings_.enabled && translucent_scene_; }
    // RGBA16F at full resolution: rgb the light through translucent pixels (0 elsewhere); a the
    // thickness's transmittance exp(-thickness / mfp) there (0 elsewhere). 1 x 1 and never
    // written for a scene without a translucent material.
    Image& radiance() { return radiance_; }

    // The probe (the SH lobe view's back-light samples): from the next frame on, pixel (x, y)
    // of the full-resolution image records its march (nullopt: none). read_probe, after that
    // frame has finished, gives it, or nullopt when no frame since set_probe ran the pass.
    void set_probe(std::optional<glm::uvec2> pixel);
    std::optional<SubsurfaceTrace> read_probe();

private:
    ScreenOcclusion& occlusion_;
    bool translucent_scene_;
    SubsurfaceSettings settings_;
    Image radiance_;
    Buffer probe_;  // GpuSubsurfaceProbe
    std::optional<glm::uvec2> probe_pixel_;
    uint32_t serial_ = 0;
    bool probe_recorded_ = false;
    UniqueHandle<VkSampler> nearest_, linear_;
    BindingTable bindings_;
    ComputePipeline pipeline_;
};

}  // namespace cs
