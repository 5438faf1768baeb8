// Shader hot reload without a device: edits to a copy of shaders/ are recompiled, a compile
// error names the file and line and replaces nothing, a fix replaces what load_spirv gives.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/vk/shader_compiler.h"
#include "workbench/shader_watcher.h"

namespace cs::test {
namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

// Writes and moves the modification time on, so coarse file-system clocks still see a change.
void save(const fs::path& p, const std::string& text) {
    const auto before = fs::exists(p) ? fs::last_write_time(p) : fs::file_time_type::min();
    {
        std::ofstream out(p, std::ios::binary | std::ios::trunc);
        out << text;
    }
    if (fs::last_write_time(p) <= before) fs::last_write_time(p, before + std::chrono::seconds(1));
}

class ShaderWatcherTest : public ::testing::Test {
protected:
    void SetUp() override {
        dir = fs::temp_directory_path() / ("conescope-shaders-" + std::to_string(::getpid()));
        fs::remove_all(dir);
        fs::copy(shader_source_dir(), dir, fs::copy_options::recursive);
    }
    void TearDown() override {
        clear_spirv_overrides();
        fs::remove_all(dir);
    }
    fs::path dir;
};

TEST_F(ShaderWatcherTest, ErrorsKeepTheOldShaderAndAFixReplacesIt) {
    ShaderWatcher watcher(dir.string());
    EXPECT_FALSE(watcher.poll().has_value()) << "nothing changed yet";

    const fs::path file = dir / "tonemap.comp";
    const std::string original = read(file);
    const int lines = int(std::count(original.begin(), original.end(), '\n'));
    auto loaded = load_spirv("tonemap.comp");
    ASSERT_TRUE(loaded.ok()) << loaded.error().message;
    const Spirv built = *loaded;

    save(file, original + "this is not glsl;\n");
    auto broken = watcher.poll();
    ASSERT_TRUE(broken.has_value());
    EXPECT_TRUE(broken->compiled.empty());
    EXPECT_NE(broken->error.find("tonemap.comp:" + std::to_string(lines + 1) + ":"), std::string::npos) << broken->error;
    auto after_error = load_spirv("tonemap.comp");
    ASSERT_TRUE(after_error.ok());
    EXPECT_EQ(*after_error, built) << "a failed reload must not replace the running shader";
    EXPECT_FALSE(watcher.poll().has_value()) << "no new change";

    // The fix: the edited (and valid) shader replaces the built one.
    const std::string edited = original + "// edited\n";
    save(file, edited);
    auto fixed = watcher.poll();
    ASSERT_TRUE(fixed.has_value());
    EXPECT_EQ(fixed->error, "");
    EXPECT_EQ(fixed->compiled, std::vector<std::string>{"tonemap.comp"});
    auto expected = compile_glsl_file(file.string());
    ASSERT_TRUE(expected.ok());
    auto reloaded = load_spirv("tonemap.comp");
    ASSERT_TRUE(reloaded.ok());
    EXPECT_EQ(*reloaded, *expected);
    EXPECT_NE(*reloaded, built) << "the edit (a comment) should still change the SPIR-V (its source text is embedded)";
}

TEST_F(ShaderWatcherTest, ASharedHeaderRecompilesEveryStage) {
    ShaderWatcher watcher(dir.string());
    const fs::path header = dir / "shared" / "common.glsl";
    save(header, read(header) + "\n");
    auto reload = watcher.poll();
    ASSERT_TRUE(reload.has_value());
    EXPECT_EQ(reload->error, "");
    size_t stages = 0;
    for (const auto& entry : fs::directory_iterator(dir)) {
        const std::string ext = entry.path().extension().string();
        stages += ext == ".comp" || ext == ".vert" || ext == ".frag";
    }
    EXPECT_EQ(reload->compiled.size(), stages);
    EXPECT_GT(stages, 10u);
}

}  // namespace
}  // namespace cs::test
