// Barrier planning as a pure function of the declared uses: what the pass graph (pass_graph.h)
// inserts before each pass, derived from the state each image and buffer was left in and how the
// pass uses it. No device is needed, so the rules are unit-tested on the CPU
// (tests/unit/barrier_plan_test.cpp).
#pragma once

#include <vulkan/vulkan.h>

#include <optional>

#include "core/vk/resource_state.h"

namespace cs {

// Mixed: a pass that records several kinds of work (e.g. draws, then dispatches) and orders
// them itself; the graph then synchronises it against all stages.
enum class PassKind { Compute, Graphics, Transfer, Mixed };

enum class ImageAccess {
    Sampled,           // texture() in a shader
    StorageRead,       // imageLoad
    StorageWrite,      // imageStore, whole image rewritten by the pass
    StorageReadWrite,  // imageLoad + imageStore
    ColorAttachment,
    DepthAttachment,
    TransferSrc,
    TransferDst,
};

enum class BufferAccess { Uniform, StorageRead, StorageWrite, StorageReadWrite, IndirectArgs, Vertex, Index, TransferSrc, TransferDst };

struct PlannedBarrier {
    VkPipelineStageFlags2 src_stages = VK_PIPELINE_STAGE_2_NONE, dst_stages = VK_PIPELINE_STAGE_2_NONE;
    VkAccessFlags2 src_access = VK_ACCESS_2_NONE, dst_access = VK_ACCESS_2_NONE;
    VkImageLayout old_layout = VK_IMAGE_LAYOUT_UNDEFINED, new_layout = VK_IMAGE_LAYOUT_UNDEFINED;  // images only
};

// The barrier an image needs before a pass of `kind` uses it with `access` (none for a read
// after a read in the same layout), and the state it leaves: read after write and write after
// write wait for the writer's stages and make its writes visible; write after read waits for
// the readers' stages (an execution dependency only); a layout change is always a barrier, and
// a whole-image storage write transitions from UNDEFINED (the old contents may be discarded).
std::optional<PlannedBarrier> plan_image_use(ResourceState& state, ImageAccess access, PassKind kind);
// The same for a buffer (no layouts). A buffer's first use needs no barrier.
std::optional<PlannedBarrier> plan_buffer_use(ResourceState& state, BufferAccess access, PassKind kind);

}  // namespace cs
