// Output directories: ConeScope writes into a directory it made or wrote before (it leaves a
// marker file there) and refuses, unless forced, a directory that holds other files, so a
// user's files are never overwritten without asking.
#pragma once

#include <string>

#include "core/result.h"

namespace cs {

inline constexpr const char* kOutputMarker = ".conescope-output";

// Creates `dir` if needed; fails (naming the directory) if it holds files ConeScope did not
// write and `force` is false, or if it is not a directory.
Status prepare_output_dir(const std::string& dir, const std::string& flag, bool force);

}  // namespace cs
