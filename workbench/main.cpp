// conescope: the command line. Subcommands: gui (also what `conescope` alone opens), run,
// export cascades, bench [cascades], record, replay, compare, devices, params.
#include <CLI/CLI.hpp>

#include <cstdio>

#include "core/frame/renderer.h"
#include "core/params.h"
#include "core/vk/context.h"
#include "workbench/bench_command.h"
#include "core/passes/roofline.h"
#include "core/graph/binding_table.h"
#include "workbench/capture_commands.h"
#include "workbench/gui/gui_command.h"
#include "workbench/quality_command.h"
#include "workbench/reference_command.h"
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
        std::printf("%-24s default %-8s %s%s\n    %s\n", name.c_str(), params.value_text(name).c_str(), range.c_str(),
                    spec.live ? "  (live)" : "", spec.description.c_str());
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"ConeScope: a workbench for cascaded voxel cone tracing GI (The Tomorrow Children, Q-Games)",
                 "conescope"};
    app.require_subcommand(0, 1);

    cs::GuiOptions gui;
    CLI::App* gui_cmd = app.add_subcommand(
        "gui", "open the workbench window (the default with no command); --frames N --screenshot F: scripted run");
    cs::add_gui_flags(*gui_cmd, gui);

    cs::RunOptions run;
    CLI::App* run_cmd = app.add_subcommand("run", "render frames of a scene headless and write images and timings");
    cs::add_session_flags(*run_cmd, run.session);
    run_cmd->add_flag("--dump-passes", run.dump_passes, "also write every pass's 2D output images to DIR/passes/");
    run_cmd->add_option("--progress", run.progress_every,
                        "every N frames print 'run: frame F/N, S s, rss M MiB' to stderr (0: never)")
        ->check(CLI::Range(0, 100000));

    cs::ExportOptions export_options;
    export_options.session.frames = 64;
    export_options.session.out = "out/cascades";
    CLI::App* export_cmd = app.add_subcommand("export", "write pipeline data as files for other tools");
    export_cmd->require_subcommand(1);
    CLI::App* export_cascades = export_cmd->add_subcommand(
        "cascades", "render frames, then write every cascade texture per level as VTK ImageData (.vti) for ParaView");
    cs::add_session_flags(*export_cascades, export_options.session);
    export_cascades->add_option("--only", export_options.only, "texture names to export (default: all)")
        ->delimiter(',');

    cs::BenchOptions bench_trace;
    bench_trace.session.frames = 5;
    bench_trace.session.out = "";
    bench_trace.session.declare_more_params = cs::RooflineSettings::declare_params;  // roofline.*
    CLI::App* bench_cmd = app.add_subcommand(
        "bench", "measure the screen trace's optimizations against what they replace, side by side in one process");
    bench_cmd->require_subcommand(0, 1);
    cs::add_session_flags(*bench_cmd, bench_trace.session);
    bench_cmd->add_option("--json", bench_trace.json, "also write the results as JSON to this file");
    cs::BenchOptions bench;
    bench.session.frames = 72;
    bench.session.out = "";
    CLI::App* bench_cascades = bench_cmd->add_subcommand(
        "cascades", "amortized cascade update: the ctz schedule (P5) against updating all levels every frame");
    cs::add_session_flags(*bench_cascades, bench.session);
    bench_cascades->add_option("--json", bench.json, "also write the results as JSON to this file");

    cs::RecordOptions record;
    record.session.out = "";
    CLI::App* record_cmd = app.add_subcommand("record", "render frames headless and record their inputs and outputs to a capture file");
    cs::add_session_flags(*record_cmd, record.session);
    record_cmd->add_option("-o,--output", record.output, "the capture file to write (refused if it exists, unless --force)")
        ->required();
    record_cmd->add_option("--camera-path", record.camera_path, "static, orbit, walk, or a JSON file of per-frame cameras")
        ->capture_default_str();
    record_cmd->add_option("--set-at", record.set_at, "change a parameter from a frame on: FRAME:name=value");
    record_cmd->add_option("--store", record.store, "images to store besides the hashes: final, passes, none")
        ->delimiter(',')
        ->capture_default_str();
    record_cmd->add_option("--cascades", record.cascades, "cascade textures to store (names, or all)")->delimiter(',');
    record_cmd->add_option("--cascade-frames", record.cascade_frames, "frames that store --cascades (default: the last)")
        ->delimiter(',');
    record_cmd->add_option("--tolerance", record.tolerance, "relative RMSE a replay on another device may differ by")
        ->capture_default_str();

    record_cmd->add_flag("--embed-scene", record.embed_scene,
                         "embed a built-in scene in the capture (scene files always are; built-ins are named and hashed)");

    cs::ReplayOptions replay;
    CLI::App* replay_cmd = app.add_subcommand("replay", "re-run a capture's recorded inputs; --check compares the outputs");
    replay_cmd->add_option("capture", replay.capture, "the capture file")->required();
    replay_cmd->add_option("--out", replay.out, "write final.exr, final.png and replay.json to this directory");
    replay_cmd->add_flag("--check", replay.check, "compare every output with the recorded one: exit 1 on a difference");
    replay_cmd->add_option("--from", replay.from, "first frame to check (earlier frames run unchecked to rebuild state)");
    replay_cmd->add_option("--to", replay.to, "last frame to replay");
    replay_cmd->add_flag("--update-reference", replay.update_reference,
                         "re-record the capture's expected outputs from this run (replaces the file)");
    replay_cmd->add_option("--device", replay.device, "Vulkan device index (see `conescope devices`)");
    replay_cmd->add_flag("--validate", replay.validate, "enable VK_LAYER_KHRONOS_validation; errors make it exit 1");
    replay_cmd->add_flag("--force", replay.force, "write into an --out directory that holds other files");

    cs::CompareOptions compare;
    CLI::App* compare_cmd = app.add_subcommand("compare", "per-pass timing ratios and image differences between two captures");
    compare_cmd->add_option("a", compare.a, "the capture before the change")->required();
    compare_cmd->add_option("b", compare.b, "the capture after the change")->required();
    compare_cmd->add_option("--json", compare.json, "also write the comparison as JSON to this file");
    compare_cmd->add_flag("--force", compare.force, "overwrite an existing --json file");

    cs::ReferenceOptions reference;
    CLI::App* reference_cmd = app.add_subcommand(
        "reference", "path-trace the scene on the CPU (Embree): the ground truth ConeScope is measured against");
    cs::add_reference_flags(*reference_cmd, reference);

    cs::QualityOptions quality;
    CLI::App* quality_cmd = app.add_subcommand(
        "quality", "ConeScope's stages against the reference on the same camera: per-stage error, error maps, leak probe");
    cs::add_quality_flags(*quality_cmd, quality);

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
    // No command: the workbench on the demo scene.
    // A pass whose shader is missing, fails reflection or disagrees with its binding table
    // cannot be set up: the error names the pass, the shader and the binding (exit 1).
    try {
        if (gui_cmd->parsed() || argc == 1) return cs::gui_command(gui, gui_cmd);
        if (run_cmd->parsed()) return cs::run_command(run);
        if (export_cascades->parsed()) return cs::export_cascades_command(export_options);
        if (bench_cascades->parsed()) return cs::bench_cascades_command(bench);
        if (bench_cmd->parsed()) return cs::bench_trace_command(bench_trace);
        if (record_cmd->parsed()) return cs::record_command(record);
        if (replay_cmd->parsed()) return cs::replay_command(replay);
        if (compare_cmd->parsed()) return cs::compare_command(compare);
        if (reference_cmd->parsed()) return cs::reference_command(reference);
        if (quality_cmd->parsed()) return cs::quality_command(quality);
        if (app.got_subcommand("devices")) return devices_command();
        if (app.got_subcommand("params")) return params_command();
    } catch (const cs::SetupError& e) {
        std::fprintf(stderr, "conescope: %s\n", e.what());
        return 1;
    }
    std::printf("%s", app.help().c_str());
    return 0;
}
