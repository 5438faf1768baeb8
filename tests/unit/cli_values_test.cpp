#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "workbench/cli_values.h"
#include "workbench/output_dir.h"

namespace cs::test {
namespace {

TEST(CliValues, Size) {
    auto s = parse_size("--size", "640x360");
    ASSERT_TRUE(s.ok());
    EXPECT_EQ(s->width, 640u);
    EXPECT_EQ(s->height, 360u);
    for (const char* bad : {"640", "x360", "640x", "10x10", "640x360.5", "abcxdef", "99999x100", "-640x360", ""}) {
        auto r = parse_size("--size", bad);
        ASSERT_FALSE(r.ok()) << bad;
        EXPECT_NE(r.error().message.find("--size"), std::string::npos);
    }
}

TEST(CliValues, Vec3) {
    auto v = parse_vec3("--eye", "1,-2.5,3e1");
    ASSERT_TRUE(v.ok());
    EXPECT_EQ(*v, glm::vec3(1.0f, -2.5f, 30.0f));
    for (const char* bad : {"1,2", "1,2,3,4", "a,b,c", "1,,3", "", "1,2,inf"}) {
        auto r = parse_vec3("--eye", bad);
        ASSERT_FALSE(r.ok()) << bad;
        EXPECT_NE(r.error().message.find("--eye"), std::string::npos);
    }
}

TEST(OutputDir, RefusesForeignFilesUnlessForced) {
    namespace fs = std::filesystem;
    const fs::path root = fs::temp_directory_path() / ("cs-outdir-" + std::to_string(::getpid()));
    fs::remove_all(root);
    // A new directory is created and marked.
    ASSERT_TRUE(prepare_output_dir((root / "new").string(), "--out", false).ok());
    EXPECT_TRUE(fs::exists(root / "new" / kOutputMarker));
    // Ours: may be written again.
    EXPECT_TRUE(prepare_output_dir((root / "new").string(), "--out", false).ok());
    // Someone else's files: refused, then allowed with force.
    fs::create_directories(root / "theirs");
    std::ofstream(root / "theirs" / "notes.txt") << "keep me";
    auto refused = prepare_output_dir((root / "theirs").string(), "--out", false);
    ASSERT_FALSE(refused.ok());
    EXPECT_NE(refused.error().message.find("--force"), std::string::npos);
    EXPECT_TRUE(prepare_output_dir((root / "theirs").string(), "--out", true).ok());
    // A file where a directory should be.
    std::ofstream(root / "file") << "x";
    EXPECT_FALSE(prepare_output_dir((root / "file").string(), "--out", true).ok());
    fs::remove_all(root);
}

}  // namespace
}  // namespace cs::test
