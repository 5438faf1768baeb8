// libFuzzer target for the capture reader: any bytes, read as a capture file, must give a
// capture or an error, never a crash, a hang or a sanitizer report. It opens the bytes as an
// in-memory database (the same checks as a file, without the file system) and then reads
// everything a replay or the UI would: the embedded scene, every stored image and volume.
// The same bytes also go to the embedded-scene decoder directly.
#include <cstddef>
#include <cstdint>

#include "captures/capture_file.h"
#include "captures/scene_codec.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    // The scene codec on its own too: inside a capture the blob's hash keeps mutations out.
    (void)cs::decode_scene(std::vector<uint8_t>(data, data + size), "fuzz-scene");
    auto reader = cs::CaptureReader::from_bytes(data, size, "fuzz-input");
    if (!reader) return 0;
    const cs::CaptureReader& capture = **reader;
    (void)capture.scene();
    for (uint32_t f = 0; f < capture.frame_count(); ++f) {
        if (auto names = capture.image_names(f))
            for (const auto& name : *names) (void)capture.image(f, name);
        if (auto names = capture.volume_names(f))
            for (const auto& name : *names) (void)capture.volume(f, name);
    }
    return 0;
}
