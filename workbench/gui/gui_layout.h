// The layout sidecar of a scripted run's screenshot (NAME.layout.json, schema
// conescope-gui-layout/1): every panel's rect, what the viewport and the 3D views showed, and
// the run's own numbers. The GUI tests (tests/gui/) read it rather than parse pixels.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>

#include "workbench/gui/gui_state.h"

namespace cs {

// The layout sidecar of a screenshot: "shot.png" -> "shot.layout.json".
std::string layout_path_for(const std::string& screenshot);

// What the sidecar records besides the GUI state.
struct LayoutRun {
    int framebuffer_w = 0, framebuffer_h = 0;
    std::string device;        // the worker's device name
    uint64_t ui_frames = 0;    // UI frames drawn, the screenshot's included
    std::string capture_path;  // --capture ("" none)
    Camera scene_camera;       // the scene's own camera, before any navigation
};

// The rects of the frame last drawn (panels, images, buttons, tabs) in window pixels, by name.
nlohmann::ordered_json rects_json(const GuiState& s);

// The sidecar of the frame just drawn. It may render the cascades view, to find where a click
// on a drawn voxel lands: the window's GL context is current again on return.
nlohmann::ordered_json scripted_layout(GuiState& s, const LayoutRun& run);

}  // namespace cs
