// The workbench window's layout: where the six panels go in the 1280x800 window, the draggable
// splits between them, the panel enlarged to the whole window (if any) and whether the cone table
// is open. ImGui 1.86 has no docking, so the layout is ours: a few split fractions turned into
// rects. It is remembered between runs in a file beside the user's settings (never in the
// project): $XDG_CONFIG_HOME/conescope/gui-layout.json, or ~/.config/conescope/gui-layout.json,
// schema conescope-gui-window/1, written atomically (temp file + rename) when the window closes.
// A damaged file or one with wrong values is ignored with a message naming it; never a crash.
// No ImGui here: the rects and the file are plain data.
#pragma once

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/result.h"

namespace cs {

// A window rect (pixels, top-left origin).
struct PanelRect {
    float x = 0, y = 0, w = 0, h = 0;
};

// The panel names, in drawing order (also the ImGui window titles).
inline const std::array<const char*, 6> kPanelNames = {"Viewport", "Timings", "3D views", "Parameters", "Memory", "Capture"};
bool is_panel_name(const std::string& name);

// Each split is the fraction of its region that the first (left or top) side gets.
struct WindowLayout {
    float columns = 0.5f;        // left column (Viewport over Timings) | right column
    float left_rows = 0.5375f;   // Viewport | Timings (430 of 800)
    float right_rows = 0.5875f;  // 3D views | the bottom row (470 of 800)
    float bottom = 0.53125f;     // Parameters | Memory over Capture (340 of 640)
    float memory = 0.3636f;      // Memory | Capture (120 of 330)
    std::string enlarged;        // a panel name: it covers the whole window; "" none
    bool cone_table_open = true;
};

// Splits stay inside [kMinSplit, kMaxSplit] so no panel can be dragged away to nothing.
inline constexpr float kMinSplit = 0.15f, kMaxSplit = 0.85f;

// The rect of every panel in a window of width x height (the enlarged one over the whole window,
// the others absent then).
std::map<std::string, PanelRect> panel_rects(const WindowLayout& layout, float width, float height);

// A draggable split: the bar between two panels (window pixels) and how it moves.
struct SplitHandle {
    const char* name;    // "columns", "left_rows", ...
    PanelRect bar;       // where the handle is grabbed
    bool vertical;       // true: a vertical bar, dragged along x
    float region_start;  // the split's region along the drag axis, pixels
    float region_size;
};
// The handles of the splits shown (none while a panel is enlarged). `thickness` in pixels.
std::vector<SplitHandle> split_handles(const WindowLayout& layout, float width, float height, float thickness);
// The split named `name` (one of split_handles' names); null for an unknown name.
float* split_value(WindowLayout& layout, const std::string& name);

// The default layout file: $XDG_CONFIG_HOME/conescope/gui-layout.json when XDG_CONFIG_HOME is
// set to an absolute path (the XDG base directory rule), else $HOME/.config/conescope/...;
// "" when neither is known.
std::string default_layout_path();

std::string layout_to_json(const WindowLayout& layout);
// Parses a layout file's text; the error says what is wrong (not where the file is).
Result<WindowLayout> layout_from_json(const std::string& text);

// Reads `path`. Nothing (and no message) when the file does not exist; the error names the
// file and what is wrong with it.
Result<std::optional<WindowLayout>> read_layout_file(const std::string& path);
// Writes `path` atomically, making its folder when missing.
Status write_layout_file(const std::string& path, const WindowLayout& layout);

}  // namespace cs
