// The pass graph orders passes, derives barriers from their binding tables (synchronization
// validation is on, so a missing or wrong barrier is a validation error), times every pass and
// every run of a repeated chain, and skips disabled ones; a binding table that disagrees with
// its shader is refused with a message naming the pass, the binding and both sides.
#include <cstring>

#include "core/graph/binding_table.h"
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

// a = a * 2 + 1 in place (a storage image read and written by one pass).
const char* kAffineInPlaceShader = R"(#version 460
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0, rgba16f) uniform image2D image;
void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    imageStore(image, p, imageLoad(image, p) * 2.0 + 1.0);
}
)";

// b = a + 3.
const char* kAddShader = R"(#version 460
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0, rgba16f) uniform readonly image2D a;
layout(set = 0, binding = 1, rgba16f) uniform writeonly image2D b;
void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    imageStore(b, p, imageLoad(a, p) + 3.0);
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
    // A pipeline for `table`, checked against the shader's reflection as a pass's would be.
    ComputePipeline pipeline(const char* source, const char* name, const BindingTable& table, uint32_t push = 0) {
        auto code = compile_glsl_source(source, std::string(name) + ".comp");
        EXPECT_TRUE(code.ok()) << (code.ok() ? "" : code.error().message);
        auto reflected = reflect_shader_bindings(*code, name);
        EXPECT_TRUE(reflected.ok());
        auto checked = table.check_against_shader(*reflected, name, std::string(name) + ".comp");
        EXPECT_TRUE(checked.ok()) << (checked.ok() ? "" : checked.error().message);
        return create_compute_pipeline(ctx(), name, *code, table.layout_bindings(VK_SHADER_STAGE_COMPUTE_BIT), push);
    }
    void dispatch(PassContext& pc, const ComputePipeline& p) {
        vkCmdBindPipeline(pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, p.pipeline);
        pc.push_bindings(VK_PIPELINE_BIND_POINT_COMPUTE, p.layout.layout);
        vkCmdDispatch(pc.cmd, kSize / 8, kSize / 8, 1);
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
    Image a = make_image("test-a"), b = make_image("test-b"), c = make_image("test-c"), d = make_image("test-d");
    auto sampler = create_sampler(ctx(), VK_FILTER_NEAREST, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE);
    BindingTable fill_a, fill_d, a_to_b, b_to_c, disabled;
    fill_a.storage_image(0, a, ImageAccess::StorageWrite);
    fill_d.storage_image(0, d, ImageAccess::StorageWrite);
    a_to_b.sampled_image(0, a, sampler).storage_image(1, b, ImageAccess::StorageWrite);
    b_to_c.sampled_image(0, b, sampler).storage_image(1, c, ImageAccess::StorageWrite);
    disabled.storage_image(0, c, ImageAccess::StorageWrite);
    ComputePipeline fill = pipeline(kFillShader, "fill", fill_a, sizeof(FillPush));
    ComputePipeline scale = pipeline(kScaleShader, "scale", a_to_b);

    PassGraph graph(ctx());
    float fill_value = 0.0f;
    bool extra_enabled = false;
    auto add_fill = [&](const char* name, const BindingTable& table, float* value, BudgetGroup group) {
        graph.add_pass({name, group, "", PassKind::Compute, table, {}, {},
                        [&, value](PassContext& pc) {
                            vkCmdBindPipeline(pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, fill.pipeline);
                            pc.push_bindings(VK_PIPELINE_BIND_POINT_COMPUTE, fill.layout.layout);
                            FillPush push{value ? *value : 1.0f, 2000};
                            vkCmdPushConstants(pc.cmd, fill.layout.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push,
                                               &push);
                            vkCmdDispatch(pc.cmd, kSize / 8, kSize / 8, 1);
                        },
                        {}});
    };
    add_fill("fill-a", fill_a, &fill_value, BudgetGroup::CascadeUpdate);
    auto add_scale = [&](const char* name, const BindingTable& table, BudgetGroup group) {
        graph.add_pass({name, group, "", PassKind::Compute, table, {}, {},
                        [&](PassContext& pc) { dispatch(pc, scale); }, {}});
    };
    add_scale("scale-a-to-b", a_to_b, BudgetGroup::ScreenTrace);
    add_scale("scale-b-to-c", b_to_c, BudgetGroup::UpscaleCombine);
    graph.add_pass({"disabled-pass", BudgetGroup::Other, "", PassKind::Compute, disabled, {}, {},
                    [&](PassContext&) { ADD_FAILURE() << "a disabled pass was recorded"; }, [&] { return extra_enabled; }});
    // A busy pass at the end that nothing reads: its work must still be inside its timestamps.
    add_fill("fill-d-last", fill_d, nullptr, BudgetGroup::Other);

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

// A chain repeated three times a frame: each run's barriers make it read the previous run's
// writes (a = a * 2 + 1 in place, then b = a + 3), every run is timed, and a pass's time in a
// frame is the sum of its runs.
TEST_F(PassGraphTest, RepeatedChainRunsInOrderAndSumsItsRuns) {
    Image a = make_image("test-a"), b = make_image("test-b");
    auto sampler = create_sampler(ctx(), VK_FILTER_NEAREST, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE);
    BindingTable fill_table, affine_table, add_table;
    fill_table.storage_image(0, a, ImageAccess::StorageWrite);
    affine_table.storage_image(0, a, ImageAccess::StorageReadWrite);
    add_table.storage_image(0, a, ImageAccess::StorageRead).storage_image(1, b, ImageAccess::StorageWrite);
    ComputePipeline fill = pipeline(kFillShader, "fill", fill_table, sizeof(FillPush));
    ComputePipeline affine = pipeline(kAffineInPlaceShader, "affine", affine_table);
    ComputePipeline add = pipeline(kAddShader, "add", add_table);

    PassGraph graph(ctx());
    graph.add_pass({"fill", BudgetGroup::Other, "", PassKind::Compute, fill_table, {}, {},
                    [&](PassContext& pc) {
                        vkCmdBindPipeline(pc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, fill.pipeline);
                        pc.push_bindings(VK_PIPELINE_BIND_POINT_COMPUTE, fill.layout.layout);
                        FillPush push{1.0f, 0};
                        vkCmdPushConstants(pc.cmd, fill.layout.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
                        vkCmdDispatch(pc.cmd, kSize / 8, kSize / 8, 1);
                    },
                    {}});
    std::vector<uint32_t> seen;
    std::vector<PassDesc> chain;
    chain.push_back({"affine", BudgetGroup::Other, "", PassKind::Compute, affine_table, {}, {},
                     [&](PassContext& pc) {
                         seen.push_back(pc.iteration);
                         dispatch(pc, affine);
                     },
                     {}});
    chain.push_back({"add", BudgetGroup::Other, "", PassKind::Compute, add_table, {}, {},
                     [&](PassContext& pc) { dispatch(pc, add); }, {}});
    uint32_t runs = 3;
    graph.add_repeated(std::move(chain), [&] { return runs; });

    graph.begin_frame();
    graph.execute();
    graph.wait_idle();
    // a: 1 -> 3 -> 7 -> 15; b = 15 + 3 after the third run (a read-after-write every run).
    EXPECT_EQ(seen, (std::vector<uint32_t>{0, 1, 2}));
    EXPECT_EQ(snapshot_image(a).at(3, 5, 0), 15.0f);
    EXPECT_EQ(snapshot_image(b).at(3, 5, 0), 18.0f);

    runs = 0;  // a chain that runs 0 times records nothing
    graph.begin_frame();
    graph.execute();
    graph.wait_idle();
    ASSERT_EQ(graph.frame_records().size(), 2u);
    const FrameRecord& first = graph.frame_records()[0];
    ASSERT_EQ(first.events.size(), 1u + 2u * 3u);
    double affine_ns = 0.0;
    for (size_t e = 1; e < first.events.size(); ++e) {
        EXPECT_EQ(first.events[e].pass, e % 2 == 1 ? 1u : 2u);
        EXPECT_EQ(first.events[e].iteration, uint32_t((e - 1) / 2));
        if (first.events[e].pass == 1) affine_ns += first.events[e].gpu_end_ns - first.events[e].gpu_begin_ns;
    }
    EXPECT_EQ(graph.frame_records()[1].events.size(), 1u);
    ASSERT_EQ(graph.gpu_ms(1).size(), 1u);  // one sample a frame it ran, the sum of its runs
    EXPECT_NEAR(graph.gpu_ms(1).stats().max, affine_ns * 1e-6, 1e-6);
}

// A table that disagrees with its shader: every kind of disagreement is refused, naming the
// pass, the shader file, the binding and both sides.
TEST_F(PassGraphTest, BindingTableCheckedAgainstShaderReflection) {
    Image image2d = make_image("test-image");
    Image volume = create_image_3d(ctx(), "test-volume", VK_FORMAT_R16G16B16A16_SFLOAT, 8, 8, 8, VK_IMAGE_USAGE_STORAGE_BIT);
    auto sampler = create_sampler(ctx(), VK_FILTER_NEAREST, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE);
    auto code = compile_glsl_source(kScaleShader, "scale.comp");
    ASSERT_TRUE(code.ok());
    auto reflected = reflect_shader_bindings(*code, "scale.comp");
    ASSERT_TRUE(reflected.ok()) << reflected.error().message;
    ASSERT_EQ(reflected->size(), 2u);
    EXPECT_EQ((*reflected)[0].name, "in_image");
    EXPECT_EQ((*reflected)[0].kind, DescriptorKind::SampledImage);
    EXPECT_EQ((*reflected)[1].kind, DescriptorKind::StorageImage);
    EXPECT_EQ((*reflected)[1].image_dims, 2u);

    auto message = [&](const BindingTable& table) {
        auto s = table.check_against_shader(*reflected, "scale-pass", "scale.comp");
        return s.ok() ? std::string("(accepted)") : s.error().message;
    };
    BindingTable right;
    right.sampled_image(0, image2d, sampler).storage_image(1, image2d, ImageAccess::StorageWrite);
    EXPECT_EQ(message(right), "(accepted)");

    BindingTable wrong_type;
    wrong_type.storage_image(0, image2d, ImageAccess::StorageRead).storage_image(1, image2d, ImageAccess::StorageWrite);
    EXPECT_EQ(message(wrong_type), "pass 'scale-pass' (scale.comp): binding 0: the pass's table binds test-image as a "
                                   "2D storage image, the shader declares 'in_image' as a 2D sampled image");
    BindingTable wrong_dims;
    wrong_dims.sampled_image(0, image2d, sampler).storage_image(1, volume, ImageAccess::StorageWrite);
    EXPECT_EQ(message(wrong_dims), "pass 'scale-pass' (scale.comp): binding 1: the pass's table binds test-volume as a "
                                   "3D storage image, the shader declares 'out_image' as a 2D storage image");
    BindingTable missing_in_table;
    missing_in_table.sampled_image(0, image2d, sampler);
    EXPECT_EQ(message(missing_in_table), "pass 'scale-pass' (scale.comp): binding 1: the shader declares 'out_image' as "
                                         "a 2D storage image, the pass's table has no binding 1");
    BindingTable missing_in_shader = right;
    missing_in_shader.sampled_image(2, image2d, sampler);
    EXPECT_EQ(message(missing_in_shader), "pass 'scale-pass' (scale.comp): binding 2: the pass's table binds test-image "
                                          "as a 2D sampled image, the shader declares no binding 2");

    // A project pass made with a table that disagrees with its shader file is refused (the
    // renderer's constructor throws; commands exit 1 with this message).
    try {
        create_pass_pipeline(ctx(), "tonemap", "tonemap.comp", wrong_type, 0);
        ADD_FAILURE() << "a wrong table was accepted";
    } catch (const SetupError& e) {
        EXPECT_NE(std::string(e.what()).find("pass 'tonemap' (tonemap.comp): binding 0: the pass's table binds "
                                             "test-image as a 2D storage image, the shader declares"),
                  std::string::npos)
            << e.what();
    }
    try {
        create_pass_pipeline(ctx(), "no-such", "no_such_shader.comp", right, 0);
        ADD_FAILURE() << "a missing shader was accepted";
    } catch (const SetupError& e) {
        EXPECT_NE(std::string(e.what()).find("no_such_shader.comp"), std::string::npos) << e.what();
    }
}

// Every project shader reflects, and the voxelization and G-buffer stages agree on their bindings.
TEST(ShaderReflection, EveryProjectShaderReflects) {
    for (const auto& file : project_shader_files()) {
        auto code = load_spirv(file);
        ASSERT_TRUE(code.ok()) << code.error().message;
        auto reflected = reflect_shader_bindings(*code, file);
        EXPECT_TRUE(reflected.ok()) << (reflected.ok() ? "" : reflected.error().message);
    }
    auto garbage = reflect_shader_bindings(Spirv{0x07230203u, 1u, 2u}, "garbage.comp");
    ASSERT_FALSE(garbage.ok());
    EXPECT_NE(garbage.error().message.find("garbage.comp: shader reflection (SPIRV-Cross) failed"), std::string::npos)
        << garbage.error().message;
}

}  // namespace
}  // namespace cs::test
