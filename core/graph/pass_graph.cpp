#include "core/graph/pass_graph.h"

#include <algorithm>
#include <regex>

#include "core/check.h"

namespace cs {

bool is_kebab_case(const std::string& name) {
    static const std::regex re("^[a-z0-9]+(-[a-z0-9]+)*$");
    return std::regex_match(name, re);
}

PassGraph::PassGraph(Context& ctx, uint32_t max_passes) : ctx_(ctx), max_passes_(max_passes) {
    cpu_epoch_ = std::chrono::steady_clock::now();
    VkQueueFamilyProperties family{};
    {
        uint32_t count = 0;
        vkGetPhysicalDeviceQueueFamilyProperties(ctx.physical_device(), &count, nullptr);
        std::vector<VkQueueFamilyProperties> families(count);
        vkGetPhysicalDeviceQueueFamilyProperties(ctx.physical_device(), &count, families.data());
        family = families[ctx.queue_family()];
    }
    if (family.timestampValidBits < 64) timestamp_mask_ = (1ull << family.timestampValidBits) - 1;
    contiguous_timing_ = ctx.properties().deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU;

    for (auto& slot : slots_) {
        VkCommandPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
        pool_info.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
        pool_info.queueFamilyIndex = ctx.queue_family();
        VkCommandPool pool;
        VK_CHECK(vkCreateCommandPool(ctx.device(), &pool_info, nullptr, &pool));
        slot.pool = UniqueHandle<VkCommandPool>(ctx.device(), pool, vkDestroyCommandPool);
        VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
        alloc.commandPool = pool;
        alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
        alloc.commandBufferCount = 1;
        VK_CHECK(vkAllocateCommandBuffers(ctx.device(), &alloc, &slot.cmd));
        VkFenceCreateInfo fence_info{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
        fence_info.flags = VK_FENCE_CREATE_SIGNALED_BIT;
        VkFence fence;
        VK_CHECK(vkCreateFence(ctx.device(), &fence_info, nullptr, &fence));
        slot.fence = UniqueHandle<VkFence>(ctx.device(), fence, vkDestroyFence);
        VkQueryPoolCreateInfo query_info{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
        query_info.queryType = VK_QUERY_TYPE_TIMESTAMP;
        query_info.queryCount = 2 * kMaxRunsPerFrame + 1;  // + the frame's start
        VkQueryPool queries;
        VK_CHECK(vkCreateQueryPool(ctx.device(), &query_info, nullptr, &queries));
        slot.queries = UniqueHandle<VkQueryPool>(ctx.device(), queries, vkDestroyQueryPool);
    }
}

PassGraph::~PassGraph() { vkDeviceWaitIdle(ctx_.device()); }

void PassGraph::add_pass(PassDesc desc) {
    CS_CHECK(is_kebab_case(desc.name), ("pass name is not kebab-case: " + desc.name).c_str());
    CS_CHECK(find_pass(desc.name) == nullptr, ("duplicate pass name: " + desc.name).c_str());
    CS_CHECK(passes_.size() < max_passes_, "too many passes for the timestamp pool");
    CS_CHECK(bool(desc.record), ("pass without a record function: " + desc.name).c_str());
    // The table's uses first, then the declared ones (an image or buffer in both would need two
    // accesses in one barrier: a programming error).
    std::vector<ImageUse> images = desc.bindings.image_uses();
    for (const auto& use : desc.images) {
        auto it = std::find_if(images.begin(), images.end(), [&](const ImageUse& u) { return u.image == use.image; });
        CS_CHECK(it == images.end(), ("pass " + desc.name + " declares an image its binding table binds: " +
                                      (use.image ? use.image->name() : "null")).c_str());
        images.push_back(use);
    }
    desc.images = std::move(images);
    std::vector<BufferUse> buffers = desc.bindings.buffer_uses();
    for (const auto& use : desc.buffers) {
        auto it = std::find_if(buffers.begin(), buffers.end(), [&](const BufferUse& u) { return u.buffer == use.buffer; });
        CS_CHECK(it == buffers.end(), ("pass " + desc.name + " declares a buffer its binding table binds: " +
                                       (use.buffer ? use.buffer->name() : "null")).c_str());
        buffers.push_back(use);
    }
    desc.buffers = std::move(buffers);
    for (const auto& use : desc.images) CS_CHECK(use.image && *use.image, ("null image in " + desc.name).c_str());
    for (const auto& use : desc.buffers) CS_CHECK(use.buffer && *use.buffer, ("null buffer in " + desc.name).c_str());
    passes_.push_back(std::move(desc));
    gpu_ms_.emplace_back();
    cpu_ms_.emplace_back();
}

void PassGraph::add_repeated(std::vector<PassDesc> chain, std::function<uint32_t()> count) {
    CS_CHECK(!chain.empty() && bool(count), "add_repeated: an empty chain or no count");
    RepeatedChain c;
    c.first = uint32_t(passes_.size());
    for (auto& desc : chain) add_pass(std::move(desc));
    c.last = uint32_t(passes_.size()) - 1;
    c.count = std::move(count);
    chains_.push_back(std::move(c));
}

void PassContext::push_bindings(VkPipelineBindPoint bind_point, VkPipelineLayout layout) const {
    CS_CHECK(pass != nullptr, "push_bindings outside a pass");
    pass->bindings.push(ctx, cmd, bind_point, layout, slot);
}

const PassDesc* PassGraph::find_pass(const std::string& name) const {
    for (const auto& p : passes_)
        if (p.name == name) return &p;
    return nullptr;
}

double PassGraph::cpu_now_ns() const {
    return std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - cpu_epoch_).count();
}

uint32_t PassGraph::begin_frame() {
    CS_CHECK(!slot_acquired_, "begin_frame called twice without execute");
    current_slot_ = uint32_t(frame_ % kFramesInFlight);
    Slot& slot = slots_[current_slot_];
    VkFence fence = slot.fence;
    VK_CHECK(vkWaitForFences(ctx_.device(), 1, &fence, VK_TRUE, UINT64_MAX));
    collect(slot);
    slot_acquired_ = true;
    return current_slot_;
}

void PassGraph::collect(Slot& slot) {
    if (!slot.pending) return;
    slot.pending = false;
    const uint32_t n = uint32_t(slot.record.events.size());
    if (n == 0) return;
    std::vector<uint64_t> ticks(2 * n + 1);
    VK_CHECK(vkGetQueryPoolResults(ctx_.device(), slot.queries, 0, 2 * n + 1, ticks.size() * sizeof(uint64_t),
                                   ticks.data(), sizeof(uint64_t), VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
    const double period = ctx_.timestamp_period_ns();
    if (!gpu_epoch_set_) {
        gpu_epoch_ticks_ = ticks[0] & timestamp_mask_;
        gpu_epoch_set_ = true;
    }
    auto to_ns = [&](uint64_t t) { return double(int64_t((t & timestamp_mask_) - gpu_epoch_ticks_)) * period; };
    std::vector<double> gpu_sum(passes_.size(), -1.0), cpu_sum(passes_.size(), 0.0);
    for (uint32_t i = 0; i < n; ++i) {
        PassEvent& e = slot.record.events[i];
        // On lavapipe a pass's work lands between the previous pass's end timestamp and its own
        // begin timestamp (the timestamps do not wait for the dispatches before them; the
        // barriers do), so a pass's time there is the interval since the previous pass ended.
        // GPUs honour ALL_COMMANDS timestamps, and their passes get [begin, end].
        e.gpu_begin_ns = contiguous_timing_ ? to_ns(ticks[2 * i]) : to_ns(ticks[2 * i + 1]);
        e.gpu_end_ns = to_ns(ticks[2 * i + 2]);
        gpu_sum[e.pass] = std::max(0.0, gpu_sum[e.pass]) + std::max(0.0, (e.gpu_end_ns - e.gpu_begin_ns) * 1e-6);
        cpu_sum[e.pass] += (e.cpu_end_ns - e.cpu_begin_ns) * 1e-6;
    }
    for (uint32_t p = 0; p < passes_.size(); ++p) {
        if (gpu_sum[p] < 0.0) continue;  // did not run this frame
        gpu_ms_[p].add(gpu_sum[p]);
        cpu_ms_[p].add(cpu_sum[p]);
    }
    records_.push_back(slot.record);
    if (records_.size() > 1024) records_.erase(records_.begin());
}

void PassGraph::insert_barriers(VkCommandBuffer cmd, const PassDesc& pass) {
    // The rules are barrier_plan's (tested without a device); this only turns plans into Vulkan barriers.
    std::vector<VkImageMemoryBarrier2> image_barriers;
    for (const auto& use : pass.images) {
        Image& image = *use.image;
        const auto plan = plan_image_use(image.state, use.access, pass.kind);
        if (!plan) continue;
        VkImageMemoryBarrier2 b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
        b.srcStageMask = plan->src_stages;
        b.srcAccessMask = plan->src_access;
        b.dstStageMask = plan->dst_stages;
        b.dstAccessMask = plan->dst_access;
        b.oldLayout = plan->old_layout;
        b.newLayout = plan->new_layout;
        b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
        b.image = image.handle();
        b.subresourceRange = image.whole_range();
        image_barriers.push_back(b);
    }
    std::vector<VkBufferMemoryBarrier2> buffer_barriers;
    for (const auto& use : pass.buffers) {
        const auto plan = plan_buffer_use(buffer_states_[use.buffer->handle()], use.access, pass.kind);
        if (!plan) continue;
        VkBufferMemoryBarrier2 b{VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER_2};
        b.srcStageMask = plan->src_stages;
        b.srcAccessMask = plan->src_access;
        b.dstStageMask = plan->dst_stages;
        b.dstAccessMask = plan->dst_access;
        b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
        b.buffer = use.buffer->handle();
        b.offset = 0;
        b.size = VK_WHOLE_SIZE;
        buffer_barriers.push_back(b);
    }
    if (image_barriers.empty() && buffer_barriers.empty()) return;
    VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
    dep.imageMemoryBarrierCount = uint32_t(image_barriers.size());
    dep.pImageMemoryBarriers = image_barriers.data();
    dep.bufferMemoryBarrierCount = uint32_t(buffer_barriers.size());
    dep.pBufferMemoryBarriers = buffer_barriers.data();
    vkCmdPipelineBarrier2(cmd, &dep);
}

void PassGraph::execute() {
    CS_CHECK(slot_acquired_, "execute without begin_frame");
    slot_acquired_ = false;
    Slot& slot = slots_[current_slot_];
    VkFence fence = slot.fence;
    VK_CHECK(vkResetFences(ctx_.device(), 1, &fence));
    VK_CHECK(vkResetCommandBuffer(slot.cmd, 0));
    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    VK_CHECK(vkBeginCommandBuffer(slot.cmd, &begin));
    if (profiling_) {
        vkCmdResetQueryPool(slot.cmd, slot.queries, 0, 2 * kMaxRunsPerFrame + 1);
        vkCmdWriteTimestamp2(slot.cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, slot.queries, 0);
    }

    slot.record = FrameRecord{};
    slot.record.frame = frame_;
    uint32_t query = 1;
    for (uint32_t i = 0; i < passes_.size();) {
        auto chain = std::find_if(chains_.begin(), chains_.end(), [i](const RepeatedChain& c) { return c.first == i; });
        if (chain == chains_.end()) {
            if (!passes_[i].enabled || passes_[i].enabled()) record_run(slot, i, 0, query);
            ++i;
            continue;
        }
        std::vector<uint32_t> on;
        for (uint32_t p = chain->first; p <= chain->last; ++p)
            if (!passes_[p].enabled || passes_[p].enabled()) on.push_back(p);
        const uint32_t runs = on.empty() ? 0 : chain->count();
        for (uint32_t it = 0; it < runs; ++it)
            for (uint32_t p : on) record_run(slot, p, it, query);
        i = chain->last + 1;
    }
    VK_CHECK(vkEndCommandBuffer(slot.cmd));
    VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    submit.commandBufferCount = 1;
    submit.pCommandBuffers = &slot.cmd;
    slot.record.cpu_submit_ns = cpu_now_ns();
    VK_CHECK(vkQueueSubmit(ctx_.queue(), 1, &submit, fence));
    slot.pending = true;
    ++frame_;
}

void PassGraph::record_run(Slot& slot, uint32_t pass_index, uint32_t iteration, uint32_t& query) {
    CS_CHECK(query + 1 <= 2 * kMaxRunsPerFrame, "more pass runs in one frame than the timestamp pool holds");
    const PassDesc& pass = passes_[pass_index];
    PassContext pc{ctx_, slot.cmd, current_slot_, frame_, iteration, &pass};
    if (!profiling_) {
        insert_barriers(slot.cmd, pass);
        pass.record(pc);
        return;
    }
    PassEvent event;
    event.pass = pass_index;
    event.iteration = iteration;
    event.cpu_begin_ns = cpu_now_ns();
    ctx_.begin_label(slot.cmd, pass.name);
    insert_barriers(slot.cmd, pass);
    vkCmdWriteTimestamp2(slot.cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, slot.queries, query++);
    pass.record(pc);
    vkCmdWriteTimestamp2(slot.cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, slot.queries, query++);
    ctx_.end_label(slot.cmd);
    event.cpu_end_ns = cpu_now_ns();
    slot.record.events.push_back(event);
}

void PassGraph::wait_idle() {
    CS_CHECK(!slot_acquired_, "wait_idle between begin_frame and execute");
    // Collect in submission order so frame records stay sorted.
    for (uint64_t k = 0; k < kFramesInFlight; ++k) {
        Slot& slot = slots_[(frame_ + k) % kFramesInFlight];
        VkFence fence = slot.fence;
        VK_CHECK(vkWaitForFences(ctx_.device(), 1, &fence, VK_TRUE, UINT64_MAX));
        collect(slot);
    }
}

void PassGraph::clear_timings() {
    for (auto& h : gpu_ms_) h.clear();
    for (auto& h : cpu_ms_) h.clear();
    records_.clear();
}

std::vector<PassOutputImage> pass_output_images(const PassGraph& graph) {
    auto writes = [](ImageAccess a) {
        return a == ImageAccess::StorageWrite || a == ImageAccess::StorageReadWrite || a == ImageAccess::ColorAttachment ||
               a == ImageAccess::DepthAttachment || a == ImageAccess::TransferDst;
    };
    std::vector<PassOutputImage> out;
    for (const auto& pass : graph.passes()) {
        if (pass.enabled && !pass.enabled()) continue;
        for (const auto& use : pass.images)
            if (writes(use.access) && use.image->desc().type == VK_IMAGE_TYPE_2D) out.push_back({pass.name, use.image});
    }
    return out;
}

}  // namespace cs
