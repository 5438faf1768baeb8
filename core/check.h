// Checks that stay on in every build. A failed Vulkan call or broken invariant is a bug or a
// lost device, not bad user input: it aborts naming the call, file and line.
#pragma once

#include <vulkan/vulkan.h>

#include <cstdio>
#include <cstdlib>

namespace cs {

const char* vk_result_name(VkResult result);

[[noreturn]] inline void fail_check(const char* what, const char* detail, const char* file, int line) {
    std::fprintf(stderr, "conescope: internal error: %s%s%s at %s:%d\n", what, detail[0] ? ": " : "", detail, file,
                 line);
    std::fflush(stderr);
    std::abort();
}

}  // namespace cs

#define CS_CHECK(cond, msg)                                       \
    do {                                                          \
        if (!(cond)) ::cs::fail_check(#cond, (msg), __FILE__, __LINE__); \
    } while (0)

#define VK_CHECK(call)                                                                  \
    do {                                                                                \
        VkResult cs_vk_result_ = (call);                                                \
        if (cs_vk_result_ != VK_SUCCESS)                                                \
            ::cs::fail_check(#call, ::cs::vk_result_name(cs_vk_result_), __FILE__, __LINE__); \
    } while (0)
