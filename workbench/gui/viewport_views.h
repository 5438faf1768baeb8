// The viewport's debug views, by stable name (--view and the viewport's combo key on them).
// One table (viewport_views.cpp) defines each view whole: its name and description, the
// parameter it sets, how its display image is made and whether the reference measures it;
// the GUI's list, --view's check and the render worker all derive from it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/scene/scene.h"

namespace cs {

class Renderer;

// What the GUI knows of a view.
struct ViewportView {
    const char* name;
    const char* description;
    // The frame's linear final image and irradiance come with its report, for the reference
    // view to measure against (workbench/gui/reference_view.cpp).
    bool compared_with_reference = false;
};
const std::vector<ViewportView>& viewport_views();
// The view of that name; null when there is none.
const ViewportView* find_viewport_view(const std::string& name);
bool is_viewport_view(const std::string& name);

// What a view's display image is made from: the renderer's latest frame, finished.
struct ViewSource {
    Renderer& renderer;
    const Camera& camera;
    double time_s;  // scene time, for the frame constants
};

// A view's display image: RGBA8, top row first. Empty when this configuration lacks what the
// view shows (the cascades are off); width and height 0 when it has the render's size.
struct DisplayImage {
    std::vector<uint8_t> rgba;
    uint32_t width = 0, height = 0;
};

// What the render worker needs of a view.
struct ViewDefinition {
    ViewportView view;
    // A parameter the view sets in the worker's copy of the parameters (the GUI's stay as the
    // person left them); null for none.
    const char* param = nullptr;
    const char* param_value = nullptr;
    // Makes its display image; null: the final LDR image (pass tonemap).
    DisplayImage (*display)(const ViewSource&) = nullptr;
};
// The view of that name; null when there is none.
const ViewDefinition* find_view_definition(const std::string& name);

}  // namespace cs
