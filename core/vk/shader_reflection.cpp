#include "core/vk/shader_reflection.h"

#include <spirv_cross/spirv_cross_c.h>

#include <algorithm>
#include <memory>

namespace cs {

const char* descriptor_kind_name(DescriptorKind kind) {
    switch (kind) {
        case DescriptorKind::UniformBuffer: return "uniform buffer";
        case DescriptorKind::StorageBuffer: return "storage buffer";
        case DescriptorKind::StorageImage: return "storage image";
        case DescriptorKind::SampledImage: return "sampled image";
        case DescriptorKind::Other: return "unsupported descriptor";
    }
    return "?";
}

namespace {

uint32_t image_dims(SpvDim dim) {
    switch (dim) {
        case SpvDim1D: return 1;
        case SpvDim2D: case SpvDimCube: case SpvDimRect: return 2;
        case SpvDim3D: return 3;
        default: return 0;
    }
}

}  // namespace

Result<std::vector<ShaderBinding>> reflect_shader_bindings(const Spirv& code, const std::string& what) {
    spvc_context context = nullptr;
    if (spvc_context_create(&context) != SPVC_SUCCESS) return make_error(what + ": SPIRV-Cross: no context");
    std::unique_ptr<std::remove_pointer_t<spvc_context>, void (*)(spvc_context)> owner(context, spvc_context_destroy);
    auto failed = [&](const char* step) {
        return make_error(what + ": shader reflection (SPIRV-Cross) failed to " + step + ": " +
                          spvc_context_get_last_error_string(context));
    };
    spvc_parsed_ir ir = nullptr;
    if (code.empty() || spvc_context_parse_spirv(context, code.data(), code.size(), &ir) != SPVC_SUCCESS)
        return failed("parse the module");
    spvc_compiler compiler = nullptr;
    if (spvc_context_create_compiler(context, SPVC_BACKEND_NONE, ir, SPVC_CAPTURE_MODE_TAKE_OWNERSHIP, &compiler) !=
        SPVC_SUCCESS)
        return failed("make a compiler");
    spvc_resources resources = nullptr;
    if (spvc_compiler_create_shader_resources(compiler, &resources) != SPVC_SUCCESS) return failed("list resources");

    const std::pair<spvc_resource_type, DescriptorKind> kinds[] = {
        {SPVC_RESOURCE_TYPE_UNIFORM_BUFFER, DescriptorKind::UniformBuffer},
        {SPVC_RESOURCE_TYPE_STORAGE_BUFFER, DescriptorKind::StorageBuffer},
        {SPVC_RESOURCE_TYPE_STORAGE_IMAGE, DescriptorKind::StorageImage},
        {SPVC_RESOURCE_TYPE_SAMPLED_IMAGE, DescriptorKind::SampledImage},
        {SPVC_RESOURCE_TYPE_SEPARATE_IMAGE, DescriptorKind::Other},
        {SPVC_RESOURCE_TYPE_SEPARATE_SAMPLERS, DescriptorKind::Other},
        {SPVC_RESOURCE_TYPE_ACCELERATION_STRUCTURE, DescriptorKind::Other},
    };
    std::vector<ShaderBinding> out;
    for (const auto& [type, kind] : kinds) {
        const spvc_reflected_resource* list = nullptr;
        size_t count = 0;
        if (spvc_resources_get_resource_list_for_type(resources, type, &list, &count) != SPVC_SUCCESS)
            return failed("read a resource list");
        for (size_t i = 0; i < count; ++i) {
            ShaderBinding b;
            b.set = spvc_compiler_get_decoration(compiler, list[i].id, SpvDecorationDescriptorSet);
            b.binding = spvc_compiler_get_decoration(compiler, list[i].id, SpvDecorationBinding);
            b.kind = kind;
            b.name = list[i].name ? list[i].name : "";
            if (kind == DescriptorKind::StorageImage || kind == DescriptorKind::SampledImage) {
                spvc_type type = spvc_compiler_get_type_handle(compiler, list[i].type_id);
                b.image_dims = image_dims(spvc_type_get_image_dimension(type));
                b.image_arrayed = spvc_type_get_image_arrayed(type) != SPVC_FALSE;
            }
            out.push_back(std::move(b));
        }
    }
    std::sort(out.begin(), out.end(), [](const ShaderBinding& a, const ShaderBinding& b) {
        return a.set != b.set ? a.set < b.set : a.binding < b.binding;
    });
    return out;
}

}  // namespace cs
