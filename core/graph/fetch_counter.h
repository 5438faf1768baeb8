// The counter a counting pipeline adds its texture fetches to (shaders/shared/fetch_count.glsl):
// two 32-bit words, low and carried high, of a device buffer that a pass binds as a storage
// buffer (read-write) in its binding table. The count is never reset: read() before and after
// the frames to count and take the difference.
#pragma once

#include <cstdint>
#include <string>

#include "core/vk/context.h"
#include "core/vk/resources.h"

namespace cs {

class FetchCounter {
public:
    FetchCounter() = default;
    FetchCounter(Context& ctx, const std::string& name);  // starts at 0
    Buffer& buffer() { return buffer_; }
    // Fetches counted since the counter was made. Waits for the queue to be idle.
    uint64_t read();

private:
    Buffer buffer_;
};

}  // namespace cs
