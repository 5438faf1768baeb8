#include "core/params.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "core/check.h"

namespace cs {

void ParamRegistry::declare(ParamSpec spec) {
    CS_CHECK(!specs_.count(spec.name), ("parameter declared twice: " + spec.name).c_str());
    Value v{spec.default_number, spec.default_choice};
    values_[spec.name] = v;
    specs_[spec.name] = std::move(spec);
}

void ParamRegistry::mark_live(const std::string& name) {
    CS_CHECK(specs_.count(name), ("mark_live of an undeclared parameter: " + name).c_str());
    specs_[name].live = true;
}

void ParamRegistry::declare_float(const std::string& name, double def, double min, double max,
                                  const std::string& description) {
    ParamSpec s{name, ParamType::Float, description, def, min, max, {}, {}};
    declare(std::move(s));
}

void ParamRegistry::declare_int(const std::string& name, int def, int min, int max, const std::string& description) {
    ParamSpec s{name, ParamType::Int, description, double(def), double(min), double(max), {}, {}};
    declare(std::move(s));
}

void ParamRegistry::declare_bool(const std::string& name, bool def, const std::string& description) {
    ParamSpec s{name, ParamType::Bool, description, def ? 1.0 : 0.0, 0.0, 1.0, {}, {}};
    declare(std::move(s));
}

void ParamRegistry::declare_choice(const std::string& name, const std::string& def, std::vector<std::string> choices,
                                   const std::string& description) {
    ParamSpec s{name, ParamType::Choice, description, 0.0, 0.0, 0.0, std::move(choices), def};
    declare(std::move(s));
}

namespace {

std::string join(const std::vector<std::string>& items, const char* sep) {
    std::string out;
    for (size_t i = 0; i < items.size(); ++i) out += (i ? sep : "") + items[i];
    return out;
}

std::string format_number(double v) {
    std::ostringstream ss;
    ss.precision(9);
    ss << v;
    return ss.str();
}

}  // namespace

Status ParamRegistry::set(const std::string& name, const std::string& text) {
    auto it = specs_.find(name);
    if (it == specs_.end())
        return make_error("unknown parameter '" + name + "' (known: " + join(names(), ", ") + ")");
    const ParamSpec& spec = it->second;
    Value v;
    switch (spec.type) {
        case ParamType::Float:
        case ParamType::Int: {
            char* end = nullptr;
            const double number = std::strtod(text.c_str(), &end);
            if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(number))
                return make_error(name + ": '" + text + "' is not a number");
            if (spec.type == ParamType::Int && number != std::floor(number))
                return make_error(name + ": '" + text + "' is not a whole number");
            if (number < spec.min || number > spec.max)
                return make_error(name + ": " + text + " is out of range [" + format_number(spec.min) + ", " +
                                  format_number(spec.max) + "]");
            v.number = number;
            break;
        }
        case ParamType::Bool:
            if (text == "true" || text == "1" || text == "on") v.number = 1.0;
            else if (text == "false" || text == "0" || text == "off") v.number = 0.0;
            else return make_error(name + ": '" + text + "' is not a boolean (true, false, 1, 0, on, off)");
            break;
        case ParamType::Choice: {
            bool found = false;
            for (const auto& c : spec.choices) found |= c == text;
            if (!found) return make_error(name + ": '" + text + "' is not one of " + join(spec.choices, ", "));
            v.choice = text;
            break;
        }
    }
    values_[name] = v;
    ++generation_;
    return ok_status();
}

Status ParamRegistry::set_assignment(const std::string& assignment) {
    const auto eq = assignment.find('=');
    if (eq == std::string::npos || eq == 0)
        return make_error("'" + assignment + "' is not of the form name=value");
    return set(assignment.substr(0, eq), assignment.substr(eq + 1));
}

void ParamRegistry::reset(const std::string& name) {
    const ParamSpec& s = spec(name);
    values_[name] = Value{s.default_number, s.default_choice};
    ++generation_;
}

void ParamRegistry::reset_all() {
    for (const auto& [name, s] : specs_) values_[name] = Value{s.default_number, s.default_choice};
    ++generation_;
}

const ParamSpec& ParamRegistry::spec(const std::string& name) const {
    auto it = specs_.find(name);
    CS_CHECK(it != specs_.end(), ("no such parameter: " + name).c_str());
    return it->second;
}

double ParamRegistry::get_float(const std::string& name) const {
    CS_CHECK(spec(name).type == ParamType::Float, name.c_str());
    return values_.at(name).number;
}

int ParamRegistry::get_int(const std::string& name) const {
    CS_CHECK(spec(name).type == ParamType::Int, name.c_str());
    return int(values_.at(name).number);
}

bool ParamRegistry::get_bool(const std::string& name) const {
    CS_CHECK(spec(name).type == ParamType::Bool, name.c_str());
    return values_.at(name).number != 0.0;
}

const std::string& ParamRegistry::get_choice(const std::string& name) const {
    CS_CHECK(spec(name).type == ParamType::Choice, name.c_str());
    return values_.at(name).choice;
}

std::string ParamRegistry::value_text(const std::string& name) const {
    const ParamSpec& s = spec(name);
    const Value& v = values_.at(name);
    switch (s.type) {
        case ParamType::Float: return format_number(v.number);
        case ParamType::Int: return std::to_string(int(v.number));
        case ParamType::Bool: return v.number != 0.0 ? "true" : "false";
        case ParamType::Choice: return v.choice;
    }
    return "";
}

bool ParamRegistry::is_default(const std::string& name) const {
    const ParamSpec& s = spec(name);
    const Value& v = values_.at(name);
    return s.type == ParamType::Choice ? v.choice == s.default_choice : v.number == s.default_number;
}

std::vector<std::string> ParamRegistry::names() const {
    std::vector<std::string> out;
    for (const auto& [name, s] : specs_) out.push_back(name);
    return out;
}

void FloatParam::declare(ParamRegistry& p) const {
    p.declare_float(name, def, min, max, description);
    if (liveness == Liveness::Live) p.mark_live(name);
}

void IntParam::declare(ParamRegistry& p) const {
    p.declare_int(name, def, min, max, description);
    if (liveness == Liveness::Live) p.mark_live(name);
}

void BoolParam::declare(ParamRegistry& p) const {
    p.declare_bool(name, def, description);
    if (liveness == Liveness::Live) p.mark_live(name);
}

void ChoiceParam::declare(ParamRegistry& p) const {
    p.declare_choice(name, def, choices, description);
    if (liveness == Liveness::Live) p.mark_live(name);
}

size_t ChoiceParam::read(const ParamRegistry& p) const {
    const std::string& value = p.get_choice(name);
    for (size_t i = 0; i < choices.size(); ++i)
        if (choices[i] == value) return i;
    CS_CHECK(false, (std::string("parameter ") + name + " holds a value it does not declare").c_str());
    return 0;
}

}  // namespace cs
