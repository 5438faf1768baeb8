// `conescope gui`: the workbench window (panels: Viewport, Timings, Parameters, Memory, and the
// 3D views Cascades, Cones and Lobes). With --frames N it is a scripted run: N GI frames, then the
// views are filled, a PNG of the whole window (--screenshot) and a layout sidecar are written
// and it exits (gui_layout.h); this is what the tests and the README's screenshot use.
#pragma once

#include <string>

#include "workbench/session.h"

namespace CLI {
class App;
}

namespace cs {

struct GuiOptions {
    SessionOptions session;  // --scene, --size (render size), --set, --device, --validate, --force
    bool scripted = false;   // --frames given
    std::string screenshot;  // PNG of the window after a scripted run; "" none
    std::string view = "final";  // a viewport view (see viewport_views()) or a 3D view: cascades, cones
    std::string texture = "auto";  // the cascade texture the cascades view opens on ("auto": of cascade_opening_candidates(), the one that shows the most)
    std::string cascade_mode = "cubes";  // cubes | volume
    bool all_levels = false;  // the cascades view shows every level nested (cubes)
    std::string cone_colour = "level";  // level | radiance | visibility | occlusion: what the cone view colours by
    std::string lobe_mode = "pixel";    // pixel | object | particle | subsurface: what the lobes view shows once a pixel is picked
    double linger_s = 0.0;  // scripted run: seconds to keep drawing after the views are filled
    std::string pick;  // "X,Y": the render pixel a scripted run picks for the cone view ("": the centre)
    std::string record;   // record the session to this capture from the first frame ("" none)
    std::string capture;  // open this capture in the Capture panel
    int capture_frame = 0;  // and show this frame of it (stored image in the viewport, stored cascades in the view)
};

// Adds the gui flags; `cmd` must be the gui subcommand.
void add_gui_flags(CLI::App& cmd, GuiOptions& options);
// Runs the GUI. Exit codes: 0 done, 1 no display / no device / validation errors, 2 bad input.
int gui_command(GuiOptions options, const CLI::App* cmd);

}  // namespace cs
