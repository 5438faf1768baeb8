// The shared structs of shaders/shared/gpu_types.h have the same layout in GLSL as in C++:
// a shader writes a value that encodes each field through the GLSL layout and C++ reads each
// field back through its own struct.
#include <cstring>

#include "core/vk/pipeline.h"
#include "gpu/gpu_test.h"
#include "shaders/shared/gpu_types.h"

namespace cs::test {
namespace {

struct Probe {
    gpu::FrameConstants frame;
    gpu::GpuMaterial material;
    gpu::GpuPointLight light;
    gpu::DrawConstants draw;
};

void expect_mat(const glm::mat4& m, float base, const char* what) {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) EXPECT_EQ(m[c][r], base + float(c * 4 + r)) << what << "[" << c << "][" << r << "]";
}

void expect_vec(const glm::vec4& v, float base, const char* what) {
    for (int i = 0; i < 4; ++i) EXPECT_EQ(v[i], base + float(i)) << what << "[" << i << "]";
}

class StructLayoutTest : public GpuTest {};

TEST_F(StructLayoutTest, GlslAndCppAgreeOnEveryField) {
    auto code = load_spirv("layout_probe.comp");
    ASSERT_TRUE(code.ok()) << code.error().message;
    ComputePipeline pipeline = create_compute_pipeline(ctx(), "layout-probe", *code, std::vector<VkDescriptorType>{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER});
    Buffer out(ctx(), "layout-probe-out", sizeof(Probe), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryKind::Readback);
    std::memset(out.mapped(), 0, sizeof(Probe));
    ctx().submit_and_wait([&](VkCommandBuffer cmd) {
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.pipeline);
        DescriptorPush().storage(out).push(ctx(), cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.layout.layout);
        vkCmdDispatch(cmd, 1, 1, 1);
    });
    Probe p;
    auto bytes = out.read_back();
    std::memcpy(&p, bytes.data(), sizeof p);
    expect_mat(p.frame.view, 100, "view");
    expect_mat(p.frame.proj, 200, "proj");
    expect_mat(p.frame.view_proj, 300, "view_proj");
    expect_mat(p.frame.inv_view_proj, 400, "inv_view_proj");
    expect_vec(p.frame.camera_position, 500, "camera_position");
    expect_vec(p.frame.sun_direction, 510, "sun_direction");
    expect_vec(p.frame.sun_irradiance, 520, "sun_irradiance");
    expect_vec(p.frame.sky_radiance, 530, "sky_radiance");
    EXPECT_EQ(p.frame.frame_info, glm::uvec4(540, 541, 542, 543));
    expect_vec(p.frame.tonemap, 550, "tonemap");
    expect_vec(p.material.albedo, 600, "material.albedo");
    expect_vec(p.material.emission, 610, "material.emission");
    expect_vec(p.material.specular, 620, "material.specular");
    expect_vec(p.light.position_radius, 700, "light.position_radius");
    expect_vec(p.light.intensity, 710, "light.intensity");
    expect_mat(p.draw.model, 800, "draw.model");
}

}  // namespace
}  // namespace cs::test
