#include "captures/scene_codec.h"

#include "core/check.h"

#include <cstring>
#include <limits>

namespace cs {

namespace {

// The blob's layout version (scene_codec.h: kSceneBlobVersion) is written first; bump it with
// any change to the fields below, and keep reading the older layouts.
constexpr uint32_t kMaxCount = 1u << 26;  // refuses absurd counts before allocating

struct Writer {
    std::vector<uint8_t> out;
    void raw(const void* p, size_t n) {
        const auto* b = static_cast<const uint8_t*>(p);
        out.insert(out.end(), b, b + n);
    }
    void u32(uint32_t v) { raw(&v, 4); }  // the project only targets little-endian machines
    void f32(float v) { raw(&v, 4); }
    void f64(double v) { raw(&v, 8); }
    void boolean(bool v) { out.push_back(v ? 1 : 0); }
    void vec3(const glm::vec3& v) { f32(v.x), f32(v.y), f32(v.z); }
    void str(const std::string& s) { u32(uint32_t(s.size())), raw(s.data(), s.size()); }
    void path(const Path& p) {
        u32(uint32_t(p.waypoints.size()));
        for (const auto& w : p.waypoints) vec3(w);
        f32(p.speed_mps), boolean(p.loop), boolean(p.face_travel), f32(p.bob_height), f32(p.bob_period_s);
    }
};

struct Reader {
    const std::vector<uint8_t>& in;
    size_t at = 0;
    bool failed = false;
    bool raw(void* p, size_t n) {
        if (failed || n > in.size() - at) return !(failed = true);
        if (n == 0) return true;  // p may be an empty vector's null data(): memcpy must not see it
        std::memcpy(p, in.data() + at, n);
        at += n;
        return true;
    }
    uint32_t u32() { uint32_t v = 0; raw(&v, 4); return v; }
    float f32() { float v = 0; raw(&v, 4); return v; }
    bool boolean() { uint8_t v = 0; raw(&v, 1); if (v > 1) failed = true; return v == 1; }
    glm::vec3 vec3() { glm::vec3 v; v.x = f32(), v.y = f32(), v.z = f32(); return v; }
    // A count of items each at least `min_bytes` long: must fit in what is left.
    uint32_t count(size_t min_bytes) {
        const uint32_t n = u32();
        if (n > kMaxCount || size_t(n) * min_bytes > in.size() - std::min(at, in.size())) failed = true;
        return failed ? 0 : n;
    }
    std::string str() {
        const uint32_t n = count(1);
        std::string s(n, '\0');
        raw(s.data(), n);
        return s;
    }
    Path path() {
        Path p;
        p.waypoints.resize(count(12));
        for (auto& w : p.waypoints) w = vec3();
        p.speed_mps = f32(), p.loop = boolean(), p.face_travel = boolean(), p.bob_height = f32(), p.bob_period_s = f32();
        return p;
    }
};

}  // namespace

std::string fnv1a_hex(const void* data, size_t size) {
    uint64_t h = 0xcbf29ce484222325ull;
    const auto* b = static_cast<const uint8_t*>(data);
    for (size_t i = 0; i < size; ++i) h = (h ^ b[i]) * 0x100000001b3ull;
    static const char* digits = "0123456789abcdef";
    std::string s(16, '0');
    for (int i = 15; i >= 0; --i, h >>= 4) s[size_t(i)] = digits[h & 15];
    return s;
}

std::vector<uint8_t> encode_scene(const Scene& s, uint32_t version) {
    CS_CHECK(version >= kOldestSceneBlobVersion && version <= kSceneBlobVersion, "scene blob layout version out of range");
    Writer w;
    w.u32(version);
    w.str(s.name);
    w.u32(uint32_t(s.materials.size()));
    for (const auto& m : s.materials) {
        w.str(m.name), w.vec3(m.albedo), w.vec3(m.emission);
        if (version >= 2) w.f32(m.roughness), w.f32(m.metalness), w.f32(m.specular);
        if (version >= 3) w.f32(m.translucency);
    }
    w.u32(uint32_t(s.meshes.size()));
    for (const auto& m : s.meshes) {
        w.str(m.name);
        w.u32(uint32_t(m.vertices.size()));
        for (const auto& v : m.vertices) w.vec3(v.position), w.vec3(v.normal), w.u32(v.material);
        w.u32(uint32_t(m.indices.size()));
        w.raw(m.indices.data(), m.indices.size() * sizeof(uint32_t));
        w.boolean(m.dynamic);
        w.path(m.path);
    }
    w.u32(uint32_t(s.capsules.size()));
    for (const auto& c : s.capsules) w.str(c.name), w.vec3(c.base), w.f32(c.height), w.f32(c.radius), w.vec3(c.albedo), w.path(c.path);
    w.u32(uint32_t(s.point_lights.size()));
    for (const auto& l : s.point_lights) w.vec3(l.position), w.vec3(l.intensity), w.f32(l.radius);
    w.vec3(s.sun.direction), w.vec3(s.sun.irradiance), w.f32(s.sun.angular_diameter_deg);
    w.vec3(s.sky.radiance);
    const Camera& c = s.camera;
    w.vec3(c.eye), w.vec3(c.target), w.vec3(c.up), w.f32(c.fov_y_deg), w.f32(c.near_m), w.f32(c.far_m);
    w.u32(uint32_t(s.params.size()));
    for (const auto& [name, value] : s.params) w.str(name), w.str(value);
    // Layout 4 (P22): the particle emitters, appended so every earlier field stays where it was.
    if (version >= 4) {
        w.u32(uint32_t(s.particles.size()));
        for (const auto& e : s.particles) {
            w.str(e.name), w.vec3(e.position), w.f32(e.radius), w.str(e.mesh), w.path(e.path);
            w.f32(e.rate_per_s), w.f32(e.lifetime_s), w.f32(e.start_s), w.vec3(e.velocity), w.f32(e.spread_mps);
            w.vec3(e.acceleration), w.f32(e.size_start_m), w.f32(e.size_end_m), w.vec3(e.albedo), w.f32(e.opacity);
        }
    }
    return std::move(w.out);
}

Result<Scene> decode_scene(const std::vector<uint8_t>& blob, const std::string& label) {
    Reader r{blob};
    const uint32_t version = r.u32();
    if (!r.failed && (version < kOldestSceneBlobVersion || version > kSceneBlobVersion))
        return make_error(label + ": embedded scene has layout version " + std::to_string(version) +
                          "; this conescope reads versions " + std::to_string(kOldestSceneBlobVersion) + " to " +
                          std::to_string(kSceneBlobVersion));
    Scene s;
    s.name = r.str();
    s.materials.resize(r.count(version >= 3 ? 44 : version >= 2 ? 40 : 28));
    for (auto& m : s.materials) {
        m.name = r.str(), m.albedo = r.vec3(), m.emission = r.vec3();
        if (version >= 2) m.roughness = r.f32(), m.metalness = r.f32(), m.specular = r.f32();
        if (version >= 3) m.translucency = r.f32();  // layouts 1 and 2: opaque, as they rendered
    }
    s.meshes.resize(r.count(4 + 4 + 4 + 1 + 4));
    for (auto& m : s.meshes) {
        m.name = r.str();
        m.vertices.resize(r.count(28));
        for (auto& v : m.vertices) v.position = r.vec3(), v.normal = r.vec3(), v.material = r.u32();
        m.indices.resize(r.count(4));
        r.raw(m.indices.data(), m.indices.size() * sizeof(uint32_t));
        m.dynamic = r.boolean();
        m.path = r.path();
    }
    s.capsules.resize(r.count(4 + 12 + 8 + 12 + 4));
    for (auto& c : s.capsules) c.name = r.str(), c.base = r.vec3(), c.height = r.f32(), c.radius = r.f32(), c.albedo = r.vec3(), c.path = r.path();
    s.point_lights.resize(r.count(28));
    for (auto& l : s.point_lights) l.position = r.vec3(), l.intensity = r.vec3(), l.radius = r.f32();
    s.sun.direction = r.vec3(), s.sun.irradiance = r.vec3(), s.sun.angular_diameter_deg = r.f32();
    s.sky.radiance = r.vec3();
    Camera& c = s.camera;
    c.eye = r.vec3(), c.target = r.vec3(), c.up = r.vec3(), c.fov_y_deg = r.f32(), c.near_m = r.f32(), c.far_m = r.f32();
    s.params.resize(r.count(8));
    for (auto& [name, value] : s.params) name = r.str(), value = r.str();
    if (version >= 4) {  // older layouts have no emitters: they replay with no particles, as recorded
        s.particles.resize(r.count(106));
        for (auto& e : s.particles) {
            e.name = r.str(), e.position = r.vec3(), e.radius = r.f32(), e.mesh = r.str(), e.path = r.path();
            e.rate_per_s = r.f32(), e.lifetime_s = r.f32(), e.start_s = r.f32(), e.velocity = r.vec3(), e.spread_mps = r.f32();
            e.acceleration = r.vec3(), e.size_start_m = r.f32(), e.size_end_m = r.f32(), e.albedo = r.vec3(), e.opacity = r.f32();
        }
    }
    if (r.failed) return make_error(label + ": embedded scene is truncated or damaged (at byte " + std::to_string(r.at) + ")");
    if (r.at != blob.size())
        return make_error(label + ": embedded scene has " + std::to_string(blob.size() - r.at) + " unexpected trailing bytes");
    if (auto st = validate_scene(s, label + ": embedded scene"); !st) return st.error();
    return s;
}

}  // namespace cs
