// JSON scene files: a mesh file plus camera, lights and parameter overrides.
//
//   {
//     "mesh": "town.glb",                      // required; .obj, .gltf or .glb, relative to this file
//     "default_albedo": [0.7, 0.7, 0.7],       // albedo of the mesh's default material (faces
//                                              // without a material); ignored if it has none
//     "default_roughness": 0.5,                // roughness of the same default material, [0, 1]
//     "materials": {"NAME": {"albedo": [r,g,b], "emission": [r,g,b], "roughness": 0.2,
//                            "metalness": 0.0, "specular": 0.04, "translucency": 0.5}},
//     "camera": {"eye": [x,y,z], "target": [x,y,z], "fov_y_deg": 50},
//     "sun": {"direction": [x,y,z],            // towards the sun; normalised on load
//             "irradiance": [r,g,b], "angular_diameter_deg": 0.53},
//     "sky": {"radiance": [r,g,b]},
//     "point_lights": [{"position": [x,y,z], "intensity": [r,g,b], "radius": 0.05}],
//     "particles": [{"name": "smoke",            // required, unique
//                    "position": [x,y,z], "radius": 0.3,   // a point or ball source, or
//                    "mesh": "NAME",                       // the surface of a mesh of the file
//                    "rate": 20, "lifetime": 4, "start": 0,           // 1/s, s, s
//                    "velocity": [0,1,0], "spread": 0.2,              // m/s
//                    "acceleration": [0,0.1,0],                       // m/s^2
//                    "size_start": 0.3, "size_end": 1.2,              // billboard half-width, m
//                    "albedo": [0.6,0.6,0.6], "opacity": 0.4}],       // [0,1]
//     "params": {"name": 1.5, "other": true, "mode": "fast"}
//   }
//
// Every key but "mesh" is optional; so is every key inside "camera", "sun" and "sky", which
// override the mesh file's defaults (set_mesh_file_defaults: camera framing the bounds, dim sky,
// a sun) one by one. To turn the default sun or sky off, give it a zero irradiance / radiance.
// In a point light "position" and "intensity" are required and "radius" defaults to 0.05 m;
// "point_lights" replaces the (empty) list of the mesh file. "params" values (numbers, booleans,
// strings) are kept as text in file order: strings as written, booleans as true/false, numbers
// as nlohmann's dump() prints them (the shortest text that reads back to the same double).
//
// Materials: "default_albedo" and "default_roughness" touch only the mesh's default material
// (kDefaultMaterialName, which faces without a material get), never the file's own materials,
// whose roughness their file gives (MTL Pr or Ns, glTF roughnessFactor): override those by name
// in "materials". Each "materials" entry names a material of the mesh file ("(default)" is the
// default material's name where it has one) and sets any of albedo ([0, 1] per channel),
// emission (>= 0), roughness, metalness, specular (the dielectric F0) and translucency (P23),
// each in [0, 1]; what it
// leaves out keeps the file's value. "materials" is applied after the default_* keys, so it wins for
// "(default)". A name the mesh file does not define is an error that lists the names it does.
//
// Particles (P22, core/scene/scene.h: ParticleEmitter): each entry needs a "name" and either
// "position" or "mesh" (not both); the rest default as ParticleEmitter does. Each error names the
// emitter by name and the field, as materials do: "'particles.dust.rate' must be > 0 ...".
//
// Unknown and duplicate keys are errors (typos must not pass silently), as are wrong types and
// out-of-range values; every error names the file and the key path, and parse errors give
// "<file>:<line>:<column>: <what>".
#include "core/scene/scene.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

namespace cs {

namespace {

using Json = nlohmann::ordered_json;

std::string describe(const Json& j) {
    switch (j.type()) {
        case Json::value_t::null: return "null";
        case Json::value_t::boolean: return "a boolean";
        case Json::value_t::number_integer:
        case Json::value_t::number_unsigned:
        case Json::value_t::number_float: return "a number";
        case Json::value_t::string: return "a string";
        case Json::value_t::array: return "an array of " + std::to_string(j.size());
        case Json::value_t::object: return "an object";
        default: return "an unsupported value";
    }
}

std::string vec_text(const glm::vec3& v) {
    std::ostringstream os;
    os << "[" << v.x << ", " << v.y << ", " << v.z << "]";
    return os.str();
}

// Thrown inside the parser of one file, caught in load_json_scene.
struct JsonError {
    std::string message;
};

class Reader {
public:
    explicit Reader(std::string file) : file_(std::move(file)) {}

    [[noreturn]] void fail(const std::string& what) const { throw JsonError{file_ + ": " + what}; }

    void check_keys(const Json& obj, const std::string& prefix, std::initializer_list<const char*> known) const {
        for (auto it = obj.begin(); it != obj.end(); ++it) {
            bool ok = false;
            for (const char* k : known) ok = ok || it.key() == k;
            if (!ok) {
                std::string list;
                for (const char* k : known) list += std::string(list.empty() ? "" : ", ") + k;
                fail("unknown key '" + prefix + it.key() + "' (known: " + list + ")");
            }
        }
    }

    const Json& object(const Json& j, const std::string& key) const {
        if (!j.is_object()) fail("'" + key + "' must be an object, got " + describe(j));
        return j;
    }

    float number(const Json& j, const std::string& key) const {
        if (!j.is_number()) fail("'" + key + "' must be a number, got " + describe(j));
        const double v = j.get<double>();
        if (!std::isfinite(v)) fail("'" + key + "' must be a finite number");
        return static_cast<float>(v);
    }

    glm::vec3 vec3(const Json& j, const std::string& key) const {
        if (!j.is_array() || j.size() != 3) fail("'" + key + "' must be an array of 3 numbers, got " + describe(j));
        glm::vec3 v;
        for (size_t i = 0; i < 3; ++i) {
            const std::string element = key + "[" + std::to_string(i) + "]";
            const Json& e = j[i];
            if (!e.is_number()) {
                const bool short_value = e.is_string() || e.is_boolean();  // arrays and objects may be long
                fail("'" + element + "' must be a number, got " + describe(e) + (short_value ? " " + e.dump() : ""));
            }
            const double d = e.get<double>();
            if (!std::isfinite(d)) fail("'" + element + "' must be a finite number");
            v[static_cast<int>(i)] = static_cast<float>(d);
        }
        return v;
    }

    glm::vec3 non_negative(const Json& j, const std::string& key) const {
        const glm::vec3 v = vec3(j, key);
        if (v.x < 0.0f || v.y < 0.0f || v.z < 0.0f) fail("'" + key + "' must not be negative, got " + vec_text(v));
        return v;
    }

    glm::vec3 unit_range(const Json& j, const std::string& key) const {
        const glm::vec3 v = vec3(j, key);
        for (int i = 0; i < 3; ++i) {
            if (v[i] < 0.0f || v[i] > 1.0f) fail("'" + key + "' must be in [0, 1] per channel, got " + vec_text(v));
        }
        return v;
    }

    float unit_number(const Json& j, const std::string& key) const {
        const float v = number(j, key);
        if (v < 0.0f || v > 1.0f) fail("'" + key + "' must be in [0, 1], got " + j.dump());
        return v;
    }

private:
    std::string file_;
};

// One entry of "materials": what it overrides of the named material.
struct MaterialOverride {
    std::string name;
    std::optional<glm::vec3> albedo, emission;
    std::optional<float> roughness, metalness, specular, translucency;
};

// Everything the JSON asks for, read and checked before the mesh is loaded.
struct Overrides {
    std::string mesh;
    std::optional<glm::vec3> default_albedo;
    std::optional<float> default_roughness;
    std::vector<MaterialOverride> materials;
    std::optional<glm::vec3> eye, target;
    std::optional<float> fov;
    std::optional<glm::vec3> sun_direction, sun_irradiance;
    std::optional<float> sun_diameter;
    std::optional<glm::vec3> sky_radiance;
    std::optional<std::vector<PointLight>> point_lights;
    std::vector<ParticleEmitter> particles;
    std::vector<std::pair<std::string, ParamText>> params;
};

// One "particles" entry; `key` is "particles[i]".
ParticleEmitter read_emitter(const Reader& r, const Json& j, const std::string& index_key) {
    const Json& obj = r.object(j, index_key);
    r.check_keys(obj, index_key + ".", {"name", "position", "radius", "mesh", "rate", "lifetime", "start", "velocity",
                                        "spread", "acceleration", "size_start", "size_end", "albedo", "opacity"});
    if (!obj.contains("name") || !obj["name"].is_string() || obj["name"].get<std::string>().empty())
        r.fail("'" + index_key + "' needs a 'name' (a non-empty string)");
    ParticleEmitter e;
    e.name = obj["name"].get<std::string>();
    // Keys name the emitter as materials do ("materials.NAME.albedo"): "particles.smoke.rate".
    const std::string key = "particles." + e.name;
    auto number = [&](const char* f, float& out, float lo, bool lo_open, const char* rule) {
        if (!obj.contains(f)) return;
        const std::string k = key + "." + f;
        const float v = r.number(obj[f], k);
        if (lo_open ? !(v > lo) : !(v >= lo)) r.fail("'" + k + "' must be " + rule + ", got " + obj[f].dump());
        out = v;
    };
    const bool has_position = obj.contains("position"), has_mesh = obj.contains("mesh");
    if (has_position == has_mesh)
        r.fail("'" + key + "' needs exactly one source: 'position' (a point or ball) or 'mesh' (a mesh's surface)");
    if (has_position) e.position = r.vec3(obj["position"], key + ".position");
    if (has_mesh) {
        if (!obj["mesh"].is_string() || obj["mesh"].get<std::string>().empty())
            r.fail("'" + key + ".mesh' must be a mesh name (a non-empty string), got " + describe(obj["mesh"]));
        e.mesh = obj["mesh"].get<std::string>();
    }
    number("radius", e.radius, 0.0f, false, ">= 0 metres");
    number("rate", e.rate_per_s, 0.0f, true, "> 0 particles per second");
    number("lifetime", e.lifetime_s, 0.0f, true, "> 0 seconds");
    if (obj.contains("start")) e.start_s = r.number(obj["start"], key + ".start");  // negative: pre-warmed
    number("spread", e.spread_mps, 0.0f, false, ">= 0 m/s");
    number("size_start", e.size_start_m, 0.0f, true, "> 0 metres");
    number("size_end", e.size_end_m, 0.0f, true, "> 0 metres");
    if (obj.contains("velocity")) e.velocity = r.vec3(obj["velocity"], key + ".velocity");
    if (obj.contains("acceleration")) e.acceleration = r.vec3(obj["acceleration"], key + ".acceleration");
    if (obj.contains("albedo")) e.albedo = r.unit_range(obj["albedo"], key + ".albedo");
    if (obj.contains("opacity")) e.opacity = r.unit_number(obj["opacity"], key + ".opacity");
    return e;
}

Overrides read_overrides(const Reader& r, const Json& root) {
    Overrides o;
    if (!root.is_object()) r.fail("the top level must be an object, got " + describe(root));
    r.check_keys(root, "", {"mesh", "default_albedo", "default_roughness", "materials", "camera", "sun", "sky",
                            "point_lights", "particles", "params"});

    if (!root.contains("mesh")) r.fail("missing required key 'mesh' (the .obj, .gltf or .glb file to load)");
    if (!root["mesh"].is_string()) r.fail("'mesh' must be a string, got " + describe(root["mesh"]));
    o.mesh = root["mesh"].get<std::string>();
    if (o.mesh.empty()) r.fail("'mesh' must not be empty");

    if (root.contains("default_albedo")) o.default_albedo = r.unit_range(root["default_albedo"], "default_albedo");
    if (root.contains("default_roughness")) {
        o.default_roughness = r.unit_number(root["default_roughness"], "default_roughness");
    }
    if (root.contains("materials")) {
        const Json& materials = r.object(root["materials"], "materials");
        for (auto it = materials.begin(); it != materials.end(); ++it) {
            const std::string key = "materials." + it.key();
            const Json& m = r.object(it.value(), key);
            r.check_keys(m, key + ".", {"albedo", "emission", "roughness", "metalness", "specular", "translucency"});
            MaterialOverride mo;
            mo.name = it.key();
            if (m.contains("albedo")) mo.albedo = r.unit_range(m["albedo"], key + ".albedo");
            if (m.contains("emission")) mo.emission = r.non_negative(m["emission"], key + ".emission");
            if (m.contains("roughness")) mo.roughness = r.unit_number(m["roughness"], key + ".roughness");
            if (m.contains("metalness")) mo.metalness = r.unit_number(m["metalness"], key + ".metalness");
            if (m.contains("specular")) mo.specular = r.unit_number(m["specular"], key + ".specular");
            if (m.contains("translucency")) mo.translucency = r.unit_number(m["translucency"], key + ".translucency");
            o.materials.push_back(std::move(mo));
        }
    }

    if (root.contains("camera")) {
        const Json& cam = r.object(root["camera"], "camera");
        r.check_keys(cam, "camera.", {"eye", "target", "fov_y_deg"});
        if (cam.contains("eye")) o.eye = r.vec3(cam["eye"], "camera.eye");
        if (cam.contains("target")) o.target = r.vec3(cam["target"], "camera.target");
        if (cam.contains("fov_y_deg")) {
            const float fov = r.number(cam["fov_y_deg"], "camera.fov_y_deg");
            if (!(fov > 0.0f && fov < 180.0f)) {
                r.fail("'camera.fov_y_deg' must be in (0, 180) degrees, got " + cam["fov_y_deg"].dump());
            }
            o.fov = fov;
        }
    }

    if (root.contains("sun")) {
        const Json& sun = r.object(root["sun"], "sun");
        r.check_keys(sun, "sun.", {"direction", "irradiance", "angular_diameter_deg"});
        if (sun.contains("direction")) {
            const glm::vec3 d = r.vec3(sun["direction"], "sun.direction");
            const float len = glm::length(d);
            if (!(len > 1e-12f) || !std::isfinite(len)) {
                r.fail("'sun.direction' must not be zero-length (it points towards the sun), got " + vec_text(d));
            }
            o.sun_direction = d / len;
        }
        if (sun.contains("irradiance")) o.sun_irradiance = r.non_negative(sun["irradiance"], "sun.irradiance");
        if (sun.contains("angular_diameter_deg")) {
            const float a = r.number(sun["angular_diameter_deg"], "sun.angular_diameter_deg");
            if (a < 0.0f || a >= 180.0f) {
                r.fail("'sun.angular_diameter_deg' must be in [0, 180) degrees, got " +
                       sun["angular_diameter_deg"].dump());
            }
            o.sun_diameter = a;
        }
    }

    if (root.contains("sky")) {
        const Json& sky = r.object(root["sky"], "sky");
        r.check_keys(sky, "sky.", {"radiance"});
        if (sky.contains("radiance")) o.sky_radiance = r.non_negative(sky["radiance"], "sky.radiance");
    }

    if (root.contains("point_lights")) {
        const Json& lights = root["point_lights"];
        if (!lights.is_array()) r.fail("'point_lights' must be an array, got " + describe(lights));
        std::vector<PointLight> list;
        for (size_t i = 0; i < lights.size(); ++i) {
            const std::string key = "point_lights[" + std::to_string(i) + "]";
            const Json& l = r.object(lights[i], key);
            r.check_keys(l, key + ".", {"position", "intensity", "radius"});
            if (!l.contains("position")) r.fail("'" + key + "' needs a 'position'");
            if (!l.contains("intensity")) r.fail("'" + key + "' needs an 'intensity'");
            PointLight light;
            light.position = r.vec3(l["position"], key + ".position");
            light.intensity = r.non_negative(l["intensity"], key + ".intensity");
            light.radius = 0.05f;
            if (l.contains("radius")) {
                light.radius = r.number(l["radius"], key + ".radius");
                if (light.radius < 0.0f) r.fail("'" + key + ".radius' must not be negative, got " + l["radius"].dump());
            }
            list.push_back(light);
        }
        o.point_lights = std::move(list);
    }

    if (root.contains("particles")) {
        const Json& list = root["particles"];
        if (!list.is_array()) r.fail("'particles' must be an array of emitters, got " + describe(list));
        std::set<std::string> names;
        for (size_t i = 0; i < list.size(); ++i) {
            ParticleEmitter e = read_emitter(r, list[i], "particles[" + std::to_string(i) + "]");
            if (!names.insert(e.name).second)
                r.fail("'particles[" + std::to_string(i) + "]': the name '" + e.name + "' is already used by another emitter");
            o.particles.push_back(std::move(e));
        }
    }

    if (root.contains("params")) {
        const Json& params = r.object(root["params"], "params");
        for (auto it = params.begin(); it != params.end(); ++it) {
            const Json& v = it.value();
            std::string text;
            if (v.is_string()) {
                text = v.get<std::string>();
            } else if (v.is_boolean()) {
                text = v.get<bool>() ? "true" : "false";
            } else if (v.is_number()) {
                if (v.is_number_float() && !std::isfinite(v.get<double>())) {
                    r.fail("'params." + it.key() + "' must be a finite number");
                }
                text = v.dump();
            } else {
                r.fail("'params." + it.key() + "' must be a number, a boolean or a string, got " + describe(v));
            }
            o.params.emplace_back(it.key(), std::move(text));
        }
    }
    return o;
}

// "[json.exception.parse_error.101] parse error at line 3, column 1: syntax error ..." -> the
// part after the position.
std::string parse_error_what(const std::string& what) {
    const size_t at = what.find("column ");
    if (at != std::string::npos) {
        const size_t colon = what.find(": ", at);
        if (colon != std::string::npos) return what.substr(colon + 2);
    }
    const size_t bracket = what.find("] ");
    return bracket != std::string::npos ? what.substr(bracket + 2) : what;
}

Result<Scene> load_json_impl(const std::string& path) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) return make_error(path + ": no such file");
    std::string text;
    {
        std::ifstream in(path, std::ios::binary);
        if (!in) return make_error(path + ": cannot open file");
        std::ostringstream ss;
        ss << in.rdbuf();
        text = ss.str();
    }

    // Track keys per object to catch duplicates (nlohmann keeps the last one silently).
    std::vector<std::set<std::string>> open_objects;
    std::string duplicate;
    const Json::parser_callback_t track = [&](int, Json::parse_event_t event, Json& parsed) {
        using E = Json::parse_event_t;
        if (event == E::object_start) {
            open_objects.emplace_back();
        } else if (event == E::object_end) {
            if (!open_objects.empty()) open_objects.pop_back();
        } else if (event == E::key && !open_objects.empty() && parsed.is_string()) {
            const std::string key = parsed.get<std::string>();
            if (!open_objects.back().insert(key).second && duplicate.empty()) duplicate = key;
        }
        return true;
    };

    Json root;
    try {
        root = Json::parse(text, track);
    } catch (const nlohmann::json::parse_error& e) {
        // e.byte is the 1-based offset of the character where parsing failed (one past the end
        // for a truncated file).
        const size_t offset = std::min(e.byte > 0 ? e.byte - 1 : 0, text.size());
        size_t line = 1, column = 1;
        for (size_t i = 0; i < offset; ++i) {
            if (text[i] == '\n') {
                ++line;
                column = 1;
            } else {
                ++column;
            }
        }
        return make_error(path + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " +
                          parse_error_what(e.what()));
    }
    if (!duplicate.empty()) return make_error(path + ": duplicate key '" + duplicate + "'");

    const Reader reader(path);
    Overrides o;
    try {
        o = read_overrides(reader, root);
    } catch (const JsonError& e) {
        return make_error(e.message);
    }

    std::filesystem::path mesh_path(o.mesh);
    if (mesh_path.is_relative()) mesh_path = std::filesystem::path(path).parent_path() / mesh_path;
    std::string ext = mesh_path.extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    Result<Scene> loaded = make_error("");
    if (ext == ".obj") {
        loaded = load_obj_scene(mesh_path.string());
    } else if (ext == ".gltf" || ext == ".glb") {
        loaded = load_gltf_scene(mesh_path.string());
    } else {
        return make_error(path + ": 'mesh' must name a .obj, .gltf or .glb file, got '" + o.mesh + "'");
    }
    if (!loaded) return make_error(path + ": 'mesh': " + loaded.error().message);
    Scene scene = std::move(loaded.value());
    scene.name = path;

    for (Material& m : scene.materials) {
        if (m.name != kDefaultMaterialName) continue;
        if (o.default_albedo) m.albedo = *o.default_albedo;
        if (o.default_roughness) m.roughness = *o.default_roughness;
    }
    for (const MaterialOverride& mo : o.materials) {
        auto found = std::find_if(scene.materials.begin(), scene.materials.end(),
                                  [&](const Material& m) { return m.name == mo.name; });
        if (found == scene.materials.end()) {
            std::string list;
            for (const Material& m : scene.materials) list += (list.empty() ? "'" : ", '") + m.name + "'";
            return make_error(path + ": 'materials." + mo.name + "': the mesh file '" + o.mesh +
                              "' has no material '" + mo.name + "' (its materials: " + list + ")");
        }
        if (mo.albedo) found->albedo = *mo.albedo;
        if (mo.emission) found->emission = *mo.emission;
        if (mo.roughness) found->roughness = *mo.roughness;
        if (mo.metalness) found->metalness = *mo.metalness;
        if (mo.specular) found->specular = *mo.specular;
        if (mo.translucency) found->translucency = *mo.translucency;
    }
    if (o.eye) scene.camera.eye = *o.eye;
    if (o.target) scene.camera.target = *o.target;
    if (o.fov) scene.camera.fov_y_deg = *o.fov;
    if (o.eye || o.target) {
        if (scene.camera.eye == scene.camera.target) {
            return make_error(path + ": 'camera.eye' and 'camera.target' are the same point " +
                              vec_text(scene.camera.eye));
        }
        // Keep near/far sensible for the new viewpoint.
        const Aabb b = scene.bounds();
        const float reach = glm::length(scene.camera.eye - 0.5f * (b.min + b.max)) + glm::length(b.extent());
        scene.camera.far_m = std::max(scene.camera.far_m, 2.0f * reach);
        const glm::vec3 view = glm::normalize(scene.camera.target - scene.camera.eye);
        if (glm::length(glm::cross(view, scene.camera.up)) < 1e-6f) {
            return make_error(path + ": the camera looks straight up or down ('camera.eye' to 'camera.target' is "
                              "parallel to +Y, the up vector)");
        }
    }
    if (o.sun_direction) scene.sun.direction = *o.sun_direction;
    if (o.sun_irradiance) scene.sun.irradiance = *o.sun_irradiance;
    if (o.sun_diameter) scene.sun.angular_diameter_deg = *o.sun_diameter;
    if (o.sky_radiance) scene.sky.radiance = *o.sky_radiance;
    if (o.point_lights) scene.point_lights = *o.point_lights;
    scene.params = std::move(o.params);
    scene.particles = std::move(o.particles);

    if (auto st = validate_scene(scene, path); !st) return st.error();
    return scene;
}

}  // namespace

Result<Scene> load_json_scene(const std::string& path) {
    try {
        return load_json_impl(path);
    } catch (const std::exception& e) {
        return make_error(path + ": " + e.what());
    } catch (...) {
        return make_error(path + ": unknown error while reading the JSON scene");
    }
}

}  // namespace cs
