// What a shader itself says about its descriptors, read from its SPIR-V with SPIRV-Cross
// (Debian's libspirv-cross-c-shared): every binding of every set, its descriptor type, the
// image dimension for images and the name the GLSL gave it. Passes compare their binding
// table with this when their pipeline is made (core/graph/binding_table.h), so a table and a
// shader cannot disagree silently.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/result.h"
#include "core/vk/shader_compiler.h"

namespace cs {

enum class DescriptorKind { UniformBuffer, StorageBuffer, StorageImage, SampledImage, Other };
const char* descriptor_kind_name(DescriptorKind kind);

struct ShaderBinding {
    uint32_t set = 0;
    uint32_t binding = 0;
    DescriptorKind kind = DescriptorKind::Other;
    uint32_t image_dims = 0;  // 1, 2 or 3 for images (cube counts as 2); 0 for buffers
    bool image_arrayed = false;  // an array image (sampler2DArray, image2DArray)
    std::string name;         // the GLSL name (block instance or variable), e.g. "cascade_light"
};

// The descriptor bindings `code` declares, sorted by (set, binding). An error when SPIRV-Cross
// cannot parse the module; `what` names it in the message (usually the shader file).
Result<std::vector<ShaderBinding>> reflect_shader_bindings(const Spirv& code, const std::string& what);

}  // namespace cs
