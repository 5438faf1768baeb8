#include "core/reference/reference_scene.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/render/scene_gpu.h"  // tessellate_capsule: the capsule shape the G-buffer draws

namespace cs {

namespace {

// Capsules: the G-buffer draws them with 16 x 8 segments; the reference uses a finer
// tessellation, so its capsules are within 0.1 % of the true surface.
constexpr uint32_t kCapsuleSegments = 64, kCapsuleRings = 32;

void embree_error(void* user, RTCError, const char* message) {
    auto* last = static_cast<std::string*>(user);
    *last = message ? message : "unknown Embree error";
}

std::string& last_embree_error() {
    static thread_local std::string message;
    return message;
}

}  // namespace

ReferenceScene::~ReferenceScene() {
    if (rtc_scene_) rtcReleaseScene(rtc_scene_);
    if (device_) rtcReleaseDevice(device_);
}

Result<std::unique_ptr<ReferenceScene>> ReferenceScene::build(const Scene& scene, double t) {
    std::unique_ptr<ReferenceScene> rs(new ReferenceScene());
    rs->scene_ = scene;
    rs->device_ = rtcNewDevice(nullptr);
    if (!rs->device_)
        return make_error("reference: Embree could not start (rtcNewDevice: error " +
                          std::to_string(int(rtcGetDeviceError(nullptr))) + ")");
    rtcSetDeviceErrorFunction(rs->device_, embree_error, &last_embree_error());

    rs->materials_ = scene.materials;
    if (rs->materials_.empty()) rs->materials_.push_back(Material{});

    auto add_mesh = [&](const Mesh& mesh, const glm::mat4& to_world, uint32_t material_override, bool use_override) {
        const glm::mat3 normal_matrix = glm::transpose(glm::inverse(glm::mat3(to_world)));
        for (size_t i = 0; i + 2 < mesh.indices.size(); i += 3) {
            glm::vec3 p[3], n[3];
            uint32_t material = 0;
            for (int k = 0; k < 3; ++k) {
                const Vertex& v = mesh.vertices[mesh.indices[i + k]];
                p[k] = glm::vec3(to_world * glm::vec4(v.position, 1.0f));
                n[k] = glm::normalize(normal_matrix * v.normal);
                material = use_override ? material_override : v.material;
            }
            if (material >= rs->materials_.size()) material = 0;
            for (int k = 0; k < 3; ++k) {
                rs->positions_.push_back(p[k]);
                rs->normals_.push_back(n[k]);
                rs->extent_ = std::max({rs->extent_, std::abs(p[k].x), std::abs(p[k].y), std::abs(p[k].z)});
            }
            rs->triangle_material_.push_back(material);
        }
    };
    for (const Mesh& mesh : scene.meshes) {
        const glm::mat4 to_world = mesh.dynamic ? mesh.path.transform_at(t) : glm::mat4(1.0f);
        add_mesh(mesh, to_world, 0, false);
    }
    for (const Capsule& capsule : scene.capsules) {
        const uint32_t material = uint32_t(rs->materials_.size());
        rs->materials_.push_back({capsule.name, capsule.albedo, glm::vec3(0.0f)});
        const Mesh mesh = tessellate_capsule(capsule.radius, capsule.height, material, kCapsuleSegments, kCapsuleRings);
        // As the G-buffer places it (core/render/scene_gpu.cpp): rest at the base, then the path.
        const glm::mat4 to_world = glm::translate(glm::mat4(1.0f), capsule.base) * capsule.path.transform_at(t);
        add_mesh(mesh, to_world, material, true);
    }

    const size_t triangles = rs->triangle_material_.size();
    rs->rtc_scene_ = rtcNewScene(rs->device_);
    if (triangles > 0) {
        RTCGeometry geometry = rtcNewGeometry(rs->device_, RTC_GEOMETRY_TYPE_TRIANGLE);
        auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0,
                                                                     RTC_FORMAT_FLOAT3, 3 * sizeof(float), 3 * triangles));
        auto* indices = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0,
                                                                       RTC_FORMAT_UINT3, 3 * sizeof(uint32_t), triangles));
        if (!vertices || !indices) {
            rtcReleaseGeometry(geometry);
            return make_error("reference: Embree could not allocate the scene's " + std::to_string(triangles) +
                              " triangles (" + last_embree_error() + ")");
        }
        for (size_t i = 0; i < 3 * triangles; ++i) {
            vertices[3 * i] = rs->positions_[i].x;
            vertices[3 * i + 1] = rs->positions_[i].y;
            vertices[3 * i + 2] = rs->positions_[i].z;
            indices[i] = uint32_t(i);
        }
        rtcCommitGeometry(geometry);
        rtcAttachGeometry(rs->rtc_scene_, geometry);
        rtcReleaseGeometry(geometry);
    }
    rtcSetSceneBuildQuality(rs->rtc_scene_, RTC_BUILD_QUALITY_HIGH);
    rtcCommitScene(rs->rtc_scene_);
    if (rtcGetDeviceError(rs->device_) != RTC_ERROR_NONE)
        return make_error("reference: Embree failed to build the scene (" + last_embree_error() + ")");

    // Emissive triangles, for next-event estimation, chosen in proportion to their power.
    double total = 0.0;
    for (size_t i = 0; i < triangles; ++i) {
        const Material& m = rs->materials_[rs->triangle_material_[i]];
        const float power = m.emission.x + m.emission.y + m.emission.z;
        if (!(power > 0.0f)) continue;
        EmissiveTriangle e;
        e.a = rs->positions_[3 * i];
        e.b = rs->positions_[3 * i + 1];
        e.c = rs->positions_[3 * i + 2];
        const glm::vec3 cross = glm::cross(e.b - e.a, e.c - e.a);
        e.area = 0.5f * glm::length(cross);
        if (!(e.area > 0.0f)) continue;
        e.normal = cross / (2.0f * e.area);
        const glm::vec3 vertex_normals = rs->normals_[3 * i] + rs->normals_[3 * i + 1] + rs->normals_[3 * i + 2];
        if (glm::dot(e.normal, vertex_normals) < 0.0f) e.normal = -e.normal;
        e.radiance = m.emission;
        rs->emissive_.push_back(e);
        total += double(e.area) * power;
        rs->emissive_cdf_.push_back(float(total));
    }
    for (float& c : rs->emissive_cdf_) c = float(c / total);
    if (!rs->emissive_cdf_.empty()) rs->emissive_cdf_.back() = 1.0f;
    return rs;
}

ReferenceHit ReferenceScene::intersect(glm::vec3 o, glm::vec3 d, float t_near, float t_far) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit rh{};
    rh.ray.org_x = o.x;
    rh.ray.org_y = o.y;
    rh.ray.org_z = o.z;
    rh.ray.dir_x = d.x;
    rh.ray.dir_y = d.y;
    rh.ray.dir_z = d.z;
    rh.ray.tnear = t_near;
    rh.ray.tfar = t_far;
    rh.ray.mask = 0xffffffffu;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(rtc_scene_, &context, &rh);
    ReferenceHit h;
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return h;
    h.hit = true;
    h.t = rh.ray.tfar;
    h.triangle = rh.hit.primID;
    h.material = triangle_material_[h.triangle];
    const float u = rh.hit.u, v = rh.hit.v, w = 1.0f - u - v;
    const size_t i = 3 * size_t(h.triangle);
    const glm::vec3 &a = positions_[i], &b = positions_[i + 1], &c = positions_[i + 2];
    h.position = w * a + u * b + v * c;
    glm::vec3 n = w * normals_[i] + u * normals_[i + 1] + v * normals_[i + 2];
    const float len = glm::length(n);
    glm::vec3 ng = glm::normalize(glm::cross(b - a, c - a));
    if (!(len > 1e-8f)) n = ng;
    else n /= len;
    if (glm::dot(ng, n) < 0.0f) ng = -ng;
    h.geometric_normal = ng;
    h.shading_normal = n;
    return h;
}

bool ReferenceScene::occluded(glm::vec3 o, glm::vec3 d, float t_near, float t_far) const {
    if (!(t_far > t_near)) return false;
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRay ray{};
    ray.org_x = o.x;
    ray.org_y = o.y;
    ray.org_z = o.z;
    ray.dir_x = d.x;
    ray.dir_y = d.y;
    ray.dir_z = d.z;
    ray.tnear = t_near;
    ray.tfar = t_far;
    ray.mask = 0xffffffffu;
    rtcOccluded1(rtc_scene_, &context, &ray);
    return ray.tfar == -std::numeric_limits<float>::infinity();
}

}  // namespace cs
