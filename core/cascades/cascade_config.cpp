#include "core/cascades/cascade_config.h"

#include <bit>
#include <cmath>

namespace cs {

float CascadeConfig::level_voxel_size(int level) const { return voxel_size * std::pow(ratio, float(level)); }

namespace {

const IntParam kCount{"cascades.count", 6, 1, 8, "number of voxel cascade levels (P1)"};
const IntParam kResolution{"cascades.resolution", 32, 8, 64, "voxels per axis in each level (P1); a multiple of 8"};
const FloatParam kVoxelSize{"cascades.voxel_size", 0.4, 0.01, 100.0, "voxel edge of level 0, metres (P1)"};
const FloatParam kRatio{"cascades.ratio", 2.0, 1.25, 4.0, "voxel size ratio between consecutive levels (P1)"};
const ChoiceParam kSchedule{"cascades.schedule", "ctz", {"ctz", "round-robin", "all"},
                            "which levels update each frame (P5): ctz (one a frame, level l every 2^(l+1) frames), "
                            "round-robin, or all every frame"};
const FloatParam kFarSplit{"cascades.far_split", 4.0, 1.0, 32.0,
                           "distance, in voxels of the level, where the far-cone texture takes over (P14, P18)"};
const FloatParam kCentreAhead{"cascades.centre_ahead", 0.0, 0.0, 1000.0,
                              "metres along the view direction the levels are centred (P1: 0, the eye); for a "
                              "camera that looks at a small scene from outside it, so level 0 holds what is seen"};
const BoolParam kPaused{"cascades.paused", false,
                        "skip every cascade-update pass; the cascades keep their state (benchmarks, inspection)",
                        Liveness::Live};
const BoolParam kFreezeLight{"cascades.debug_freeze_light", false,
                             "DEBUG: skip cascade-light, -propagate, -precombine and -far (scrolling and voxelization "
                             "still run), to inspect what scrolling alone does",
                             Liveness::Live};
const FloatParam kBoostScale{"bounce.boost_scale", 10.0, 0.0, 100.0,
                             "P11: bounce_diff = min(scale * max(second - first, 0), ...)"};
const FloatParam kBoostLimit{"bounce.boost_limit", 0.5, 0.0, 10.0, "P11: ... limit * second bounce)"};
const BoolParam kInfinite{"bounce.infinite", true,
                          "Bounce-Bounce gathers last step's Bounce-Bounce (every bounce, one more per update of the "
                          "level); false: the talk's direct + 1st + 2nd bounce + the P11 boost"};

}  // namespace

void declare_cascade_params(ParamRegistry& p) {
    kCount.declare(p);
    kResolution.declare(p);
    kVoxelSize.declare(p);
    kRatio.declare(p);
    kSchedule.declare(p);
    kFarSplit.declare(p);
    kCentreAhead.declare(p);
    kPaused.declare(p);
    kFreezeLight.declare(p);
    kBoostScale.declare(p);
    kBoostLimit.declare(p);
    kInfinite.declare(p);
}

CascadeConfig cascade_config_from(const ParamRegistry& p) {
    CascadeConfig c;
    c.count = kCount.read(p);
    c.resolution = kResolution.read(p) / 8 * 8;
    c.voxel_size = kVoxelSize.read(p);
    c.ratio = kRatio.read(p);
    c.schedule = kSchedule.choices[kSchedule.read(p)];
    c.far_split_voxels = kFarSplit.read(p);
    c.centre_ahead = kCentreAhead.read(p);
    c.debug_freeze_light = kFreezeLight.read(p);
    c.boost_scale = kBoostScale.read(p);
    c.boost_limit = kBoostLimit.read(p);
    c.infinite_bounces = kInfinite.read(p);
    return c;
}

CascadeLiveSettings CascadeLiveSettings::read(const ParamRegistry& p) { return {kPaused.read(p), kFreezeLight.read(p)}; }

std::vector<int> levels_for_frame(const std::string& schedule, uint64_t frame, int count) {
    if (count <= 1) return {0};
    if (schedule == "all") {
        std::vector<int> all;
        for (int l = 0; l < count; ++l) all.push_back(l);
        return all;
    }
    if (schedule == "round-robin") return {int(frame % uint64_t(count))};
    const uint32_t mask = ~((1u << (count - 1)) - 1u);  // caps the result at count - 1
    return {std::countr_zero(uint32_t(frame) | mask)};
}

int max_levels_per_frame(const std::string& schedule, int count) {
    return schedule == "all" ? std::max(count, 1) : 1;
}

glm::vec3 cascade_centre(const CascadeConfig& config, const glm::vec3& eye, const glm::vec3& view_direction) {
    if (config.centre_ahead == 0.0f) return eye;
    const float length = glm::length(view_direction);
    if (!(length > 0.0f)) return eye;  // a degenerate camera has no direction to move along
    return eye + view_direction * (config.centre_ahead / length);
}

glm::ivec3 level_min_index(const CascadeConfig& config, int level, const glm::vec3& camera) {
    const float s = config.level_voxel_size(level);
    // Snapped to whole voxels of the level (P6), so data scrolls by whole voxels.
    const glm::ivec3 centre(glm::floor(camera / s));
    return centre - glm::ivec3(config.resolution / 2);
}

const std::array<glm::vec3, kCascadeDirections>& cascade_directions() {
    // Found by minimising the design energy sum_{i,j} sum_{l=1..5} (2l+1) P_l(x_i . x_j), which
    // is zero exactly for a 5-design (Delsarte, Goethals, Seidel); the residual here is ~1e-8.
    // tests/unit/cascade_config_test checks the design property numerically.
    static const std::array<glm::vec3, kCascadeDirections> dirs = {{
        {-0.540574639f, 0.838371268f, -0.070090493f}, {-0.658124214f, -0.710241280f, 0.249859646f},
        {0.388024039f, -0.205561979f, 0.898432868f},  {0.351197110f, 0.907535847f, -0.230302574f},
        {-0.976463902f, 0.136789912f, 0.166753613f},  {0.265228030f, -0.214352328f, -0.940057005f},
        {-0.462909914f, -0.087430408f, 0.882082952f}, {-0.190342522f, 0.507344832f, -0.840458771f},
        {0.821262534f, 0.258764322f, -0.508496682f},  {0.625877601f, 0.584075796f, 0.516848811f},
        {-0.773383369f, -0.071435661f, -0.629900874f}, {-0.196556338f, 0.694918289f, 0.691703822f},
        {-0.318950416f, -0.781370428f, -0.536405524f}, {0.961313046f, -0.196067882f, 0.193480266f},
        {0.148677197f, -0.882247073f, 0.446693624f},  {0.555725694f, -0.779092910f, -0.290143395f},
    }};
    return dirs;
}

glm::vec3 face_direction(int face) {
    glm::vec3 d(0.0f);
    d[face / 2] = (face % 2 == 0) ? 1.0f : -1.0f;
    return d;
}

std::string cascade_slot_name(int slots, int slot) {
    static const char* faces[] = {"+x", "-x", "+y", "-y", "+z", "-z"};
    static const char* coefficients[] = {"Y00", "Y1-1", "Y10", "Y11"};
    if (slots == 6 && slot >= 0 && slot < 6) return faces[slot];
    if (slots == 4 && slot >= 0 && slot < 4) return coefficients[slot];
    if (slots == 1) return "voxel";
    return (slot < 10 ? "dir-0" : "dir-") + std::to_string(slot);
}

}  // namespace cs
