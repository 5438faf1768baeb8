#include "core/graph/fetch_counter.h"

#include <cstring>

namespace cs {

FetchCounter::FetchCounter(Context& ctx, const std::string& name)
    : buffer_(ctx, name, 2 * sizeof(uint32_t),
              VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
              MemoryKind::DeviceLocal) {
    const uint32_t zero[2] = {0, 0};
    buffer_.upload(zero, sizeof zero);
}

uint64_t FetchCounter::read() {
    const std::vector<std::byte> bytes = buffer_.read_back();
    uint32_t words[2];
    std::memcpy(words, bytes.data(), sizeof words);
    return uint64_t(words[0]) | (uint64_t(words[1]) << 32);
}

}  // namespace cs
