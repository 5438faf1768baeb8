// Parsing of command-line values with errors that name the flag and what it expects.
#pragma once

#include <glm/glm.hpp>

#include <string>

#include "core/result.h"

namespace cs {

struct Size2D {
    uint32_t width = 0, height = 0;
};

// "640x360" -> {640, 360}; each side in [16, 8192].
Result<Size2D> parse_size(const std::string& flag, const std::string& text);
// "1,2.5,-3" -> vec3.
Result<glm::vec3> parse_vec3(const std::string& flag, const std::string& text);

}  // namespace cs
