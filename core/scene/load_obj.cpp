// Wavefront OBJ + MTL scenes, read with tinyobjloader.
//
// - Materials are keyed on `usemtl` (tinyobjloader's per-face material ids), never on `g`/`o`
//   groups: many files (McGuire's Cornell box among them) put faces in the "wrong" group.
//   Kd -> albedo, Ke -> emission, and the specular terms (docs/pipeline-decisions.md, "The
//   material model"): `Pr` -> roughness and `Pm` -> metalness (the PBR extension, tinyobjloader's
//   `roughness` and `metallic`); without `Pr`, roughness from the Blinn-Phong exponent `Ns`:
//   alpha = sqrt(2 / (Ns + 2)), roughness = sqrt(alpha), Ns clamped to >= 0 (neither: roughness
//   1); `Ks` -> dielectric F0 = clamp(max(Ks), 0, 1) * 0.08 (Blender writes its Principled
//   "Specular" slider, 0.5 for F0 0.04, as Ks), so Ks 0 or none is no specular lobe. Pr or Pm
//   outside [0, 1] is refused (validate_scene). Everything else in the MTL (textures, Ka, d,
//   illum, ...) is ignored.
//   Faces before any `usemtl` get the default material (kDefaultMaterialName, albedo 0.8).
//   A `usemtl` naming a material no library defines is an error, as is an `mtllib` that
//   cannot be found (typos must not silently render grey).
// - Polygons are triangulated (tinyobjloader's fan/shortest-diagonal split).
// - Normals: the file's vertex normals where a face corner has one, else the flat face normal.
// - tinyobjloader accepts out-of-range vertex indices silently (and resolves negative, i.e.
//   relative, ones without checking), so this loader pre-scans the `f` lines itself and reports
//   the first bad reference with its face number and line before tinyobjloader sees the file.
// - One Mesh per tinyobjloader shape (per `g`/`o` group and material run), named after it.
// - The scene gets set_mesh_file_defaults(): a camera framing the bounds from in front (+z,
//   looking along -z, fov 50 deg), a dim sky (0.3, 0.3, 0.3) and a sun, so a bare OBJ renders.
#include "core/scene/scene.h"

#include <tiny_obj_loader.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

namespace cs {

namespace {

std::vector<std::string> split_ws(const std::string& line) {
    std::vector<std::string> out;
    std::istringstream is(line);
    std::string tok;
    while (is >> tok) {
        if (tok[0] == '#') break;
        out.push_back(tok);
    }
    return out;
}

// Parses a whole token as a (signed) integer.
bool parse_int(const std::string& s, long& out) {
    if (s.empty()) return false;
    errno = 0;
    char* end = nullptr;
    out = std::strtol(s.c_str(), &end, 10);
    return errno == 0 && end && *end == '\0';
}

// The file names of an `mtllib` line, split the way tinyobjloader's SplitString does: on
// spaces, a backslash making the next character literal.
std::vector<std::string> mtllib_names(const std::string& line) {
    std::vector<std::string> names;
    std::string cur;
    bool escaping = false;
    for (size_t i = line.find("mtllib") + 6; i < line.size(); ++i) {
        const char c = line[i];
        if (escaping) {
            escaping = false;
        } else if (c == '\\') {
            escaping = true;
            continue;
        } else if (c == ' ') {
            if (!cur.empty()) names.push_back(std::move(cur));
            cur.clear();
            continue;
        }
        cur.push_back(c);
    }
    if (!cur.empty()) names.push_back(std::move(cur));
    return names;
}

// tinyobjloader reads "nan", "inf" and other non-numbers in a `v` line as 0 without a word,
// and takes 1e30 as it is (the bounds and the camera framing then overflow), so the pre-scan
// checks the three coordinates of every vertex itself: each must be a number, finite and within
// kMaxSceneCoordinate. A fourth value (w) or vertex colours after them are left to tinyobjloader.
Status check_vertex_line(const std::string& path, const std::vector<std::string>& toks, long vertex,
                         size_t line_no) {
    const std::string where = path + ": vertex " + std::to_string(vertex) + " (line " + std::to_string(line_no) + ")";
    if (toks.size() < 4) {
        return make_error(where + ": has " + std::to_string(toks.size() - 1) + " coordinates; a vertex needs x, y and z");
    }
    static const char* kAxis[3] = {"x", "y", "z"};
    for (int k = 0; k < 3; ++k) {
        const std::string& t = toks[size_t(k) + 1];
        errno = 0;
        char* end = nullptr;
        const double d = std::strtod(t.c_str(), &end);
        // strtod reads hexadecimal floats, tinyobjloader does not (it would give 0).
        if (end == t.c_str() || *end != '\0' || t.find_first_of("xX") != std::string::npos) {
            return make_error(where + ": " + kAxis[k] + " coordinate '" + t + "' is not a number");
        }
        if (std::isnan(d) || (std::isinf(d) && errno != ERANGE)) {  // ERANGE: 1e400, too large
            return make_error(where + ": " + kAxis[k] + " coordinate '" + t + "' is not a finite number");
        }
        if (std::abs(d) > double(kMaxSceneCoordinate)) {
            return make_error(where + ": " + kAxis[k] + " coordinate " + t +
                              " is beyond the scene bound (each coordinate must be within [-1e6, 1e6] m)");
        }
    }
    return ok_status();
}

struct PreScan {
    size_t faces = 0;
    std::vector<std::pair<std::string, size_t>> usemtl;                // name, line
    std::vector<std::pair<std::vector<std::string>, size_t>> mtllibs;  // file names, line
};

// Checks every `f` line's references against the file's vertex, texture coordinate and normal
// counts, the way tinyobjloader resolves them (positive: 1-based into the whole file; negative:
// relative to the count read so far).
Status prescan_obj(const std::string& path, const std::string& text, PreScan& scan) {
    std::vector<std::string> lines;
    {
        std::istringstream is(text);
        std::string line;
        while (std::getline(is, line)) {
            if (!line.empty() && line.back() == '\r') line.pop_back();
            lines.push_back(std::move(line));
        }
    }
    long total[3] = {0, 0, 0};  // v, vt, vn
    for (const std::string& line : lines) {
        const auto toks = split_ws(line);
        if (toks.empty()) continue;
        if (toks[0] == "v") ++total[0];
        else if (toks[0] == "vt") ++total[1];
        else if (toks[0] == "vn") ++total[2];
    }

    static const char* kWhat[3] = {"vertex", "texture coordinate", "normal"};
    static const char* kPlural[3] = {"vertices", "texture coordinates", "normals"};
    long seen[3] = {0, 0, 0};
    for (size_t li = 0; li < lines.size(); ++li) {
        const auto toks = split_ws(lines[li]);
        if (toks.empty()) continue;
        const size_t line_no = li + 1;
        const std::string& key = toks[0];
        if (key == "v") {
            ++seen[0];
            if (auto st = check_vertex_line(path, toks, seen[0], line_no); !st) return st;
            continue;
        }
        if (key == "vt") { ++seen[1]; continue; }
        if (key == "vn") { ++seen[2]; continue; }
        if (key == "usemtl") {
            if (toks.size() >= 2) scan.usemtl.emplace_back(toks[1], line_no);
            continue;
        }
        if (key == "mtllib") {
            scan.mtllibs.emplace_back(mtllib_names(lines[li]), line_no);
            continue;
        }
        if (key != "f") continue;

        const size_t face = ++scan.faces;
        const std::string where =
            path + ": face " + std::to_string(face) + " (line " + std::to_string(line_no) + ")";
        if (toks.size() < 4) {
            return make_error(where + ": has " + std::to_string(toks.size() - 1) +
                              " vertices; a face needs at least 3");
        }
        for (size_t t = 1; t < toks.size(); ++t) {
            // Split "v", "v/vt", "v//vn" or "v/vt/vn".
            std::vector<std::string> parts;
            size_t start = 0;
            while (true) {
                const size_t slash = toks[t].find('/', start);
                parts.push_back(toks[t].substr(start, slash - start));
                if (slash == std::string::npos) break;
                start = slash + 1;
            }
            if (parts.size() > 3 || parts[0].empty()) {
                return make_error(where + ": bad vertex reference '" + toks[t] + "'");
            }
            for (size_t k = 0; k < parts.size(); ++k) {
                if (parts[k].empty()) {
                    if (k == 1 && parts.size() == 3) continue;  // "v//vn"
                    return make_error(where + ": bad vertex reference '" + toks[t] + "'");
                }
                long idx = 0;
                if (!parse_int(parts[k], idx)) {
                    return make_error(where + ": bad vertex reference '" + toks[t] + "'");
                }
                const bool ok = idx > 0 ? idx <= total[k] : (idx < 0 && seen[k] + idx >= 0);
                if (!ok) {
                    return make_error(where + ": " + kWhat[k] + " index " + std::to_string(idx) +
                                      " out of range (file has " + std::to_string(total[k]) + " " +
                                      kPlural[k] + ")");
                }
            }
        }
    }
    return ok_status();
}

// tinyobjloader gives Pr and Ns defaults (0 and 1) when a material has no such line, so which
// materials set them is read from the libraries here, by material name as tinyobjloader takes it
// (the rest of the `newmtl` line, trailing blanks trimmed).
struct MtlKeys {
    std::set<std::string> with_pr, with_ns;
};

void scan_mtl(const std::filesystem::path& file, MtlKeys& keys) {
    std::ifstream in(file, std::ios::binary);
    std::string line, current;
    bool named = false;
    while (std::getline(in, line)) {
        const size_t end = line.find_last_not_of(" \t\r\n");
        line.erase(end == std::string::npos ? 0 : end + 1);
        const size_t start = line.find_first_not_of(" \t");
        if (start == std::string::npos) continue;
        const std::string body = line.substr(start);
        auto key_is = [&](const char* key) {
            const size_t n = std::strlen(key);
            return body.compare(0, n, key) == 0 && body.size() > n && (body[n] == ' ' || body[n] == '\t');
        };
        if (key_is("newmtl")) {
            current = body.substr(7);
            named = true;
        } else if (named && key_is("Pr")) {
            keys.with_pr.insert(current);
        } else if (named && key_is("Ns")) {
            keys.with_ns.insert(current);
        }
    }
}

// Perceptual roughness of a Blinn-Phong exponent: the Beckmann-equivalent alpha sqrt(2 / (Ns + 2))
// (Walter et al. 2007's correspondence, which GGX shares near the peak), roughness = sqrt(alpha).
float roughness_from_ns(float ns) {
    const float alpha = std::sqrt(2.0f / (std::max(ns, 0.0f) + 2.0f));
    return std::clamp(std::sqrt(alpha), 0.0f, 1.0f);
}

std::string unique_name(std::string name, std::set<std::string>& used) {
    if (name == kDefaultMaterialName) name += "-file";
    std::string candidate = name;
    for (int i = 2; used.count(candidate); ++i) candidate = name + "-" + std::to_string(i);
    used.insert(candidate);
    return candidate;
}

Result<Scene> load_obj_impl(const std::string& path) {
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

    PreScan scan;
    if (auto st = prescan_obj(path, text, scan); !st) return st.error();
    if (scan.faces == 0) return make_error(path + ": no faces (an OBJ scene needs at least one 'f' line)");

    const std::filesystem::path dir = std::filesystem::path(path).parent_path();
    MtlKeys mtl_keys;
    for (const auto& [names, line] : scan.mtllibs) {
        if (names.empty()) {
            return make_error(path + ":" + std::to_string(line) + ": mtllib without a file name");
        }
        bool found = false;
        for (const std::string& n : names) {
            if (std::filesystem::exists(dir / n, ec)) {
                found = true;
                scan_mtl(dir / n, mtl_keys);
            }
        }
        if (!found) {
            std::string list;
            for (const std::string& n : names) list += (list.empty() ? "" : ", ") + (dir / n).string();
            return make_error(path + ":" + std::to_string(line) + ": material library not found: " + list);
        }
    }

    tinyobj::ObjReaderConfig config;
    config.triangulate = true;
    config.vertex_color = false;
    config.mtl_search_path = dir.empty() ? std::string("./") : dir.string();
    tinyobj::ObjReader reader;
    if (!reader.ParseFromFile(path, config)) {
        std::string err = reader.Error();
        while (!err.empty() && (err.back() == '\n' || err.back() == '\r')) err.pop_back();
        return make_error(path + ": " + (err.empty() ? std::string("cannot parse") : err));
    }
    const std::string& warn = reader.Warning();
    if (warn.find("Material file [") != std::string::npos ||
        warn.find("Failed to load material file") != std::string::npos) {
        std::string w = warn;
        while (!w.empty() && w.back() == '\n') w.pop_back();
        return make_error(path + ": material library not loaded: " + w);
    }

    const tinyobj::attrib_t& attrib = reader.GetAttrib();
    const auto& shapes = reader.GetShapes();
    const auto& obj_materials = reader.GetMaterials();

    Scene scene;
    scene.name = path;
    std::set<std::string> used_names;
    std::set<std::string> defined;
    for (const tinyobj::material_t& m : obj_materials) {
        defined.insert(m.name);
        Material mat;
        mat.name = unique_name(m.name.empty() ? std::string("material") : m.name, used_names);
        mat.albedo = glm::vec3(m.diffuse[0], m.diffuse[1], m.diffuse[2]);
        mat.emission = glm::vec3(m.emission[0], m.emission[1], m.emission[2]);
        if (mtl_keys.with_pr.count(m.name)) {
            mat.roughness = m.roughness;
        } else if (mtl_keys.with_ns.count(m.name)) {
            mat.roughness = roughness_from_ns(m.shininess);
        }
        mat.metalness = m.metallic;
        const float ks = std::max({m.specular[0], m.specular[1], m.specular[2]});
        mat.specular = std::clamp(ks, 0.0f, 1.0f) * 0.08f;
        scene.materials.push_back(mat);
    }
    for (const auto& [name, line] : scan.usemtl) {
        if (!defined.count(name)) {
            return make_error(path + ":" + std::to_string(line) + ": usemtl '" + name +
                              "' names a material that no material library defines");
        }
    }
    uint32_t default_material = UINT32_MAX;
    auto material_for = [&](int id) -> uint32_t {
        if (id >= 0 && static_cast<size_t>(id) < scene.materials.size()) return static_cast<uint32_t>(id);
        if (default_material == UINT32_MAX) {
            default_material = static_cast<uint32_t>(scene.materials.size());
            scene.materials.push_back({kDefaultMaterialName, glm::vec3(0.8f), glm::vec3(0.0f)});
        }
        return default_material;
    };

    const size_t nv = attrib.vertices.size() / 3, nn = attrib.normals.size() / 3;
    auto position = [&](int i) {
        return glm::vec3(attrib.vertices[3 * i], attrib.vertices[3 * i + 1], attrib.vertices[3 * i + 2]);
    };
    std::set<std::string> used_mesh_names;
    const std::string stem = std::filesystem::path(path).stem().string();
    for (size_t s = 0; s < shapes.size(); ++s) {
        const tinyobj::mesh_t& src = shapes[s].mesh;
        if (src.indices.empty()) continue;
        Mesh mesh;
        std::string base = shapes[s].name.empty() ? stem + "-" + std::to_string(s) : shapes[s].name;
        std::string name = base;
        for (int i = 2; used_mesh_names.count(name); ++i) name = base + "-" + std::to_string(i);
        used_mesh_names.insert(name);
        mesh.name = name;

        std::map<std::tuple<int, int, uint32_t>, uint32_t> shared;  // (v, vn, material) -> vertex
        size_t offset = 0;
        for (size_t f = 0; f < src.num_face_vertices.size(); ++f) {
            const size_t count = src.num_face_vertices[f];
            if (offset + count > src.indices.size()) {
                return make_error(path + ": internal: face data of shape '" + name + "' is truncated");
            }
            const int mat_id = f < src.material_ids.size() ? src.material_ids[f] : -1;
            const uint32_t material = material_for(mat_id);
            for (size_t k = 0; k < count; ++k) {
                const tinyobj::index_t& ix = src.indices[offset + k];
                if (ix.vertex_index < 0 || static_cast<size_t>(ix.vertex_index) >= nv ||
                    ix.normal_index >= static_cast<int>(nn)) {
                    return make_error(path + ": shape '" + name + "': vertex index " +
                                      std::to_string(ix.vertex_index + 1) + " out of range (file has " +
                                      std::to_string(nv) + " vertices)");
                }
            }
            // Fan-triangulate whatever tinyobjloader left (it already gives triangles).
            for (size_t k = 1; k + 1 < count; ++k) {
                const tinyobj::index_t corner[3] = {src.indices[offset], src.indices[offset + k],
                                                    src.indices[offset + k + 1]};
                const glm::vec3 p[3] = {position(corner[0].vertex_index), position(corner[1].vertex_index),
                                        position(corner[2].vertex_index)};
                glm::vec3 flat = glm::cross(p[1] - p[0], p[2] - p[0]);
                const float flat_len = glm::length(flat);
                flat = flat_len > 0.0f && std::isfinite(flat_len) ? flat / flat_len : glm::vec3(0, 1, 0);
                for (int c = 0; c < 3; ++c) {
                    glm::vec3 n = flat;
                    bool file_normal = false;
                    if (corner[c].normal_index >= 0) {
                        const int ni = corner[c].normal_index;
                        const glm::vec3 fn(attrib.normals[3 * ni], attrib.normals[3 * ni + 1],
                                           attrib.normals[3 * ni + 2]);
                        const float len = glm::length(fn);
                        if (len > 1e-12f && std::isfinite(len)) {
                            n = fn / len;
                            file_normal = true;
                        }
                    }
                    if (file_normal) {
                        const auto key = std::make_tuple(corner[c].vertex_index, corner[c].normal_index, material);
                        auto it = shared.find(key);
                        if (it != shared.end()) {
                            mesh.indices.push_back(it->second);
                            continue;
                        }
                        shared.emplace(key, static_cast<uint32_t>(mesh.vertices.size()));
                    }
                    mesh.indices.push_back(static_cast<uint32_t>(mesh.vertices.size()));
                    mesh.vertices.push_back({p[c], n, material});
                }
            }
            offset += count;
        }
        if (!mesh.indices.empty()) scene.meshes.push_back(std::move(mesh));
    }
    if (scene.meshes.empty()) return make_error(path + ": no faces with 3 or more vertices");

    set_mesh_file_defaults(scene);
    if (auto st = validate_scene(scene, path); !st) return st.error();
    return scene;
}

}  // namespace

Result<Scene> load_obj_scene(const std::string& path) {
    try {
        return load_obj_impl(path);
    } catch (const std::exception& e) {
        return make_error(path + ": " + e.what());
    } catch (...) {
        return make_error(path + ": unknown error while reading the OBJ");
    }
}

}  // namespace cs
