#include "workbench/cli_values.h"

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <vector>

namespace cs {

namespace {

bool parse_double(const std::string& text, double& out) {
    if (text.empty()) return false;
    char* end = nullptr;
    out = std::strtod(text.c_str(), &end);
    return end == text.c_str() + text.size() && std::isfinite(out);
}

}  // namespace

Result<Size2D> parse_size(const std::string& flag, const std::string& text) {
    const auto x = text.find('x');
    const std::string expect = flag + " " + text + ": expected WIDTHxHEIGHT, e.g. 640x360, each from 16 to 8192";
    if (x == std::string::npos) return make_error(expect);
    double w, h;
    if (!parse_double(text.substr(0, x), w) || !parse_double(text.substr(x + 1), h)) return make_error(expect);
    if (w != std::floor(w) || h != std::floor(h) || w < 16 || h < 16 || w > 8192 || h > 8192) return make_error(expect);
    return Size2D{uint32_t(w), uint32_t(h)};
}

Result<glm::vec3> parse_vec3(const std::string& flag, const std::string& text) {
    std::vector<std::string> parts;
    std::stringstream ss(text);
    std::string part;
    while (std::getline(ss, part, ',')) parts.push_back(part);
    glm::vec3 v;
    if (parts.size() != 3) return make_error(flag + " " + text + ": expected three numbers X,Y,Z, e.g. 0,1.5,-4");
    for (int i = 0; i < 3; ++i) {
        double d;
        if (!parse_double(parts[i], d))
            return make_error(flag + " " + text + ": '" + parts[i] + "' is not a number (expected X,Y,Z)");
        v[i] = float(d);
    }
    return v;
}

}  // namespace cs
