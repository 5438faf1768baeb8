// The synchronisation state of one image or buffer between passes: what the pass graph keeps
// per resource and plans barriers from (core/graph/barrier_plan.h). Plain data, no device.
#pragma once

#include <vulkan/vulkan.h>

namespace cs {

// Where the last uses left a resource: the layout (images), the stages and accesses a later
// use must wait for, and whether the last use wrote it.
struct ResourceState {
    VkImageLayout layout = VK_IMAGE_LAYOUT_UNDEFINED;  // images only
    VkPipelineStageFlags2 stages = VK_PIPELINE_STAGE_2_NONE;
    VkAccessFlags2 access = VK_ACCESS_2_NONE;
    bool written = false;  // the last use wrote it (a later use must wait for it)
    // The last write, and the stages and accesses it has been made visible to since: a later
    // read by another stage (a copy after a shader read it, say) still needs a barrier from it.
    VkPipelineStageFlags2 write_stages = VK_PIPELINE_STAGE_2_NONE;
    VkAccessFlags2 write_access = VK_ACCESS_2_NONE;
    VkPipelineStageFlags2 visible_stages = VK_PIPELINE_STAGE_2_NONE;
    VkAccessFlags2 visible_access = VK_ACCESS_2_NONE;
};

}  // namespace cs
