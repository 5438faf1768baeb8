// How a capture's values are stored, shared by its writer and reader (captures/FORMAT.md):
// pixel and texel encodings, and the JSON of cameras and name -> value maps. Internal to
// captures/: the public API is capture_file.h.
//
// The decoders throw std::runtime_error (or nlohmann's exceptions) on malformed text; the
// reader turns them into "damaged capture" errors naming the table and row.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "captures/capture_file.h"
#include "core/scene/scene.h"
#include "core/snapshot.h"

namespace cs::capture_codec {

// capture.format of every capture.
inline constexpr const char* kFormatName = "conescope-capture";

// Bytes per value of an encoding ("u8", "f16", "f32"); 0 for an unknown one.
size_t encoding_bytes(const std::string& encoding);
// The encoding an image is stored with.
std::string encoding_for(const ImageSnapshot& image);
std::vector<uint8_t> encode_values(const std::vector<float>& values, const std::string& encoding);
// `encoding` must be known (encoding_bytes() != 0).
std::vector<float> decode_values(const std::vector<uint8_t>& data, const std::string& encoding);

nlohmann::json camera_json(const Camera& camera);
// Checks what a replay relies on: finite vectors, 0 < fov < 180, 0 < near < far.
Camera json_camera(const nlohmann::json& j);

// A JSON object of strings (params_json, param_changes_json); `what` names the column in errors.
std::map<std::string, std::string> json_string_map(const std::string& text, const char* what);
std::string string_map_json(const std::map<std::string, std::string>& map);

// A frame's capsules and moving objects (objects_json): [{"name", "kind", "values"}...].
std::string objects_json(const std::vector<CaptureObject>& objects);
std::vector<CaptureObject> json_objects(const std::string& text);

// fnv1a_hex's form: 16 lowercase hex digits.
bool is_hex16(const std::string& s);

}  // namespace cs::capture_codec
