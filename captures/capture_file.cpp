#include "captures/capture_file.h"

#include <fcntl.h>
#include <glm/gtc/packing.hpp>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <algorithm>

#include "captures/scene_codec.h"

namespace cs {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// The schema of kCaptureFormatVersion; captures/FORMAT.md documents every column.
constexpr const char* kSchema = R"sql(
CREATE TABLE capture (
  id INTEGER PRIMARY KEY CHECK (id = 1),
  format TEXT NOT NULL,
  conescope_version TEXT NOT NULL,
  created_utc TEXT NOT NULL,
  finished_utc TEXT,
  device_name TEXT NOT NULL,
  device_type TEXT NOT NULL,
  driver TEXT NOT NULL,
  api_version TEXT NOT NULL,
  width INTEGER NOT NULL,
  height INTEGER NOT NULL,
  frame_seconds REAL NOT NULL,
  frames_planned INTEGER NOT NULL,
  camera_path TEXT NOT NULL,
  tolerance_metric TEXT NOT NULL,
  tolerance REAL NOT NULL,
  scene_name TEXT NOT NULL,
  scene_source TEXT NOT NULL,
  scene_hash TEXT NOT NULL,
  scene_blob BLOB NOT NULL,
  params_json TEXT NOT NULL
);
CREATE TABLE frame (
  frame INTEGER PRIMARY KEY,
  t_seconds REAL NOT NULL,
  camera_json TEXT NOT NULL,
  param_changes_json TEXT NOT NULL,
  objects_json TEXT NOT NULL,
  cascade_levels_json TEXT NOT NULL,
  fail_pixels INTEGER NOT NULL,
  cpu_frame_ms REAL NOT NULL
);
CREATE TABLE pass_timing (
  frame INTEGER NOT NULL REFERENCES frame(frame),
  pass_index INTEGER NOT NULL,
  pass TEXT NOT NULL,
  gpu_ms REAL NOT NULL,
  cpu_ms REAL NOT NULL,
  PRIMARY KEY (frame, pass_index)
) WITHOUT ROWID;
CREATE TABLE output (
  frame INTEGER NOT NULL REFERENCES frame(frame),
  name TEXT NOT NULL,
  width INTEGER NOT NULL,
  height INTEGER NOT NULL,
  channels INTEGER NOT NULL,
  hash TEXT NOT NULL,
  PRIMARY KEY (frame, name)
) WITHOUT ROWID;
CREATE TABLE image (
  frame INTEGER NOT NULL REFERENCES frame(frame),
  name TEXT NOT NULL,
  encoding TEXT NOT NULL,
  width INTEGER NOT NULL,
  height INTEGER NOT NULL,
  channels INTEGER NOT NULL,
  srgb INTEGER NOT NULL,
  data BLOB NOT NULL,
  PRIMARY KEY (frame, name)
);
CREATE TABLE volume (
  frame INTEGER NOT NULL REFERENCES frame(frame),
  texture TEXT NOT NULL,
  encoding TEXT NOT NULL,
  width INTEGER NOT NULL,
  height INTEGER NOT NULL,
  depth INTEGER NOT NULL,
  channels INTEGER NOT NULL,
  levels_json TEXT NOT NULL,
  data BLOB NOT NULL,
  PRIMARY KEY (frame, texture)
);
)sql";

constexpr const char* kFormatName = "conescope-capture";

size_t encoding_bytes(const std::string& encoding) {
    if (encoding == "u8") return 1;
    if (encoding == "f16") return 2;
    if (encoding == "f32") return 4;
    return 0;
}

// Linear colour is stored as half floats and display images as bytes: lossless for the
// RGBA16F and RGBA8 images they come from. Depth (one channel) keeps 32-bit floats.
std::string encoding_for(const ImageSnapshot& image) {
    if (image.srgb_encoded) return "u8";
    return image.channels == 1 ? "f32" : "f16";
}

std::vector<uint8_t> encode_values(const std::vector<float>& values, const std::string& encoding) {
    std::vector<uint8_t> out(values.size() * encoding_bytes(encoding));
    for (size_t i = 0; i < values.size(); ++i) {
        if (encoding == "u8") {
            out[i] = uint8_t(std::lround(std::clamp(values[i], 0.0f, 1.0f) * 255.0f));
        } else if (encoding == "f16") {
            const uint16_t h = glm::packHalf1x16(values[i]);
            std::memcpy(&out[2 * i], &h, 2);
        } else {
            std::memcpy(&out[4 * i], &values[i], 4);
        }
    }
    return out;
}

std::vector<float> decode_values(const std::vector<uint8_t>& data, const std::string& encoding) {
    const size_t bytes = encoding_bytes(encoding);
    std::vector<float> out(data.size() / bytes);
    for (size_t i = 0; i < out.size(); ++i) {
        if (encoding == "u8") {
            out[i] = float(data[i]) / 255.0f;
        } else if (encoding == "f16") {
            uint16_t h;
            std::memcpy(&h, &data[2 * i], 2);
            out[i] = glm::unpackHalf1x16(h);
        } else {
            std::memcpy(&out[i], &data[4 * i], 4);
        }
    }
    return out;
}

json vec3_json(const glm::vec3& v) { return json::array({v.x, v.y, v.z}); }

glm::vec3 json_vec3(const json& j, const char* key) {
    const json& a = j.at(key);
    if (!a.is_array() || a.size() != 3) throw std::runtime_error(std::string("'") + key + "' must be 3 numbers");
    glm::vec3 v(a.at(0).get<float>(), a.at(1).get<float>(), a.at(2).get<float>());
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
        throw std::runtime_error(std::string("'") + key + "' is not finite");
    return v;
}

json camera_json(const Camera& c) {
    return {{"eye", vec3_json(c.eye)}, {"target", vec3_json(c.target)}, {"up", vec3_json(c.up)},
            {"fov_y_deg", c.fov_y_deg}, {"near_m", c.near_m}, {"far_m", c.far_m}};
}

Camera json_camera(const json& j) {
    Camera c;
    c.eye = json_vec3(j, "eye");
    c.target = json_vec3(j, "target");
    c.up = json_vec3(j, "up");
    c.fov_y_deg = j.at("fov_y_deg").get<float>();
    c.near_m = j.at("near_m").get<float>();
    c.far_m = j.at("far_m").get<float>();
    if (!(c.fov_y_deg > 0 && c.fov_y_deg < 180)) throw std::runtime_error("'fov_y_deg' must be in (0, 180)");
    if (!(c.near_m > 0 && c.far_m > c.near_m && std::isfinite(c.far_m)))
        throw std::runtime_error("'near_m' and 'far_m' must satisfy 0 < near < far");
    return c;
}

std::map<std::string, std::string> json_string_map(const std::string& text, const char* what) {
    const json j = json::parse(text);
    if (!j.is_object()) throw std::runtime_error(std::string(what) + " must be a JSON object");
    std::map<std::string, std::string> out;
    for (const auto& [k, v] : j.items()) {
        if (!v.is_string()) throw std::runtime_error(std::string(what) + " '" + k + "' must be a string");
        out[k] = v.get<std::string>();
    }
    return out;
}

std::string string_map_json(const std::map<std::string, std::string>& m) {
    json j = json::object();
    for (const auto& [k, v] : m) j[k] = v;
    return j.dump();
}

bool is_hex16(const std::string& s) {
    return s.size() == 16 && s.find_first_not_of("0123456789abcdef") == std::string::npos;
}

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

}  // namespace

std::string utc_now_iso8601() {
    const std::time_t now = std::time(nullptr);
    std::tm tm{};
    gmtime_r(&now, &tm);
    char text[32];
    std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
    return text;
}

std::string image_hash(const ImageSnapshot& image) {
    return fnv1a_hex(image.pixels.data(), image.pixels.size() * sizeof(float));
}

double relative_rmse(const ImageSnapshot& test, const ImageSnapshot& ref) {
    if (test.width != ref.width || test.height != ref.height || test.channels != ref.channels) return INFINITY;
    const uint32_t used = std::min(ref.channels, 3u);  // RGB, not alpha
    double sum_sq = 0, sum_abs = 0;
    size_t n = 0;
    for (size_t p = 0; p < size_t(ref.width) * ref.height; ++p)
        for (uint32_t c = 0; c < used; ++c) {
            const double r = ref.pixels[p * ref.channels + c], t = test.pixels[p * ref.channels + c];
            sum_sq += (t - r) * (t - r);
            sum_abs += std::abs(r);
            ++n;
        }
    if (n == 0) return 0.0;
    return std::sqrt(sum_sq / double(n)) / std::max(sum_abs / double(n), 1e-6);
}

// --- Writer ---

Result<std::unique_ptr<CaptureWriter>> CaptureWriter::create(const std::string& path, const CaptureHeader& h) {
    // O_EXCL: never replace a file that appeared since the caller checked.
    const int fd = ::open(path.c_str(), O_CREAT | O_EXCL | O_WRONLY, 0644);
    if (fd < 0) return make_error(path + ": cannot create (" + std::strerror(errno) + ")");
    ::close(fd);
    auto db = SqliteDb::open(path, SQLITE_OPEN_READWRITE, path);
    if (!db) return db.error();
    // One rollback journal per transaction, synced: a kill or power loss keeps every committed frame.
    if (auto s = db->exec("PRAGMA journal_mode=DELETE; PRAGMA synchronous=FULL; PRAGMA application_id=" +
                          std::to_string(kCaptureApplicationId) + "; PRAGMA user_version=" +
                          std::to_string(kCaptureFormatVersion) + ";");
        !s)
        return s.error();
    auto tx = SqliteTransaction::begin(*db);
    if (!tx) return tx.error();
    if (auto s = db->exec(kSchema); !s) return s.error();
    auto insert = db->prepare(
        "INSERT INTO capture (id, format, conescope_version, created_utc, finished_utc, device_name, device_type, driver,"
        " api_version, width, height, frame_seconds, frames_planned, camera_path, tolerance_metric, tolerance, scene_name,"
        " scene_source, scene_hash, scene_blob, params_json) VALUES (1,?,?,?,NULL,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)");
    if (!insert) return insert.error();
    insert->bind(1, std::string(kFormatName)).bind(2, h.conescope_version).bind(3, h.created_utc);
    insert->bind(4, h.device_name).bind(5, h.device_type).bind(6, h.driver).bind(7, h.api_version);
    insert->bind(8, int64_t(h.width)).bind(9, int64_t(h.height)).bind(10, h.frame_seconds);
    insert->bind(11, int64_t(h.frames_planned)).bind(12, h.camera_path).bind(13, h.tolerance_metric).bind(14, h.tolerance);
    insert->bind(15, h.scene_name).bind(16, h.scene_source).bind(17, h.scene_hash);
    insert->bind_blob(18, h.scene_blob.data(), h.scene_blob.size()).bind(19, string_map_json(h.params));
    if (auto s = insert->run(); !s) return s.error();
    if (auto s = tx->commit(); !s) return s.error();
    return std::unique_ptr<CaptureWriter>(new CaptureWriter(std::move(db).value()));
}

Status CaptureWriter::write_frame(const CaptureFrame& f, const std::vector<ImageSnapshot>& images,
                                  const std::vector<CaptureVolume>& volumes) {
    auto tx = SqliteTransaction::begin(db_);
    if (!tx) return tx.error();
    json objects = json::array();
    for (const auto& o : f.objects) objects.push_back({{"name", o.name}, {"kind", o.kind}, {"values", o.values}});
    auto frame = db_.prepare("INSERT INTO frame VALUES (?,?,?,?,?,?,?,?)");
    if (!frame) return frame.error();
    frame->bind(1, int64_t(f.frame)).bind(2, f.t_seconds).bind(3, camera_json(f.camera).dump());
    frame->bind(4, string_map_json(f.param_changes)).bind(5, objects.dump()).bind(6, json(f.cascade_levels).dump());
    frame->bind(7, int64_t(f.fail_pixels)).bind(8, f.cpu_frame_ms);
    if (auto s = frame->run(); !s) return s.error();
    auto timing = db_.prepare("INSERT INTO pass_timing VALUES (?,?,?,?,?)");
    if (!timing) return timing.error();
    for (size_t i = 0; i < f.timings.size(); ++i) {
        const CapturePassTiming& t = f.timings[i];
        timing->bind(1, int64_t(f.frame)).bind(2, int64_t(i)).bind(3, t.pass).bind(4, t.gpu_ms).bind(5, t.cpu_ms);
        if (auto s = timing->run(); !s) return s;
    }
    auto output = db_.prepare("INSERT INTO output VALUES (?,?,?,?,?,?)");
    if (!output) return output.error();
    for (const auto& o : f.outputs) {
        output->bind(1, int64_t(f.frame)).bind(2, o.name).bind(3, int64_t(o.width)).bind(4, int64_t(o.height));
        if (auto s = output->bind(5, int64_t(o.channels)).bind(6, o.hash).run(); !s) return s;
    }
    auto image = db_.prepare("INSERT INTO image VALUES (?,?,?,?,?,?,?,?)");
    if (!image) return image.error();
    for (const auto& im : images) {
        const std::string encoding = encoding_for(im);
        const std::vector<uint8_t> data = encode_values(im.pixels, encoding);
        image->bind(1, int64_t(f.frame)).bind(2, im.name).bind(3, encoding).bind(4, int64_t(im.width));
        image->bind(5, int64_t(im.height)).bind(6, int64_t(im.channels)).bind(7, int64_t(im.srgb_encoded ? 1 : 0));
        if (auto s = image->bind_blob(8, data.data(), data.size()).run(); !s) return s;
    }
    auto volume = db_.prepare("INSERT INTO volume VALUES (?,?,?,?,?,?,?,?,?)");
    if (!volume) return volume.error();
    for (const auto& v : volumes) {
        const std::vector<uint8_t> data = encode_values(v.volume.texels, "f16");
        volume->bind(1, int64_t(f.frame)).bind(2, v.texture).bind(3, std::string("f16")).bind(4, int64_t(v.volume.width));
        volume->bind(5, int64_t(v.volume.height)).bind(6, int64_t(v.volume.depth)).bind(7, int64_t(v.volume.channels));
        if (auto s = volume->bind(8, v.levels_json).bind_blob(9, data.data(), data.size()).run(); !s) return s;
    }
    return tx->commit();
}

Status CaptureWriter::finish(const std::string& finished_utc) {
    auto update = db_.prepare("UPDATE capture SET finished_utc = ? WHERE id = 1");
    if (!update) return update.error();
    return update->bind(1, finished_utc).run();
}

// --- Reader ---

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
        // A recording was killed inside a frame's transaction: SQLite's rollback would modify
        // the file, so roll back a private copy instead.
        std::string tmpl = (fs::temp_directory_path() / "conescope-capture-XXXXXX").string();
        if (!mkdtemp(tmpl.data())) return make_error(path + ": cannot make a temporary directory to recover it");
        private_dir = tmpl;
        open_path = (fs::path(private_dir) / "capture").string();
        for (const char* suffix : {"", "-journal", "-wal"}) {
            if (!fs::exists(path + suffix, ec)) continue;
            fs::copy_file(path + suffix, open_path + suffix, ec);
            if (ec) {
                fs::remove_all(private_dir, ec);
                return make_error(path + ": cannot copy it to recover the interrupted recording (" + ec.message() + ")");
            }
        }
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
    auto damaged = [&](const std::string& what) { return make_error(label + ": damaged capture: " + what); };
    auto app_id = db.pragma_int("application_id");
    if (!app_id) return damaged(app_id.error().message.substr(label.size() + 2));
    auto version = db.pragma_int("user_version");
    if (!version) return damaged(version.error().message.substr(label.size() + 2));
    if (*app_id != kCaptureApplicationId)
        return make_error(label + ": not a capture: an SQLite database, but not a ConeScope capture (application_id " +
                          std::to_string(*app_id) + ", captures have " + std::to_string(kCaptureApplicationId) + ")");
    if (*version != kCaptureFormatVersion)
        return make_error(label + ": capture format version " + std::to_string(*version) + "; this conescope reads version " +
                          std::to_string(kCaptureFormatVersion) +
                          (*version > kCaptureFormatVersion ? " (made by a newer conescope)" : ""));
    // Structural damage inside the b-trees, before any query trusts them.
    {
        auto check = db.prepare("PRAGMA quick_check(5)");
        if (!check) return damaged(check.error().message.substr(label.size() + 2));
        std::string problems;
        for (;;) {
            auto row = check->step();
            if (!row) return damaged(row.error().message.substr(label.size() + 2));
            if (!*row) break;
            std::string line = check->column_text(0);
            std::replace(line.begin(), line.end(), '\n', ' ');
            if (line != "ok") problems += (problems.empty() ? "" : "; ") + line;
        }
        if (!problems.empty()) return damaged(problems);
    }

    std::unique_ptr<CaptureReader> r(new CaptureReader());
    r->label_ = label;
    CaptureHeader& h = r->header_;
    try {
        auto q = db.prepare(
            "SELECT format, conescope_version, created_utc, finished_utc, device_name, device_type, driver, api_version,"
            " width, height, frame_seconds, frames_planned, camera_path, tolerance_metric, tolerance, scene_name, scene_source,"
            " scene_hash, scene_blob, params_json FROM capture");
        if (!q) return damaged(q.error().message.substr(label.size() + 2));
        auto row = q->step();
        if (!row) return damaged(row.error().message.substr(label.size() + 2));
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
        if (h.scene_blob.empty() && h.scene_source != "builtin:demo" && h.scene_source != "builtin:cornell")
            return damaged("no embedded scene, and scene_source '" + h.scene_source + "' is not a built-in scene");
        h.params = json_string_map(q->column_text(19), "params_json");
        auto more = q->step();
        if (!more) return damaged(more.error().message.substr(label.size() + 2));
        if (*more) return damaged("the capture table has more than one row");
    } catch (const std::exception& e) {
        return damaged(std::string("capture table: ") + e.what());
    }

    // Runs `sql`, calling `row` for each row; the first error (SQLite's, as damage, or the
    // row's own) ends it.
    auto rows = [&](const char* sql, auto&& row) -> Status {
        auto q = db.prepare(sql);
        if (!q) return damaged(q.error().message.substr(label.size() + 2));
        for (;;) {
            auto more = q->step();
            if (!more) return damaged(more.error().message.substr(label.size() + 2));
            if (!*more) return ok_status();
            if (Status st = row(*q); !st) return st;
        }
    };
    Status st = rows("SELECT frame, t_seconds, camera_json, param_changes_json, objects_json, cascade_levels_json,"
                     " fail_pixels, cpu_frame_ms FROM frame ORDER BY frame",
                     [&](SqliteStatement& q) -> Status {
        const int64_t n = q.column_int(0);
        if (n != int64_t(r->frames_.size()))
            return damaged("frame " + std::to_string(r->frames_.size()) + " is missing (next is " + std::to_string(n) + ")");
        if (n >= kCaptureMaxFrames) return damaged("too many frames");
        CaptureFrame f;
        f.frame = uint32_t(n);
        try {
            f.t_seconds = q.column_double(1);
            if (!std::isfinite(f.t_seconds) || f.t_seconds < 0) throw std::runtime_error("t_seconds is not a time");
            f.camera = json_camera(json::parse(q.column_text(2)));
            f.param_changes = json_string_map(q.column_text(3), "param_changes_json");
            const json objects = json::parse(q.column_text(4));
            if (!objects.is_array()) throw std::runtime_error("objects_json must be an array");
            for (const auto& o : objects)
                f.objects.push_back({o.at("name").get<std::string>(), o.at("kind").get<std::string>(),
                                     o.at("values").get<std::vector<float>>()});
            f.cascade_levels = json::parse(q.column_text(5)).get<std::vector<int>>();
            const int64_t fail = q.column_int(6);
            if (fail < 0 || fail > int64_t(h.width) * h.height) throw std::runtime_error("fail_pixels is out of range");
            f.fail_pixels = uint32_t(fail);
            f.cpu_frame_ms = q.column_double(7);
        } catch (const std::exception& e) {
            return damaged("frame " + std::to_string(n) + ": " + e.what());
        }
        r->frames_.push_back(std::move(f));
        return ok_status();
    });
    if (!st) return st.error();
    auto frame_of = [&](int64_t n) -> CaptureFrame* {
        return n >= 0 && n < int64_t(r->frames_.size()) ? &r->frames_[size_t(n)] : nullptr;
    };
    st = rows("SELECT frame, pass, gpu_ms, cpu_ms FROM pass_timing ORDER BY frame, pass_index", [&](SqliteStatement& q) -> Status {
        CaptureFrame* f = frame_of(q.column_int(0));
        if (!f) return damaged("pass_timing names frame " + std::to_string(q.column_int(0)) + ", which is not in the capture");
        CapturePassTiming t{q.column_text(1), q.column_double(2), q.column_double(3)};
        if (!(std::isfinite(t.gpu_ms) && std::isfinite(t.cpu_ms) && t.gpu_ms >= 0 && t.cpu_ms >= 0))
            return damaged("frame " + std::to_string(f->frame) + " pass " + t.pass + ": timing is not a duration");
        f->timings.push_back(std::move(t));
        return ok_status();
    });
    if (!st) return st.error();
    st = rows("SELECT frame, name, width, height, channels, hash FROM output ORDER BY frame, name", [&](SqliteStatement& q) -> Status {
        CaptureFrame* f = frame_of(q.column_int(0));
        if (!f) return damaged("output names frame " + std::to_string(q.column_int(0)) + ", which is not in the capture");
        const int64_t w = q.column_int(2), ht = q.column_int(3), c = q.column_int(4);
        CaptureOutput o{q.column_text(1), uint32_t(w), uint32_t(ht), uint32_t(c), q.column_text(5)};
        if (w < 1 || ht < 1 || w > kCaptureMaxImageSide || ht > kCaptureMaxImageSide || c < 1 || c > 4 || !is_hex16(o.hash))
            return damaged("frame " + std::to_string(f->frame) + " output " + o.name + ": bad size or hash");
        f->outputs.push_back(std::move(o));
        return ok_status();
    });
    if (!st) return st.error();
    // Stored images and volumes: their declared sizes against their data, without reading the
    // data, so a damaged row is refused on open rather than in the middle of a replay.
    st = rows("SELECT frame, name, encoding, width, height, 1, channels, length(data) FROM image UNION ALL "
              "SELECT frame, texture, encoding, width, height, depth, channels, length(data) FROM volume",
              [&](SqliteStatement& q) -> Status {
        const std::string what = "frame " + std::to_string(q.column_int(0)) + " stored " + q.column_text(1) + ": ";
        if (!frame_of(q.column_int(0))) return damaged(what + "its frame is not in the capture");
        const std::string encoding = q.column_text(2);
        const int64_t w = q.column_int(3), ht = q.column_int(4), d = q.column_int(5), c = q.column_int(6);
        if (encoding_bytes(encoding) == 0) return damaged(what + "unknown encoding '" + encoding + "'");
        if (w < 1 || ht < 1 || d < 1 || w > kCaptureMaxImageSide || ht > kCaptureMaxImageSide || d > 4096 || c < 1 || c > 4)
            return damaged(what + "size out of range");
        const uint64_t expected = uint64_t(w) * uint64_t(ht) * uint64_t(d) * uint64_t(c) * encoding_bytes(encoding);
        if (uint64_t(q.column_int(7)) != expected)
            return damaged(what + std::to_string(q.column_int(7)) + " bytes of data, its size needs " + std::to_string(expected));
        return ok_status();
    });
    if (!st) return st.error();
    r->db_ = std::move(db);
    return r;
}

Result<Scene> CaptureReader::scene() const {
    if (!header_.scene_blob.empty()) return decode_scene(header_.scene_blob, label_);
    // A built-in scene by reference: this build's must be the one recorded, bit for bit.
    Scene scene = header_.scene_source == "builtin:demo" ? make_demo_scene() : make_cornell_scene();
    const std::string now = fnv1a_hex(encode_scene(scene));
    if (now != header_.scene_hash)
        return make_error(label_ + ": the built-in scene '" + scene.name + "' has changed since this capture was recorded (hash " +
                          header_.scene_hash + ", now " + now + "); re-record it (or record with --embed-scene)");
    return scene;
}

namespace {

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
    if (w < 1 || h < 1 || w > kCaptureMaxImageSide || h > kCaptureMaxImageSide || c < 1 || c > 4)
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
