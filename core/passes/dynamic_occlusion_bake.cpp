#include "core/passes/dynamic_occlusion_bake.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <thread>

#include "shaders/shared/sh_visibility_cpp.h"

namespace cs {

float dynamic_grid_margin(const Aabb& bounds) {
    const glm::vec3 e = bounds.extent();
    return std::max(1.0f, 0.5f * std::max(e.x, std::max(e.y, e.z)));
}

Aabb dynamic_grid_box(const Mesh& mesh) {
    Aabb b;
    for (const Vertex& v : mesh.vertices) b.extend(v.position);
    if (b.empty()) return b;
    const float m = dynamic_grid_margin(b);
    b.min -= glm::vec3(m);
    b.max += glm::vec3(m);
    return b;
}

std::vector<glm::vec3> fibonacci_directions(uint32_t n) {
    std::vector<glm::vec3> out;
    out.reserve(n);
    const double golden = 3.14159265358979323846 * (3.0 - std::sqrt(5.0));
    for (uint32_t i = 0; i < n; ++i) {
        const double z = 1.0 - (i + 0.5) * 2.0 / n;
        const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
        const double phi = golden * i;
        out.emplace_back(float(r * std::cos(phi)), float(r * std::sin(phi)), float(z));
    }
    return out;
}

namespace {

struct EmbreeMesh {
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;
    ~EmbreeMesh() {
        if (scene) rtcReleaseScene(scene);
        if (device) rtcReleaseDevice(device);
    }
};

}  // namespace

Result<DynamicVisibilityGrid> bake_dynamic_visibility(const Mesh& mesh, const DynamicBakeSettings& settings) {
    const auto start = std::chrono::steady_clock::now();
    if (mesh.triangle_count() == 0)
        return make_error("dynamic-occlusion: mesh '" + mesh.name + "' has no triangles to bake");
    if (settings.resolution < 2 || settings.rays < 1)
        return make_error("dynamic-occlusion: bake resolution and ray count must be positive");

    // Each triangle's normal, on the side its vertex normals face (the winding may be either).
    std::vector<glm::vec3> face_normal(mesh.triangle_count());
    for (size_t t = 0; t < mesh.triangle_count(); ++t) {
        const Vertex& a = mesh.vertices[mesh.indices[3 * t]];
        const Vertex& b = mesh.vertices[mesh.indices[3 * t + 1]];
        const Vertex& c = mesh.vertices[mesh.indices[3 * t + 2]];
        glm::vec3 n = glm::cross(b.position - a.position, c.position - a.position);
        if (glm::dot(n, a.normal + b.normal + c.normal) < 0.0f) n = -n;
        face_normal[t] = n;
    }

    EmbreeMesh em;
    em.device = rtcNewDevice("threads=1");
    if (!em.device)
        return make_error("dynamic-occlusion: Embree could not start (rtcNewDevice: error " +
                          std::to_string(int(rtcGetDeviceError(nullptr))) + ")");
    em.scene = rtcNewScene(em.device);
    RTCGeometry geometry = rtcNewGeometry(em.device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0,
                                                                 RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                                 mesh.vertices.size()));
    auto* indices = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0,
                                                                   RTC_FORMAT_UINT3, 3 * sizeof(uint32_t),
                                                                   mesh.triangle_count()));
    if (!vertices || !indices) {
        rtcReleaseGeometry(geometry);
        return make_error("dynamic-occlusion: Embree could not allocate the buffers of mesh '" + mesh.name + "'");
    }
    for (size_t v = 0; v < mesh.vertices.size(); ++v)
        for (int c = 0; c < 3; ++c) vertices[3 * v + size_t(c)] = mesh.vertices[v].position[c];
    std::copy(mesh.indices.begin(), mesh.indices.end(), indices);
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(em.scene, geometry);
    rtcReleaseGeometry(geometry);
    rtcCommitScene(em.scene);
    if (rtcGetDeviceError(em.device) != RTC_ERROR_NONE)
        return make_error("dynamic-occlusion: Embree could not build the BVH of mesh '" + mesh.name + "'");

    DynamicVisibilityGrid grid;
    grid.mesh_name = mesh.name;
    grid.box = dynamic_grid_box(mesh);
    grid.resolution = settings.resolution;
    const uint32_t n = settings.resolution;
    grid.sh.assign(size_t(n) * n * n, glm::vec4(0.0f));
    const std::vector<glm::vec3> directions = fibonacci_directions(settings.rays);
    std::vector<glm::vec4> basis;
    for (const glm::vec3& d : directions) basis.push_back(shv::sh2_basis(d));
    const float weight = float(4.0 * 3.14159265358979323846 / double(directions.size()));

    std::atomic<uint32_t> next_slice{0}, interior{0};
    auto work = [&] {
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        for (uint32_t k = next_slice++; k < n; k = next_slice++)
            for (uint32_t j = 0; j < n; ++j)
                for (uint32_t i = 0; i < n; ++i) {
                    const glm::vec3 o = grid.texel_centre(i, j, k);
                    glm::vec4 sum(0.0f);
                    uint32_t back_hits = 0;
                    for (size_t r = 0; r < directions.size(); ++r) {
                        const glm::vec3& d = directions[r];
                        RTCRayHit rh{};
                        rh.ray.org_x = o.x, rh.ray.org_y = o.y, rh.ray.org_z = o.z;
                        rh.ray.dir_x = d.x, rh.ray.dir_y = d.y, rh.ray.dir_z = d.z;
                        rh.ray.tnear = 0.0f;
                        rh.ray.tfar = std::numeric_limits<float>::infinity();
                        rh.ray.mask = 0xffffffffu;
                        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
                        rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
                        rtcIntersect1(em.scene, &context, &rh);
                        if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) {
                            sum += basis[r];  // open
                        } else if (glm::dot(face_normal[rh.hit.primID], d) > 0.0f) {
                            ++back_hits;
                        }
                    }
                    glm::vec4& out = grid.sh[(size_t(k) * n + j) * n + i];
                    if (2 * back_hits >= directions.size()) {
                        out = glm::vec4(0.0f);
                        ++interior;
                    } else {
                        out = sum * weight;
                    }
                }
    };
    const uint32_t threads = std::clamp(std::thread::hardware_concurrency(), 1u, 2u);
    std::vector<std::thread> pool;
    for (uint32_t t = 1; t < threads; ++t) pool.emplace_back(work);
    work();
    for (auto& t : pool) t.join();
    grid.interior_texels = interior;
    grid.bake_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return grid;
}

}  // namespace cs
