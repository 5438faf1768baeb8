// The pass graph orders passes, derives barriers (synchronization validation is on, so a
// missing or wrong barrier is a validation error), times every pass and skips disabled ones.
#include <cstring>

#include "core/graph/pass_graph.h"
#include "core/snapshot.h"
#include "core/vk/pipeline.h"
#include "gpu/gpu_test.h"

namespace cs::test {
namespace {

const char* kFillShader = R"(#version 460
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0, rgba16f) uniform writeonly image2D out_image;
layout(push_constant) uniform P { float value; uint work; } p;
void main() {
    float v = p.value;
    // Busy work that does not change the result, so passes can be made longer.
    float acc = 0.0;
    for (uint i = 0; i < p.work; ++i) acc += sin(float(i) * v) * 1e-30;
    imageStore(out_image, ivec2(gl_GlobalInvocationID.xy), vec4(v + acc));
}
)";

const char* kScaleShader = R"(#version 460
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform sampler2D in_image;
layout(set = 0, binding = 1, rgba16f) uniform writeonly image2D out_image;
void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    imageStore(out_image, p, texelFetch(in_image, p, 0) * 2.0 + 1.0);
}
)";

struct FillPush {
    float value;
    uint32_t work;
};

class PassGraphTest : public GpuTest {
protected:
    static constexpr uint32_t kSize = 32;
    Image make_image(const std::string& name) {
        ImageDesc d;
        d.width = d.height = kSize;
        d.usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_SAMPLED_BIT;
        return Image(ctx(), name, d);
    }
    ComputePipeline pipeline(const char* source, const char* name, std::vector<VkDescriptorType> bindings,
                             uint32_t push = 0) {
        auto code = compile_glsl_source(source, std::string(name) + ".comp");
        EXPECT_TRUE(code.ok()) << (code.ok() ? "" : code.error().message);
        return create_compute_pipeline(ctx(), name, *code, bindings, push);
    }
};

TEST(PassNames, KebabCase) {
    EXPECT_TRUE(is_kebab_case("gbuffer"));
    EXPECT_TRUE(is_kebab_case("preview-direct"));
    EXPECT_TRUE(is_kebab_case("cascade-update-l0"));
    EXPECT_FALSE(is_kebab_case("Preview-direct"));
    EXPECT_FALSE(is_kebab_case("preview_direct"));
    EXPECT_FALSE(is_kebab_case("-a"));
    EXPECT_FALSE(is_kebab_case("a--b"));
    EXPECT_FALSE(is_kebab_case(""));
}

TEST_F(PassGraphTest, ChainedPassesSeeEachOthersWritesAndAreTimed) {
    Image a = make_image("test-a"), b = make_image("test-b"), c = make_image("test-c");
    ComputePipeline fill = pipeline(kFillShader, "fill", {VK_DESCRIPTOR_TYPE_STORAGE_IMAGE}, sizeof(FillPush));
    const auto sampled = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
    ComputePipeline scale = pipeline(kScaleShader, "scale", {sampled, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE});
    auto sampler = create_sampler(ctx(), VK_FILTER_NEAREST, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE);

    PassGraph graph(ctx());
    float fill_value = 0.0f;
    bool extra_enabled = false;
    graph.add_pass({"fill-a", BudgetGroup::CascadeUpdate, "", PassKind::Compute, {{&a, ImageAccess::StorageWrite}}, {},
                    [&](PassContext& pc) {
                        vkCmdBindPipeline(pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, fill.pipeline);
                        DescriptorPush().storage_image(a).push(ctx(), pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE,
                                                               fill.layout.layout);
                        FillPush push{fill_value, 2000};
                        vkCmdPushConstants(pc.cmd, fill.layout.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
                        vkCmdDispatch(pc.cmd, kSize / 8, kSize / 8, 1);
                    },
                    {}});
    auto add_scale = [&](const char* name, Image& in, Image& out, BudgetGroup group) {
        graph.add_pass({name, group, "", PassKind::Compute,
                        {{&in, ImageAccess::Sampled}, {&out, ImageAccess::StorageWrite}}, {},
                        [&](PassContext& pc) {
                            vkCmdBindPipeline(pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, scale.pipeline);
                            DescriptorPush().sampled_image(in, sampler).storage_image(out).push(
                                ctx(), pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, scale.layout.layout);
                            vkCmdDispatch(pc.cmd, kSize / 8, kSize / 8, 1);
                        },
                        {}});
    };
    add_scale("scale-a-to-b", a, b, BudgetGroup::ScreenTrace);
    add_scale("scale-b-to-c", b, c, BudgetGroup::UpscaleCombine);
    graph.add_pass({"disabled-pass", BudgetGroup::Other, "", PassKind::Compute, {{&c, ImageAccess::StorageWrite}}, {},
                    [&](PassContext&) { ADD_FAILURE() << "a disabled pass was recorded"; }, [&] { return extra_enabled; }});

    // A busy pass at the end that nothing reads: its work must still be inside its timestamps.
    Image d = make_image("test-d");
    graph.add_pass({"fill-d-last", BudgetGroup::Other, "", PassKind::Compute, {{&d, ImageAccess::StorageWrite}}, {},
                    [&](PassContext& pc) {
                        vkCmdBindPipeline(pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, fill.pipeline);
                        DescriptorPush().storage_image(d).push(ctx(), pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE,
                                                               fill.layout.layout);
                        FillPush push{1.0f, 2000};
                        vkCmdPushConstants(pc.cmd, fill.layout.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
                        vkCmdDispatch(pc.cmd, kSize / 8, kSize / 8, 1);
                    },
                    {}});

    const int frames = 5;
    for (int f = 0; f < frames; ++f) {
        graph.begin_frame();
        fill_value = float(f + 1);
        graph.execute();
    }
    graph.wait_idle();

    // Last frame filled 5: c = (5 * 2 + 1) * 2 + 1 = 23, exactly representable in half floats.
    ImageSnapshot snap = snapshot_image(c);
    for (uint32_t y = 0; y < kSize; y += 7)
        for (uint32_t x = 0; x < kSize; x += 5) ASSERT_EQ(snap.at(x, y, 0), 23.0f) << x << "," << y;

    // Every enabled pass is timed in every frame, the last one too (no later pass waits on it),
    // and its events come in pass order without overlapping on the GPU or CPU clock. How long
    // a pass takes is not asserted: on lavapipe that depends on the build (a sanitizer build
    // runs the busy pass barely slower than a scale pass) and on what else runs on the 2 cores.
    const std::vector<uint32_t> enabled = {0, 1, 2, 4};
    ASSERT_EQ(graph.frame_records().size(), size_t(frames));
    for (uint32_t i : enabled) {
        EXPECT_EQ(graph.gpu_ms(i).size(), size_t(frames)) << graph.passes()[i].name;
        EXPECT_EQ(graph.cpu_ms(i).size(), size_t(frames)) << graph.passes()[i].name;
        EXPECT_GE(graph.gpu_ms(i).stats().min, 0.0) << graph.passes()[i].name;
        EXPECT_GE(graph.cpu_ms(i).stats().min, 0.0) << graph.passes()[i].name;
    }
    EXPECT_EQ(graph.gpu_ms(3).size(), 0u) << "disabled pass was timed";
    for (size_t r = 0; r < graph.frame_records().size(); ++r) {
        const FrameRecord& record = graph.frame_records()[r];
        EXPECT_EQ(record.frame, r);
        ASSERT_EQ(record.events.size(), enabled.size());
        for (size_t e = 0; e < record.events.size(); ++e) {
            const PassEvent& ev = record.events[e];
            EXPECT_EQ(ev.pass, enabled[e]) << "frame " << r << " event " << e;
            EXPECT_LE(ev.gpu_begin_ns, ev.gpu_end_ns);
            EXPECT_LE(ev.cpu_begin_ns, ev.cpu_end_ns);
            if (e > 0) {
                EXPECT_LE(record.events[e - 1].gpu_end_ns, ev.gpu_begin_ns + 1.0);
                EXPECT_LE(record.events[e - 1].cpu_end_ns, ev.cpu_begin_ns);
            }
        }
        // Frames are recorded one after another (on the GPU they may overlap).
        if (r > 0) {
            EXPECT_LE(graph.frame_records()[r - 1].events.back().cpu_end_ns, record.events.front().cpu_begin_ns);
        }
    }
}

}  // namespace
}  // namespace cs::test
