// Named pipeline parameters: what `--set name=value`, a scene file's "params", the UI and a
// capture all speak. Each pass declares its parameters (name "<pass-or-stage>.<what>", type,
// default, range, description); values are checked against the declaration when set.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "core/result.h"

namespace cs {

enum class ParamType { Float, Int, Bool, Choice };

struct ParamSpec {
    std::string name;         // e.g. "tonemap.exposure"
    ParamType type = ParamType::Float;
    std::string description;  // one line, with units
    double default_number = 0.0;  // Float, Int, Bool (0/1)
    double min = -1e30, max = 1e30;  // inclusive range for Float and Int
    std::vector<std::string> choices;  // Choice: the accepted words
    std::string default_choice;
    // Read every frame: a change shows on the next frame. Any other parameter sizes or builds
    // something when a renderer is created, so changing it means a new renderer.
    bool live = false;
};

class ParamRegistry {
public:
    void declare_float(const std::string& name, double def, double min, double max, const std::string& description);
    void declare_int(const std::string& name, int def, int min, int max, const std::string& description);
    void declare_bool(const std::string& name, bool def, const std::string& description);
    void declare_choice(const std::string& name, const std::string& def, std::vector<std::string> choices,
                        const std::string& description);

    // Marks a declared parameter as live (see ParamSpec::live).
    void mark_live(const std::string& name);

    // Parses and checks `text` for parameter `name`. The error names the parameter and says
    // what is accepted, e.g. "tonemap.exposure: 'abc' is not a number".
    Status set(const std::string& name, const std::string& text);
    // Parses "name=value" (the form of --set).
    Status set_assignment(const std::string& assignment);
    void reset(const std::string& name);
    void reset_all();

    double get_float(const std::string& name) const;
    int get_int(const std::string& name) const;
    bool get_bool(const std::string& name) const;
    const std::string& get_choice(const std::string& name) const;
    std::string value_text(const std::string& name) const;
    bool is_default(const std::string& name) const;

    bool has(const std::string& name) const { return specs_.count(name) != 0; }
    const ParamSpec& spec(const std::string& name) const;
    std::vector<std::string> names() const;  // sorted
    // Bumps on every change, so a pass can cheaply see that it must rebuild something.
    uint64_t generation() const { return generation_; }

private:
    struct Value {
        double number = 0.0;
        std::string choice;
    };
    void declare(ParamSpec spec);
    std::map<std::string, ParamSpec> specs_;
    std::map<std::string, Value> values_;
    uint64_t generation_ = 0;
};

// One declaration per parameter: its name, default, range, description and whether it is live,
// in one place beside the pass that reads it. `declare` registers it (so --set, scene files,
// the UI and captures know it); `read` gives its typed value. A pass reads its parameters by
// these handles, once a frame, into a settings struct, never by a string it could mistype.
enum class Liveness { NewRenderer, Live };

struct FloatParam {
    const char* name;
    double def, min, max;
    const char* description;
    Liveness liveness = Liveness::NewRenderer;
    void declare(ParamRegistry& p) const;
    float read(const ParamRegistry& p) const { return float(p.get_float(name)); }
};

struct IntParam {
    const char* name;
    int def, min, max;
    const char* description;
    Liveness liveness = Liveness::NewRenderer;
    void declare(ParamRegistry& p) const;
    int read(const ParamRegistry& p) const { return p.get_int(name); }
};

struct BoolParam {
    const char* name;
    bool def;
    const char* description;
    Liveness liveness = Liveness::NewRenderer;
    void declare(ParamRegistry& p) const;
    bool read(const ParamRegistry& p) const { return p.get_bool(name); }
};

struct ChoiceParam {
    const char* name;
    const char* def;
    std::vector<std::string> choices;
    const char* description;
    Liveness liveness = Liveness::NewRenderer;
    void declare(ParamRegistry& p) const;
    // The index of the value in `choices`.
    size_t read(const ParamRegistry& p) const;
};

}  // namespace cs
