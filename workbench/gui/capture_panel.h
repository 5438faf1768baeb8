// The Capture panel's operations, shared by the panel and by scripted runs (--capture).
#pragma once

#include <string>

#include "captures/capture_file.h"
#include "core/result.h"
#include "views/cascade_view.h"

namespace cs {

struct GuiState;

// A stored cascade texture as the cascades view shows it (levels from its levels_json).
Result<CascadeVolume> cascade_volume_from_capture(const CaptureVolume& stored, const CaptureFrame& frame);

// Opens a capture read-only into the panel (errors name the file, as `replay` does).
Status open_capture(GuiState& s, const std::string& path);
// Shows `frame` of the open capture: its stored image (for the viewport) and, when
// `volume_texture` is not empty, that stored cascade texture in the cascades view.
Status show_capture_frame(GuiState& s, int frame, const std::string& volume_texture);

}  // namespace cs
