// Fixture for GPU tests: one Vulkan context per test binary, validation on. Every test fails
// if the validation layer reported an error while it ran.
#pragma once

#include <gtest/gtest.h>

#include <memory>

#include "core/frame/renderer.h"
#include "core/params.h"
#include "core/vk/context.h"

namespace cs::test {

class GpuTest : public ::testing::Test {
protected:
    static Context& ctx() {
        static std::unique_ptr<Context> context = [] {
            auto created = Context::create({-1, true});
            if (!created) {
                ADD_FAILURE() << created.error().message;
                std::abort();
            }
            return std::move(created).value();
        }();
        return *context;
    }
    void SetUp() override { errors_before_ = ctx().validation_error_count(); }
    void TearDown() override {
        vkDeviceWaitIdle(ctx().device());
        const auto errors = ctx().validation_errors();
        EXPECT_EQ(errors.size(), errors_before_) << "Vulkan validation errors; last: "
                                                 << (errors.empty() ? "" : errors.back());
    }

private:
    size_t errors_before_ = 0;
};

// A GPU test that renders scenes: a renderer of `scene` (its own parameters, then `sets`,
// name=value each) at w x h after `frames` frames 1/30 s apart, finished. The parameters live
// in the fixture until the next render.
class RendererTest : public GpuTest {
public:
    std::unique_ptr<Renderer> render(const Scene& scene, const std::vector<std::string>& sets, int frames,
                                     uint32_t w = 160, uint32_t h = 90) {
        params_ = std::make_unique<ParamRegistry>();
        Renderer::declare_params(*params_);
        for (const auto& [name, value] : scene.params) EXPECT_TRUE(params_->set(name, value).ok()) << name;
        for (const auto& s : sets) EXPECT_TRUE(params_->set_assignment(s).ok()) << s;
        auto r = std::make_unique<Renderer>(ctx(), scene, *params_, w, h);
        for (int f = 0; f < frames; ++f) r->render_frame(f / 30.0);
        r->finish();
        return r;
    }

protected:
    std::unique_ptr<ParamRegistry> params_;
};

}  // namespace cs::test
