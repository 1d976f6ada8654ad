// ringpatch/config/schema.hpp — the parameter schema, generated from parameter_table.hpp: every
// key's type, default, unit, allowed range or values and help. The TOML reader, `--set`,
// `validate`, `params --markdown` (docs/parameters.md) and /RunParameters all read it.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace ringpatch::config {

using Value = std::variant<bool, std::int64_t, double, std::string>;

enum class ValueType { boolean, integer, real, text, choice };

struct ParamSpec {
  std::string section;
  std::string key;
  ValueType type;
  std::optional<Value> default_value;  // nullopt: unset unless the user gives it
  std::string unit;                    // "" for dimensionless
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;
  std::vector<std::string> choices;  // for ValueType::choice
  std::string help;

  std::string name() const { return section + "." + key; }
};

// All keys, grouped by section in the order they are documented.
const std::vector<ParamSpec>& schema();
enum class Key : std::size_t;
// The spec of a key, and the position of a spec in schema() (its Key).
const ParamSpec& spec_of(Key key);
std::size_t index_of(const ParamSpec& spec);
// The spec of "section.key", or nullptr.
const ParamSpec* find_spec(std::string_view name);
// The known name closest to `name` (edit distance), or "" when nothing is close.
std::string nearest_name(std::string_view name);

std::string type_name(ValueType type);
// A value as it would be written in TOML (strings quoted, inf as `inf`).
std::string to_toml(const Value& value);

// docs/parameters.md, generated.
std::string markdown_reference();

}  // namespace ringpatch::config
