// P22's particle simulation: closed-form motion from each particle's birth, counter-based
// randomness (particles.h states the contract).
#include "core/scene/particles.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>

#include "core/scene/hash.h"

namespace cs {

namespace {

// Uniform in [0, 1) from (emitter, particle index, which random number of that particle).
double rand01(uint32_t emitter, uint64_t k, uint32_t draw) {
    const uint32_t h = hash_u32(hash_u32(hash_u32(emitter * 0x9e3779b9u + draw) ^ uint32_t(k)) ^ uint32_t(k >> 32));
    return double(h >> 8) * (1.0 / 16777216.0);
}

// A point uniformly in the unit ball (by rejection-free spherical mapping).
glm::dvec3 in_unit_ball(uint32_t e, uint64_t k, uint32_t draw) {
    const double u = rand01(e, k, draw), v = rand01(e, k, draw + 1), w = rand01(e, k, draw + 2);
    const double z = 2.0 * u - 1.0, phi = 2.0 * 3.14159265358979323846 * v;
    const double r = std::cbrt(w), s = std::sqrt(std::max(0.0, 1.0 - z * z));
    return r * glm::dvec3(s * std::cos(phi), s * std::sin(phi), z);
}

const Mesh* find_mesh(const Scene& scene, const std::string& name) {
    for (const Mesh& m : scene.meshes) {
        if (m.name == name) return &m;
    }
    return nullptr;
}

// Area-weighted triangle choice on a mesh: the cumulative areas, built once per call.
struct SurfaceSampler {
    const Mesh* mesh = nullptr;
    std::vector<double> cumulative;

    explicit SurfaceSampler(const Mesh* m) : mesh(m) {
        double sum = 0.0;
        for (size_t t = 0; t < m->triangle_count(); ++t) {
            const glm::dvec3 a = m->vertices[m->indices[3 * t]].position;
            const glm::dvec3 b = m->vertices[m->indices[3 * t + 1]].position;
            const glm::dvec3 c = m->vertices[m->indices[3 * t + 2]].position;
            sum += 0.5 * glm::length(glm::cross(b - a, c - a));
            cumulative.push_back(sum);
        }
    }
    // Object-space point for three uniform numbers.
    glm::dvec3 point(double pick, double u, double v) const {
        const double target = pick * cumulative.back();
        const size_t t = std::min(size_t(std::upper_bound(cumulative.begin(), cumulative.end(), target) - cumulative.begin()),
                                  cumulative.size() - 1);
        if (u + v > 1.0) u = 1.0 - u, v = 1.0 - v;
        const glm::dvec3 a = mesh->vertices[mesh->indices[3 * t]].position;
        const glm::dvec3 b = mesh->vertices[mesh->indices[3 * t + 1]].position;
        const glm::dvec3 c = mesh->vertices[mesh->indices[3 * t + 2]].position;
        return a + u * (b - a) + v * (c - a);
    }
};

// Opacity over normalised age a in [0, 1): a quick fade in, a long fade out, so particles
// neither pop in nor out.
double opacity_envelope(double a) {
    const double in = std::clamp(a / 0.1, 0.0, 1.0);
    const double out = std::clamp((1.0 - a) / 0.3, 0.0, 1.0);
    return std::min(in, out);
}

}  // namespace

uint64_t max_live_particles(const Scene& scene) {
    uint64_t total = 0;
    for (const ParticleEmitter& e : scene.particles)
        total += uint64_t(std::ceil(double(e.rate_per_s) * double(e.lifetime_s))) + 1u;
    return total;
}

std::vector<gpu::GpuParticle> simulate_particles(const Scene& scene, double t) {
    std::vector<gpu::GpuParticle> out;
    for (size_t ei = 0; ei < scene.particles.size(); ++ei) {
        const ParticleEmitter& e = scene.particles[ei];
        const uint32_t eid = uint32_t(ei);
        const double rate = e.rate_per_s, life = e.lifetime_s;
        const double since = t - double(e.start_s);
        if (since < 0.0) continue;
        // Alive: 0 <= age < life with age = since - k / rate, i.e. (since - life) * rate < k <= since * rate.
        const int64_t k_last = int64_t(std::floor(since * rate));
        int64_t k_first = std::max<int64_t>(0, int64_t(std::floor((since - life) * rate)));
        std::optional<SurfaceSampler> surface;
        const Mesh* mesh = e.mesh.empty() ? nullptr : find_mesh(scene, e.mesh);
        if (mesh) surface.emplace(mesh);
        for (int64_t k = k_first; k <= k_last; ++k) {
            const double birth = double(k) / rate;
            const double age = since - birth;
            if (age < 0.0 || age >= life) continue;
            const uint64_t uk = uint64_t(k);
            const double birth_time = double(e.start_s) + birth;
            glm::dvec3 origin;
            if (surface) {
                const glm::dvec3 p = surface->point(rand01(eid, uk, 0), rand01(eid, uk, 1), rand01(eid, uk, 2));
                const glm::dmat4 to_world = mesh->dynamic ? glm::dmat4(mesh->path.transform_at(birth_time)) : glm::dmat4(1.0);
                origin = glm::dvec3(to_world * glm::dvec4(p, 1.0));
            } else {
                const glm::dvec3 p = glm::dvec3(e.position) + double(e.radius) * in_unit_ball(eid, uk, 0);
                origin = glm::dvec3(glm::dmat4(e.path.transform_at(birth_time)) * glm::dvec4(p, 1.0));
            }
            const glm::dvec3 v0 = glm::dvec3(e.velocity) + double(e.spread_mps) * in_unit_ball(eid, uk, 3);
            const glm::dvec3 x = origin + v0 * age + 0.5 * glm::dvec3(e.acceleration) * age * age;
            const double a = age / life;
            const double size = double(e.size_start_m) + (double(e.size_end_m) - double(e.size_start_m)) * a;
            gpu::GpuParticle p;
            p.position_size = glm::vec4(glm::vec3(x), float(size));
            p.albedo_opacity = glm::vec4(e.albedo, float(double(e.opacity) * opacity_envelope(a)));
            out.push_back(p);
        }
    }
    return out;
}

std::string particle_hash(const std::vector<gpu::GpuParticle>& particles) {
    uint64_t h = 0xcbf29ce484222325ull;
    const auto* b = reinterpret_cast<const uint8_t*>(particles.data());
    for (size_t i = 0; i < particles.size() * sizeof(gpu::GpuParticle); ++i) h = (h ^ b[i]) * 0x100000001b3ull;
    static const char* digits = "0123456789abcdef";
    std::string s(16, '0');
    for (int i = 15; i >= 0; --i, h >>= 4) s[size_t(i)] = digits[h & 15];
    return s;
}

Status validate_emitter(const Scene& scene, const ParticleEmitter& e, const std::string& where) {
    auto bad = [&](const std::string& field, const std::string& what) {
        return make_error(where + ": '" + field + "' " + what);
    };
    auto finite3 = [](const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); };
    if (!finite3(e.position) || glm::any(glm::greaterThan(glm::abs(e.position), glm::vec3(kMaxSceneCoordinate))))
        return bad("position", "must be finite and within [-1e6, 1e6] m");
    if (!(std::isfinite(e.radius) && e.radius >= 0.0f)) return bad("radius", "must be >= 0 metres");
    if (!(std::isfinite(e.rate_per_s) && e.rate_per_s > 0.0f)) return bad("rate", "must be > 0 particles per second");
    if (!(std::isfinite(e.lifetime_s) && e.lifetime_s > 0.0f)) return bad("lifetime", "must be > 0 seconds");
    if (double(e.rate_per_s) * double(e.lifetime_s) > kMaxLiveParticlesPerEmitter) {
        std::ostringstream os;
        os << "times 'lifetime' is " << double(e.rate_per_s) * double(e.lifetime_s)
           << " live particles; at most 1e6 per emitter (lower the rate or the lifetime)";
        return bad("rate", os.str());
    }
    if (!std::isfinite(e.start_s)) return bad("start", "must be a finite time in seconds");
    if (!finite3(e.velocity)) return bad("velocity", "must be finite (m/s)");
    if (!(std::isfinite(e.spread_mps) && e.spread_mps >= 0.0f)) return bad("spread", "must be >= 0 m/s");
    if (!finite3(e.acceleration)) return bad("acceleration", "must be finite (m/s^2)");
    if (!(std::isfinite(e.size_start_m) && e.size_start_m > 0.0f)) return bad("size_start", "must be > 0 metres");
    if (!(std::isfinite(e.size_end_m) && e.size_end_m > 0.0f)) return bad("size_end", "must be > 0 metres");
    if (!finite3(e.albedo) || glm::any(glm::lessThan(e.albedo, glm::vec3(0.0f))) ||
        glm::any(glm::greaterThan(e.albedo, glm::vec3(1.0f))))
        return bad("albedo", "must be in [0, 1] per channel");
    if (!(std::isfinite(e.opacity) && e.opacity >= 0.0f && e.opacity <= 1.0f)) return bad("opacity", "must be in [0, 1]");
    if (!e.mesh.empty()) {
        const Mesh* m = find_mesh(scene, e.mesh);
        if (!m) return bad("mesh", "names no mesh of the scene ('" + e.mesh + "')");
        if (m->triangle_count() == 0) return bad("mesh", "names mesh '" + e.mesh + "', which has no triangles");
    }
    return ok_status();
}

}  // namespace cs
