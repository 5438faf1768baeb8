// The capture file without a GPU: the embedded-scene codec, the writer and reader round trip,
// the image metric, and the two promises about files on disk (opening never modifies a
// capture; a recording killed mid-frame still reads up to its last complete frame).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <glm/gtc/packing.hpp>

#include "captures/capture_file.h"
#include "captures/scene_codec.h"
#include "core/scene/particles.h"

namespace cs::test {
namespace {

namespace fs = std::filesystem;

std::vector<uint8_t> file_bytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), {});
}

struct TempDir {
    fs::path path;
    TempDir() {
        std::string tmpl = (fs::temp_directory_path() / "cs-capture-test-XXXXXX").string();
        path = mkdtemp(tmpl.data());
    }
    ~TempDir() { fs::remove_all(path); }
};

CaptureHeader test_header() {
    CaptureHeader h;
    h.conescope_version = "test";
    h.created_utc = "2026-12-13T00:00:00Z";
    h.device_name = "test-device", h.device_type = "cpu", h.driver = "test-driver", h.api_version = "1.3.0";
    h.width = 4, h.height = 2;
    h.frames_planned = 3;
    h.camera_path = "static";
    h.scene_name = "cornell", h.scene_source = "builtin:cornell";
    h.scene_blob = encode_scene(make_cornell_scene());
    h.scene_hash = fnv1a_hex(h.scene_blob);
    h.params = {{"trace.scale", "2"}, {"view.shading", "cone-traced"}};
    return h;
}

// Half-float-exact values, so the f16 storage round trip must be bit exact.
ImageSnapshot test_image(float base) {
    ImageSnapshot im;
    im.name = "final";
    im.width = 4, im.height = 2, im.channels = 4;
    for (int i = 0; i < 32; ++i) im.pixels.push_back(glm::unpackHalf1x16(glm::packHalf1x16(base + 0.37f * float(i))));
    return im;
}

CaptureFrame test_frame(uint32_t n) {
    CaptureFrame f;
    f.frame = n;
    f.t_seconds = n / 30.0;
    f.camera.eye = {0.0f, 1.0f, 3.0f + float(n)};
    f.param_changes = n == 1 ? std::map<std::string, std::string>{{"trace.scale", "1"}} : std::map<std::string, std::string>{};
    f.objects.push_back({"walker", "capsule", {0, 0, 0, 0, 1, 0}});
    f.cascade_levels = {0, int(n)};
    f.fail_pixels = n;
    f.cpu_frame_ms = 10.0 + n;
    f.timings = {{"gbuffer", 1.5, 0.1}, {"screen-trace", 2.5 + n, 0.2}};
    ImageSnapshot im = test_image(float(n));
    f.outputs.push_back({"final", im.width, im.height, im.channels, image_hash(im)});
    return f;
}

TEST(SceneCodec, RoundTripsBuiltInScenesExactly) {
    for (const Scene& scene : {make_demo_scene(), make_cornell_scene(), make_cornell_mirror_scene()}) {
        const std::vector<uint8_t> blob = encode_scene(scene);
        auto decoded = decode_scene(blob, "test");
        ASSERT_TRUE(decoded.ok()) << decoded.error().message;
        EXPECT_EQ(encode_scene(*decoded), blob) << scene.name;  // every field survives, bit for bit
        EXPECT_EQ(decoded->triangle_count(), scene.triangle_count());
        EXPECT_EQ(decoded->capsules.size(), scene.capsules.size());
        EXPECT_EQ(decoded->params, scene.params);
    }
}

// Layout 2 carries each material's roughness, metalness and specular F0, bit for bit.
TEST(SceneCodec, RoundTripsTheSpecularTerms) {
    Scene scene = make_cornell_mirror_scene();
    scene.materials[0].roughness = 0.15f, scene.materials[0].metalness = 0.25f, scene.materials[0].specular = 0.04f;
    const std::vector<uint8_t> blob = encode_scene(scene, 2);
    uint32_t version = 0;
    std::memcpy(&version, blob.data(), 4);
    EXPECT_EQ(version, 2u);
    auto decoded = decode_scene(blob, "test");
    ASSERT_TRUE(decoded.ok()) << decoded.error().message;
    ASSERT_EQ(decoded->materials.size(), scene.materials.size());
    for (size_t i = 0; i < scene.materials.size(); ++i) {
        EXPECT_EQ(decoded->materials[i].roughness, scene.materials[i].roughness) << i;
        EXPECT_EQ(decoded->materials[i].metalness, scene.materials[i].metalness) << i;
        EXPECT_EQ(decoded->materials[i].specular, scene.materials[i].specular) << i;
    }
    EXPECT_EQ(decoded->materials.back().name, "mirror");
    EXPECT_EQ(decoded->materials.back().metalness, 1.0f);
    EXPECT_EQ(decoded->materials.back().roughness, 0.02f);
}

// Layout 1 is what the code before the specular terms wrote: the committed sample captures hold
// the hashes of the built-in scenes' layout-1 blobs, and this build's layout-1 encoding of the
// same scenes must hash the same (the demo gained gloss, nothing else). A layout-1 blob decodes
// with the default terms: Lambertian, as it was recorded.
TEST(SceneCodec, LayoutOneIsThePreviousVersionAndDecodesWithDefaults) {
    EXPECT_EQ(fnv1a_hex(encode_scene(make_cornell_scene(), 1)), "e6753fd4f0f2782c");  // samples/cornell-*.capture
    EXPECT_EQ(fnv1a_hex(encode_scene(make_demo_scene(), 1)), "4d52852283709416");     // samples/demo-orbit.capture
    const Scene demo = make_demo_scene();
    const std::vector<uint8_t> old = encode_scene(demo, 1);
    EXPECT_EQ(old.size() + 12 * demo.materials.size(), encode_scene(demo, 2).size());  // layout 2: 3 f32 more
    EXPECT_EQ(old.size() + 16 * demo.materials.size(), encode_scene(demo, 3).size());  // layout 3: 4 f32 more
    auto decoded = decode_scene(old, "old");
    ASSERT_TRUE(decoded.ok()) << decoded.error().message;
    ASSERT_EQ(decoded->materials.size(), demo.materials.size());
    for (size_t i = 0; i < demo.materials.size(); ++i) {
        const Material& m = decoded->materials[i];
        EXPECT_EQ(m.name, demo.materials[i].name);
        EXPECT_EQ(m.albedo, demo.materials[i].albedo);
        EXPECT_EQ(m.emission, demo.materials[i].emission);
        EXPECT_EQ(m.roughness, 1.0f) << m.name;
        EXPECT_EQ(m.metalness, 0.0f) << m.name;
        EXPECT_EQ(m.specular, 0.0f) << m.name;
    }
    EXPECT_EQ(decoded->triangle_count(), demo.triangle_count());
    EXPECT_EQ(encode_scene(*decoded, 1), old);
    for (size_t n = 0; n < old.size(); n += 97) {  // a cut layout-1 blob is refused like a cut layout-2 one
        EXPECT_FALSE(decode_scene(std::vector<uint8_t>(old.begin(), old.begin() + long(n)), "cut").ok()) << n;
    }
}

// Layout 4 (P22) appends the particle emitters: every field survives bit for bit, so a replay
// simulates the same particles (hash for hash); layout 3 (P23's translucency, before the
// emitters) is layout 4 less its tail and decodes with none.
TEST(SceneCodec, LayoutFourCarriesTheEmittersAndGivesTheSameParticles) {
    Scene demo = make_demo_scene();
    ASSERT_FALSE(demo.particles.empty());
    demo.particles[0].mesh = "house-09";  // a surface source too
    const std::vector<uint8_t> blob = encode_scene(demo);
    EXPECT_EQ(blob[0], 4);
    auto decoded = decode_scene(blob, "test");
    ASSERT_TRUE(decoded.ok()) << decoded.error().message;
    ASSERT_EQ(decoded->particles.size(), demo.particles.size());
    EXPECT_EQ(encode_scene(*decoded), blob);
    for (double t : {0.0, 2.5, 11.0}) {
        EXPECT_EQ(particle_hash(simulate_particles(*decoded, t)), particle_hash(simulate_particles(demo, t))) << t;
    }
    const std::vector<uint8_t> v3 = encode_scene(demo, 3);
    std::vector<uint8_t> head(blob.begin() + 4, blob.begin() + long(v3.size()));
    EXPECT_TRUE(std::equal(head.begin(), head.end(), v3.begin() + 4));  // the tail is appended, nothing moved
    auto none = decode_scene(v3, "v3");
    ASSERT_TRUE(none.ok()) << none.error().message;
    EXPECT_TRUE(none->particles.empty());
    for (size_t n = v3.size(); n < blob.size(); n += 5) {  // a cut tail is refused
        EXPECT_FALSE(decode_scene(std::vector<uint8_t>(blob.begin(), blob.begin() + long(n)), "cut").ok()) << n;
    }
    std::vector<uint8_t> five = v3;
    five[0] = 5;
    auto refused = decode_scene(five, "v5");
    ASSERT_FALSE(refused.ok());
    EXPECT_NE(refused.error().message.find("layout version 5"), std::string::npos) << refused.error().message;
}

// tests/data/captures/small-valid.capture embeds a layout-1 Cornell box; the sample captures name
// built-in scenes by a layout-1 hash. Both still give their scene, with the default terms.
TEST(CaptureFile, CapturesOfThePreviousLayoutStillLoad) {
    auto embedded = CaptureReader::open(std::string(CONESCOPE_TEST_DATA) + "/captures/small-valid.capture");
    ASSERT_TRUE(embedded.ok()) << embedded.error().message;
    ASSERT_FALSE((*embedded)->header().scene_blob.empty());
    EXPECT_EQ((*embedded)->header().scene_blob[0], 1);  // layout 1
    auto scene = (*embedded)->scene();
    ASSERT_TRUE(scene.ok()) << scene.error().message;
    EXPECT_EQ(scene->triangle_count(), make_cornell_scene().triangle_count());
    for (const Material& m : scene->materials) EXPECT_EQ(m.specular, 0.0f) << m.name;

    for (const char* sample : {"demo-orbit.capture", "cornell-static.capture"}) {
        auto named = CaptureReader::open(std::string(CONESCOPE_SAMPLES) + "/" + sample);
        ASSERT_TRUE(named.ok()) << named.error().message;
        ASSERT_TRUE((*named)->header().scene_blob.empty()) << sample;
        auto s = (*named)->scene();
        ASSERT_TRUE(s.ok()) << sample << ": " << s.error().message;
        for (const Material& m : s->materials) {
            EXPECT_EQ(m.roughness, 1.0f) << sample << " " << m.name;
            EXPECT_EQ(m.metalness, 0.0f) << sample << " " << m.name;
            EXPECT_EQ(m.specular, 0.0f) << sample << " " << m.name;
        }
    }
}

// Layout 3 carries P23's translucency; a layout-2 blob (what ConeScope wrote before it) decodes
// with every material opaque (translucency 0) and the rest as written, so a layout-2 capture
// replays what it rendered.
TEST(SceneCodec, LayoutTwoDecodesOpaqueAndLayoutThreeKeepsTranslucency) {
    Scene scene = make_demo_scene();
    size_t translucent = 0;
    for (const Material& m : scene.materials) translucent += m.translucency > 0.0f;
    ASSERT_GE(translucent, 1u) << "the demo has a translucent material (its lamp heads)";
    scene.materials[0].translucency = 0.375f;
    const std::vector<uint8_t> now = encode_scene(scene);
    auto decoded = decode_scene(now, "now");
    ASSERT_TRUE(decoded.ok()) << decoded.error().message;
    for (size_t i = 0; i < scene.materials.size(); ++i)
        EXPECT_EQ(decoded->materials[i].translucency, scene.materials[i].translucency) << i;

    const std::vector<uint8_t> two = encode_scene(scene, 2);
    EXPECT_EQ(two[0], 2);
    EXPECT_EQ(two.size() + 4 * scene.materials.size(), encode_scene(scene, 3).size());
    auto old = decode_scene(two, "two");
    ASSERT_TRUE(old.ok()) << old.error().message;
    for (size_t i = 0; i < scene.materials.size(); ++i) {
        const Material& m = old->materials[i];
        EXPECT_EQ(m.translucency, 0.0f) << m.name;
        EXPECT_EQ(m.roughness, scene.materials[i].roughness) << m.name;
        EXPECT_EQ(m.specular, scene.materials[i].specular) << m.name;
    }
    EXPECT_EQ(encode_scene(*old, 2), two);
    for (size_t n = 0; n < two.size(); n += 97)
        EXPECT_FALSE(decode_scene(std::vector<uint8_t>(two.begin(), two.begin() + long(n)), "cut").ok()) << n;
}

// A built-in scene recorded by reference at layout 2 (its scene_hash the layout-2 blob's) still
// replays: the reader falls back to this build's scene encoded as layout 2, opaque.
TEST(CaptureFile, BuiltInSceneByLayoutTwoHashStillLoads) {
    TempDir dir;
    const std::string path = (dir.path / "layout2.capture").string();
    CaptureHeader h = test_header();
    h.scene_name = "demo", h.scene_source = "builtin:demo";
    h.scene_blob.clear();
    h.scene_hash = fnv1a_hex(encode_scene(make_demo_scene(), 2));
    {
        auto writer = CaptureWriter::create(path, h);
        ASSERT_TRUE(writer.ok()) << writer.error().message;
    }
    auto r = CaptureReader::open(path);
    ASSERT_TRUE(r.ok()) << r.error().message;
    auto scene = (*r)->scene();
    ASSERT_TRUE(scene.ok()) << scene.error().message;
    EXPECT_EQ(scene->triangle_count(), make_demo_scene().triangle_count());
    for (const Material& m : scene->materials) EXPECT_EQ(m.translucency, 0.0f) << m.name;
}

TEST(SceneCodec, RefusesEveryTruncationAndTrailingBytes) {
    const std::vector<uint8_t> blob = encode_scene(make_cornell_scene());
    for (size_t n = 0; n < blob.size(); n += 7) {
        auto r = decode_scene(std::vector<uint8_t>(blob.begin(), blob.begin() + long(n)), "cut");
        ASSERT_FALSE(r.ok()) << n;
        EXPECT_NE(r.error().message.find("cut: "), std::string::npos);
    }
    std::vector<uint8_t> longer = blob;
    longer.push_back(0);
    auto r = decode_scene(longer, "long");
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("trailing"), std::string::npos);
    std::vector<uint8_t> future = blob;
    future[0] = 9;
    r = decode_scene(future, "future");
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("layout version 9"), std::string::npos);
}

TEST(SceneCodec, HashIsFnv1a64) {
    EXPECT_EQ(fnv1a_hex("", 0), "cbf29ce484222325");  // the FNV offset basis
    EXPECT_EQ(fnv1a_hex("a", 1), "af63dc4c8601ec8c");  // published FNV-1a 64 test vector
}

TEST(ImageMetric, RelativeRmse) {
    ImageSnapshot a = test_image(1.0f), b = a;
    EXPECT_EQ(relative_rmse(a, a), 0.0);
    double mean = 0;
    int n = 0;
    for (size_t i = 0; i < b.pixels.size(); ++i)
        if (i % 4 != 3) b.pixels[i] += 0.1f, mean += a.pixels[i], ++n;  // RGB only; alpha ignored
    mean /= n;
    EXPECT_NEAR(relative_rmse(b, a), 0.1 / mean, 1e-6);
    b.pixels[3] += 100.0f;  // alpha does not count
    EXPECT_NEAR(relative_rmse(b, a), 0.1 / mean, 1e-6);
    b.width = 2;
    EXPECT_TRUE(std::isinf(relative_rmse(b, a)));
}

TEST(CaptureFile, WritesAndReadsBack) {
    TempDir dir;
    const std::string path = (dir.path / "t.capture").string();
    {
        auto writer = CaptureWriter::create(path, test_header());
        ASSERT_TRUE(writer.ok()) << writer.error().message;
        for (uint32_t n = 0; n < 3; ++n) {
            CaptureVolume v;
            v.texture = "occlusion";
            v.volume = {"occlusion", 2, 2, 2, 1, {0, 0.5f, 1, 2, 0.25f, 4, 8, -1}};
            v.levels_json = "[]";
            auto s = (*writer)->write_frame(test_frame(n), {test_image(float(n))}, n == 2 ? std::vector{v} : std::vector<CaptureVolume>{});
            ASSERT_TRUE(s.ok()) << s.error().message;
        }
        ASSERT_TRUE((*writer)->finish("2026-12-13T00:00:01Z").ok());
    }
    auto reader = CaptureReader::open(path);
    ASSERT_TRUE(reader.ok()) << reader.error().message;
    const CaptureReader& r = **reader;
    EXPECT_FALSE(r.recovered());
    EXPECT_EQ(r.header().device_name, "test-device");
    EXPECT_EQ(r.header().finished_utc, "2026-12-13T00:00:01Z");
    EXPECT_EQ(r.header().params.at("trace.scale"), "2");
    ASSERT_EQ(r.frame_count(), 3u);
    EXPECT_EQ(r.frame(1).param_changes.at("trace.scale"), "1");
    EXPECT_EQ(r.frame(2).camera.eye.z, 5.0f);
    ASSERT_EQ(r.frame(2).timings.size(), 2u);
    EXPECT_EQ(r.frame(2).timings[0].pass, "gbuffer");  // pipeline order kept
    EXPECT_EQ(r.frame(2).timings[1].gpu_ms, 4.5);
    EXPECT_EQ(r.frame(2).cascade_levels, (std::vector<int>{0, 2}));
    EXPECT_EQ(r.frame(2).objects[0].values[4], 1.0f);
    auto scene = r.scene();
    ASSERT_TRUE(scene.ok());
    EXPECT_EQ(scene->name, "cornell");
    auto image = r.image(1, "final");
    ASSERT_TRUE(image.ok() && image->has_value());
    EXPECT_EQ((*image)->pixels, test_image(1.0f).pixels);  // half floats stored losslessly
    EXPECT_EQ(image_hash(**image), r.frame(1).outputs[0].hash);
    auto missing = r.image(1, "pass/none/none");
    ASSERT_TRUE(missing.ok());
    EXPECT_FALSE(missing->has_value());
    auto volume = r.volume(2, "occlusion");
    ASSERT_TRUE(volume.ok() && volume->has_value());
    EXPECT_EQ((*volume)->volume.texels, (std::vector<float>{0, 0.5f, 1, 2, 0.25f, 4, 8, -1}));
    EXPECT_EQ(r.volume_names(1)->size(), 0u);
}

TEST(CaptureFile, CreateNeverReplacesAFile) {
    TempDir dir;
    const fs::path path = dir.path / "mine.txt";
    std::ofstream(path) << "my notes";
    auto writer = CaptureWriter::create(path.string(), test_header());
    ASSERT_FALSE(writer.ok());
    EXPECT_NE(writer.error().message.find("mine.txt: cannot create"), std::string::npos);
    EXPECT_EQ(file_bytes(path), (std::vector<uint8_t>{'m', 'y', ' ', 'n', 'o', 't', 'e', 's'}));
}

TEST(CaptureFile, OpeningNeverModifiesIt) {
    TempDir dir;
    const fs::path path = dir.path / "t.capture";
    {
        auto writer = CaptureWriter::create(path.string(), test_header());
        ASSERT_TRUE(writer.ok());
        ASSERT_TRUE((*writer)->write_frame(test_frame(0), {test_image(0)}, {}).ok());
    }
    const auto before = file_bytes(path);
    const auto mtime = fs::last_write_time(path);
    for (int i = 0; i < 2; ++i) {
        auto r = CaptureReader::open(path.string());
        ASSERT_TRUE(r.ok()) << r.error().message;
        ASSERT_TRUE((*r)->image(0, "final").ok());
    }
    EXPECT_EQ(file_bytes(path), before);
    EXPECT_EQ(fs::last_write_time(path), mtime);
    EXPECT_FALSE(fs::exists(path.string() + "-journal"));
}

// A child process writes two frames, then dies by SIGKILL in the middle of the third frame's
// transaction after SQLite has already written some of its pages into the file (a one-page
// cache forces that), leaving a hot journal. The reader must give the two complete frames and
// leave the file and its journal exactly as they were.
TEST(CaptureFile, KilledMidFrameStillReadsItsCompleteFrames) {
    TempDir dir;
    const std::string path = (dir.path / "killed.capture").string();
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
        auto writer = CaptureWriter::create(path, test_header());
        if (!writer) _exit(3);
        for (uint32_t n = 0; n < 2; ++n)
            if (!(*writer)->write_frame(test_frame(n), {test_image(float(n))}, {})) _exit(4);
        auto db = SqliteDb::open(path, SQLITE_OPEN_READWRITE, path);
        if (!db || !db->exec("PRAGMA cache_size=1; BEGIN IMMEDIATE; INSERT INTO frame VALUES "
                             "(2, 0.1, '{}', '{}', '[]', '[]', 0, 0);").ok())
            _exit(5);
        // Enough data that it cannot stay in the cache.
        for (int i = 0; i < 64; ++i)
            if (!db->exec("INSERT INTO image VALUES (2, 'junk" + std::to_string(i) + "', 'u8', 1, 1, 1, 0, zeroblob(8000));").ok())
                _exit(6);
        raise(SIGKILL);
    }
    int status = 0;
    waitpid(child, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "child exit " << WEXITSTATUS(status);
    ASSERT_TRUE(fs::exists(path + "-journal") && fs::file_size(path + "-journal") > 0) << "no hot journal left";
    const auto db_before = file_bytes(path), journal_before = file_bytes(path + "-journal");

    auto r = CaptureReader::open(path);
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_TRUE((*r)->recovered());
    EXPECT_EQ((*r)->frame_count(), 2u);
    EXPECT_TRUE((*r)->header().finished_utc.empty());
    auto image = (*r)->image(1, "final");
    ASSERT_TRUE(image.ok() && image->has_value());
    EXPECT_EQ(image_hash(**image), (*r)->frame(1).outputs[0].hash);
    r = Error{};  // close it
    EXPECT_EQ(file_bytes(path), db_before);
    EXPECT_EQ(file_bytes(path + "-journal"), journal_before);
}

TEST(CaptureFile, BuiltInSceneByReferenceMustStillHashTheSame) {
    TempDir dir;
    for (const bool changed : {false, true}) {
        const std::string path = (dir.path / (changed ? "changed.capture" : "same.capture")).string();
        CaptureHeader h = test_header();
        h.scene_blob.clear();  // named, not embedded
        h.scene_hash = changed ? "0123456789abcdef" : fnv1a_hex(encode_scene(make_cornell_scene()));
        {
            auto writer = CaptureWriter::create(path, h);
            ASSERT_TRUE(writer.ok());
        }
        auto r = CaptureReader::open(path);
        ASSERT_TRUE(r.ok()) << r.error().message;
        auto scene = (*r)->scene();
        EXPECT_EQ(scene.ok(), !changed);
        if (changed) {
            EXPECT_NE(scene.error().message.find("has changed since this capture was recorded"), std::string::npos);
        }
    }
}

TEST(CaptureFile, RefusesWhatIsNotACapture) {
    TempDir dir;
    EXPECT_NE(CaptureReader::open((dir.path / "absent.capture").string()).error().message.find("no such file"), std::string::npos);
    EXPECT_NE(CaptureReader::open(dir.path.string()).error().message.find("not a regular file"), std::string::npos);
    const std::string text = "hello";
    auto r = CaptureReader::from_bytes(reinterpret_cast<const uint8_t*>(text.data()), text.size(), "mem");
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("mem: not a capture"), std::string::npos);
}

}  // namespace
}  // namespace cs::test
