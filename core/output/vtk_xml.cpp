#include "core/output/vtk_xml.h"

#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <set>
#include <type_traits>

#include "core/output/image_writer.h"

namespace cs {

namespace {

constexpr int kMaxComponents = 9;

// Shortest text that reads back as the same float (std::to_chars), e.g. 0.05f -> "0.05".
std::string fmt_float(float v) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}

std::string fmt_vec3(const glm::vec3& v) { return fmt_float(v.x) + " " + fmt_float(v.y) + " " + fmt_float(v.z); }

// For messages: "(1, nan, 2)".
std::string paren_vec3(const glm::vec3& v) {
    return "(" + fmt_float(v.x) + ", " + fmt_float(v.y) + ", " + fmt_float(v.z) + ")";
}

bool finite3(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

std::string xml_attr_escape(const std::string& s) {
    std::string out;
    out.reserve(s.size());
    for (char c : s) {
        switch (c) {
            case '&': out += "&amp;"; break;
            case '<': out += "&lt;"; break;
            case '>': out += "&gt;"; break;
            case '"': out += "&quot;"; break;
            case '\'': out += "&apos;"; break;
            default: out += c;
        }
    }
    return out;
}

// Checks one group of arrays (the cell arrays, or the point arrays) against the number of tuples
// they must have. `what` is "cell" or "point"; `tuple_noun` names a tuple in messages ("voxels").
Status validate_arrays(const std::string& path, const char* what, const std::vector<VtkArray>& arrays,
                       uint64_t tuples, const char* tuple_noun) {
    std::set<std::string> names;
    for (size_t i = 0; i < arrays.size(); ++i) {
        const VtkArray& a = arrays[i];
        const std::string label = std::string(what) + " array '" + a.name + "'";
        if (a.name.empty())
            return make_error(path + ": " + what + " array #" + std::to_string(i) + " has an empty name");
        for (unsigned char c : a.name)
            if (c < 0x20 || c == 0x7f) return make_error(path + ": " + label + ": name contains a control character");
        if (!names.insert(a.name).second)
            return make_error(path + ": " + label + " appears more than once among the " + what + " arrays");
        if (a.components < 1 || a.components > kMaxComponents)
            return make_error(path + ": " + label + " has " + std::to_string(a.components) +
                              " components; must be 1.." + std::to_string(kMaxComponents));
        const uint64_t expected = tuples * uint64_t(a.components);
        if (a.values.size() != expected)
            return make_error(path + ": " + label + " has " + std::to_string(a.values.size()) +
                              (a.values.size() == 1 ? " value; expected " : " values; expected ") +
                              std::to_string(expected) + " (" + std::to_string(tuples) + " " + tuple_noun + " x " +
                              std::to_string(a.components) + (a.components == 1 ? " component)" : " components)"));
    }
    return ok_status();
}

// Raw little-endian bytes of `count` values of T (float, int64_t), whatever the host's order.
template <typename T>
void append_le(std::vector<uint8_t>& bytes, const T* values, size_t count) {
    static_assert(std::is_trivially_copyable_v<T>);
    const size_t at = bytes.size();
    bytes.resize(at + count * sizeof(T));
    if constexpr (std::endian::native == std::endian::little) {
        if (count > 0) std::memcpy(bytes.data() + at, values, count * sizeof(T));
    } else {
        for (size_t i = 0; i < count; ++i) {
            uint8_t raw[sizeof(T)];
            std::memcpy(raw, &values[i], sizeof(T));
            for (size_t b = 0; b < sizeof(T); ++b) bytes[at + i * sizeof(T) + b] = raw[sizeof(T) - 1 - b];
        }
    }
}

void append_base64(std::string& out, const std::vector<uint8_t>& bytes) {
    static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    const size_t n = bytes.size();
    const size_t at = out.size();
    out.resize(at + (n + 2) / 3 * 4);
    char* o = out.data() + at;
    size_t i = 0;
    for (; i + 3 <= n; i += 3) {
        const uint32_t v = uint32_t(bytes[i]) << 16 | uint32_t(bytes[i + 1]) << 8 | bytes[i + 2];
        *o++ = kAlphabet[v >> 18 & 63];
        *o++ = kAlphabet[v >> 12 & 63];
        *o++ = kAlphabet[v >> 6 & 63];
        *o++ = kAlphabet[v & 63];
    }
    if (const size_t rest = n - i; rest > 0) {
        const uint32_t v = uint32_t(bytes[i]) << 16 | (rest == 2 ? uint32_t(bytes[i + 1]) << 8 : 0u);
        *o++ = kAlphabet[v >> 18 & 63];
        *o++ = kAlphabet[v >> 12 & 63];
        *o++ = rest == 2 ? kAlphabet[v >> 6 & 63] : '=';
        *o++ = '=';
    }
}

// A format="binary" DataArray element: base64 of [UInt64 payload byte count][payload] as one
// stream (how VTK's own writer encodes uncompressed data).
template <typename T>
void append_data_array(std::string& out, const std::string& indent, const char* type, const std::string& name,
                       int components, const std::vector<T>& values) {
    out += indent + "<DataArray type=\"" + type + "\" Name=\"" + xml_attr_escape(name) + "\"";
    if (components != 1) out += " NumberOfComponents=\"" + std::to_string(components) + "\"";
    out += " format=\"binary\">\n" + indent + "  ";
    std::vector<uint8_t> bytes;
    bytes.reserve(sizeof(uint64_t) + values.size() * sizeof(T));
    const uint64_t payload = uint64_t(values.size()) * sizeof(T);
    append_le(bytes, &payload, 1);
    append_le(bytes, values.data(), values.size());
    append_base64(out, bytes);
    out += "\n" + indent + "</DataArray>\n";
}

// <CellData ...> / <PointData ...> with its arrays; the first is the active Scalars (VTK 9 takes an
// array of any width as Scalars).
void append_attribute_data(std::string& out, const std::string& indent, const char* element,
                           const std::vector<VtkArray>& arrays) {
    out += indent + "<" + element;
    if (!arrays.empty()) out += " Scalars=\"" + xml_attr_escape(arrays.front().name) + "\"";  // what ParaView colours by
    out += ">\n";
    for (const VtkArray& a : arrays) append_data_array(out, indent + "  ", "Float32", a.name, a.components, a.values);
    out += indent + "</" + element + ">\n";
}

size_t estimated_size(const std::vector<VtkArray>& arrays) {
    size_t bytes = 0;
    for (const VtkArray& a : arrays) bytes += (a.values.size() * sizeof(float) + 8) * 4 / 3 + 256;
    return bytes;
}

const char* kFileHeader = "<?xml version=\"1.0\"?>\n";

std::string vtkfile_open(const char* type) {
    return std::string("<VTKFile type=\"") + type +
           "\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n";
}

}  // namespace

Status write_vti(const std::string& path, const std::array<int, 3>& dims, const glm::vec3& origin,
                 const glm::vec3& spacing, const std::vector<VtkArray>& cell_arrays) {
    const std::string dims_text =
        "(" + std::to_string(dims[0]) + ", " + std::to_string(dims[1]) + ", " + std::to_string(dims[2]) + ")";
    uint64_t cells = 1;
    for (int d : dims) {
        // Point extents run to d, and VTK stores d + 1 points per axis in an int.
        if (d < 1 || d == std::numeric_limits<int>::max())
            return make_error(path + ": dims " + dims_text + " must be >= 1 (and < 2^31 - 1) on every axis");
        if (cells > std::numeric_limits<uint64_t>::max() / uint64_t(kMaxComponents * sizeof(float)) / uint64_t(d))
            return make_error(path + ": dims " + dims_text + " give too many voxels");
        cells *= uint64_t(d);
    }
    if (!finite3(origin)) return make_error(path + ": origin " + paren_vec3(origin) + " is not finite");
    if (!finite3(spacing) || !(spacing.x > 0.0f && spacing.y > 0.0f && spacing.z > 0.0f))
        return make_error(path + ": spacing " + paren_vec3(spacing) + " must be finite and > 0 on every axis");
    if (Status s = validate_arrays(path, "cell", cell_arrays, cells, "voxels"); !s) return s;

    const std::string extent = "0 " + std::to_string(dims[0]) + " 0 " + std::to_string(dims[1]) + " 0 " +
                               std::to_string(dims[2]);
    std::string xml;
    xml.reserve(estimated_size(cell_arrays) + 1024);
    xml += kFileHeader;
    xml += vtkfile_open("ImageData");
    xml += "  <ImageData WholeExtent=\"" + extent + "\" Origin=\"" + fmt_vec3(origin) + "\" Spacing=\"" +
           fmt_vec3(spacing) + "\">\n";
    xml += "    <Piece Extent=\"" + extent + "\">\n";
    xml += "      <PointData>\n      </PointData>\n";
    append_attribute_data(xml, "      ", "CellData", cell_arrays);
    xml += "    </Piece>\n";
    xml += "  </ImageData>\n";
    xml += "</VTKFile>\n";
    return write_text_file(path, xml);
}

Status write_vtp(const std::string& path, const std::vector<glm::vec3>& points, const std::vector<uint32_t>& triangles,
                 const std::vector<VtkArray>& cell_arrays, const std::vector<VtkArray>& point_arrays) {
    for (size_t i = 0; i < points.size(); ++i)
        if (!finite3(points[i]))
            return make_error(path + ": point " + std::to_string(i) + " " + paren_vec3(points[i]) + " is not finite");
    if (triangles.size() % 3 != 0)
        return make_error(path + ": triangles has " + std::to_string(triangles.size()) +
                          " indices, which is not a multiple of 3");
    const size_t triangle_count = triangles.size() / 3;
    for (size_t t = 0; t < triangle_count; ++t) {
        for (int k = 0; k < 3; ++k) {
            const uint32_t index = triangles[t * 3 + k];
            if (index >= points.size())
                return make_error(path + ": triangle " + std::to_string(t) + " (" + std::to_string(triangles[t * 3]) +
                                  ", " + std::to_string(triangles[t * 3 + 1]) + ", " +
                                  std::to_string(triangles[t * 3 + 2]) + ") has point index " +
                                  std::to_string(index) + ", but there are " + std::to_string(points.size()) +
                                  " points");
        }
    }
    if (Status s = validate_arrays(path, "cell", cell_arrays, triangle_count, "triangles"); !s) return s;
    if (Status s = validate_arrays(path, "point", point_arrays, points.size(), "points"); !s) return s;

    std::vector<float> xyz;
    xyz.reserve(points.size() * 3);
    for (const glm::vec3& p : points) xyz.insert(xyz.end(), {p.x, p.y, p.z});
    std::vector<int64_t> connectivity(triangles.begin(), triangles.end());
    std::vector<int64_t> offsets(triangle_count);
    for (size_t t = 0; t < triangle_count; ++t) offsets[t] = int64_t(3 * (t + 1));  // end of each cell

    std::string xml;
    xml.reserve(estimated_size(cell_arrays) + estimated_size(point_arrays) +
                (xyz.size() * 4 + connectivity.size() * 8 + offsets.size() * 8) * 4 / 3 + 2048);
    xml += kFileHeader;
    xml += vtkfile_open("PolyData");
    xml += "  <PolyData>\n";
    xml += "    <Piece NumberOfPoints=\"" + std::to_string(points.size()) +
           "\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"" +
           std::to_string(triangle_count) + "\">\n";
    append_attribute_data(xml, "      ", "PointData", point_arrays);
    append_attribute_data(xml, "      ", "CellData", cell_arrays);
    xml += "      <Points>\n";
    append_data_array(xml, "        ", "Float32", "Points", 3, xyz);
    xml += "      </Points>\n";
    xml += "      <Polys>\n";
    append_data_array(xml, "        ", "Int64", "connectivity", 1, connectivity);
    append_data_array(xml, "        ", "Int64", "offsets", 1, offsets);
    xml += "      </Polys>\n";
    xml += "    </Piece>\n";
    xml += "  </PolyData>\n";
    xml += "</VTKFile>\n";
    return write_text_file(path, xml);
}

}  // namespace cs
