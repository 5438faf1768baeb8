#include <gtest/gtest.h>

#include <filesystem>

#include "core/vk/shader_compiler.h"

namespace cs::test {
namespace {

TEST(ShaderCompiler, EveryProjectShaderCompilesAtRunTime) {
    int compiled = 0;
    for (const auto& entry : std::filesystem::directory_iterator(shader_source_dir())) {
        const auto ext = entry.path().extension();
        if (ext != ".comp" && ext != ".vert" && ext != ".frag") continue;
        auto spirv = compile_glsl_file(entry.path().string());
        ASSERT_TRUE(spirv.ok()) << spirv.error().message;
        ASSERT_GT(spirv->size(), 5u);
        EXPECT_EQ((*spirv)[0], 0x07230203u) << entry.path();
        // The build-time SPIR-V of the same file exists and has the same magic and version.
        auto offline = load_spirv(entry.path().filename().string());
        ASSERT_TRUE(offline.ok()) << offline.error().message;
        EXPECT_EQ((*offline)[1], (*spirv)[1]) << "SPIR-V version differs for " << entry.path();
        ++compiled;
    }
    EXPECT_GE(compiled, 4);
}

TEST(ShaderCompiler, ErrorNamesFileAndLine) {
    const std::string source =
        "#version 460\n"
        "layout(local_size_x = 1) in;\n"
        "void main() {\n"
        "    float x = 1.0;\n"
        "    x = undeclared_thing * 2.0;\n"
        "}\n";
    auto spirv = compile_glsl_source(source, "shaders/broken.comp");
    ASSERT_FALSE(spirv.ok());
    EXPECT_NE(spirv.error().message.find("shaders/broken.comp:5:"), std::string::npos) << spirv.error().message;
    EXPECT_NE(spirv.error().message.find("undeclared_thing"), std::string::npos) << spirv.error().message;
}

TEST(ShaderCompiler, MissingIncludeIsNamed) {
    const std::string source =
        "#version 460\n#extension GL_GOOGLE_include_directive : require\n#include \"shared/no_such_header.h\"\n"
        "layout(local_size_x = 1) in;\nvoid main() {}\n";
    auto spirv = compile_glsl_source(source, "inc.comp");
    ASSERT_FALSE(spirv.ok());
    EXPECT_NE(spirv.error().message.find("no_such_header.h"), std::string::npos) << spirv.error().message;
    EXPECT_NE(spirv.error().message.find("inc.comp:3:"), std::string::npos) << spirv.error().message;
}

TEST(ShaderCompiler, UnknownStageAndMissingFile) {
    auto a = compile_glsl_source("void main(){}", "x.glsl");
    ASSERT_FALSE(a.ok());
    EXPECT_NE(a.error().message.find("x.glsl"), std::string::npos);
    auto b = compile_glsl_file("/nonexistent/dir/y.comp");
    ASSERT_FALSE(b.ok());
    EXPECT_NE(b.error().message.find("/nonexistent/dir/y.comp"), std::string::npos);
    auto c = load_spirv("no_such_shader.comp");
    ASSERT_FALSE(c.ok());
    EXPECT_NE(c.error().message.find("no_such_shader.comp.spv"), std::string::npos);
}

}  // namespace
}  // namespace cs::test
