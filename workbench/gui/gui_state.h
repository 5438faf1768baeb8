// What the workbench window keeps between frames, shared by its panels (workbench/gui/*.cpp).
#pragma once

#include <glm/glm.hpp>

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <imgui.h>

#include "captures/capture_file.h"
#include "core/graph/timing.h"
#include "views/cascade_view.h"
#include "views/cone_view.h"
#include "views/distance_field_view.h"
#include "views/sh_lobe_view.h"
#include "core/reference/image_error.h"
#include "workbench/gui/reference_worker.h"
#include "workbench/gui/render_worker.h"
#include "workbench/gui/window_layout.h"

namespace cs {

struct GuiState {
    RenderWorker* worker = nullptr;
    WorkerControls controls;       // what the GUI wants; handed to the worker when changed
    bool controls_dirty = false;
    std::shared_ptr<const FrameReport> report;  // latest frame shown

    // Viewport
    unsigned viewport_texture = 0;
    int selected_pass = -1;        // for the history plot; -1: the whole GI frame
    std::map<std::string, PanelRect> rects;  // panel and image rects of this frame (as drawn)

    // The window's layout (workbench/gui/window_layout.h): splits, the enlarged panel, the cone
    // table; read from layout_path at start (layout_message: why a file was ignored), written back
    // when the window closes.
    WindowLayout layout;
    std::map<std::string, PanelRect> panel_rects;  // this frame's, from `layout`
    std::string layout_path;
    bool layout_read = false;
    std::string layout_message;

    // 3D views
    std::string view_tab = "cascades";
    bool select_tab = true;        // force the tab once (from --view or a pick)
    CascadeView cascade_view;
    ConeView cone_view;
    ShLobeView lobe_view;          // the "lobes" tab: the picked pixel's SH visibility and cone factors
    DistanceFieldView distance_view;  // the "distance" tab: the cascades' jump-flood distance fields (P24)
    DistanceFieldSettings distance_settings;
    std::shared_ptr<const CascadeVolume> shown_distance;  // the last "distance" snapshot
    bool distance_wanted = false;  // a "distance" snapshot was asked for this tab (not the cascades tab)
    std::string picked_distance_text;
    bool frame_march_wanted = false;  // --view distance --pick: frame the march once it comes
    // --lobe-mode other than pixel: switch the lobes view to it once a pick has what it shows.
    std::optional<ShLobeView::Mode> lobe_mode_wanted;
    CascadeViewSettings cascade_settings;
    std::string cascade_texture = "auto";  // "auto": the opening candidate that shows the most; or kParticleVolumeTexture
    bool cascade_live = false;     // re-snapshot the cascades every second
    double cascade_requested_at = -1e9;
    std::shared_ptr<const CascadeVolume> shown_volume;
    std::shared_ptr<const ConePick> shown_pick;
    bool user_picked = false;      // a click in the viewport chose the cone view's pixel
    std::string picked_voxel_text;
    unsigned view_texture = 0;
    int view_width = 0, view_height = 0;
    bool view_dirty = true;
    std::vector<uint8_t> view_pixels;
    bool show_far = false;
    int highlight_cone = -1;
    int table_hover_cone = -1;     // the cone table's row under the mouse last frame
    std::vector<std::pair<int, std::string>> cone_hovers;  // every cone hovered, and where ("view", "table")
    // For input scripts (the sidecar): every size the 3D view image took, with the panel enlarged
    // then, and what moved each view's camera ("orbit", "zoom", "reset": the button) how often.
    struct ViewImageSize {
        int w = 0, h = 0;
        std::string tab, enlarged;
    };
    std::vector<ViewImageSize> view_image_sizes;
    std::map<std::string, std::map<std::string, int>> camera_events;
    bool cascade_camera_set = false;  // the render camera handed to the cascades view
    glm::vec3 cascade_camera_eye{0.0f}, cascade_camera_target{0.0f};
    double cascade_camera_at = -1e9;  // ImGui time of the last hand-over

    std::function<void()> make_gl_current;  // VTK renders make their own context current
    double view_render_ms = 0.0;            // last 3D view render, for the UI's own numbers

    // Capture panel: recording through the worker, and an open capture (read-only) whose
    // stored frames are shown without re-running anything.
    char record_path[256] = "";  // set to out/gui-<UTC time>.capture when the window opens
    char open_path[256] = "";
    std::unique_ptr<CaptureReader> capture;
    std::string capture_message;       // the last open's error, or what the panel did
    int capture_frame = 0;
    bool capture_in_viewport = false;  // the viewport shows the capture's stored image
    unsigned capture_texture = 0;
    int capture_texture_frame = -1;    // the frame whose stored image the texture holds
    uint32_t capture_image_w = 0, capture_image_h = 0;
    std::string capture_volume;        // the stored cascade texture shown in the cascades view ("" none)
    std::shared_ptr<const CascadeVolume> last_worker_volume;  // so a capture's volume is not replaced by an old live one
    std::shared_ptr<const ParticleVolumeSnapshot> last_particle_volume;  // the worker's last one taken in

    // The `reference` and `error` views (workbench/gui/reference_view.cpp).
    ReferenceWorker* reference = nullptr;
    std::shared_ptr<const ReferenceView> shown_reference;      // the one the viewport shows
    std::shared_ptr<const FrameReport> reference_compared_to;  // the frame it was measured against
    bool reference_matches = false;  // the shown reference is of the shown frame's camera and size
    std::optional<ImageComparison> reference_final, reference_irradiance;

    // UI frame time
    TimingHistory ui_ms{240};
    double last_ui_ms = 0.0;
    std::string error;             // shown in red in the viewport
};

// Begins the ImGui window of panel `name` at its place in s.panel_rects, with the enlarge /
// restore button in its title bar, and records its rect. Call only for a panel in
// s.panel_rects, and ImGui::End() after it whatever it returns.
bool begin_panel(GuiState& s, const char* name);
// The draggable bars between the panels (none while one is enlarged); call after the panels.
void draw_split_handles(GuiState& s);
// Enlarges panel `name` to the whole window, or restores the split layout when it is enlarged.
void toggle_enlarged(GuiState& s, const std::string& name);
// Records the last item's rect as `name` (for the layout sidecar and tests).
void record_item_rect(GuiState& s, const std::string& name);
ImTextureID as_id(unsigned texture);

void draw_viewport_panel(GuiState& s);
void draw_capture_panel(GuiState& s);
void draw_timings_panel(GuiState& s);
void draw_parameters_panel(GuiState& s);
void draw_memory_panel(GuiState& s);
void draw_views_panel(GuiState& s);
// Asks the worker for a snapshot of s.cascade_texture, or of every opening candidate while it is
// `auto` (the view then opens on the one that shows the most).
void request_cascade_snapshot(GuiState& s);
// A snapshot of the texture "distance" for the distance tab.
void request_distance_snapshot(GuiState& s);
// The worker's new cascade and cone snapshots into the 3D views (every UI frame, drawn or not).
void take_view_snapshots(GuiState& s);
// Asks the reference worker for the frame shown, and while the `reference` or `error` view is
// on, puts its image (or the error map) in the viewport texture and measures the frame against
// it. Returns true when the viewport texture was replaced.
bool update_reference_view(GuiState& s);
bool shows_reference(const GuiState& s);
// The reference's spp and the figures, above the viewport image (reference and error views).
void draw_reference_status(GuiState& s);

// Uploads RGBA8 pixels (top row first) into `texture`, creating it on first use. `nearest`:
// magnify without filtering, so the render's own pixels show.
void upload_rgba_texture(unsigned& texture, int width, int height, const uint8_t* rgba, bool nearest);

inline constexpr int kWindowWidth = 1280, kWindowHeight = 800;

}  // namespace cs
