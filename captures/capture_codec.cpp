#include "captures/capture_codec.h"

#include <glm/gtc/packing.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace cs::capture_codec {

using nlohmann::json;

size_t encoding_bytes(const std::string& encoding) {
    if (encoding == "u8") return 1;
    if (encoding == "f16") return 2;
    if (encoding == "f32") return 4;
    return 0;
}

// Linear colour is stored as half floats and display images as bytes: lossless for the
// RGBA16F and RGBA8 images they come from. Depth (one channel) keeps 32-bit floats.
std::string encoding_for(const ImageSnapshot& image) {
    if (image.srgb_encoded) return "u8";
    return image.channels == 1 ? "f32" : "f16";
}

std::vector<uint8_t> encode_values(const std::vector<float>& values, const std::string& encoding) {
    std::vector<uint8_t> out(values.size() * encoding_bytes(encoding));
    for (size_t i = 0; i < values.size(); ++i) {
        if (encoding == "u8") {
            out[i] = uint8_t(std::lround(std::clamp(values[i], 0.0f, 1.0f) * 255.0f));
        } else if (encoding == "f16") {
            const uint16_t h = glm::packHalf1x16(values[i]);
            std::memcpy(&out[2 * i], &h, 2);
        } else {
            std::memcpy(&out[4 * i], &values[i], 4);
        }
    }
    return out;
}

std::vector<float> decode_values(const std::vector<uint8_t>& data, const std::string& encoding) {
    const size_t bytes = encoding_bytes(encoding);
    std::vector<float> out(data.size() / bytes);
    for (size_t i = 0; i < out.size(); ++i) {
        if (encoding == "u8") {
            out[i] = float(data[i]) / 255.0f;
        } else if (encoding == "f16") {
            uint16_t h;
            std::memcpy(&h, &data[2 * i], 2);
            out[i] = glm::unpackHalf1x16(h);
        } else {
            std::memcpy(&out[i], &data[4 * i], 4);
        }
    }
    return out;
}

namespace {

json vec3_json(const glm::vec3& v) { return json::array({v.x, v.y, v.z}); }

glm::vec3 json_vec3(const json& j, const char* key) {
    const json& a = j.at(key);
    if (!a.is_array() || a.size() != 3) throw std::runtime_error(std::string("'") + key + "' must be 3 numbers");
    glm::vec3 v(a.at(0).get<float>(), a.at(1).get<float>(), a.at(2).get<float>());
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
        throw std::runtime_error(std::string("'") + key + "' is not finite");
    return v;
}

}  // namespace

json camera_json(const Camera& c) {
    return {{"eye", vec3_json(c.eye)}, {"target", vec3_json(c.target)}, {"up", vec3_json(c.up)},
            {"fov_y_deg", c.fov_y_deg}, {"near_m", c.near_m}, {"far_m", c.far_m}};
}

Camera json_camera(const json& j) {
    Camera c;
    c.eye = json_vec3(j, "eye");
    c.target = json_vec3(j, "target");
    c.up = json_vec3(j, "up");
    c.fov_y_deg = j.at("fov_y_deg").get<float>();
    c.near_m = j.at("near_m").get<float>();
    c.far_m = j.at("far_m").get<float>();
    if (!(c.fov_y_deg > 0 && c.fov_y_deg < 180)) throw std::runtime_error("'fov_y_deg' must be in (0, 180)");
    if (!(c.near_m > 0 && c.far_m > c.near_m && std::isfinite(c.far_m)))
        throw std::runtime_error("'near_m' and 'far_m' must satisfy 0 < near < far");
    return c;
}

std::map<std::string, std::string> json_string_map(const std::string& text, const char* what) {
    const json j = json::parse(text);
    if (!j.is_object()) throw std::runtime_error(std::string(what) + " must be a JSON object");
    std::map<std::string, std::string> out;
    for (const auto& [k, v] : j.items()) {
        if (!v.is_string()) throw std::runtime_error(std::string(what) + " '" + k + "' must be a string");
        out[k] = v.get<std::string>();
    }
    return out;
}

std::string string_map_json(const std::map<std::string, std::string>& m) {
    json j = json::object();
    for (const auto& [k, v] : m) j[k] = v;
    return j.dump();
}

std::string objects_json(const std::vector<CaptureObject>& objects) {
    json j = json::array();
    for (const auto& o : objects) j.push_back({{"name", o.name}, {"kind", o.kind}, {"values", o.values}});
    return j.dump();
}

std::vector<CaptureObject> json_objects(const std::string& text) {
    const json j = json::parse(text);
    if (!j.is_array()) throw std::runtime_error("objects_json must be an array");
    std::vector<CaptureObject> objects;
    for (const auto& o : j)
        objects.push_back({o.at("name").get<std::string>(), o.at("kind").get<std::string>(), o.at("values").get<std::vector<float>>()});
    return objects;
}

bool is_hex16(const std::string& s) {
    return s.size() == 16 && s.find_first_not_of("0123456789abcdef") == std::string::npos;
}

}  // namespace cs::capture_codec
