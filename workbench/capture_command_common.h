// What `conescope record`, `replay` and `compare` (capture_*_command.cpp) share: their error
// exit, the per-pass timing table two sets of frames are compared by, and the JSON reports.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "captures/capture_file.h"
#include "core/result.h"

namespace cs {

// Prints "conescope COMMAND: MESSAGE" to stderr and returns `code` (2: bad input, 1: trouble
// on the way; capture_commands.h has the exit codes).
int fail_capture_command(const std::string& command, const std::string& message, int code = 2);

// Prints a table of per-pass median GPU ms, `before` against `after`, with the ratio
// after/before, in pipeline order, and returns it as JSON rows.
nlohmann::ordered_json timing_table(const std::vector<CaptureFrame>& before, const std::vector<CaptureFrame>& after,
                                    const char* before_label, const char* after_label);

// Writes `j` indented, with a final newline.
Status write_json_file(const std::string& path, const nlohmann::ordered_json& j);

}  // namespace cs
