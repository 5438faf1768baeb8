// The scene a capture embeds: every field of cs::Scene in a little-endian binary blob, so a
// capture replays the exact scene it recorded even after the scene file changed or moved, and
// built-in scenes that change between versions are caught by the content hash.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/result.h"
#include "core/scene/scene.h"

namespace cs {

// Layouts of the blob (FORMAT.md): 1 without the materials' specular terms, 2 with them
// (roughness, metalness, specular after each material's emission), 3 with P23's translucency
// after them, 4 with the particle emitters (P22) appended at the end.
inline constexpr uint32_t kSceneBlobVersion = 4;        // what encode_scene writes by default
inline constexpr uint32_t kOldestSceneBlobVersion = 1;  // the oldest decode_scene reads

// `version` kOldestSceneBlobVersion..kSceneBlobVersion; layout 1 leaves out the specular terms,
// layout 2 the translucency, layout 3 the emitters (what a capture recorded before them hashed:
// see CaptureReader::scene).
std::vector<uint8_t> encode_scene(const Scene& scene, uint32_t version = kSceneBlobVersion);
// Decodes any layout and validates (validate_scene); a layout-1 blob's materials get the
// default specular terms (roughness 1, metalness 0, specular 0: Lambertian, as recorded), a
// layout-1 or 2 blob's translucency 0 (opaque, as recorded), a layout-1 to 3 blob no emitters.
// `label` names the blob's origin in errors.
Result<Scene> decode_scene(const std::vector<uint8_t>& blob, const std::string& label);

// FNV-1a 64 as 16 hex digits: a content hash for change detection (not cryptographic).
std::string fnv1a_hex(const void* data, size_t size);
inline std::string fnv1a_hex(const std::vector<uint8_t>& bytes) { return fnv1a_hex(bytes.data(), bytes.size()); }

}  // namespace cs
