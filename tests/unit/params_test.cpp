#include <gtest/gtest.h>

#include "core/frame/renderer.h"
#include "core/params.h"

namespace cs::test {
namespace {

ParamRegistry sample() {
    ParamRegistry p;
    p.declare_float("a.scale", 1.5, 0.0, 10.0, "scale");
    p.declare_int("a.count", 6, 1, 8, "count");
    p.declare_bool("a.flag", true, "flag");
    p.declare_choice("a.mode", "ctz", {"ctz", "round-robin", "all"}, "mode");
    return p;
}

TEST(Params, DefaultsAndSetting) {
    ParamRegistry p = sample();
    EXPECT_EQ(p.get_float("a.scale"), 1.5);
    EXPECT_EQ(p.get_int("a.count"), 6);
    EXPECT_TRUE(p.get_bool("a.flag"));
    EXPECT_EQ(p.get_choice("a.mode"), "ctz");
    EXPECT_TRUE(p.is_default("a.mode"));
    const auto g = p.generation();
    ASSERT_TRUE(p.set("a.scale", "2.25").ok());
    ASSERT_TRUE(p.set_assignment("a.count=3").ok());
    ASSERT_TRUE(p.set("a.flag", "off").ok());
    ASSERT_TRUE(p.set("a.mode", "all").ok());
    EXPECT_GT(p.generation(), g);
    EXPECT_EQ(p.get_float("a.scale"), 2.25);
    EXPECT_EQ(p.get_int("a.count"), 3);
    EXPECT_FALSE(p.get_bool("a.flag"));
    EXPECT_EQ(p.value_text("a.mode"), "all");
    EXPECT_FALSE(p.is_default("a.mode"));
    p.reset("a.mode");
    EXPECT_EQ(p.get_choice("a.mode"), "ctz");
    p.reset_all();
    EXPECT_EQ(p.get_int("a.count"), 6);
}

void expect_error(const Status& s, const std::string& fragment) {
    ASSERT_FALSE(s.ok()) << "expected an error containing: " << fragment;
    EXPECT_NE(s.error().message.find(fragment), std::string::npos) << s.error().message;
}

TEST(Params, BadValuesAreRefusedWithTheirName) {
    ParamRegistry p = sample();
    expect_error(p.set("a.scale", "abc"), "a.scale: 'abc' is not a number");
    expect_error(p.set("a.scale", "11"), "out of range [0, 10]");
    expect_error(p.set("a.scale", "nan"), "is not a number");
    expect_error(p.set("a.scale", ""), "is not a number");
    expect_error(p.set("a.count", "2.5"), "not a whole number");
    expect_error(p.set("a.flag", "maybe"), "is not a boolean");
    expect_error(p.set("a.mode", "sometimes"), "is not one of ctz, round-robin, all");
    expect_error(p.set("a.scal", "1"), "unknown parameter 'a.scal'");
    expect_error(p.set_assignment("a.scale"), "not of the form name=value");
    expect_error(p.set_assignment("=3"), "not of the form name=value");
    EXPECT_EQ(p.get_float("a.scale"), 1.5) << "a refused value must not change the parameter";
}

TEST(Params, RendererDeclaresTonemapParameters) {
    ParamRegistry p;
    Renderer::declare_params(p);
    EXPECT_TRUE(p.has("tonemap.exposure"));
    EXPECT_TRUE(p.has("tonemap.operator"));
    for (const auto& name : p.names()) {
        const auto dot = name.find('.');
        EXPECT_NE(dot, std::string::npos) << name << " should be <pass>.<what>";
    }
}

}  // namespace
}  // namespace cs::test
