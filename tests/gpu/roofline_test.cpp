// Issue 13: the roofline micro-passes and the counting variants of the traced passes, read back
// and checked (core/passes/roofline.h, shaders/shared/fetch_count.glsl).
#include "core/cascades/cascade_config.h"
#include "core/frame/renderer.h"
#include "core/params.h"
#include "core/passes/roofline.h"
#include "core/snapshot.h"
#include "gpu/gpu_test.h"
#include "gpu/test_scenes.h"

namespace cs::test {
namespace {

class RooflineTest : public GpuTest {};

void run_frame(PassGraph& graph) {
    graph.begin_frame();
    graph.execute();
    graph.wait_idle();
}

// 4160 invocations (65 groups) x 37 samples of a 96x32x16 volume: the counting variant must
// count 153,920 samples a run exactly, twice that after two runs (the counter accumulates), and
// the timed variant (COUNT_FETCHES = 0) nothing.
TEST_F(RooflineTest, SamplePassCountsExactlyTheSamplesItWasDispatchedWith) {
    const uint64_t want = 4160ull * 37;
    {
        PassGraph graph(ctx(), 1);
        RooflineSamplePass pass(ctx(), 96, 32, 16, 4160, 37, true);
        ASSERT_EQ(pass.dispatched_samples(), want);
        pass.add_to(graph);
        run_frame(graph);
        EXPECT_EQ(pass.counter().read(), want);
        run_frame(graph);
        EXPECT_EQ(pass.counter().read(), 2 * want);
        ASSERT_EQ(graph.frame_records().size(), 2u);
        EXPECT_GT(graph.gpu_ms(0).stats().median, 0.0);
    }
    {
        PassGraph graph(ctx(), 1);
        RooflineSamplePass pass(ctx(), 96, 32, 16, 4160, 37, false);
        pass.add_to(graph);
        run_frame(graph);
        EXPECT_EQ(pass.counter().read(), 0u) << "the timed variant must not count";
    }
}

TEST_F(RooflineTest, MeasureGivesPositiveRatesAndTheCountedSamples) {
    CascadeConfig config;
    config.count = 2;
    config.resolution = 16;
    RooflineSettings s;
    s.repeats = 3;
    s.invocations = 8192;
    s.samples_per_invocation = 16;
    s.bandwidth_mib = 2;
    const Roofline r = measure_roofline(ctx(), config, s);
    EXPECT_EQ(r.volume, "RGBA16F 96x32x16");
    EXPECT_EQ(r.samples_dispatched, 8192u * 16u);
    EXPECT_EQ(r.samples_per_run, r.samples_dispatched);
    EXPECT_EQ(r.sample_ms.size(), 3u);
    EXPECT_EQ(r.copy_ms.size(), 3u);
    EXPECT_GT(r.samples_per_s, 0.0);
    EXPECT_EQ(r.bytes_per_run, 2u * (2u << 20));
    EXPECT_GT(r.bytes_per_s, 0.0);
}

// The counting variant of screen-trace writes the same image as the timed one: two frames of
// the same paused cascades, one counted, compared bit for bit; and it counts samples (the
// plane's cones step through the cascades), as do cascade-light and cascade-far on an update.
TEST_F(RooflineTest, CountingTraceGivesTheSameImage) {
    Scene s;
    s.name = "test-plane-block";
    s.materials = {{"white", glm::vec3(0.5f), glm::vec3(0.0f)}};
    add_box(s, "slab", {-20.0f, -0.3f, -20.0f}, {20.0f, 0.0f, 20.0f}, 0);
    add_box(s, "block", {-0.8f, 0.0f, -0.6f}, {0.9f, 1.5f, 0.7f}, 0);
    s.sky.radiance = {0.2f, 0.4f, 0.8f};
    s.camera.eye = {2.0f, 4.0f, 3.0f};
    s.camera.target = {0.0f, 0.5f, 0.0f};
    s.camera.fov_y_deg = 50.0f;
    ParamRegistry params;
    Renderer::declare_params(params);
    for (const char* a : {"cascades.schedule=all", "cascades.count=2", "cascades.resolution=16"})
        ASSERT_TRUE(params.set_assignment(a).ok()) << a;
    Renderer r(ctx(), s, params, 160, 90);
    r.render_frame(0.0);
    // One counted cascade update (every level: schedule all).
    r.set_fetch_counting(true);
    const auto before = r.read_fetch_counts();
    r.render_frame(0.0);
    r.finish();
    const auto after = r.read_fetch_counts();
    r.set_fetch_counting(false);
    EXPECT_GT(after.at("cascade-light") - before.at("cascade-light"), 0u);
    EXPECT_GT(after.at("cascade-far") - before.at("cascade-far"), 0u);
    EXPECT_GT(after.at("screen-trace") - before.at("screen-trace"), 0u);

    ASSERT_TRUE(params.set("cascades.paused", "true").ok());
    r.render_frame(0.0);
    r.finish();
    const ImageSnapshot timed = snapshot_image(r.radiance());
    r.set_fetch_counting(true);
    const uint64_t trace_before = r.read_fetch_counts().at("screen-trace");
    r.render_frame(0.0);
    r.finish();
    const uint64_t counted = r.read_fetch_counts().at("screen-trace") - trace_before;
    r.set_fetch_counting(false);
    const ImageSnapshot counting = snapshot_image(r.radiance());
    EXPECT_GT(counted, 0u);
    ASSERT_EQ(timed.pixels.size(), counting.pixels.size());
    size_t differing = 0;
    for (size_t i = 0; i < timed.pixels.size(); ++i) differing += timed.pixels[i] != counting.pixels[i];
    EXPECT_EQ(differing, 0u) << "channels that differ between the counting and the timed trace";
    // The same paused state counts the same again: the count is exact, not sampled.
    r.set_fetch_counting(true);
    const uint64_t again_before = r.read_fetch_counts().at("screen-trace");
    r.render_frame(0.0);
    r.finish();
    EXPECT_EQ(r.read_fetch_counts().at("screen-trace") - again_before, counted);
    r.set_fetch_counting(false);
}

// Profiling off: the frame runs (same image) but records no timestamps, labels or records.
TEST_F(RooflineTest, ProfilingOffRecordsNoTimings) {
    PassGraph graph(ctx(), 1);
    RooflineSamplePass pass(ctx(), 96, 32, 16, 64, 4, true);
    pass.add_to(graph);
    graph.set_profiling(false);
    run_frame(graph);
    EXPECT_TRUE(graph.frame_records().empty());
    EXPECT_EQ(pass.counter().read(), 256u) << "the pass still ran";
    graph.set_profiling(true);
    run_frame(graph);
    EXPECT_EQ(graph.frame_records().size(), 1u);
}

}  // namespace
}  // namespace cs::test
