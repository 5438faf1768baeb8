#include "workbench/camera_path.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <sstream>

namespace cs {

namespace {

constexpr double kOrbitSecondsPerTurn = 12.0;
constexpr float kWalkSpeedMps = 1.4f;

Result<std::vector<Camera>> cameras_from_file(const std::string& path, const Camera& base, int frames) {
    const std::string where = "--camera-path " + path;
    std::ifstream in(path);
    if (!in) return make_error(where + ": cannot open the file (expected orbit, walk, static or a JSON file)");
    std::stringstream text;
    text << in.rdbuf();
    const nlohmann::json j = nlohmann::json::parse(text.str(), nullptr, false);
    if (j.is_discarded()) return make_error(where + ": not valid JSON");
    if (!j.is_object() || !j.contains("frames") || !j["frames"].is_array())
        return make_error(where + ": expected an object with a \"frames\" array");
    const auto& list = j["frames"];
    if (list.size() < size_t(frames))
        return make_error(where + ": has " + std::to_string(list.size()) + " frames, the recording needs " +
                          std::to_string(frames));
    std::vector<Camera> cameras;
    for (int f = 0; f < frames; ++f) {
        const auto& e = list[size_t(f)];
        const std::string at = where + ": frames[" + std::to_string(f) + "]";
        Camera c = base;
        auto vec3 = [&](const char* key, glm::vec3& out) -> Status {
            if (!e.is_object() || !e.contains(key)) return make_error(at + ": missing \"" + key + "\"");
            const auto& a = e[key];
            if (!a.is_array() || a.size() != 3 || !a[0].is_number() || !a[1].is_number() || !a[2].is_number())
                return make_error(at + ": \"" + key + "\" must be an array of 3 numbers");
            out = glm::vec3(a[0].get<float>(), a[1].get<float>(), a[2].get<float>());
            if (!std::isfinite(out.x) || !std::isfinite(out.y) || !std::isfinite(out.z))
                return make_error(at + ": \"" + key + "\" is not finite");
            return ok_status();
        };
        if (auto s = vec3("eye", c.eye); !s) return s.error();
        if (auto s = vec3("target", c.target); !s) return s.error();
        if (e.contains("fov_y_deg")) {
            if (!e["fov_y_deg"].is_number() || !(e["fov_y_deg"].get<double>() > 0 && e["fov_y_deg"].get<double>() < 180))
                return make_error(at + ": \"fov_y_deg\" must be a number of degrees between 0 and 180");
            c.fov_y_deg = e["fov_y_deg"].get<float>();
        }
        if (glm::length(c.eye - c.target) < 1e-6f) return make_error(at + ": eye and target are the same point");
        cameras.push_back(c);
    }
    return cameras;
}

}  // namespace

Result<std::vector<Camera>> camera_path(const std::string& spec, const Camera& base, int frames, double frame_seconds) {
    std::vector<Camera> cameras;
    if (spec == "static") {
        cameras.assign(size_t(frames), base);
        return cameras;
    }
    if (spec == "orbit") {
        const glm::vec3 offset = base.eye - base.target;
        const float radius = std::hypot(offset.x, offset.z);
        if (radius < 1e-4f) return make_error("--camera-path orbit: the camera looks straight down or up; nothing to orbit");
        const double start = std::atan2(offset.z, offset.x);
        for (int f = 0; f < frames; ++f) {
            const double angle = start + 2.0 * M_PI * (f * frame_seconds) / kOrbitSecondsPerTurn;
            Camera c = base;
            c.eye = base.target + glm::vec3(radius * float(std::cos(angle)), offset.y, radius * float(std::sin(angle)));
            cameras.push_back(c);
        }
        return cameras;
    }
    if (spec == "walk") {
        glm::vec3 forward = base.target - base.eye;
        forward.y = 0;
        if (glm::length(forward) < 1e-4f) return make_error("--camera-path walk: the camera looks straight down or up; no direction to walk");
        forward = glm::normalize(forward);
        for (int f = 0; f < frames; ++f) {
            Camera c = base;
            const glm::vec3 step = forward * (kWalkSpeedMps * float(f * frame_seconds));
            c.eye += step;
            c.target += step;
            cameras.push_back(c);
        }
        return cameras;
    }
    return cameras_from_file(spec, base, frames);
}

}  // namespace cs
