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
};

}  // namespace cs
