// Fixture for GPU tests: one Vulkan context per test binary, validation on. Every test fails
// if the validation layer reported an error while it ran.
#pragma once

#include <gtest/gtest.h>

#include <memory>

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

}  // namespace cs::test
