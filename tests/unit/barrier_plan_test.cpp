// The pass graph's barrier rules without a GPU (core/graph/barrier_plan.h): read after write,
// write after read, write after write, read after read, layout transitions, discards, and
// sub-pass chains; images and buffers.
#include <gtest/gtest.h>

#include "core/graph/barrier_plan.h"

namespace cs {
namespace {

constexpr VkPipelineStageFlags2 kCompute = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;
constexpr VkPipelineStageFlags2 kRaster = VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT | VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT;

TEST(BarrierPlan, FirstWriteDiscardsFromUndefined) {
    ResourceState s;
    auto b = plan_image_use(s, ImageAccess::StorageWrite, PassKind::Compute);
    ASSERT_TRUE(b);
    EXPECT_EQ(b->src_stages, VK_PIPELINE_STAGE_2_TOP_OF_PIPE_BIT);  // nothing to wait for
    EXPECT_EQ(b->src_access, VK_ACCESS_2_NONE);
    EXPECT_EQ(b->old_layout, VK_IMAGE_LAYOUT_UNDEFINED);
    EXPECT_EQ(b->new_layout, VK_IMAGE_LAYOUT_GENERAL);
    EXPECT_EQ(b->dst_stages, kCompute);
    EXPECT_EQ(b->dst_access, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
    EXPECT_TRUE(s.written);
}

TEST(BarrierPlan, ReadAfterWriteWaitsForTheWriterAndChangesLayout) {
    ResourceState s;
    (void)plan_image_use(s, ImageAccess::StorageWrite, PassKind::Compute);
    auto b = plan_image_use(s, ImageAccess::Sampled, PassKind::Graphics);
    ASSERT_TRUE(b);
    EXPECT_EQ(b->src_stages, kCompute);
    EXPECT_EQ(b->src_access, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);  // the writes made visible
    EXPECT_EQ(b->dst_stages, kRaster);
    EXPECT_EQ(b->dst_access, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
    EXPECT_EQ(b->old_layout, VK_IMAGE_LAYOUT_GENERAL);
    EXPECT_EQ(b->new_layout, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    EXPECT_FALSE(s.written);
}

TEST(BarrierPlan, ReadAfterReadInTheSameLayoutNeedsNoneButIsRemembered) {
    ResourceState s;
    (void)plan_image_use(s, ImageAccess::StorageWrite, PassKind::Compute);
    (void)plan_image_use(s, ImageAccess::Sampled, PassKind::Compute);
    EXPECT_FALSE(plan_image_use(s, ImageAccess::Sampled, PassKind::Compute));  // the write is visible to it
    // A reader in another stage still needs the compute write made visible to it.
    auto raster = plan_image_use(s, ImageAccess::Sampled, PassKind::Graphics);
    ASSERT_TRUE(raster);
    EXPECT_EQ(raster->src_stages, kCompute);
    EXPECT_EQ(raster->src_access, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
    EXPECT_EQ(raster->dst_stages, kRaster);
    EXPECT_EQ(raster->old_layout, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);  // no layout change
    EXPECT_EQ(raster->new_layout, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    EXPECT_FALSE(plan_image_use(s, ImageAccess::Sampled, PassKind::Graphics));
    // A later writer waits for both readers (compute and raster), with no memory to flush.
    auto w = plan_image_use(s, ImageAccess::StorageWrite, PassKind::Compute);
    ASSERT_TRUE(w);
    EXPECT_EQ(w->src_stages, kCompute | kRaster);
    EXPECT_EQ(w->src_access, VK_ACCESS_2_NONE);  // write after read: an execution dependency
    EXPECT_EQ(w->old_layout, VK_IMAGE_LAYOUT_UNDEFINED);  // whole-image write: contents discarded
}

// Found by synchronization validation: a buffer written by a shader, read by the next shader
// and then copied; the copy must wait for the write although a read came between.
TEST(BarrierPlan, BufferCopiedAfterAShaderReadStillWaitsForTheWrite) {
    ResourceState s;
    (void)plan_buffer_use(s, BufferAccess::StorageReadWrite, PassKind::Compute);
    ASSERT_TRUE(plan_buffer_use(s, BufferAccess::StorageRead, PassKind::Compute));
    auto copy = plan_buffer_use(s, BufferAccess::TransferSrc, PassKind::Transfer);
    ASSERT_TRUE(copy);
    EXPECT_EQ(copy->src_stages, kCompute);
    EXPECT_EQ(copy->src_access, VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
    EXPECT_EQ(copy->dst_stages, VK_PIPELINE_STAGE_2_COPY_BIT);
    EXPECT_EQ(copy->dst_access, VK_ACCESS_2_TRANSFER_READ_BIT);
}

TEST(BarrierPlan, ReadWriteKeepsTheContents) {
    ResourceState s;
    (void)plan_image_use(s, ImageAccess::ColorAttachment, PassKind::Graphics);
    (void)plan_image_use(s, ImageAccess::Sampled, PassKind::Compute);
    auto b = plan_image_use(s, ImageAccess::StorageReadWrite, PassKind::Compute);
    ASSERT_TRUE(b);
    EXPECT_EQ(b->old_layout, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);  // not UNDEFINED: it reads them
    EXPECT_EQ(b->new_layout, VK_IMAGE_LAYOUT_GENERAL);
}

TEST(BarrierPlan, WriteAfterWriteInOneLayoutStillOrdersTheWrites) {
    ResourceState s;
    (void)plan_image_use(s, ImageAccess::StorageReadWrite, PassKind::Compute);
    auto b = plan_image_use(s, ImageAccess::StorageReadWrite, PassKind::Compute);
    ASSERT_TRUE(b);
    EXPECT_EQ(b->old_layout, VK_IMAGE_LAYOUT_GENERAL);
    EXPECT_EQ(b->new_layout, VK_IMAGE_LAYOUT_GENERAL);
    EXPECT_NE(b->src_access & VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, 0u);
    EXPECT_NE(b->dst_access & VK_ACCESS_2_SHADER_STORAGE_READ_BIT, 0u);
}

TEST(BarrierPlan, SubPassChainHasOneBarrierPerStep) {
    // raster -> resolve -> fill -> sample: each step waits for the one before, nothing more.
    ResourceState s;
    const struct {
        ImageAccess access;
        PassKind kind;
        VkImageLayout layout;
    } chain[] = {{ImageAccess::ColorAttachment, PassKind::Graphics, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL},
                 {ImageAccess::StorageReadWrite, PassKind::Compute, VK_IMAGE_LAYOUT_GENERAL},
                 {ImageAccess::StorageReadWrite, PassKind::Compute, VK_IMAGE_LAYOUT_GENERAL},
                 {ImageAccess::Sampled, PassKind::Compute, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL}};
    VkPipelineStageFlags2 previous = VK_PIPELINE_STAGE_2_TOP_OF_PIPE_BIT;
    VkImageLayout layout = VK_IMAGE_LAYOUT_UNDEFINED;
    for (const auto& step : chain) {
        auto b = plan_image_use(s, step.access, step.kind);
        ASSERT_TRUE(b);
        EXPECT_EQ(b->src_stages, previous);
        EXPECT_EQ(b->old_layout, layout);
        EXPECT_EQ(b->new_layout, step.layout);
        previous = b->dst_stages;
        layout = step.layout;
    }
    EXPECT_EQ(s.layout, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
}

TEST(BarrierPlan, DepthAttachmentThenSampled) {
    ResourceState s;
    auto d = plan_image_use(s, ImageAccess::DepthAttachment, PassKind::Graphics);
    ASSERT_TRUE(d);
    EXPECT_EQ(d->new_layout, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL);
    auto r = plan_image_use(s, ImageAccess::Sampled, PassKind::Compute);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->src_stages, VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT);
    EXPECT_NE(r->src_access & VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT, 0u);
}

TEST(BarrierPlan, Buffers) {
    ResourceState s;
    // The first use of a buffer waits for nothing.
    EXPECT_FALSE(plan_buffer_use(s, BufferAccess::StorageWrite, PassKind::Compute));
    // Indirect arguments written by a compute pass: read after write.
    auto raw = plan_buffer_use(s, BufferAccess::IndirectArgs, PassKind::Compute);
    ASSERT_TRUE(raw);
    EXPECT_EQ(raw->src_stages, kCompute);
    EXPECT_EQ(raw->src_access, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
    EXPECT_EQ(raw->dst_stages, VK_PIPELINE_STAGE_2_DRAW_INDIRECT_BIT);
    EXPECT_EQ(raw->dst_access, VK_ACCESS_2_INDIRECT_COMMAND_READ_BIT);
    // A shader read after the indirect read: the write was made visible to the indirect stage
    // only, so this read needs its own barrier from the writer; a second one does not.
    auto shader_read = plan_buffer_use(s, BufferAccess::StorageRead, PassKind::Compute);
    ASSERT_TRUE(shader_read);
    EXPECT_EQ(shader_read->src_stages, kCompute);
    EXPECT_EQ(shader_read->src_access, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
    EXPECT_EQ(shader_read->dst_access, VK_ACCESS_2_SHADER_STORAGE_READ_BIT);
    EXPECT_FALSE(plan_buffer_use(s, BufferAccess::StorageRead, PassKind::Compute));
    auto war = plan_buffer_use(s, BufferAccess::TransferDst, PassKind::Transfer);
    ASSERT_TRUE(war);
    EXPECT_EQ(war->src_stages, VK_PIPELINE_STAGE_2_DRAW_INDIRECT_BIT | kCompute);
    EXPECT_EQ(war->src_access, VK_ACCESS_2_NONE);
}

}  // namespace
}  // namespace cs
