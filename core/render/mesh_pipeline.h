// Graphics pipelines that draw the scene's meshes (cs::Vertex: position, normal, material),
// with dynamic rendering, dynamic viewport/scissor and no culling: the G-buffer and the
// voxelization draws share this, and differ in attachments, depth test and depth clamp.
#pragma once

#include <string>
#include <vector>

#include "core/render/scene_gpu.h"
#include "core/vk/pipeline.h"

namespace cs {

struct MeshPipelineDesc {
    std::string name;         // debug name of the pipeline
    std::string vertex_shader, fragment_shader;  // SPIR-V files, e.g. "gbuffer.vert"
    VkPipelineLayout layout = VK_NULL_HANDLE;
    std::vector<VkFormat> color_formats;         // none: no color attachments
    VkFormat depth_format = VK_FORMAT_UNDEFINED;  // UNDEFINED: no depth attachment and no depth test
    bool depth_clamp = false;
};

UniqueHandle<VkPipeline> create_mesh_pipeline(Context& ctx, const MeshPipelineDesc& desc);

// Binds the mesh's vertex and index buffers and draws it (push constants are the caller's).
void draw_mesh(VkCommandBuffer cmd, const GpuMesh& mesh);

}  // namespace cs
