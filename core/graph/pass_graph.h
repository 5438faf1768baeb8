// The pass graph: every GPU pass of a frame, in order, each with a stable kebab-case name, a
// budget group, its binding table (the resources its shader binds, core/graph/binding_table.h)
// and any other resources it touches, and a record function that only records.
//
// A step of a pass that must finish before the next step starts is a pass of its own (a
// sub-pass), so the graph times and synchronises it; steps repeated per cascade level are a
// repeated chain (add_repeated): every run of every pass of the chain gets its barriers and
// its timestamps, and a pass's time in a frame is the sum over its runs.
//
// The graph, not the passes, derives and inserts the barriers from the declared uses, wraps
// each pass in a debug label, writes GPU timestamps around it and measures its CPU recording
// time. Frames are pipelined: each of kFramesInFlight slots has its own command buffer, fence
// and timestamp query pool; a slot's timestamps are read when the slot comes round again
// (its fence has signalled), so reading timings never stalls the frame being recorded.
#pragma once

#include <vulkan/vulkan.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "core/graph/barrier_plan.h"
#include "core/graph/binding_table.h"
#include "core/graph/timing.h"
#include "core/vk/context.h"
#include "core/vk/resources.h"

namespace cs {

struct PassDesc;

struct PassContext {
    Context& ctx;
    VkCommandBuffer cmd;
    uint32_t slot;   // frame-in-flight slot: index of per-slot resources (constant buffers)
    uint64_t frame;  // frame number since the graph was made
    uint32_t iteration = 0;  // which run of a repeated chain (add_repeated); 0 otherwise
    const PassDesc* pass = nullptr;

    // Pushes the pass's binding table (set 0) for this frame's slot.
    void push_bindings(VkPipelineBindPoint bind_point, VkPipelineLayout layout) const;
};

struct PassDesc {
    std::string name;      // stable kebab-case id: timings, captures, UI and tests key on it
    BudgetGroup group = BudgetGroup::Other;
    std::string stages;    // pipeline.md stage ids it implements, e.g. "P17"; "" when none
    PassKind kind = PassKind::Compute;
    BindingTable bindings;           // what its shader binds; the graph adds the rows' uses
    std::vector<ImageUse> images;    // other images it touches (attachments, copies), with how
    std::vector<BufferUse> buffers;  // other buffers (vertices, indirect arguments, copies)
    std::function<void(PassContext&)> record;
    std::function<bool()> enabled;   // optional; a disabled pass is skipped (no barriers, no timing)
};

// One pass's measurements in one frame. Times are nanoseconds; GPU times on the device's
// timestamp clock relative to the graph's first GPU timestamp, CPU times on steady_clock
// relative to the graph's creation.
struct PassEvent {
    uint32_t pass = 0;       // index into passes()
    uint32_t iteration = 0;  // run of a repeated chain; a pass has one event per run
    double gpu_begin_ns = 0, gpu_end_ns = 0;
    double cpu_begin_ns = 0, cpu_end_ns = 0;
};

struct FrameRecord {
    uint64_t frame = 0;
    double cpu_submit_ns = 0;  // when the frame was submitted
    std::vector<PassEvent> events;
};

class PassGraph {
public:
    explicit PassGraph(Context& ctx, uint32_t max_passes = 64);
    // The most pass runs one frame may record (repeated chains run their passes several times).
    static constexpr uint32_t kMaxRunsPerFrame = 256;
    ~PassGraph();
    PassGraph(const PassGraph&) = delete;
    PassGraph& operator=(const PassGraph&) = delete;

    // Adds a pass at the end of the frame. Names must be unique and kebab-case (aborts otherwise:
    // a pass name is a programming decision, not user input).
    // The binding table's uses are merged into the declared ones.
    void add_pass(PassDesc desc);
    // Adds passes that run as a chain `count()` times a frame (0: not at all), e.g. the steps
    // of voxelizing one cascade level, for each level that needs it; each run sees its index
    // as PassContext::iteration. A pass's `enabled` is still asked once a frame.
    void add_repeated(std::vector<PassDesc> chain, std::function<uint32_t()> count);

    // Waits until the next slot's previous frame has finished, folds its timestamps into the
    // history, and returns the slot the coming frame will use (for per-slot constant buffers).
    uint32_t begin_frame();
    // Records every enabled pass into the slot's command buffer and submits it.
    void execute();
    // Waits for all submitted frames and folds in their timings.
    void wait_idle();

    const std::vector<PassDesc>& passes() const { return passes_; }
    const PassDesc* find_pass(const std::string& name) const;
    const TimingHistory& gpu_ms(uint32_t pass) const { return gpu_ms_[pass]; }
    const TimingHistory& cpu_ms(uint32_t pass) const { return cpu_ms_[pass]; }
    // Frames whose GPU timings have arrived, oldest first (bounded to the last 1024).
    const std::vector<FrameRecord>& frame_records() const { return records_; }
    uint64_t frames_submitted() const { return frame_; }
    void clear_timings();
    // Profiling (on by default): the per-pass timestamps and debug labels. Off, a frame records
    // its passes and barriers alone: no timestamp, no label, no CPU timing, and no FrameRecord
    // or timing history; `conescope bench` measures what profiling costs by turning it off
    // (issue 13). Takes effect from the next execute().
    void set_profiling(bool on) { profiling_ = on; }
    bool profiling() const { return profiling_; }

private:
    struct Slot {
        UniqueHandle<VkCommandPool> pool;
        VkCommandBuffer cmd = VK_NULL_HANDLE;
        UniqueHandle<VkFence> fence;
        UniqueHandle<VkQueryPool> queries;
        bool pending = false;
        FrameRecord record;  // CPU side filled at record time, GPU side when collected
    };

    struct RepeatedChain {
        uint32_t first = 0, last = 0;  // pass indices, inclusive
        std::function<uint32_t()> count;
    };

    void collect(Slot& slot);
    void insert_barriers(VkCommandBuffer cmd, const PassDesc& pass);
    void record_run(Slot& slot, uint32_t pass, uint32_t iteration, uint32_t& query);
    double cpu_now_ns() const;

    Context& ctx_;
    uint32_t max_passes_;
    std::vector<PassDesc> passes_;
    std::vector<RepeatedChain> chains_;
    std::vector<TimingHistory> gpu_ms_, cpu_ms_;
    std::vector<FrameRecord> records_;
    Slot slots_[kFramesInFlight];
    uint32_t current_slot_ = 0;
    bool slot_acquired_ = false;
    uint64_t frame_ = 0;
    std::map<VkBuffer, ResourceState> buffer_states_;
    std::chrono::steady_clock::time_point cpu_epoch_;
    uint64_t gpu_epoch_ticks_ = 0;
    bool gpu_epoch_set_ = false;
    uint64_t timestamp_mask_ = ~0ull;
    bool contiguous_timing_ = false;  // see collect(): CPU devices (lavapipe)
    bool profiling_ = true;
};

// True when `name` is kebab-case: lower-case letters and digits in words joined by single '-'.
bool is_kebab_case(const std::string& name);

// A 2D image a pass that runs this frame writes (storage, attachment or transfer destination):
// what `run --dump-passes` writes and captures hash, as "<pass>/<image>".
struct PassOutputImage {
    std::string pass;
    Image* image = nullptr;
};
// In pass order; skips disabled passes (their images are not this frame's).
std::vector<PassOutputImage> pass_output_images(const PassGraph& graph);

}  // namespace cs
