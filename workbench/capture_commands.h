// `conescope record`, `replay` and `compare`: captures (captures/FORMAT.md) from the command line.
//   record   renders a session headless and writes every frame's inputs and outputs to a capture
//   replay   re-runs a capture's inputs; --check compares the outputs with the recorded ones,
//            --update-reference re-records them on purpose
//   compare  per-pass timing ratios and image differences between two captures of the same inputs
// Exit codes: 0 success (and, for --check, every output matches), 1 a check found a difference
// or the run found a problem (no device, validation errors), 2 bad input.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "workbench/session.h"

namespace cs {

struct RecordOptions {
    SessionOptions session;
    std::string output;                       // -o FILE
    std::string camera_path = "static";       // static, orbit, walk or a JSON file
    std::vector<std::string> set_at;          // "FRAME:name=value"
    std::vector<std::string> store{"final"};  // stored images: final, passes (or none)
    std::vector<std::string> cascades;        // cascade textures to store, or "all"
    std::vector<int> cascade_frames;          // frames that store them (default: the last)
    double tolerance = 0.02;                  // relative RMSE allowed on another device
    bool embed_scene = false;                 // embed a built-in scene too (files always are)
};

struct ReplayOptions {
    std::string capture;
    std::string out;  // empty: write nothing
    bool check = false;
    std::optional<int> from, to;
    bool update_reference = false;
    bool force = false;
    int device = -1;
    bool validate = false;
};

struct CompareOptions {
    std::string a, b;
    std::string json;  // empty: no JSON report
    bool force = false;
};

int record_command(const RecordOptions& options);
int replay_command(const ReplayOptions& options);
int compare_command(const CompareOptions& options);

}  // namespace cs
