#include "core/reference/path_tracer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>
#include <thread>

#include "core/check.h"

namespace cs {

namespace {

constexpr float kPi = 3.14159265358979f;
constexpr uint32_t kTile = 16;

// splitmix64: a well-mixed 64-bit hash, used to seed each (pixel, sample) independently, so the
// image does not depend on which thread took which tile.
uint64_t mix64(uint64_t z) {
    z += 0x9e3779b97f4a7c15ull;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

// PCG32 (O'Neill): small state, good statistics.
struct Rng {
    uint64_t state, inc;
    Rng(uint64_t seed, uint64_t stream) : state(0), inc((stream << 1u) | 1u) {
        next();
        state += seed;
        next();
    }
    uint32_t next() {
        const uint64_t old = state;
        state = old * 6364136223846793005ull + inc;
        const uint32_t xorshifted = uint32_t(((old >> 18u) ^ old) >> 27u);
        const uint32_t rot = uint32_t(old >> 59u);
        return (xorshifted >> rot) | (xorshifted << ((-rot) & 31u));
    }
    float uniform() { return float(next() >> 8) * (1.0f / 16777216.0f); }  // [0, 1)
};

// An orthonormal basis around unit n (Duff et al. 2017, branchless).
void basis(glm::vec3 n, glm::vec3& t, glm::vec3& b) {
    const float sign = std::copysign(1.0f, n.z);
    const float a = -1.0f / (sign + n.z);
    const float c = n.x * n.y * a;
    t = glm::vec3(1.0f + sign * n.x * n.x * a, sign * c, -sign * n.x);
    b = glm::vec3(c, sign + n.y * n.y * a, -n.y);
}

glm::vec3 cosine_direction(glm::vec3 n, float u1, float u2) {
    const float r = std::sqrt(u1), phi = 2.0f * kPi * u2;
    glm::vec3 t, b;
    basis(n, t, b);
    return glm::normalize(r * std::cos(phi) * t + r * std::sin(phi) * b + std::sqrt(std::max(0.0f, 1.0f - u1)) * n);
}

// Uniform in the cone around unit axis whose half-angle has 1 - cos = one_minus_cos_max
// (passed as such: for the sun and small lights 1 - cos in float would lose most digits).
glm::vec3 cone_direction(glm::vec3 axis, float one_minus_cos_max, float u1, float u2) {
    const float cos_t = 1.0f - u1 * one_minus_cos_max;
    const float sin_t = std::sqrt(std::max(0.0f, 1.0f - cos_t * cos_t));
    const float phi = 2.0f * kPi * u2;
    glm::vec3 t, b;
    basis(axis, t, b);
    return glm::normalize(sin_t * std::cos(phi) * t + sin_t * std::sin(phi) * b + cos_t * axis);
}

}  // namespace

const std::array<ReferenceStageInfo, kReferenceStageCount>& reference_stages() {
    static const std::array<ReferenceStageInfo, kReferenceStageCount> stages = {{
        {ReferenceStage::Final, "final", false, "outgoing radiance, every bounce"},
        {ReferenceStage::Direct, "direct", false, "outgoing radiance from direct light only (shadowed)"},
        {ReferenceStage::OneBounce, "one-bounce", false, "outgoing radiance, direct light and one bounce"},
        {ReferenceStage::TwoBounce, "two-bounce", false, "outgoing radiance, direct light and two bounces"},
        {ReferenceStage::Irradiance, "irradiance", true, "irradiance at the visible surface, every bounce"},
        {ReferenceStage::IrradianceDirect, "irradiance-direct", true, "irradiance from direct light (sun, sky, lights, emitters)"},
        {ReferenceStage::IrradianceBounce1, "irradiance-bounce-1", true, "irradiance from light reflected once on its way"},
        {ReferenceStage::IrradianceBounce2, "irradiance-bounce-2", true, "irradiance from light reflected twice on its way"},
    }};
    return stages;
}

const ReferenceStageInfo& reference_stage_info(ReferenceStage stage) { return reference_stages()[size_t(stage)]; }

ReferenceAccumulator::ReferenceAccumulator(uint32_t width, uint32_t height)
    : width_(width), height_(height), sum_(size_t(width) * height * kValues, 0.0),
      sum_sq_(size_t(width) * height * kValues, 0.0), geometry_hits_(size_t(width) * height, 0) {}

ImageSnapshot ReferenceAccumulator::mean(ReferenceStage stage) const {
    ImageSnapshot img;
    img.name = std::string("reference-") + reference_stage_info(stage).name;
    img.width = width_;
    img.height = height_;
    img.channels = 4;
    img.pixels.resize(size_t(width_) * height_ * 4);
    const double n = std::max<uint32_t>(samples_, 1);
    for (size_t p = 0; p < size_t(width_) * height_; ++p) {
        for (int c = 0; c < 3; ++c) img.pixels[4 * p + c] = float(sum_[p * kValues + size_t(stage) * 3 + c] / n);
        img.pixels[4 * p + 3] = float(geometry_hits_[p] / n);
    }
    return img;
}

ImageSnapshot ReferenceAccumulator::standard_error(ReferenceStage stage) const {
    ImageSnapshot img;
    img.name = std::string("reference-") + reference_stage_info(stage).name + "-stderr";
    img.width = width_;
    img.height = height_;
    img.channels = 4;
    img.pixels.resize(size_t(width_) * height_ * 4);
    const double n = samples_;
    for (size_t p = 0; p < size_t(width_) * height_; ++p) {
        for (int c = 0; c < 3; ++c) {
            const size_t i = p * kValues + size_t(stage) * 3 + c;
            double se = 0.0;
            if (n > 1) {
                const double m = sum_[i] / n;
                const double var = std::max(0.0, (sum_sq_[i] - n * m * m) / (n - 1));
                se = std::sqrt(var / n);
            }
            img.pixels[4 * p + c] = float(se);
        }
        img.pixels[4 * p + 3] = 1.0f;
    }
    return img;
}

ReferenceRenderer::ReferenceRenderer(const ReferenceScene& scene, const ReferenceSettings& settings)
    : scene_(scene), settings_(settings) {
    const Camera& cam = settings.camera;
    // The G-buffer's camera (core/frame/renderer.cpp): glm::lookAt and a perspective of
    // fov_y_deg over the image aspect, row 0 at the top.
    forward_ = glm::normalize(cam.target - cam.eye);
    right_ = glm::normalize(glm::cross(forward_, cam.up));
    up_ = glm::cross(right_, forward_);
    tan_half_fov_ = std::tan(glm::radians(cam.fov_y_deg) * 0.5f);
    aspect_ = float(settings.width) / float(settings.height);
    // Ray offsets: a few float ulps of the scene's largest coordinate.
    epsilon_ = 3e-5f * scene.extent();
}

glm::vec3 ReferenceRenderer::camera_direction(float fx, float fy) const {
    const float px = fx / float(settings_.width) * 2.0f - 1.0f;
    const float py = 1.0f - fy / float(settings_.height) * 2.0f;
    return glm::normalize(forward_ + px * tan_half_fov_ * aspect_ * right_ + py * tan_half_fov_ * up_);
}

ReferenceHit ReferenceRenderer::primary_hit_along(glm::vec3 dir) const {
    // Near and far are planes (the G-buffer's depth range), not distances along the ray.
    const Camera& cam = settings_.camera;
    const float cos_forward = glm::dot(dir, forward_);
    return scene_.intersect(cam.eye, dir, cam.near_m / cos_forward, cam.far_m / cos_forward);
}

ReferenceHit ReferenceRenderer::primary_hit(float fx, float fy) const { return primary_hit_along(camera_direction(fx, fy)); }

bool ReferenceRenderer::trace_sample(uint32_t x, uint32_t y, uint32_t index, float* est, RayCounts& counts) const {
    std::fill(est, est + ReferenceAccumulator::kValues, 0.0f);
    const uint64_t pixel = uint64_t(y) * settings_.width + x;
    Rng rng(mix64(settings_.seed ^ mix64(pixel * 0x100000001b3ull + index)), mix64(settings_.seed + index));

    // The pixel's footprint: a uniform jitter over the pixel (a box filter).
    const float fx = float(x) + rng.uniform();
    const float fy = float(y) + rng.uniform();
    const glm::vec3 dir = camera_direction(fx, fy);
    ++counts.camera;
    ReferenceHit hit = primary_hit_along(dir);
    const Scene& scene = scene_.scene();
    if (!hit.hit) {
        for (int s = 0; s < 4; ++s)  // radiance stages see the sky; irradiance stages have no surface
            for (int c = 0; c < 3; ++c) est[s * 3 + c] = scene.sky.radiance[c];
        return false;
    }

    const auto& materials = scene_.materials();
    const Material& m1 = materials[hit.material];
    glm::vec3 le1(0.0f);
    if (glm::dot(-dir, hit.geometric_normal) > 0.0f) le1 = m1.emission;

    // E[k], k = 1 .. 3, and everything beyond.
    glm::vec3 e_by_order[4] = {glm::vec3(0.0f), glm::vec3(0.0f), glm::vec3(0.0f), glm::vec3(0.0f)};
    glm::vec3 throughput(1.0f);  // product of the albedos of x2 .. xk
    glm::vec3 wo = -dir;
    for (int k = 1; k <= settings_.max_bounces + 1; ++k) {
        // Shade x_k: both sides are surfaces; face the normals towards where the path came from.
        glm::vec3 ng = hit.geometric_normal, n = hit.shading_normal;
        if (glm::dot(ng, wo) < 0.0f) {
            ng = -ng;
            n = -n;
        }
        if (glm::dot(n, ng) < 0.0f) n = ng;
        const glm::vec3 origin = hit.position + ng * epsilon_;
        glm::vec3 direct(0.0f);

        // The sun: a disc of its angular diameter.
        if (glm::dot(scene.sun.irradiance, glm::vec3(1.0f)) > 0.0f) {
            const float half = glm::radians(scene.sun.angular_diameter_deg) * 0.5f;
            const float one_minus_cos = 2.0f * std::sin(half * 0.5f) * std::sin(half * 0.5f);
            const glm::vec3 w = cone_direction(glm::normalize(scene.sun.direction), one_minus_cos, rng.uniform(), rng.uniform());
            const float cos_n = glm::dot(n, w);
            if (cos_n > 0.0f && glm::dot(ng, w) > 0.0f) {
                ++counts.shadow;
                if (!scene_.occluded(origin, w, 0.0f, std::numeric_limits<float>::infinity()))
                    direct += scene.sun.irradiance * cos_n;
            }
        }
        // Point lights: spheres of uniform radiance I / (pi r^2) (irradiance I cos / d^2 from
        // far away), sampled uniformly in the cone they subtend; points when r = 0 or inside.
        // Light geometry (distances, cosines) from the surface point itself; only the shadow
        // rays start from the offset origin (else the offset would bias 1 / d^2).
        const glm::vec3 x = hit.position;
        for (const PointLight& light : scene.point_lights) {
            const glm::vec3 to_light = light.position - x;
            const float d2 = glm::dot(to_light, to_light);
            const float d = std::sqrt(d2);
            if (!(d > 0.0f)) continue;
            const glm::vec3 axis = to_light / d;
            if (light.radius > 0.0f && d > light.radius * 1.0001f) {
                const float sin_max = light.radius / d;
                const float cos_max = std::sqrt(std::max(0.0f, 1.0f - sin_max * sin_max));
                const float one_minus_cos = sin_max * sin_max / (1.0f + cos_max);
                const glm::vec3 w = cone_direction(axis, one_minus_cos, rng.uniform(), rng.uniform());
                const float cos_n = glm::dot(n, w);
                if (cos_n <= 0.0f || glm::dot(ng, w) <= 0.0f) continue;
                // Distance to the sphere's near side along w.
                const float b = glm::dot(w, to_light);
                const float disc = std::max(0.0f, b * b - (d2 - light.radius * light.radius));
                const float t_hit = b - std::sqrt(disc);
                ++counts.shadow;
                if (scene_.occluded(origin, w, 0.0f, t_hit * (1.0f - 1e-4f))) continue;
                const float solid_angle = 2.0f * kPi * one_minus_cos;
                direct += light.intensity / (kPi * light.radius * light.radius) * cos_n * solid_angle;
            } else {
                const float cos_n = glm::dot(n, axis);
                if (cos_n <= 0.0f || glm::dot(ng, axis) <= 0.0f) continue;
                ++counts.shadow;
                if (scene_.occluded(origin, axis, 0.0f, d * (1.0f - 1e-4f))) continue;
                const float dist = std::max(d, light.radius);
                direct += light.intensity * cos_n / (dist * dist);
            }
        }
        // Emissive triangles: one, chosen by power, a uniform point on it.
        const auto& emissive = scene_.emissive_triangles();
        if (!emissive.empty()) {
            const auto& cdf = scene_.emissive_cdf();
            const float u = rng.uniform();
            const size_t i = size_t(std::lower_bound(cdf.begin(), cdf.end(), u) - cdf.begin());
            const EmissiveTriangle& tri = emissive[std::min(i, emissive.size() - 1)];
            const float pmf = cdf[std::min(i, emissive.size() - 1)] - (i == 0 ? 0.0f : cdf[i - 1]);
            float s = rng.uniform(), t = rng.uniform();
            if (s + t > 1.0f) {
                s = 1.0f - s;
                t = 1.0f - t;
            }
            const glm::vec3 q = tri.a + s * (tri.b - tri.a) + t * (tri.c - tri.a);
            const glm::vec3 to_q = q - x;
            const float dist2 = glm::dot(to_q, to_q);
            const float dist = std::sqrt(dist2);
            if (dist > 0.0f && pmf > 0.0f) {
                const glm::vec3 w = to_q / dist;
                const float cos_n = glm::dot(n, w), cos_l = -glm::dot(tri.normal, w);
                if (cos_n > 0.0f && cos_l > 0.0f && glm::dot(ng, w) > 0.0f) {
                    ++counts.shadow;
                    if (!scene_.occluded(origin, w, 0.0f, dist * (1.0f - 1e-4f) - 2.0f * epsilon_))
                        direct += tri.radiance * (cos_n * cos_l / dist2 * tri.area / pmf);
                }
            }
        }
        e_by_order[std::min(k, 4) - 1] += throughput * direct;

        if (k == settings_.max_bounces + 1) break;
        // Continue: cosine-sampled, so the irradiance estimator's weight is pi.
        const glm::vec3 w = cosine_direction(n, rng.uniform(), rng.uniform());
        if (glm::dot(w, ng) <= 0.0f) break;  // below the true surface (shading normal tilt)
        ++counts.bounce;
        const ReferenceHit next = scene_.intersect(origin, w, 0.0f, std::numeric_limits<float>::infinity());
        if (!next.hit) {
            e_by_order[std::min(k, 4) - 1] += throughput * kPi * scene.sky.radiance;
            break;
        }
        // Emission found by a bounce is not added: next-event estimation counted it.
        const glm::vec3 albedo = materials[next.material].albedo;
        throughput *= albedo;
        if (k >= settings_.russian_roulette_from) {
            const float survive = std::min(0.95f, std::max({throughput.x, throughput.y, throughput.z}));
            if (!(survive > 0.0f) || rng.uniform() >= survive) break;
            throughput /= survive;
        } else if (!(std::max({throughput.x, throughput.y, throughput.z}) > 0.0f)) {
            break;
        }
        hit = next;
        wo = -w;
    }

    // E[k] now holds the irradiance at x1 by order of the light's path; build every stage.
    const glm::vec3 e_total = e_by_order[0] + e_by_order[1] + e_by_order[2] + e_by_order[3];
    const glm::vec3 reflect = m1.albedo / kPi;
    const glm::vec3 stage_values[kReferenceStageCount] = {
        le1 + reflect * e_total,
        le1 + reflect * e_by_order[0],
        le1 + reflect * (e_by_order[0] + e_by_order[1]),
        le1 + reflect * (e_by_order[0] + e_by_order[1] + e_by_order[2]),
        e_total,
        e_by_order[0],
        e_by_order[1],
        e_by_order[2],
    };
    for (int s = 0; s < kReferenceStageCount; ++s)
        for (int c = 0; c < 3; ++c) est[s * 3 + c] = stage_values[s][c];
    return true;
}

ReferenceStats ReferenceRenderer::render(ReferenceAccumulator& out,
                                         const std::function<void(const ReferenceAccumulator&, const ReferenceStats&)>& on_pass,
                                         const std::function<void(const ReferenceProgress&)>& on_progress,
                                         double progress_interval_s, const std::atomic<bool>* cancel) {
    CS_CHECK(out.width() == settings_.width && out.height() == settings_.height, "accumulator size differs from the settings");
    const unsigned threads = settings_.threads ? settings_.threads : std::max(1u, std::thread::hardware_concurrency());
    const uint32_t tiles_x = (settings_.width + kTile - 1) / kTile, tiles_y = (settings_.height + kTile - 1) / kTile;
    const uint32_t tile_count = tiles_x * tiles_y;
    ReferenceStats stats;
    stats.threads = threads;
    const auto start = std::chrono::steady_clock::now();
    double callback_seconds = 0.0;  // spent in on_pass (writing files): not tracing, not counted
    auto elapsed = [&] {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() - callback_seconds;
    };

    uint32_t done = out.samples_;
    auto cancelled = [&] { return cancel && cancel->load(); };
    while (done < settings_.spp && !cancelled()) {
        const uint32_t pass_samples = std::min(std::max(done, 1u), settings_.spp - done);  // 1, 1, 2, 4, ...
        // A cancelled pass would leave some pixels with more samples than others: it works on a
        // copy of the sums, kept only when the pass completes.
        std::vector<double> sum = out.sum_, sum_sq = out.sum_sq_;
        std::vector<uint32_t> geometry_hits = out.geometry_hits_;
        std::atomic<uint32_t> next_tile{0}, tiles_done{0};
        std::atomic<uint64_t> camera{0}, bounce{0}, shadow{0};
        auto work = [&] {
            std::vector<float> estimate(ReferenceAccumulator::kValues);
            RayCounts local;
            for (uint32_t tile = next_tile++; tile < tile_count && !cancelled(); tile = next_tile++) {
                const uint32_t x0 = (tile % tiles_x) * kTile, y0 = (tile / tiles_x) * kTile;
                for (uint32_t y = y0; y < std::min(y0 + kTile, settings_.height); ++y)
                    for (uint32_t x = x0; x < std::min(x0 + kTile, settings_.width); ++x) {
                        const size_t p = size_t(y) * settings_.width + x;
                        double* s1 = &sum[p * ReferenceAccumulator::kValues];
                        double* s2 = &sum_sq[p * ReferenceAccumulator::kValues];
                        for (uint32_t s = done; s < done + pass_samples; ++s) {
                            if (trace_sample(x, y, s, estimate.data(), local)) ++geometry_hits[p];
                            for (int v = 0; v < ReferenceAccumulator::kValues; ++v) {
                                s1[v] += estimate[size_t(v)];
                                s2[v] += double(estimate[size_t(v)]) * estimate[size_t(v)];
                            }
                        }
                    }
                ++tiles_done;
            }
            camera += local.camera;
            bounce += local.bounce;
            shadow += local.shadow;
        };
        std::vector<std::thread> pool;
        for (unsigned i = 0; i < threads; ++i) pool.emplace_back(work);
        if (on_progress) {
            // Report while the pass runs, from this thread.
            auto last = elapsed();
            while (tiles_done.load() < tile_count && !cancelled()) {
                std::this_thread::sleep_for(std::chrono::milliseconds(50));
                const double now = elapsed();
                if (now - last < progress_interval_s) continue;
                last = now;
                ReferenceProgress p;
                p.spp_done = done;
                p.spp_target = settings_.spp;
                p.fraction = (double(done) + double(pass_samples) * tiles_done.load() / tile_count) / settings_.spp;
                p.seconds = now;
                p.seconds_left = p.fraction > 0.0 ? now / p.fraction - now : 0.0;
                p.rays = stats.rays();
                on_progress(p);
            }
        }
        for (auto& t : pool) t.join();
        if (cancelled()) break;
        out.sum_ = std::move(sum);
        out.sum_sq_ = std::move(sum_sq);
        out.geometry_hits_ = std::move(geometry_hits);
        done += pass_samples;
        out.samples_ = done;
        stats.spp = done;
        stats.camera_rays += camera.load();
        stats.bounce_rays += bounce.load();
        stats.shadow_rays += shadow.load();
        stats.seconds = elapsed();
        if (on_pass) {
            const auto before = std::chrono::steady_clock::now();
            on_pass(out, stats);
            callback_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - before).count();
        }
    }
    stats.seconds = elapsed();
    return stats;
}

}  // namespace cs
