// conescope: the command line. Subcommands: run, devices, params. (`gui`, `export`, `bench`,
// `record`, `replay` and `compare` arrive with their issues.)
#include <CLI/CLI.hpp>

#include <cstdio>

#include "core/frame/renderer.h"
#include "core/params.h"
#include "core/vk/context.h"
#include "workbench/run_command.h"

namespace {

int devices_command() {
    auto devices = cs::Context::list_devices();
    if (!devices) {
        std::fprintf(stderr, "conescope devices: %s\n", devices.error().message.c_str());
        return 1;
    }
    for (const auto& d : *devices)
        std::printf("%u: %s (%s), driver %s, Vulkan %s%s\n", d.index, d.name.c_str(), d.type.c_str(), d.driver.c_str(),
                    d.api_version.c_str(), d.usable ? "" : (" - unusable: " + d.unusable_reason).c_str());
    return 0;
}

int params_command() {
    cs::ParamRegistry params;
    cs::Renderer::declare_params(params);
    for (const auto& name : params.names()) {
        const auto& spec = params.spec(name);
        std::string range;
        if (spec.type == cs::ParamType::Choice) {
            for (const auto& c : spec.choices) range += (range.empty() ? "" : "|") + c;
        } else if (spec.type == cs::ParamType::Bool) {
            range = "true|false";
        } else {
            range = "[" + std::to_string(spec.min) + ", " + std::to_string(spec.max) + "]";
        }
        std::printf("%-24s default %-8s %s\n    %s\n", name.c_str(), params.value_text(name).c_str(), range.c_str(),
                    spec.description.c_str());
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"ConeScope: a workbench for cascaded voxel cone tracing GI (The Tomorrow Children, Q-Games)",
                 "conescope"};
    app.require_subcommand(0, 1);

    cs::RunOptions run;
    CLI::App* run_cmd = app.add_subcommand("run", "render frames of a scene headless and write images and timings");
    run_cmd->add_option("--scene", run.scene, "demo, cornell, or a .obj/.gltf/.glb/.json scene file")
        ->capture_default_str();
    run_cmd->add_option("--frames", run.frames, "frames to render (30 Hz scene time)")->capture_default_str();
    run_cmd->add_option("--size", run.size, "image size WIDTHxHEIGHT")->capture_default_str();
    run_cmd->add_option("--eye", run.eye, "camera position X,Y,Z in metres (overrides the scene's)");
    run_cmd->add_option("--target", run.target, "camera target X,Y,Z in metres");
    run_cmd->add_option("--fov", run.fov_deg, "vertical field of view in degrees");
    run_cmd->add_option("--set", run.sets, "set a pipeline parameter, name=value (see `conescope params`)");
    run_cmd->add_option("--out", run.out, "output directory")->capture_default_str();
    run_cmd->add_option("--device", run.device, "Vulkan device index (see `conescope devices`); default: a GPU if any");
    run_cmd->add_flag("--validate", run.validate, "enable VK_LAYER_KHRONOS_validation; errors make the run exit 1");
    run_cmd->add_flag("--dump-passes", run.dump_passes, "also write every pass's output images to DIR/passes/");
    run_cmd->add_flag("--force", run.force, "write into an output directory that holds other files");

    app.add_subcommand("devices", "list the Vulkan devices and which one --device N selects");
    app.add_subcommand("params", "list every pipeline parameter with its default, range and meaning");

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::fprintf(stderr, "conescope: %s\nRun `conescope --help` (or `conescope <command> --help`) for usage.\n",
                     e.what());
        return 2;
    }
    if (run_cmd->parsed()) return cs::run_command(run);
    if (app.got_subcommand("devices")) return devices_command();
    if (app.got_subcommand("params")) return params_command();
    std::printf("%s", app.help().c_str());
    return 0;
}
