// CaptureReader: opens a capture read-only and checks all of it that a replay trusts before
// handing out anything; images and volumes are read (and checked again) on demand.
#include "captures/capture_file.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "captures/capture_codec.h"
#include "captures/scene_codec.h"

namespace cs {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace capture_codec;

namespace {

uint32_t be32(const uint8_t* p) { return uint32_t(p[0]) << 24 | uint32_t(p[1]) << 16 | uint32_t(p[2]) << 8 | p[3]; }

// Checks the 100-byte SQLite header before SQLite sees the bytes, so the common damage
// (not a database, cut short) gets a precise message rather than "file is not a database".
// `data` holds the first `head_size` bytes (up to 100) of a file of `size` bytes.
Status check_sqlite_header(const uint8_t* data, size_t head_size, uint64_t size, const std::string& label) {
    static const char kMagic[] = "SQLite format 3";  // and a NUL: 16 bytes
    if (size == 0) return make_error(label + ": not a capture: the file is empty");
    if (head_size < 100 || std::memcmp(data, kMagic, 16) != 0) {
        if (head_size >= 15 && std::memcmp(data, kMagic, 15) == 0)
            return make_error(label + (head_size < 100 ? ": truncated capture: " + std::to_string(size) +
                                                             " bytes, less than the 100-byte SQLite header"
                                                       : std::string(": not a capture: damaged SQLite header")));
        return make_error(label + ": not a capture: not an SQLite database (a capture is an SQLite 3 file; see captures/FORMAT.md)");
    }
    uint32_t page_size = uint32_t(data[16]) << 8 | data[17];
    if (page_size == 1) page_size = 65536;
    if (page_size < 512 || (page_size & (page_size - 1)) != 0)
        return make_error(label + ": damaged capture: invalid page size " + std::to_string(page_size) + " in the SQLite header");
    if (size % page_size != 0)
        return make_error(label + ": truncated capture: " + std::to_string(size) + " bytes is not a whole number of " +
                          std::to_string(page_size) + "-byte pages");
    // The in-header page count is valid when "version-valid-for" equals the change counter.
    if (be32(data + 92) == be32(data + 24)) {
        const uint64_t pages = be32(data + 28);
        if (pages * page_size > size)
            return make_error(label + ": truncated capture: the header says " + std::to_string(pages) + " pages, the file holds " +
                              std::to_string(size / page_size));
    }
    return ok_status();
}

Result<std::vector<uint8_t>> read_prefix(const std::string& path, size_t n, uint64_t& file_size) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return make_error(path + ": cannot open (" + std::strerror(errno) + ")");
    in.seekg(0, std::ios::end);
    file_size = uint64_t(in.tellg());
    in.seekg(0);
    std::vector<uint8_t> bytes(std::min<uint64_t>(n, file_size));
    in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(bytes.size()));
    if (!in) return make_error(path + ": cannot read");
    return bytes;
}

bool nonempty_file(const fs::path& p) {
    std::error_code ec;
    return fs::is_regular_file(p, ec) && fs::file_size(p, ec) > 0;
}

// A recording was killed inside a frame's transaction: SQLite's rollback would modify the
// file, so the reader rolls back a private copy instead. Returns the directory holding the
// copy ("capture" and its journal) for the caller to remove.
Result<std::string> make_private_copy(const std::string& path) {
    std::error_code ec;
    std::string tmpl = (fs::temp_directory_path() / "conescope-capture-XXXXXX").string();
    if (!mkdtemp(tmpl.data())) return make_error(path + ": cannot make a temporary directory to recover it");
    const std::string private_dir = tmpl;
    const std::string copy_path = (fs::path(private_dir) / "capture").string();
    for (const char* suffix : {"", "-journal", "-wal"}) {
        if (!fs::exists(path + suffix, ec)) continue;
        fs::copy_file(path + suffix, copy_path + suffix, ec);
        if (ec) {
            fs::remove_all(private_dir, ec);
            return make_error(path + ": cannot copy it to recover the interrupted recording (" + ec.message() + ")");
        }
    }
    return private_dir;
}

// The errors of a damaged file: "<label>: damaged capture: <what>". SQLite's own messages
// start with "<label>: " already; `sqlite()` drops that so the label is named once.
struct Damage {
    const std::string& label;
    Error operator()(const std::string& what) const { return make_error(label + ": damaged capture: " + what); }
    Error sqlite(const Error& e) const { return (*this)(e.message.substr(label.size() + 2)); }
};

// Runs `sql`, calling `row` for each row; the first error (SQLite's, as damage, or the row's
// own) ends it.
template <typename Row>
Status for_each_row(SqliteDb& db, const Damage& damaged, const char* sql, Row&& row) {
    auto q = db.prepare(sql);
    if (!q) return damaged.sqlite(q.error());
    for (;;) {
        auto more = q->step();
        if (!more) return damaged.sqlite(more.error());
        if (!*more) return ok_status();
        if (Status st = row(*q); !st) return st;
    }
}

// A foreign database or another format version is refused as such, not as damage.
Status check_identity(SqliteDb& db, const std::string& label) {
    const Damage damaged{label};
    auto app_id = db.pragma_int("application_id");
    if (!app_id) return damaged.sqlite(app_id.error());
    auto version = db.pragma_int("user_version");
    if (!version) return damaged.sqlite(version.error());
    if (*app_id != kCaptureApplicationId)
        return make_error(label + ": not a capture: an SQLite database, but not a ConeScope capture (application_id " +
                          std::to_string(*app_id) + ", captures have " + std::to_string(kCaptureApplicationId) + ")");
    if (*version != kCaptureFormatVersion)
        return make_error(label + ": capture format version " + std::to_string(*version) + "; this conescope reads version " +
                          std::to_string(kCaptureFormatVersion) +
                          (*version > kCaptureFormatVersion ? " (made by a newer conescope)" : ""));
    return ok_status();
}

// Structural damage inside the b-trees, before any query trusts them.
Status check_structure(SqliteDb& db, const Damage& damaged) {
    auto check = db.prepare("PRAGMA quick_check(5)");
    if (!check) return damaged.sqlite(check.error());
    std::string problems;
    for (;;) {
        auto row = check->step();
        if (!row) return damaged.sqlite(row.error());
        if (!*row) break;
        std::string line = check->column_text(0);
        std::replace(line.begin(), line.end(), '\n', ' ');
        if (line != "ok") problems += (problems.empty() ? "" : "; ") + line;
    }
    if (!problems.empty()) return damaged(problems);
    return ok_status();
}

// Table `capture`: exactly one row, every value in range.
Status read_header(SqliteDb& db, const Damage& damaged, CaptureHeader& h) {
    try {
        auto q = db.prepare(
            "SELECT format, conescope_version, created_utc, finished_utc, device_name, device_type, driver, api_version,"
            " width, height, frame_seconds, frames_planned, camera_path, tolerance_metric, tolerance, scene_name, scene_source,"
            " scene_hash, scene_blob, params_json FROM capture");
        if (!q) return damaged.sqlite(q.error());
        auto row = q->step();
        if (!row) return damaged.sqlite(row.error());
        if (!*row) return damaged("the capture table is empty");
        if (q->column_text(0) != kFormatName) return damaged("capture.format is '" + q->column_text(0) + "', not '" + kFormatName + "'");
        h.conescope_version = q->column_text(1);
        h.created_utc = q->column_text(2);
        h.finished_utc = q->column_text(3);
        h.device_name = q->column_text(4), h.device_type = q->column_text(5), h.driver = q->column_text(6);
        h.api_version = q->column_text(7);
        const int64_t w = q->column_int(8), ht = q->column_int(9);
        if (w < 1 || ht < 1 || w > kCaptureMaxImageSide || ht > kCaptureMaxImageSide)
            return damaged("image size " + std::to_string(w) + "x" + std::to_string(ht) + " is out of range");
        h.width = uint32_t(w), h.height = uint32_t(ht);
        h.frame_seconds = q->column_double(10);
        if (!(h.frame_seconds > 0 && h.frame_seconds < 3600)) return damaged("frame_seconds is out of range");
        const int64_t planned = q->column_int(11);
        if (planned < 0 || planned > kCaptureMaxFrames) return damaged("frames_planned is out of range");
        h.frames_planned = uint32_t(planned);
        h.camera_path = q->column_text(12);
        h.tolerance_metric = q->column_text(13);
        if (h.tolerance_metric != "relative-rmse") return damaged("unknown tolerance_metric '" + h.tolerance_metric + "'");
        h.tolerance = q->column_double(14);
        if (!(h.tolerance >= 0 && h.tolerance < 1e6)) return damaged("tolerance is out of range");
        h.scene_name = q->column_text(15), h.scene_source = q->column_text(16), h.scene_hash = q->column_text(17);
        h.scene_blob = q->column_blob(18);
        if (!is_hex16(h.scene_hash)) return damaged("scene_hash '" + h.scene_hash + "' is not 16 hex digits");
        if (!h.scene_blob.empty() && fnv1a_hex(h.scene_blob) != h.scene_hash)
            return damaged("the embedded scene's hash " + fnv1a_hex(h.scene_blob) + " is not the recorded " + h.scene_hash);
        if (h.scene_blob.empty() &&
            !(h.scene_source.rfind("builtin:", 0) == 0 && is_builtin_scene_name(h.scene_source.substr(8))))
            return damaged("no embedded scene, and scene_source '" + h.scene_source + "' is not a built-in scene");
        h.params = json_string_map(q->column_text(19), "params_json");
        auto more = q->step();
        if (!more) return damaged.sqlite(more.error());
        if (*more) return damaged("the capture table has more than one row");
    } catch (const std::exception& e) {
        return damaged(std::string("capture table: ") + e.what());
    }
    return ok_status();
}

// Table `frame`: frames 0, 1, ... without a gap, each one's inputs checked.
Status read_frames(SqliteDb& db, const Damage& damaged, const CaptureHeader& h, std::vector<CaptureFrame>& frames) {
    return for_each_row(db, damaged,
                        "SELECT frame, t_seconds, camera_json, param_changes_json, objects_json, cascade_levels_json,"
                        " fail_pixels, cpu_frame_ms FROM frame ORDER BY frame",
                        [&](SqliteStatement& q) -> Status {
        const int64_t n = q.column_int(0);
        if (n != int64_t(frames.size()))
            return damaged("frame " + std::to_string(frames.size()) + " is missing (next is " + std::to_string(n) + ")");
        if (n >= kCaptureMaxFrames) return damaged("too many frames");
        CaptureFrame f;
        f.frame = uint32_t(n);
        try {
            f.t_seconds = q.column_double(1);
            if (!std::isfinite(f.t_seconds) || f.t_seconds < 0) throw std::runtime_error("t_seconds is not a time");
            f.camera = json_camera(json::parse(q.column_text(2)));
            f.param_changes = json_string_map(q.column_text(3), "param_changes_json");
            f.objects = json_objects(q.column_text(4));
            f.cascade_levels = json::parse(q.column_text(5)).get<std::vector<int>>();
            const int64_t fail = q.column_int(6);
            if (fail < 0 || fail > int64_t(h.width) * h.height) throw std::runtime_error("fail_pixels is out of range");
            f.fail_pixels = uint32_t(fail);
            f.cpu_frame_ms = q.column_double(7);
        } catch (const std::exception& e) {
            return damaged("frame " + std::to_string(n) + ": " + e.what());
        }
        frames.push_back(std::move(f));
        return ok_status();
    });
}

// The frame a row of another table names; null when the capture has no such frame.
CaptureFrame* frame_of(std::vector<CaptureFrame>& frames, int64_t n) {
    return n >= 0 && n < int64_t(frames.size()) ? &frames[size_t(n)] : nullptr;
}

Status read_pass_timings(SqliteDb& db, const Damage& damaged, std::vector<CaptureFrame>& frames) {
    return for_each_row(db, damaged, "SELECT frame, pass, gpu_ms, cpu_ms FROM pass_timing ORDER BY frame, pass_index",
                        [&](SqliteStatement& q) -> Status {
        CaptureFrame* f = frame_of(frames, q.column_int(0));
        if (!f) return damaged("pass_timing names frame " + std::to_string(q.column_int(0)) + ", which is not in the capture");
        CapturePassTiming t{q.column_text(1), q.column_double(2), q.column_double(3)};
        if (!(std::isfinite(t.gpu_ms) && std::isfinite(t.cpu_ms) && t.gpu_ms >= 0 && t.cpu_ms >= 0))
            return damaged("frame " + std::to_string(f->frame) + " pass " + t.pass + ": timing is not a duration");
        f->timings.push_back(std::move(t));
        return ok_status();
    });
}

Status read_outputs(SqliteDb& db, const Damage& damaged, std::vector<CaptureFrame>& frames) {
    return for_each_row(db, damaged, "SELECT frame, name, width, height, channels, hash FROM output ORDER BY frame, name",
                        [&](SqliteStatement& q) -> Status {
        CaptureFrame* f = frame_of(frames, q.column_int(0));
        if (!f) return damaged("output names frame " + std::to_string(q.column_int(0)) + ", which is not in the capture");
        const int64_t w = q.column_int(2), ht = q.column_int(3), c = q.column_int(4);
        CaptureOutput o{q.column_text(1), uint32_t(w), uint32_t(ht), uint32_t(c), q.column_text(5)};
        if (w < 1 || ht < 1 || w > kCaptureMaxImageSide || ht > kCaptureMaxImageSide || c < 1 || c > kCaptureMaxChannels || !is_hex16(o.hash))
            return damaged("frame " + std::to_string(f->frame) + " output " + o.name + ": bad size or hash");
        f->outputs.push_back(std::move(o));
        return ok_status();
    });
}

// Stored images and volumes: their declared sizes against their data, without reading the
// data, so a damaged row is refused on open rather than in the middle of a replay.
Status check_stored_sizes(SqliteDb& db, const Damage& damaged, std::vector<CaptureFrame>& frames) {
    return for_each_row(db, damaged,
                        "SELECT frame, name, encoding, width, height, 1, channels, length(data) FROM image UNION ALL "
                        "SELECT frame, texture, encoding, width, height, depth, channels, length(data) FROM volume",
                        [&](SqliteStatement& q) -> Status {
        const std::string what = "frame " + std::to_string(q.column_int(0)) + " stored " + q.column_text(1) + ": ";
        if (!frame_of(frames, q.column_int(0))) return damaged(what + "its frame is not in the capture");
        const std::string encoding = q.column_text(2);
        const int64_t w = q.column_int(3), ht = q.column_int(4), d = q.column_int(5), c = q.column_int(6);
        if (encoding_bytes(encoding) == 0) return damaged(what + "unknown encoding '" + encoding + "'");
        if (w < 1 || ht < 1 || d < 1 || w > kCaptureMaxImageSide || ht > kCaptureMaxImageSide || d > 4096 || c < 1 || c > kCaptureMaxChannels)
            return damaged(what + "size out of range");
        const uint64_t expected = uint64_t(w) * uint64_t(ht) * uint64_t(d) * uint64_t(c) * encoding_bytes(encoding);
        if (uint64_t(q.column_int(7)) != expected)
            return damaged(what + std::to_string(q.column_int(7)) + " bytes of data, its size needs " + std::to_string(expected));
        return ok_status();
    });
}

Result<std::vector<std::string>> names_of(const SqliteDb& db_const, const std::string& sql, uint32_t frame) {
    auto& db = const_cast<SqliteDb&>(db_const);  // reading only; prepare is not const in SQLite's API
    auto q = db.prepare(sql);
    if (!q) return q.error();
    q->bind(1, int64_t(frame));
    std::vector<std::string> names;
    for (;;) {
        auto row = q->step();
        if (!row) return row.error();
        if (!*row) break;
        names.push_back(q->column_text(0));
    }
    return names;
}

}  // namespace

CaptureReader::~CaptureReader() {
    db_ = SqliteDb();  // close before removing the private copy
    if (!private_copy_dir_.empty()) {
        std::error_code ec;
        fs::remove_all(private_copy_dir_, ec);
    }
}

Result<std::unique_ptr<CaptureReader>> CaptureReader::open(const std::string& path) {
    std::error_code ec;
    if (!fs::exists(path, ec)) return make_error(path + ": no such file");
    if (!fs::is_regular_file(path, ec)) return make_error(path + ": not a regular file");
    uint64_t size = 0;
    auto head = read_prefix(path, 100, size);
    if (!head) return head.error();
    if (auto s = check_sqlite_header(head->data(), head->size(), size, path); !s) return s.error();

    std::string open_path = path;
    std::string private_dir;
    const bool interrupted = nonempty_file(path + "-journal") || nonempty_file(path + "-wal");
    if (interrupted) {
        auto copy = make_private_copy(path);
        if (!copy) return copy.error();
        private_dir = *copy;
        open_path = (fs::path(private_dir) / "capture").string();
    }
    auto db = SqliteDb::open(open_path, interrupted ? SQLITE_OPEN_READWRITE : SQLITE_OPEN_READONLY, path);
    if (!db) {
        if (!private_dir.empty()) fs::remove_all(private_dir, ec);
        return db.error();
    }
    auto reader = load(std::move(db).value(), path);
    if (!reader) {
        if (!private_dir.empty()) fs::remove_all(private_dir, ec);
        return reader.error();
    }
    (*reader)->private_copy_dir_ = private_dir;
    (*reader)->recovered_ = interrupted;
    return reader;
}

Result<std::unique_ptr<CaptureReader>> CaptureReader::from_bytes(const uint8_t* data, size_t size, const std::string& label) {
    if (auto s = check_sqlite_header(data, std::min<size_t>(size, 100), size, label); !s) return s.error();
    auto db = SqliteDb::from_bytes(data, size, label);
    if (!db) return db.error();
    return load(std::move(db).value(), label);
}

Result<std::unique_ptr<CaptureReader>> CaptureReader::load(SqliteDb db, const std::string& label) {
    const Damage damaged{label};
    if (Status st = check_identity(db, label); !st) return st.error();
    if (Status st = check_structure(db, damaged); !st) return st.error();
    std::unique_ptr<CaptureReader> r(new CaptureReader());
    r->label_ = label;
    if (Status st = read_header(db, damaged, r->header_); !st) return st.error();
    if (Status st = read_frames(db, damaged, r->header_, r->frames_); !st) return st.error();
    if (Status st = read_pass_timings(db, damaged, r->frames_); !st) return st.error();
    if (Status st = read_outputs(db, damaged, r->frames_); !st) return st.error();
    if (Status st = check_stored_sizes(db, damaged, r->frames_); !st) return st.error();
    r->db_ = std::move(db);
    return r;
}

Result<Scene> CaptureReader::scene() const {
    if (!header_.scene_blob.empty()) return decode_scene(header_.scene_blob, label_);
    // A built-in scene by reference: this build's must be the one recorded, bit for bit.
    auto made = make_builtin_scene(header_.scene_source.substr(8));  // "builtin:NAME", checked on open
    if (!made) return make_error(label_ + ": " + made.error().message);
    Scene scene = std::move(made.value());
    const std::string now = fnv1a_hex(encode_scene(scene));
    if (now == header_.scene_hash) return scene;
    // Recorded before the blob carried the emitters (layout 3), the materials' translucency too
    // (layout 2) or their specular terms too (layout 1): the hash is of that layout. Where one
    // matches, the scene replays as recorded, what that layout lacks at its defaults (no
    // particles; opaque; Lambertian), exactly as an embedded blob of that layout decodes.
    for (uint32_t older = kSceneBlobVersion - 1; older >= kOldestSceneBlobVersion; --older) {
        const std::vector<uint8_t> before = encode_scene(scene, older);
        if (fnv1a_hex(before) == header_.scene_hash) return decode_scene(before, label_);
    }
    return make_error(label_ + ": the built-in scene '" + scene.name + "' has changed since this capture was recorded (hash " +
                      header_.scene_hash + ", now " + now + "); re-record it (or record with --embed-scene)");
}

Result<std::vector<std::string>> CaptureReader::image_names(uint32_t frame) const {
    return names_of(db_, "SELECT name FROM image WHERE frame = ? ORDER BY name", frame);
}

Result<std::vector<std::string>> CaptureReader::volume_names(uint32_t frame) const {
    return names_of(db_, "SELECT texture FROM volume WHERE frame = ? ORDER BY texture", frame);
}

Result<std::optional<ImageSnapshot>> CaptureReader::image(uint32_t frame, const std::string& name) const {
    auto& db = const_cast<SqliteDb&>(db_);
    auto q = db.prepare("SELECT encoding, width, height, channels, srgb, data FROM image WHERE frame = ? AND name = ?");
    if (!q) return q.error();
    q->bind(1, int64_t(frame)).bind(2, name);
    auto row = q->step();
    if (!row) return row.error();
    if (!*row) return std::optional<ImageSnapshot>();
    const std::string where = label_ + ": damaged capture: frame " + std::to_string(frame) + " image " + name + ": ";
    const std::string encoding = q->column_text(0);
    const int64_t w = q->column_int(1), h = q->column_int(2), c = q->column_int(3);
    if (encoding_bytes(encoding) == 0) return make_error(where + "unknown encoding '" + encoding + "'");
    if (w < 1 || h < 1 || w > kCaptureMaxImageSide || h > kCaptureMaxImageSide || c < 1 || c > kCaptureMaxChannels)
        return make_error(where + "size out of range");
    const std::vector<uint8_t> data = q->column_blob(5);
    if (data.size() != size_t(w) * size_t(h) * size_t(c) * encoding_bytes(encoding))
        return make_error(where + std::to_string(data.size()) + " bytes of data for " + std::to_string(w) + "x" +
                          std::to_string(h) + "x" + std::to_string(c) + " " + encoding);
    ImageSnapshot im;
    im.name = name;
    im.width = uint32_t(w), im.height = uint32_t(h), im.channels = uint32_t(c);
    im.srgb_encoded = q->column_int(4) != 0;
    im.pixels = decode_values(data, encoding);
    return std::optional<ImageSnapshot>(std::move(im));
}

Result<std::optional<CaptureVolume>> CaptureReader::volume(uint32_t frame, const std::string& texture) const {
    auto& db = const_cast<SqliteDb&>(db_);
    auto q = db.prepare(
        "SELECT encoding, width, height, depth, channels, levels_json, data FROM volume WHERE frame = ? AND texture = ?");
    if (!q) return q.error();
    q->bind(1, int64_t(frame)).bind(2, texture);
    auto row = q->step();
    if (!row) return row.error();
    if (!*row) return std::optional<CaptureVolume>();
    const std::string where = label_ + ": damaged capture: frame " + std::to_string(frame) + " volume " + texture + ": ";
    const std::string encoding = q->column_text(0);
    const int64_t w = q->column_int(1), h = q->column_int(2), d = q->column_int(3), c = q->column_int(4);
    if (encoding_bytes(encoding) == 0) return make_error(where + "unknown encoding '" + encoding + "'");
    if (w < 1 || h < 1 || d < 1 || w > 4096 || h > 4096 || d > 4096 || c < 1 || c > 4) return make_error(where + "size out of range");
    const std::vector<uint8_t> data = q->column_blob(6);
    if (data.size() != size_t(w) * size_t(h) * size_t(d) * size_t(c) * encoding_bytes(encoding))
        return make_error(where + std::to_string(data.size()) + " bytes of data do not match its size");
    CaptureVolume v;
    v.texture = texture;
    v.levels_json = q->column_text(5);
    v.volume.name = texture;
    v.volume.width = uint32_t(w), v.volume.height = uint32_t(h), v.volume.depth = uint32_t(d), v.volume.channels = uint32_t(c);
    v.volume.texels = decode_values(data, encoding);
    return std::optional<CaptureVolume>(std::move(v));
}

}  // namespace cs
