#include "app/force_options.h"

#include <utility>

#include "core/error.h"
#include "core/text.h"
#include "sim/initial_conditions.h"

namespace phasespace::app {

ForceChoice parse_force_options(const std::string& force, const std::vector<std::string>& params) {
    std::vector<std::pair<std::string, std::vector<double>>> given;
    bool drive = false;
    for (const std::string& entry : params) {
        const std::size_t eq = entry.find('=');
        const std::string flag = "--param " + one_line(entry.substr(0, 60)) + ": ";
        if (eq == std::string::npos || eq == 0 || eq + 1 == entry.size())
            throw InvalidInput(flag + "expected NAME=VALUES, e.g. beta=0.5 or beta=lin:0:1:5");
        std::string name = entry.substr(0, eq);
        for (const auto& [other, values] : given) {
            if (other == name) throw InvalidInput(flag + "parameter " + name + " is given twice");
        }
        try {
            given.emplace_back(
                std::move(name),
                sim::parse_parameter_values(entry.substr(eq + 1), "--param", std::size_t{1} << 20));
        } catch (const InvalidInput& e) {
            throw InvalidInput(flag + e.what());
        }
        drive |= sim::is_force_preset(force) &&
                 (given.back().first == "F0" || given.back().first == "Omega");
    }
    ForceChoice out;
    if (force == "linear" && !drive) {
        if (!given.empty())
            throw InvalidInput("--param: the linear force -k q - c v has no parameters");
        return out;
    }
    std::vector<std::string> names;
    for (const auto& [name, values] : given) names.push_back(name);
    try {
        out.law = sim::ForceLaw::make(force, names, drive);
    } catch (const sim::ExpressionError& e) {
        throw InvalidInput("--force: " + std::string(e.what()));
    } catch (const InvalidInput& e) {
        throw InvalidInput("--param: " + std::string(e.what()));
    }
    for (const sim::ForceParam& p : out.law->params()) {
        std::vector<double> values{p.default_value};
        for (const auto& [name, v] : given)
            if (name == p.name) values = v;
        out.columns.push_back(std::move(values));
    }
    for (const auto& [name, values] : given) {
        bool known = false;
        std::string allowed;
        for (const sim::ForceParam& p : out.law->params()) {
            known |= p.name == name;
            allowed += (allowed.empty() ? "" : ", ") + p.name;
        }
        if (!known) {
            throw InvalidInput("--param " + name + ": unknown parameter for force " +
                               out.law->name() + " (allowed: " + allowed + ")");
        }
    }
    return out;
}

}  // namespace phasespace::app
