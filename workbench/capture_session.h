// What recording and replaying a capture share, headless or in the GUI: the capture header
// of a session, applying a frame's parameter changes, and rendering one frame alone with its
// inputs and reading back everything a capture keeps (timings, output hashes and images,
// cascade textures).
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "captures/capture_file.h"
#include "core/frame/renderer.h"
#include "core/params.h"
#include "core/vk/context.h"

namespace cs {

// The version string captures record ("0.1").
const char* conescope_version();

// What a capture records as the source of the scene --scene named: "builtin:NAME" for a
// built-in scene (is_builtin_scene_name: demo, cornell, cornell-mirror), a probe scene's name,
// or the scene file's absolute path.
std::string capture_scene_source(const std::string& scene_option);

// The header of a new capture: provenance from the device, the scene (embedded when `embed`,
// else named by `scene_source`, which must then be a "builtin:NAME") and
// every parameter's value at frame 0.
CaptureHeader make_capture_header(const Context& ctx, const Scene& scene, const std::string& scene_source, bool embed,
                                  const ParamRegistry& params, uint32_t width, uint32_t height, uint32_t frames_planned,
                                  const std::string& camera_path, double tolerance);

// The parameters whose value text differs between two registries of the same declarations, as
// name -> value in `after` (what a frame's param_changes holds).
std::map<std::string, std::string> param_differences(const ParamRegistry& before, const ParamRegistry& after);

// What one rendered frame gave: the capture row and the images behind its output hashes.
struct RenderedFrame {
    CaptureFrame frame;
    std::map<std::string, ImageSnapshot> images;  // by output name
};

// Applies a frame's parameter changes. True when one of them is not live (it takes effect only
// in a new renderer): recording and replay then both start a new renderer before the frame, as
// the GUI does, so a capture means the same thing wherever it came from.
Result<bool> apply_param_changes(ParamRegistry& params, const CaptureFrame& inputs);

// A renderer and the capture frame its first frame was (renderers count their own frames).
struct CaptureRenderer {
    std::unique_ptr<Renderer> renderer;
    uint32_t first_frame = 0;
};

// Renders frame `inputs.frame` with its time and camera (its parameter changes applied
// already), waits for it, and reads back its timings and outputs: `final`, `final-ldr` and,
// with `hash_pass_outputs`, every pass's 2D outputs. The frame is rendered alone (no other
// frame in flight), so every readback is this frame's and the result does not depend on the
// device's speed.
// `renderer_first_frame` is the capture frame the renderer's own frame 0 was.
Result<RenderedFrame> render_frame_for_capture(Renderer& renderer, uint32_t renderer_first_frame, const CaptureFrame& inputs,
                                               bool hash_pass_outputs);
inline Result<RenderedFrame> render_frame_for_capture(CaptureRenderer& cr, const CaptureFrame& inputs, bool hash_pass_outputs) {
    return render_frame_for_capture(*cr.renderer, cr.first_frame, inputs, hash_pass_outputs);
}

// The cascade textures `names` ("all": every one) of the renderer's latest frame as stored
// volumes, with each level's placement.
Result<std::vector<CaptureVolume>> cascade_volumes(Renderer& renderer, const std::vector<std::string>& names);
std::vector<std::string> cascade_texture_names(Renderer& renderer);

}  // namespace cs
