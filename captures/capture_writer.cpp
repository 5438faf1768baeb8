// CaptureWriter: creates a capture and appends one frame per transaction.
#include "captures/capture_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "captures/capture_codec.h"

namespace cs {

using nlohmann::json;
using namespace capture_codec;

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

}  // namespace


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
    auto frame = db_.prepare("INSERT INTO frame VALUES (?,?,?,?,?,?,?,?)");
    if (!frame) return frame.error();
    frame->bind(1, int64_t(f.frame)).bind(2, f.t_seconds).bind(3, camera_json(f.camera).dump());
    frame->bind(4, string_map_json(f.param_changes)).bind(5, objects_json(f.objects)).bind(6, json(f.cascade_levels).dump());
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

}  // namespace cs
