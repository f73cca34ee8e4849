#pragma once
// Between the scene parser's files: one reader per table of the file, the overrides applied
// before them and the checks of the whole scene after them (parse.cpp runs them in order).

#include <cstdint>
#include <string>
#include <vector>

#include "scene/reader.h"
#include "scene/scene.h"

namespace phasespace::scene::detail {

inline constexpr std::int64_t kMaxStates = std::int64_t{1} << 27;  ///< as sim's generators

/// What a value must be: > 0, >= 0 or any finite number.
enum class Sign { positive, non_negative, any };

/// A number, an array of numbers or (when `ranges`) { lin = [a, b, n] } / { log = [a, b, n] },
/// every value of `sign`.
std::vector<double> read_values(const Reader& r, const toml::node& n, const std::string& key,
                                Sign sign, bool ranges);

/// Refuses a scheme name with a control character, as sim's messages would carry it (a NUL
/// would cut the message short).
void check_no_control(const Reader& r, const toml::node& n, const std::string& key,
                      const std::string& names);

/// The number of initial states, as a double so that no product overflows.
double state_count(const Initial& in);

Figure read_figure(const Reader& r, const Table& t);
Model read_model(const Reader& r, const Table& t);
/// `model` gives the default radius_v (round rings in the first spring's phase portrait).
Initial read_initial(const Reader& r, const Table& t, const Model& model);
Simulation read_sim(const Reader& r, const Table& t);
/// `scene` holds the tables read before: the panel's schemes and dt are subsets of sim's.
Panel read_panel(const Reader& r, const Table& t, const Scene& scene);
Animation read_animation(const Reader& r, const Table& t);

/// What sim would reject of the whole scene (sizes, budgets, run parameters), checked before
/// anything runs; errors point at the [sim], [initial] or [[panel]] table (`panel_tables`: the
/// scene's, in order).
void validate_runs(const Reader& r, const Table& sim_table, const Table& initial_table,
                   const std::vector<Table>& panel_tables, const Scene& scene);

/// Applies one --set override "key.path=value" to the document.
void apply_override(toml::table& root, const std::string& text);

}  // namespace phasespace::scene::detail
