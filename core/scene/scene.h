// The scene model every pass reads: triangle meshes with per-material albedo and emission,
// point lights, a sun, a sky, capsules (the pipeline's stand-ins for characters, P20) and a
// camera.
//
// Units and spaces: world space is right-handed, metres, +Y up. Colours are linear RGB.
//   - Material emission and sky radiance are radiance (W / (sr m^2) per channel).
//   - Sun irradiance is irradiance at normal incidence (W / m^2); `direction` points towards the sun.
//   - Point-light intensity is radiant intensity (W / sr); irradiance at distance d is I / d^2.
// Animated things (dynamic meshes, capsules) follow a Path: a transform that is a function of
// time in seconds, so a frame's scene state is fully determined by (scene, time).
#pragma once

#include <glm/glm.hpp>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/result.h"

namespace cs {

// The material model (docs/pipeline-decisions.md, "The material model"): a Lambertian diffuse
// lobe of `albedo` plus a GGX specular lobe. The light transport today uses the diffuse lobe
// alone; the specular fields reach the G-buffer's `material` attachment for P24.
struct Material {
    std::string name;
    glm::vec3 albedo{0.8f};    // diffuse reflectance, [0,1] per channel (a metal's F0 where metalness 1)
    glm::vec3 emission{0.0f};  // emitted radiance
    float roughness = 1.0f;    // perceptual roughness, [0,1]; GGX alpha = roughness^2
    float metalness = 0.0f;    // [0,1]; F0 = mix(vec3(specular), albedo, metalness)
    // Dielectric reflectance at normal incidence (F0), [0,1]; 0.04 for plastic or glass. The
    // default 0 means no specular lobe: a material that says nothing is Lambertian, as every
    // scene was before the specular terms (and as the Embree reference still is).
    float specular = 0.0f;
    // P23's subsurface look, [0,1]: how much of the light falling on the object's back comes
    // through it towards the viewer (frosted by its screen-space thickness; subsurface.comp).
    // 0, the default, is an opaque surface: the image of before P23, bit for bit.
    float translucency = 0.0f;
};

struct Vertex {
    glm::vec3 position{0.0f};  // object space, metres
    glm::vec3 normal{0.0f, 1.0f, 0.0f};  // object space, unit length
    uint32_t material = 0;     // index into Scene::materials
};

// A closed or open polyline of waypoints walked at constant speed. The object faces its
// direction of travel (yaw about +Y) when `face_travel` is set. An empty path is the identity.
// transform_at(t) = translate(position(t) + bob(t)) * rotate_y(yaw(t)): the object's own +Z axis
// points along the horizontal direction of travel; position(0) is the first waypoint.
struct Path {
    std::vector<glm::vec3> waypoints;  // world-space offsets added to the object's rest position
    float speed_mps = 1.0f;            // metres per second along the polyline
    bool loop = true;                  // closed loop; otherwise ping-pong
    bool face_travel = false;
    float bob_height = 0.0f;           // vertical sine bob amplitude, metres (for floating objects)
    float bob_period_s = 0.0f;

    bool empty() const { return waypoints.empty(); }
    // Object-to-world transform at time t (seconds).
    glm::mat4 transform_at(double t_seconds) const;
};

struct Mesh {
    std::string name;
    std::vector<Vertex> vertices;
    std::vector<uint32_t> indices;  // triangle list, 3 per triangle, each < vertices.size()
    // Static meshes never move (voxelized once per level, P7). Dynamic meshes follow `path`;
    // they are drawn but not voxelized (P7 voxelizes static geometry only): they occlude the
    // cones through their baked SH visibility (P21, pass dynamic-occlusion).
    bool dynamic = false;
    Path path;

    size_t triangle_count() const { return indices.size() / 3; }
};

// A character stand-in: a capsule from `base` to `base + (0, height, 0)` of `radius` in its own
// space, moved by `path`. Characters are rendered but not voxelized (P20).
struct Capsule {
    std::string name;
    glm::vec3 base{0.0f};  // world position of the bottom sphere's centre at rest
    float height = 1.0f;   // distance between the two sphere centres, metres
    float radius = 0.3f;
    glm::vec3 albedo{0.7f};
    Path path;

    // World-space centres of the two end spheres at time t: a = base + the path's translation
    // at t, b = a + (0, height, 0) (the path's yaw turns the capsule about its own axis).
    void endpoints_at(double t_seconds, glm::vec3& a, glm::vec3& b) const;
};

// A particle emitter (P22): smoke, dust. Particles are born at a fixed rate on a fixed timeline
// (particle k of an emitter is born at t = start_s + k / rate_per_s), so the particles of a frame
// are a pure function of (scene, t): simulate_particles (core/scene/particles.h) gives the same
// particles, bit for bit, for the same t. Each particle's randomness (spawn point, velocity
// spread) comes from a counter-based hash of (emitter index, k), never from a running generator.
//
// Source: a point or sphere around `position` (moved by `path`, evaluated at the birth time; dust
// at a walker's feet follows the walker's path), or the surface of the mesh named `mesh` (its rest
// pose for a static mesh, its path at the birth time for a dynamic one), picked area-weighted.
// Motion: x(age) = x0 + v0 age + 0.5 acceleration age^2 (closed form: no state between frames).
struct ParticleEmitter {
    std::string name;
    glm::vec3 position{0.0f};     // world space, metres (offset by path.transform_at(birth))
    float radius = 0.0f;          // spawn within a sphere of this radius, metres (0: the point)
    std::string mesh;             // non-empty: spawn on this mesh's surface instead (position unused)
    Path path;                    // moves the point source; empty is the identity
    float rate_per_s = 10.0f;     // particles born per second, > 0
    float lifetime_s = 2.0f;      // each particle lives this long, > 0
    float start_s = 0.0f;         // the first particle is born at this time, s; negative: already running
                                  // at t = 0 (pre-warmed: at t = 0 the emitter shows -start_s of history)
    glm::vec3 velocity{0.0f, 1.0f, 0.0f};    // initial velocity, m/s
    float spread_mps = 0.2f;      // a random velocity in a ball of this radius is added, m/s, >= 0
    glm::vec3 acceleration{0.0f}; // constant (buoyancy, gravity), m/s^2
    float size_start_m = 0.2f;    // billboard half-width at birth, metres, > 0
    float size_end_m = 0.6f;      // ... at the end of life (linear in between), > 0
    glm::vec3 albedo{0.6f};       // single-scattering albedo, [0, 1] per channel
    float opacity = 0.5f;         // peak opacity, [0, 1]; fades in over the first 10 % of life, out over the last 30 %
};

struct PointLight {
    glm::vec3 position{0.0f};
    glm::vec3 intensity{0.0f};  // W / sr
    float radius = 0.0f;        // emitter radius, metres (also the near clamp of 1/d^2)
};

struct Sun {
    glm::vec3 direction{0.0f, 1.0f, 0.0f};  // unit vector towards the sun
    glm::vec3 irradiance{0.0f};             // W / m^2 at normal incidence
    float angular_diameter_deg = 0.53f;
};

struct Sky {
    glm::vec3 radiance{0.0f};  // uniform sky radiance
};

struct Camera {
    glm::vec3 eye{0.0f, 1.0f, 5.0f};
    glm::vec3 target{0.0f};
    glm::vec3 up{0.0f, 1.0f, 0.0f};
    float fov_y_deg = 60.0f;
    float near_m = 0.1f;
    float far_m = 1000.0f;
};

// A parameter value as written in a scene file's "params" or on the command line; the
// parameter registry (core/params.h) checks it against the parameter's declared type.
using ParamText = std::string;

struct Aabb {
    glm::vec3 min{1e30f};
    glm::vec3 max{-1e30f};
    void extend(const glm::vec3& p) { min = glm::min(min, p); max = glm::max(max, p); }
    bool empty() const { return min.x > max.x; }
    glm::vec3 extent() const { return empty() ? glm::vec3(0.0f) : max - min; }
};

struct Scene {
    std::string name;  // "demo", "cornell", "cornell-mirror", a probe's name, or the file's path
    std::vector<Material> materials;
    std::vector<Mesh> meshes;
    std::vector<Capsule> capsules;
    std::vector<PointLight> point_lights;
    std::vector<ParticleEmitter> particles;  // P22; empty: no particle pass output at all
    Sun sun;
    Sky sky;
    Camera camera;
    // Parameter overrides the scene asks for, as name -> value text, in file order.
    std::vector<std::pair<std::string, ParamText>> params;

    // World-space bounds of all meshes at rest (t = 0) and capsules at rest.
    Aabb bounds() const;
    size_t triangle_count() const;
};

// Built-in scenes. Both are deterministic: the same call gives the same scene bit for bit.
//   demo:    a small town on hills (> 100 m across): heightfield landscape, buildings, arches and
//            walls in coloured albedo, point lights, sun and sky, three walking capsule
//            characters and two moving objects.
//   cornell: the Cornell box from Cornell's published measurements (millimetres converted to
//            metres), lit only by its emissive ceiling light.
//   cornell-mirror: the same box with the tall block a mirror (material "mirror": albedo 0.95,
//            metalness 1, roughness 0.02); the walls, the short block and the light unchanged.
Scene make_demo_scene();
Scene make_cornell_scene();
Scene make_cornell_mirror_scene();

// The built-in scene names (besides the probes, probe_scenes.h): "demo", "cornell",
// "cornell-mirror". make_builtin_scene(name) makes one; for other names it returns an error.
bool is_builtin_scene_name(const std::string& name);
Result<Scene> make_builtin_scene(const std::string& name);

// Loads a scene by name or path: "demo", "cornell", "cornell-mirror", a probe scene, or a file
// ending in .obj, .gltf, .glb or .json. Errors name the file and, where known, the line or byte offset and what was wrong.
Result<Scene> load_scene(const std::string& name_or_path);

Result<Scene> load_obj_scene(const std::string& path);
Result<Scene> load_gltf_scene(const std::string& path);
Result<Scene> load_json_scene(const std::string& path);

// The largest magnitude a scene position (vertex, capsule, point light, camera) may have, in
// metres. Far beyond any scene this workbench is for (the demo is ~100 m across), and small
// enough that bounds, camera framing and voxel coordinates stay finite and float-precise
// (float spacing at 1e6 is 0.06 m); a vertex at 1e30 once overflowed the camera framing.
inline constexpr float kMaxSceneCoordinate = 1e6f;

// Checks invariants every pass relies on (indices in range, materials in range, finite
// numbers, positions within kMaxSceneCoordinate, unit-ish normals); loaders call it, so a Scene
// that came from load_scene is valid.
Status validate_scene(const Scene& scene, const std::string& source);

// --- Helpers the loaders share (usable by tools too) ---

// The material that mesh loaders give faces without one (OBJ faces before any `usemtl`, glTF
// primitives without a material). A JSON scene's "default_albedo" replaces its albedo. File
// materials with this name are renamed, so the name identifies it.
inline constexpr const char* kDefaultMaterialName = "(default)";

// A camera that frames `bounds` from in front (+z side), looking along -z, with the bounding
// sphere filling the vertical field of view; near/far scale with the bounds.
Camera camera_framing(const Aabb& bounds, float fov_y_deg);

// Defaults for scenes that come from a bare mesh file (OBJ, glTF), which carry no lights or
// camera of their own, so that they render as loaded:
//   camera: camera_framing(bounds, 50 deg), looking along -z from in front;
//   sky:    dim uniform radiance (0.3, 0.3, 0.3);
//   sun:    direction normalize(0.4, 0.8, 0.3), irradiance (2.5, 2.5, 2.5), 0.53 deg.
// A JSON scene overrides any of these.
void set_mesh_file_defaults(Scene& scene);

}  // namespace cs
