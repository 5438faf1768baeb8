// A capture: one recorded session in an SQLite file (captures/FORMAT.md has the schema).
// What a deterministic replay needs (the embedded scene, the size, the parameters and their
// changes by frame, the camera and moving objects per frame) and what each frame gave (per-pass
// timings, a hash of every output image, and optionally the images and cascade snapshots).
//
// The writer commits one transaction per frame, so a recording killed at any point still holds
// every frame it finished. The reader never writes to the file it opens and refuses damaged,
// truncated, foreign or wrong-version files with an error naming the file and the problem.
#pragma once

#include <glm/glm.hpp>

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "captures/sqlite_db.h"
#include "core/result.h"
#include "core/scene/scene.h"
#include "core/snapshot.h"

namespace cs {

// PRAGMA application_id of every capture: "CSCP".
inline constexpr int64_t kCaptureApplicationId = 0x43534350;
// PRAGMA user_version: the schema version this build writes and reads.
inline constexpr int64_t kCaptureFormatVersion = 1;
// Limits the reader enforces before allocating anything.
inline constexpr uint32_t kCaptureMaxImageSide = 16384;
// Channels of an output or stored image: 4 for colour, 16 for the packed cone weights and the
// 16-layer occlusion array (core/snapshot.h).
inline constexpr int64_t kCaptureMaxChannels = 16;
inline constexpr uint32_t kCaptureMaxFrames = 1000000;

// The recording's fixed inputs and provenance (table `capture`).
struct CaptureHeader {
    std::string conescope_version;
    std::string created_utc;   // ISO 8601
    std::string finished_utc;  // empty when the recording was interrupted
    std::string device_name, device_type, driver, api_version;
    uint32_t width = 0, height = 0;
    double frame_seconds = 1.0 / 30.0;
    uint32_t frames_planned = 0;
    std::string camera_path;  // "static", "orbit", "walk" or the file it came from
    // Image check on another device: relative RMSE (RMSE over RGB / mean |reference| RGB).
    std::string tolerance_metric = "relative-rmse";
    double tolerance = 0.02;
    std::string scene_name, scene_source;  // source: "builtin:demo" or the file's path
    std::string scene_hash;                // fnv1a_hex(encode_scene(scene))
    // encode_scene(scene); empty for a built-in scene recorded by reference (its hash then
    // checks that this build's built-in scene is the recorded one).
    std::vector<uint8_t> scene_blob;
    std::map<std::string, std::string> params;  // every parameter's value at frame 0
};

// One output image of one frame: its name ("final", "final-ldr", "pass/<pass>/<image>") and hash.
struct CaptureOutput {
    std::string name;
    uint32_t width = 0, height = 0, channels = 0;
    std::string hash;  // image_hash()
};

struct CapturePassTiming {
    std::string pass;
    double gpu_ms = 0, cpu_ms = 0;
};

struct CaptureObject {
    std::string name;
    std::string kind;              // "capsule" or "mesh"
    std::vector<float> values;     // capsule: a and b (6 floats); mesh: column-major 4x4 transform
};

// What one frame used and produced (tables `frame`, `pass_timing`, `output`).
struct CaptureFrame {
    uint32_t frame = 0;
    double t_seconds = 0;
    Camera camera;
    std::map<std::string, std::string> param_changes;  // applied before this frame
    std::vector<CaptureObject> objects;                // capsules and dynamic meshes at t
    std::vector<int> cascade_levels;                   // levels this frame updated
    uint32_t fail_pixels = 0;
    double cpu_frame_ms = 0;
    std::vector<CapturePassTiming> timings;
    std::vector<CaptureOutput> outputs;
};

// A stored cascade texture atlas (table `volume`) with the per-level placement it had.
struct CaptureVolume {
    std::string texture;
    VolumeSnapshot volume;
    std::string levels_json;  // [{"level", "origin":[x,y,z], "voxel_size", "filled"}...]
};

// The hash of an image's values: fnv1a over its float values. Equal on the same device and
// driver (the pipeline is deterministic there); not meant to match across devices.
std::string image_hash(const ImageSnapshot& image);

// The image-check metric: RMSE over the RGB (or single) channels divided by the mean absolute
// reference value (at least 1e-6). 0 for identical images.
double relative_rmse(const ImageSnapshot& test, const ImageSnapshot& reference);

class CaptureWriter {
public:
    // Creates `path` (which must not exist) and writes the header in the first transaction.
    static Result<std::unique_ptr<CaptureWriter>> create(const std::string& path, const CaptureHeader& header);
    // Writes one frame, its images and volumes, in one transaction.
    Status write_frame(const CaptureFrame& frame, const std::vector<ImageSnapshot>& images,
                       const std::vector<CaptureVolume>& volumes);
    // Marks the recording finished (finished_utc) and folds the journal away.
    Status finish(const std::string& finished_utc);

private:
    explicit CaptureWriter(SqliteDb db) : db_(std::move(db)) {}
    SqliteDb db_;
};

class CaptureReader {
public:
    // Opens a capture read-only. When a recording was killed mid-frame, SQLite's recovery
    // would write to the file, so the reader recovers a private copy instead and leaves the
    // file as it is (`recovered()` says so).
    static Result<std::unique_ptr<CaptureReader>> open(const std::string& path);
    // Reads a capture from memory (the fuzz target and the damaged-file tests use it).
    static Result<std::unique_ptr<CaptureReader>> from_bytes(const uint8_t* data, size_t size, const std::string& label);
    ~CaptureReader();

    const CaptureHeader& header() const { return header_; }
    const std::string& label() const { return label_; }
    bool recovered() const { return recovered_; }
    uint32_t frame_count() const { return uint32_t(frames_.size()); }
    const CaptureFrame& frame(uint32_t i) const { return frames_[i]; }
    const std::vector<CaptureFrame>& frames() const { return frames_; }
    // The recorded scene: the embedded one, decoded and validated, or the built-in one it
    // names if its hash still matches.
    Result<Scene> scene() const;

    // Stored images and volumes of a frame, read on demand (they can be large).
    Result<std::vector<std::string>> image_names(uint32_t frame) const;
    Result<std::optional<ImageSnapshot>> image(uint32_t frame, const std::string& name) const;
    Result<std::vector<std::string>> volume_names(uint32_t frame) const;
    Result<std::optional<CaptureVolume>> volume(uint32_t frame, const std::string& texture) const;

private:
    CaptureReader() = default;
    static Result<std::unique_ptr<CaptureReader>> load(SqliteDb db, const std::string& label);
    SqliteDb db_;
    std::string label_;
    std::string private_copy_dir_;  // removed on destruction
    bool recovered_ = false;
    CaptureHeader header_;
    std::vector<CaptureFrame> frames_;
};

// The current time as "2026-12-13T10:58:16Z".
std::string utc_now_iso8601();

}  // namespace cs
