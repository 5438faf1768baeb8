#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "core/output/vtk_xml.h"

namespace cs::test {
namespace {

namespace fs = std::filesystem;

// ---- A small reader for what write_vti / write_vtp produce ----------------------------------------

std::string read_file(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

std::string xml_unescape(const std::string& s) {
    static const std::pair<const char*, char> kEntities[] = {
        {"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}, {"&apos;", '\''}};
    std::string out;
    for (size_t i = 0; i < s.size();) {
        bool replaced = false;
        if (s[i] == '&') {
            for (const auto& [entity, c] : kEntities) {
                if (s.compare(i, std::strlen(entity), entity) == 0) {
                    out += c;
                    i += std::strlen(entity);
                    replaced = true;
                    break;
                }
            }
            if (!replaced) ADD_FAILURE() << "unknown entity at: " << s.substr(i, 8);
        }
        if (!replaced) out += s[i++];
    }
    return out;
}

using Attributes = std::map<std::string, std::string>;

// Attributes of the start tag whose '<' is at `at`; `end` gets the position after its '>'.
Attributes parse_tag(const std::string& xml, size_t at, size_t* end = nullptr) {
    Attributes attrs;
    size_t i = xml.find_first_of(" \t\n>/", at + 1);
    while (i < xml.size()) {
        while (i < xml.size() && std::isspace(static_cast<unsigned char>(xml[i]))) ++i;
        if (xml[i] == '>' || xml[i] == '/') break;
        const size_t eq = xml.find('=', i);
        const size_t q1 = xml.find('"', eq);
        const size_t q2 = xml.find('"', q1 + 1);
        EXPECT_NE(q2, std::string::npos) << "unterminated attribute";
        if (q2 == std::string::npos) break;
        const std::string name = xml.substr(i, eq - i);
        EXPECT_EQ(attrs.count(name), 0u) << "duplicate attribute " << name;
        attrs[name] = xml_unescape(xml.substr(q1 + 1, q2 - q1 - 1));
        i = q2 + 1;
    }
    if (end) *end = xml.find('>', i) + 1;
    return attrs;
}

size_t find_start_tag(const std::string& xml, const std::string& element, size_t from = 0) {
    for (size_t at = xml.find("<" + element, from); at != std::string::npos; at = xml.find("<" + element, at + 1)) {
        const char next = xml[at + 1 + element.size()];
        if (next == ' ' || next == '>' || next == '/' || next == '\n') return at;
    }
    return std::string::npos;
}

// Attributes of the first <element ...>; fails the test if there is none.
Attributes attributes_of(const std::string& xml, const std::string& element) {
    const size_t at = find_start_tag(xml, element);
    EXPECT_NE(at, std::string::npos) << "no <" << element << "> element";
    if (at == std::string::npos) return {};
    return parse_tag(xml, at);
}

// The text between <element ...> and </element> (the first one).
std::string section(const std::string& xml, const std::string& element) {
    const size_t at = find_start_tag(xml, element);
    EXPECT_NE(at, std::string::npos) << "no <" << element << "> element";
    if (at == std::string::npos) return {};
    size_t begin = 0;
    parse_tag(xml, at, &begin);
    const size_t end = xml.find("</" + element + ">", begin);
    EXPECT_NE(end, std::string::npos) << "<" << element << "> is not closed";
    return xml.substr(begin, end - begin);
}

std::vector<uint8_t> base64_decode(const std::string& text) {
    auto value = [](char c) -> int {
        if (c >= 'A' && c <= 'Z') return c - 'A';
        if (c >= 'a' && c <= 'z') return c - 'a' + 26;
        if (c >= '0' && c <= '9') return c - '0' + 52;
        if (c == '+') return 62;
        if (c == '/') return 63;
        return -1;
    };
    std::string s;
    for (char c : text)
        if (!std::isspace(static_cast<unsigned char>(c))) s += c;
    EXPECT_EQ(s.size() % 4, 0u) << "base64 length";
    std::vector<uint8_t> out;
    for (size_t i = 0; i + 4 <= s.size(); i += 4) {
        uint32_t v = 0;
        int pad = 0;
        for (int k = 0; k < 4; ++k) {
            const char c = s[i + k];
            if (c == '=') {
                ++pad;
                v <<= 6;
                continue;
            }
            EXPECT_EQ(pad, 0) << "base64 '=' before the end of a quantum";
            const int d = value(c);
            EXPECT_GE(d, 0) << "bad base64 character '" << c << "'";
            v = v << 6 | uint32_t(d < 0 ? 0 : d);
        }
        EXPECT_TRUE(pad == 0 || i + 4 == s.size()) << "base64 padding before the end: two streams?";
        out.push_back(uint8_t(v >> 16));
        if (pad < 2) out.push_back(uint8_t(v >> 8));
        if (pad < 1) out.push_back(uint8_t(v));
    }
    return out;
}

uint64_t le_u64(const uint8_t* p) {
    uint64_t v = 0;
    for (int b = 7; b >= 0; --b) v = v << 8 | p[b];
    return v;
}

struct DataArray {
    Attributes attrs;
    std::vector<uint8_t> payload;  // after the UInt64 header

    int components() const { return attrs.count("NumberOfComponents") ? std::stoi(attrs.at("NumberOfComponents")) : 1; }
    std::vector<uint32_t> float_bits() const {
        EXPECT_EQ(attrs.at("type"), "Float32");
        EXPECT_EQ(payload.size() % 4, 0u);
        std::vector<uint32_t> bits(payload.size() / 4);
        for (size_t i = 0; i < bits.size(); ++i)
            for (int b = 3; b >= 0; --b) bits[i] = bits[i] << 8 | payload[i * 4 + b];
        return bits;
    }
    std::vector<int64_t> int64s() const {
        EXPECT_EQ(attrs.at("type"), "Int64");
        EXPECT_EQ(payload.size() % 8, 0u);
        std::vector<int64_t> v(payload.size() / 8);
        for (size_t i = 0; i < v.size(); ++i) v[i] = int64_t(le_u64(&payload[i * 8]));
        return v;
    }
};

// Every <DataArray> in `xml`, decoded, with its UInt64 header checked against the payload.
std::vector<DataArray> data_arrays(const std::string& xml) {
    std::vector<DataArray> arrays;
    for (size_t at = find_start_tag(xml, "DataArray"); at != std::string::npos;
         at = find_start_tag(xml, "DataArray", at + 1)) {
        DataArray a;
        size_t begin = 0;
        a.attrs = parse_tag(xml, at, &begin);
        EXPECT_EQ(a.attrs["format"], "binary");
        const size_t end = xml.find("</DataArray>", begin);
        EXPECT_NE(end, std::string::npos);
        std::vector<uint8_t> bytes = base64_decode(xml.substr(begin, end - begin));
        EXPECT_GE(bytes.size(), 8u) << "no UInt64 header in " << a.attrs["Name"];
        if (bytes.size() >= 8) {
            EXPECT_EQ(le_u64(bytes.data()), bytes.size() - 8) << "header of " << a.attrs["Name"];
            a.payload.assign(bytes.begin() + 8, bytes.end());
        }
        arrays.push_back(std::move(a));
    }
    return arrays;
}

std::vector<uint32_t> bits_of(const std::vector<float>& values) {
    std::vector<uint32_t> bits;
    for (float v : values) bits.push_back(std::bit_cast<uint32_t>(v));
    return bits;
}

void expect_vtkfile_header(const std::string& xml, const char* type) {
    EXPECT_EQ(xml.rfind("<?xml version=\"1.0\"?>\n", 0), 0u);
    const Attributes f = attributes_of(xml, "VTKFile");
    EXPECT_EQ(f.at("type"), type);
    EXPECT_EQ(f.at("version"), "1.0");
    EXPECT_EQ(f.at("byte_order"), "LittleEndian");
    EXPECT_EQ(f.at("header_type"), "UInt64");
    EXPECT_EQ(f.count("compressor"), 0u);
    EXPECT_NE(xml.find("</VTKFile>"), std::string::npos);
}

void expect_error(const Status& s, const std::vector<std::string>& fragments) {
    ASSERT_FALSE(s.ok()) << "expected an error containing: " << fragments.front();
    for (const auto& f : fragments) EXPECT_NE(s.error().message.find(f), std::string::npos) << s.error().message;
}

// Awkward values that must survive bit-exactly: signed zeros, infinities, quiet and signalling
// NaNs with payloads, denormals, extremes.
std::vector<float> awkward_values(size_t n) {
    const float special[] = {0.0f,
                             -0.0f,
                             std::numeric_limits<float>::infinity(),
                             -std::numeric_limits<float>::infinity(),
                             std::bit_cast<float>(0x7fc00001u),
                             std::bit_cast<float>(0xffa5a5a5u),
                             std::bit_cast<float>(0x7f800001u),
                             std::numeric_limits<float>::denorm_min(),
                             -std::numeric_limits<float>::min(),
                             std::numeric_limits<float>::max(),
                             std::numeric_limits<float>::lowest(),
                             0.1f,
                             1.0f / 3.0f};
    std::vector<float> v(n);
    for (size_t i = 0; i < n; ++i)
        v[i] = i < std::size(special) ? special[i] : std::bit_cast<float>(uint32_t(0x9e3779b9u * (i + 1)));
    return v;
}

class VtkXml : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() / ("conescope-vtk_xml_test-" + std::to_string(getpid()) + "-" +
                                            ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override {
        std::error_code ec;
        fs::remove_all(dir_, ec);
    }
    std::string path(const std::string& name) const { return (dir_ / name).string(); }
    std::set<std::string> files() const {
        std::set<std::string> names;
        for (const auto& e : fs::directory_iterator(dir_)) names.insert(e.path().filename().string());
        return names;
    }

    fs::path dir_;
};

// ---- ImageData --------------------------------------------------------------------------------------

TEST_F(VtkXml, VtiGridAndCellArraysRoundTripBitExactly) {
    const std::array<int, 3> dims{3, 2, 4};
    const size_t cells = 3 * 2 * 4;
    const std::vector<VtkArray> arrays{{"density", 1, awkward_values(cells)},
                                       {"radiance", 4, awkward_values(cells * 4)},
                                       {"basis", 9, awkward_values(cells * 9)}};
    ASSERT_TRUE(write_vti(path("grid.vti"), dims, {-1.5f, 0.25f, 2.0f}, {0.5f, 0.25f, 0.125f}, arrays).ok());
    const std::string xml = read_file(path("grid.vti"));
    expect_vtkfile_header(xml, "ImageData");

    const Attributes image = attributes_of(xml, "ImageData");
    EXPECT_EQ(image.at("WholeExtent"), "0 3 0 2 0 4");
    EXPECT_EQ(image.at("Origin"), "-1.5 0.25 2");
    EXPECT_EQ(image.at("Spacing"), "0.5 0.25 0.125");
    EXPECT_EQ(attributes_of(xml, "Piece").at("Extent"), "0 3 0 2 0 4");
    EXPECT_EQ(attributes_of(xml, "CellData").at("Scalars"), "density");
    EXPECT_TRUE(data_arrays(section(xml, "PointData")).empty());

    const std::vector<DataArray> read = data_arrays(section(xml, "CellData"));
    EXPECT_EQ(data_arrays(xml).size(), read.size()) << "every array is cell data";
    ASSERT_EQ(read.size(), arrays.size());
    for (size_t i = 0; i < arrays.size(); ++i) {
        SCOPED_TRACE(arrays[i].name);
        EXPECT_EQ(read[i].attrs.at("Name"), arrays[i].name);
        EXPECT_EQ(read[i].attrs.at("type"), "Float32");
        EXPECT_EQ(read[i].components(), arrays[i].components);
        EXPECT_EQ(read[i].payload.size() / 4 / read[i].components(), cells) << "cell count";
        EXPECT_EQ(read[i].float_bits(), bits_of(arrays[i].values));
    }
}

TEST_F(VtkXml, VtiOriginAndSpacingReadBackAsTheSameFloats) {
    const glm::vec3 origin{0.1f, -1.0f / 3.0f, 1e-7f};
    const glm::vec3 spacing{0.05f, 1.0f / 7.0f, 3.0e5f};
    ASSERT_TRUE(write_vti(path("g.vti"), {1, 1, 1}, origin, spacing, {{"a", 1, {1.0f}}}).ok());
    const Attributes image = attributes_of(read_file(path("g.vti")), "ImageData");
    EXPECT_EQ(image.at("Spacing").substr(0, 5), "0.05 ") << "shortest round-trip text";
    for (const auto& [key, expected] : {std::pair{"Origin", origin}, std::pair{"Spacing", spacing}}) {
        std::istringstream in(image.at(key));
        std::string x, y, z, extra;
        in >> x >> y >> z;
        EXPECT_FALSE(in >> extra) << key;
        EXPECT_EQ(std::strtof(x.c_str(), nullptr), expected.x) << key;
        EXPECT_EQ(std::strtof(y.c_str(), nullptr), expected.y) << key;
        EXPECT_EQ(std::strtof(z.c_str(), nullptr), expected.z) << key;
    }
}

TEST_F(VtkXml, VtiBase64OfEveryLengthDecodes) {
    // Payloads of 12, 16 and 20 bytes with the header: all three base64 padding cases.
    for (int n = 1; n <= 6; ++n) {
        SCOPED_TRACE(n);
        const std::vector<float> values = awkward_values(size_t(n));
        ASSERT_TRUE(write_vti(path("line.vti"), {n, 1, 1}, {0, 0, 0}, {1, 1, 1}, {{"v", 1, values}}).ok());
        const std::vector<DataArray> read = data_arrays(read_file(path("line.vti")));
        ASSERT_EQ(read.size(), 1u);
        EXPECT_EQ(read[0].float_bits(), bits_of(values));
    }
}

TEST_F(VtkXml, VtiScalarsIsTheFirstArray) {
    ASSERT_TRUE(write_vti(path("a.vti"), {2, 1, 1}, {0, 0, 0}, {1, 1, 1},
                          {{"basis", 9, std::vector<float>(18)}, {"occupancy", 1, {0.0f, 1.0f}}})
                    .ok());
    EXPECT_EQ(attributes_of(read_file(path("a.vti")), "CellData").at("Scalars"), "basis");

    ASSERT_TRUE(write_vti(path("b.vti"), {2, 1, 1}, {0, 0, 0}, {1, 1, 1}, {}).ok());
    const std::string xml = read_file(path("b.vti"));
    EXPECT_EQ(attributes_of(xml, "CellData").count("Scalars"), 0u);
    EXPECT_TRUE(data_arrays(xml).empty());
}

TEST_F(VtkXml, ArrayNamesAreEscaped) {
    const std::string name = "a<b & \"c\" 'd'>";
    ASSERT_TRUE(write_vti(path("n.vti"), {1, 1, 1}, {0, 0, 0}, {1, 1, 1}, {{name, 1, {2.0f}}}).ok());
    const std::string xml = read_file(path("n.vti"));
    EXPECT_EQ(xml.find(name), std::string::npos) << "raw name in the XML";
    EXPECT_EQ(attributes_of(xml, "CellData").at("Scalars"), name);
    const std::vector<DataArray> read = data_arrays(xml);
    ASSERT_EQ(read.size(), 1u);
    EXPECT_EQ(read[0].attrs.at("Name"), name);
}

TEST_F(VtkXml, VtiBadInputsAreRefusedAndWriteNothing) {
    const std::string p = path("bad.vti");
    const glm::vec3 o{0, 0, 0}, s{1, 1, 1};
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    const std::vector<VtkArray> ok_arrays{{"density", 1, std::vector<float>(8)}};

    expect_error(write_vti(p, {0, 2, 2}, o, s, {}), {p, "dims (0, 2, 2)", ">= 1"});
    expect_error(write_vti(p, {2, -1, 2}, o, s, {}), {p, "dims (2, -1, 2)"});
    expect_error(write_vti(p, {2, 2, std::numeric_limits<int>::max()}, o, s, {}), {p, "dims"});
    expect_error(write_vti(p, {1 << 30, 1 << 30, 1 << 30}, o, s, {}), {p, "too many voxels"});
    expect_error(write_vti(p, {2, 2, 2}, {nan, 0, 0}, s, ok_arrays), {p, "origin (nan, 0, 0)", "not finite"});
    expect_error(write_vti(p, {2, 2, 2}, {0, -inf, 0}, s, ok_arrays), {p, "origin", "not finite"});
    expect_error(write_vti(p, {2, 2, 2}, o, {1, 0, 1}, ok_arrays), {p, "spacing (1, 0, 1)", "> 0"});
    expect_error(write_vti(p, {2, 2, 2}, o, {0, 1, 1}, ok_arrays), {p, "spacing (0, 1, 1)"});
    expect_error(write_vti(p, {2, 2, 2}, o, {1, 1, -0.0f}, ok_arrays), {p, "spacing (1, 1, -0)"});
    expect_error(write_vti(p, {2, 2, 2}, o, {1, 1, -0.5f}, ok_arrays), {p, "spacing"});
    expect_error(write_vti(p, {2, 2, 2}, o, {1, nan, 1}, ok_arrays), {p, "spacing", "finite"});
    expect_error(write_vti(p, {2, 2, 2}, o, {inf, 1, 1}, ok_arrays), {p, "spacing", "finite"});

    expect_error(write_vti(p, {2, 2, 2}, o, s, {{"density", 1, std::vector<float>(7)}}),
                 {p, "cell array 'density'", "has 7 values", "expected 8"});
    expect_error(write_vti(p, {2, 2, 2}, o, s, {{"density", 1, std::vector<float>(9)}}),
                 {p, "cell array 'density'", "has 9 values", "expected 8"});
    expect_error(write_vti(p, {2, 2, 2}, o, s, {ok_arrays[0], {"radiance", 4, std::vector<float>(8)}}),
                 {p, "cell array 'radiance'", "has 8 values", "expected 32", "8 voxels x 4 components"});
    expect_error(write_vti(p, {2, 2, 2}, o, s, {{"zero", 0, {}}}), {p, "cell array 'zero'", "0 components", "1..9"});
    expect_error(write_vti(p, {2, 2, 2}, o, s, {{"ten", 10, std::vector<float>(80)}}),
                 {p, "cell array 'ten'", "10 components", "1..9"});
    expect_error(write_vti(p, {2, 2, 2}, o, s, {{"", 1, std::vector<float>(8)}}), {p, "empty name"});
    expect_error(write_vti(p, {2, 2, 2}, o, s, {ok_arrays[0], ok_arrays[0]}), {p, "'density'", "more than once"});
    expect_error(write_vti(p, {2, 2, 2}, o, s, {{"a\nb", 1, std::vector<float>(8)}}), {p, "control character"});

    EXPECT_TRUE(files().empty()) << "a refused write leaves no file";
}

// ---- PolyData ---------------------------------------------------------------------------------------

TEST_F(VtkXml, VtpPointsTrianglesAndArraysRoundTrip) {
    const std::vector<glm::vec3> points{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5f, 0.5f, -0.1f}};
    const std::vector<uint32_t> triangles{0, 1, 4, 1, 2, 4, 2, 3, 4, 3, 0, 4};
    const std::vector<VtkArray> cell_arrays{{"area", 1, {0.25f, 0.25f, -0.0f, std::nanf("")}},
                                            {"tangent", 3, awkward_values(12)}};
    const std::vector<VtkArray> point_arrays{{"normal", 3, awkward_values(15)}};
    ASSERT_TRUE(write_vtp(path("mesh.vtp"), points, triangles, cell_arrays, point_arrays).ok());
    const std::string xml = read_file(path("mesh.vtp"));
    expect_vtkfile_header(xml, "PolyData");

    const Attributes piece = attributes_of(xml, "Piece");
    EXPECT_EQ(piece.at("NumberOfPoints"), "5");
    EXPECT_EQ(piece.at("NumberOfPolys"), "4");
    EXPECT_EQ(piece.at("NumberOfVerts"), "0");
    EXPECT_EQ(piece.at("NumberOfLines"), "0");
    EXPECT_EQ(piece.at("NumberOfStrips"), "0");

    const std::vector<DataArray> pts = data_arrays(section(xml, "Points"));
    ASSERT_EQ(pts.size(), 1u);
    EXPECT_EQ(pts[0].components(), 3);
    std::vector<float> xyz;
    for (const auto& p : points) xyz.insert(xyz.end(), {p.x, p.y, p.z});
    EXPECT_EQ(pts[0].float_bits(), bits_of(xyz));

    const std::vector<DataArray> polys = data_arrays(section(xml, "Polys"));
    ASSERT_EQ(polys.size(), 2u);
    EXPECT_EQ(polys[0].attrs.at("Name"), "connectivity");
    EXPECT_EQ(polys[1].attrs.at("Name"), "offsets");
    EXPECT_EQ(polys[0].int64s(), std::vector<int64_t>(triangles.begin(), triangles.end()));
    EXPECT_EQ(polys[1].int64s(), (std::vector<int64_t>{3, 6, 9, 12}));

    EXPECT_EQ(attributes_of(xml, "CellData").at("Scalars"), "area");
    const std::vector<DataArray> cells = data_arrays(section(xml, "CellData"));
    ASSERT_EQ(cells.size(), 2u);
    for (size_t i = 0; i < cells.size(); ++i) {
        EXPECT_EQ(cells[i].attrs.at("Name"), cell_arrays[i].name);
        EXPECT_EQ(cells[i].components(), cell_arrays[i].components);
        EXPECT_EQ(cells[i].payload.size() / 4 / cells[i].components(), 4u) << "one tuple per triangle";
        EXPECT_EQ(cells[i].float_bits(), bits_of(cell_arrays[i].values));
    }
    EXPECT_EQ(attributes_of(xml, "PointData").at("Scalars"), "normal");
    const std::vector<DataArray> pd = data_arrays(section(xml, "PointData"));
    ASSERT_EQ(pd.size(), 1u);
    EXPECT_EQ(pd[0].attrs.at("Name"), "normal");
    EXPECT_EQ(pd[0].components(), 3);
    EXPECT_EQ(pd[0].float_bits(), bits_of(point_arrays[0].values));
    EXPECT_EQ(data_arrays(xml).size(), 6u) << "points, connectivity, offsets, 2 cell arrays, 1 point array";
}

TEST_F(VtkXml, VtpEmptyMeshIsValid) {
    ASSERT_TRUE(write_vtp(path("empty.vtp"), {}, {}).ok());
    const std::string xml = read_file(path("empty.vtp"));
    EXPECT_EQ(attributes_of(xml, "Piece").at("NumberOfPoints"), "0");
    EXPECT_EQ(attributes_of(xml, "Piece").at("NumberOfPolys"), "0");
    const std::vector<DataArray> arrays = data_arrays(xml);
    ASSERT_EQ(arrays.size(), 3u);
    for (const auto& a : arrays) EXPECT_TRUE(a.payload.empty()) << a.attrs.at("Name");
}

TEST_F(VtkXml, VtpBadInputsAreRefusedAndWriteNothing) {
    const std::string p = path("bad.vtp");
    const std::vector<glm::vec3> points{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    const float nan = std::numeric_limits<float>::quiet_NaN();

    expect_error(write_vtp(p, points, {0, 1, 2, 0, 3, 4}), {p, "triangle 1 (0, 3, 4)", "point index 4", "4 points"});
    expect_error(write_vtp(p, points, {0, 1, 2, 0, 3}), {p, "5 indices", "multiple of 3"});
    expect_error(write_vtp(p, {{0, 0, 0}, {1, 0, 0}, {0, nan, 0}}, {0, 1, 2}), {p, "point 2 (0, nan, 0)", "not finite"});
    expect_error(write_vtp(p, {{0, 0, std::numeric_limits<float>::infinity()}}, {}), {p, "point 0", "not finite"});
    expect_error(write_vtp(p, points, {0, 1, 2, 0, 2, 3}, {{"area", 1, {1.0f}}}),
                 {p, "cell array 'area'", "has 1 value;", "expected 2", "2 triangles"});
    expect_error(write_vtp(p, points, {0, 1, 2}, {{"area", 1, {1.0f, 2.0f}}}), {p, "cell array 'area'", "expected 1"});
    expect_error(write_vtp(p, points, {0, 1, 2}, {}, {{"normal", 3, std::vector<float>(9)}}),
                 {p, "point array 'normal'", "has 9 values", "expected 12", "4 points x 3 components"});
    expect_error(write_vtp(p, points, {0, 1, 2}, {}, {{"wide", 12, std::vector<float>(48)}}),
                 {p, "point array 'wide'", "12 components"});

    EXPECT_TRUE(files().empty()) << "a refused write leaves no file";
}

// ---- Files ------------------------------------------------------------------------------------------

TEST_F(VtkXml, WritesLeaveNoTemporaryFilesAndReplaceOldFiles) {
    ASSERT_TRUE(write_vti(path("c.vti"), {1, 1, 1}, {0, 0, 0}, {1, 1, 1}, {{"v", 1, {1.0f}}}).ok());
    ASSERT_TRUE(write_vtp(path("m.vtp"), {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {0, 1, 2}).ok());
    EXPECT_EQ(files(), (std::set<std::string>{"c.vti", "m.vtp"}));

    ASSERT_TRUE(write_vti(path("c.vti"), {2, 1, 1}, {0, 0, 0}, {1, 1, 1}, {{"v", 1, {1.0f, 2.0f}}}).ok());
    EXPECT_EQ(attributes_of(read_file(path("c.vti")), "ImageData").at("WholeExtent"), "0 2 0 1 0 1");
    EXPECT_EQ(files(), (std::set<std::string>{"c.vti", "m.vtp"}));
}

TEST_F(VtkXml, MissingDirectoryIsAnErrorNamingThePath) {
    const std::string p = path("no/such/dir/c.vti");
    expect_error(write_vti(p, {1, 1, 1}, {0, 0, 0}, {1, 1, 1}, {}), {p});
    expect_error(write_vtp(path("no/such/dir/m.vtp"), {}, {}), {path("no/such/dir/m.vtp")});
    EXPECT_TRUE(files().empty());
}

}  // namespace
}  // namespace cs::test
