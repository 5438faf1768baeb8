// Scene model: paths, bounds, validation and the defaults shared by the mesh-file loaders.
#include "core/scene/scene.h"
#include "core/scene/particles.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace cs {

namespace {

// Position and horizontal travel direction at arc length s along a polyline.
struct PathSample {
    glm::dvec3 position{0.0};
    glm::dvec3 direction{0.0};  // unit segment direction (zero on a zero-length path)
};

// `points` is the polyline to walk (for a loop the first point is repeated at the end);
// s is in [0, total length].
PathSample sample_polyline(const std::vector<glm::dvec3>& points, double s) {
    PathSample out;
    out.position = points.front();
    for (size_t i = 0; i + 1 < points.size(); ++i) {
        const glm::dvec3 d = points[i + 1] - points[i];
        const double len = glm::length(d);
        if (len <= 0.0) continue;
        out.direction = d / len;
        if (s <= len || i + 2 == points.size()) {
            const double f = std::clamp(s / len, 0.0, 1.0);
            out.position = points[i] + d * f;
            return out;
        }
        s -= len;
    }
    // Only zero-length segments after the last real one, or none at all.
    out.position = points.back();
    return out;
}

std::string vec_text(const glm::vec3& v) {
    std::ostringstream os;
    os << "(" << v.x << ", " << v.y << ", " << v.z << ")";
    return os.str();
}

bool finite(const glm::vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

bool non_negative(const glm::vec3& v) { return v.x >= 0.0f && v.y >= 0.0f && v.z >= 0.0f; }

// Called on finite positions only.
Status check_bound(const glm::vec3& p, const std::string& what) {
    if (glm::any(glm::greaterThan(glm::abs(p), glm::vec3(kMaxSceneCoordinate)))) {
        return make_error(what + " " + vec_text(p) + " is beyond the scene bound (each coordinate must be within "
                          "[-1e6, 1e6] m)");
    }
    return ok_status();
}

Status check_path(const Path& path, const std::string& where) {
    for (size_t i = 0; i < path.waypoints.size(); ++i) {
        if (!finite(path.waypoints[i])) {
            return make_error(where + ": path waypoint " + std::to_string(i) + " is not finite");
        }
    }
    if (path.waypoints.size() >= 2 && !(std::isfinite(path.speed_mps) && path.speed_mps > 0.0f)) {
        return make_error(where + ": path speed must be > 0, got " + std::to_string(path.speed_mps));
    }
    if (!std::isfinite(path.bob_height) || !std::isfinite(path.bob_period_s)) {
        return make_error(where + ": path bob height/period is not finite");
    }
    if (path.bob_height != 0.0f && !(path.bob_period_s > 0.0f)) {
        return make_error(where + ": path bobs (bob_height " + std::to_string(path.bob_height) +
                          ") but bob_period_s is not > 0");
    }
    return ok_status();
}

}  // namespace

glm::mat4 Path::transform_at(double t_seconds) const {
    if (waypoints.empty()) return glm::mat4(1.0f);

    std::vector<glm::dvec3> points(waypoints.begin(), waypoints.end());
    if (loop && points.size() > 1) points.push_back(points.front());
    double total = 0.0;
    for (size_t i = 0; i + 1 < points.size(); ++i) total += glm::length(points[i + 1] - points[i]);

    PathSample sample;
    sample.position = points.front();
    if (total > 0.0 && std::isfinite(t_seconds)) {
        const double travelled = static_cast<double>(speed_mps) * t_seconds;
        if (loop) {
            double s = std::fmod(travelled, total);
            if (s < 0.0) s += total;
            sample = sample_polyline(points, s);
        } else {
            // Ping-pong: forwards over [0, total), backwards over [total, 2 total).
            double s = std::fmod(travelled, 2.0 * total);
            if (s < 0.0) s += 2.0 * total;
            if (s <= total) {
                sample = sample_polyline(points, s);
            } else {
                sample = sample_polyline(points, 2.0 * total - s);
                sample.direction = -sample.direction;
            }
        }
    }

    glm::dvec3 position = sample.position;
    if (bob_height != 0.0f && bob_period_s > 0.0f && std::isfinite(t_seconds)) {
        const double phase = 2.0 * 3.14159265358979323846 * t_seconds / bob_period_s;
        position.y += bob_height * std::sin(phase);
    }

    glm::mat4 m = glm::translate(glm::mat4(1.0f), glm::vec3(position));
    if (face_travel) {
        const double hx = sample.direction.x, hz = sample.direction.z;
        if (hx * hx + hz * hz > 1e-12) {
            // Yaw that turns local +Z onto the horizontal travel direction.
            const float yaw = static_cast<float>(std::atan2(hx, hz));
            m = glm::rotate(m, yaw, glm::vec3(0.0f, 1.0f, 0.0f));
        }
    }
    return m;
}

void Capsule::endpoints_at(double t_seconds, glm::vec3& a, glm::vec3& b) const {
    const glm::mat4 m = path.transform_at(t_seconds);
    a = base + glm::vec3(m[3]);
    b = a + glm::vec3(0.0f, height, 0.0f);
}

Aabb Scene::bounds() const {
    Aabb box;
    for (const Mesh& mesh : meshes) {
        const bool moved = mesh.dynamic && !mesh.path.empty();
        const glm::mat4 m = moved ? mesh.path.transform_at(0.0) : glm::mat4(1.0f);
        for (const Vertex& v : mesh.vertices) {
            box.extend(moved ? glm::vec3(m * glm::vec4(v.position, 1.0f)) : v.position);
        }
    }
    for (const Capsule& c : capsules) {
        glm::vec3 a, b;
        c.endpoints_at(0.0, a, b);
        box.extend(glm::min(a, b) - glm::vec3(c.radius));
        box.extend(glm::max(a, b) + glm::vec3(c.radius));
    }
    return box;
}

size_t Scene::triangle_count() const {
    size_t n = 0;
    for (const Mesh& mesh : meshes) n += mesh.triangle_count();
    return n;
}

Status validate_scene(const Scene& scene, const std::string& source) {
    const std::string& src = source.empty() ? scene.name : source;

    for (size_t i = 0; i < scene.materials.size(); ++i) {
        const Material& m = scene.materials[i];
        const std::string where = src + ": material '" + m.name + "'";
        if (!finite(m.albedo) || !finite(m.emission)) {
            return make_error(where + ": albedo or emission is not finite");
        }
        if (!non_negative(m.albedo) || glm::any(glm::greaterThan(m.albedo, glm::vec3(1.0f)))) {
            return make_error(where + ": albedo " + vec_text(m.albedo) + " is outside [0, 1]");
        }
        if (!non_negative(m.emission)) {
            return make_error(where + ": emission " + vec_text(m.emission) + " is negative");
        }
        const std::pair<const char*, float> unit_fields[] = {
            {"roughness", m.roughness}, {"metalness", m.metalness}, {"specular", m.specular},
            {"translucency", m.translucency}};
        for (const auto& [field, value] : unit_fields) {
            if (!(value >= 0.0f && value <= 1.0f)) {  // NaN fails both
                std::ostringstream os;
                os << value;
                return make_error(where + ": " + field + " " + os.str() + " is outside [0, 1]");
            }
        }
    }

    const size_t material_count = scene.materials.size();
    for (const Mesh& mesh : scene.meshes) {
        const std::string where = src + ": mesh '" + mesh.name + "'";
        if (mesh.indices.size() % 3 != 0) {
            return make_error(where + ": index count " + std::to_string(mesh.indices.size()) +
                              " is not a multiple of 3");
        }
        const size_t vertex_count = mesh.vertices.size();
        for (size_t i = 0; i < mesh.indices.size(); ++i) {
            if (mesh.indices[i] >= vertex_count) {
                return make_error(where + ": triangle " + std::to_string(i / 3) + " uses vertex " +
                                  std::to_string(mesh.indices[i]) + " out of range (mesh has " +
                                  std::to_string(vertex_count) + " vertices)");
            }
        }
        for (size_t i = 0; i < vertex_count; ++i) {
            const Vertex& v = mesh.vertices[i];
            const std::string vwhere = where + ": vertex " + std::to_string(i);
            if (!finite(v.position)) return make_error(vwhere + ": position is not finite");
            if (auto st = check_bound(v.position, vwhere + ": position"); !st) return st;
            if (!finite(v.normal)) return make_error(vwhere + ": normal is not finite");
            const float len = glm::length(v.normal);
            if (!(len > 1e-6f)) return make_error(vwhere + ": normal is zero");
            if (std::abs(len - 1.0f) > 1e-3f) {
                return make_error(vwhere + ": normal " + vec_text(v.normal) +
                                  " is not unit length (length " + std::to_string(len) + ")");
            }
            if (v.material >= material_count) {
                return make_error(vwhere + ": material " + std::to_string(v.material) +
                                  " out of range (scene has " + std::to_string(material_count) +
                                  " materials)");
            }
        }
        if (auto st = check_path(mesh.path, where); !st) return st;
    }

    for (const Capsule& c : scene.capsules) {
        const std::string where = src + ": capsule '" + c.name + "'";
        if (!finite(c.base) || !finite(c.albedo) || !std::isfinite(c.height) ||
            !std::isfinite(c.radius)) {
            return make_error(where + ": base, height, radius or albedo is not finite");
        }
        if (auto st = check_bound(c.base, where + ": base"); !st) return st;
        if (!(c.radius > 0.0f)) {
            return make_error(where + ": radius must be > 0, got " + std::to_string(c.radius));
        }
        if (c.height < 0.0f) {
            return make_error(where + ": height must be >= 0, got " + std::to_string(c.height));
        }
        if (!non_negative(c.albedo) || glm::any(glm::greaterThan(c.albedo, glm::vec3(1.0f)))) {
            return make_error(where + ": albedo " + vec_text(c.albedo) + " is outside [0, 1]");
        }
        if (auto st = check_path(c.path, where); !st) return st;
    }

    for (const ParticleEmitter& e : scene.particles) {
        const std::string where = src + ": particle emitter '" + e.name + "'";
        if (auto st = validate_emitter(scene, e, where); !st) return st;
        if (auto st = check_path(e.path, where); !st) return st;
    }

    for (size_t i = 0; i < scene.point_lights.size(); ++i) {
        const PointLight& l = scene.point_lights[i];
        const std::string where = src + ": point light " + std::to_string(i);
        if (!finite(l.position) || !finite(l.intensity) || !std::isfinite(l.radius)) {
            return make_error(where + ": position, intensity or radius is not finite");
        }
        if (auto st = check_bound(l.position, where + ": position"); !st) return st;
        if (!non_negative(l.intensity)) {
            return make_error(where + ": intensity " + vec_text(l.intensity) + " is negative");
        }
        if (l.radius < 0.0f) return make_error(where + ": radius is negative");
    }

    const Sun& sun = scene.sun;
    if (!finite(sun.direction) || !finite(sun.irradiance) ||
        !std::isfinite(sun.angular_diameter_deg)) {
        return make_error(src + ": sun direction, irradiance or angular diameter is not finite");
    }
    if (std::abs(glm::length(sun.direction) - 1.0f) > 1e-3f) {
        return make_error(src + ": sun direction " + vec_text(sun.direction) + " is not a unit vector");
    }
    if (!non_negative(sun.irradiance)) {
        return make_error(src + ": sun irradiance " + vec_text(sun.irradiance) + " is negative");
    }
    if (sun.angular_diameter_deg < 0.0f || sun.angular_diameter_deg >= 180.0f) {
        return make_error(src + ": sun angular diameter must be in [0, 180) degrees");
    }
    if (!finite(scene.sky.radiance) || !non_negative(scene.sky.radiance)) {
        return make_error(src + ": sky radiance " + vec_text(scene.sky.radiance) +
                          " must be finite and >= 0");
    }

    const Camera& cam = scene.camera;
    if (!finite(cam.eye) || !finite(cam.target) || !finite(cam.up) || !std::isfinite(cam.fov_y_deg) ||
        !std::isfinite(cam.near_m) || !std::isfinite(cam.far_m)) {
        return make_error(src + ": camera has a non-finite number");
    }
    if (cam.eye == cam.target) {
        return make_error(src + ": camera eye and target are the same point " + vec_text(cam.eye));
    }
    if (!(cam.fov_y_deg > 0.0f && cam.fov_y_deg < 180.0f)) {
        return make_error(src + ": camera fov_y_deg must be in (0, 180), got " +
                          std::to_string(cam.fov_y_deg));
    }
    const glm::vec3 view = glm::normalize(cam.target - cam.eye);
    if (glm::length(glm::cross(view, cam.up)) < 1e-6f) {
        return make_error(src + ": camera up " + vec_text(cam.up) +
                          " is zero or parallel to the view direction");
    }
    if (!(cam.near_m > 0.0f && cam.far_m > cam.near_m)) {
        return make_error(src + ": camera needs 0 < near_m < far_m");
    }
    return ok_status();
}

Camera camera_framing(const Aabb& bounds, float fov_y_deg) {
    Camera cam;
    cam.fov_y_deg = fov_y_deg;
    if (bounds.empty()) return cam;
    const glm::vec3 centre = 0.5f * (bounds.min + bounds.max);
    const float radius = std::max(0.5f * glm::length(bounds.extent()), 1e-3f);
    const float half_fov = glm::radians(fov_y_deg) * 0.5f;
    const float distance = radius / std::sin(half_fov);
    cam.target = centre;
    cam.eye = centre + glm::vec3(0.0f, 0.0f, distance);
    cam.up = glm::vec3(0.0f, 1.0f, 0.0f);
    cam.near_m = std::max(1e-4f, 0.01f * radius);
    cam.far_m = std::max(cam.near_m * 10.0f, 4.0f * (distance + radius));
    return cam;
}

void set_mesh_file_defaults(Scene& scene) {
    scene.camera = camera_framing(scene.bounds(), 50.0f);
    scene.sky.radiance = glm::vec3(0.3f);
    scene.sun.direction = glm::normalize(glm::vec3(0.4f, 0.8f, 0.3f));
    scene.sun.irradiance = glm::vec3(2.5f);
    scene.sun.angular_diameter_deg = 0.53f;
    scene.point_lights.clear();
}

}  // namespace cs
