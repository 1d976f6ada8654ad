// src/config/schema.cpp — the parameter table (parameter_table.hpp) as ParamSpecs, and what is
// derived from them: name look-up with suggestions, TOML spelling, docs/parameters.md.
#include "ringpatch/config/schema.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "ringpatch/config/settings.hpp"
#include "ringpatch/core/error.hpp"

namespace ringpatch::config {
namespace {

ParamSpec spec(std::string section, std::string key, ValueType type, std::optional<Value> def,
               std::string unit, std::string help) {
  ParamSpec s;
  s.section = std::move(section);
  s.key = std::move(key);
  s.type = type;
  s.default_value = std::move(def);
  s.unit = std::move(unit);
  s.help = std::move(help);
  return s;
}
ParamSpec boolean(std::string s, std::string k, bool def, std::string help) {
  return spec(std::move(s), std::move(k), ValueType::boolean, Value{def}, "", std::move(help));
}
ParamSpec integer(std::string s, std::string k, std::optional<std::int64_t> def, double lo,
                  double hi, std::string unit, std::string help) {
  std::optional<Value> d;
  if (def) d = Value{*def};
  ParamSpec p =
      spec(std::move(s), std::move(k), ValueType::integer, d, std::move(unit), std::move(help));
  p.min = lo;
  p.max = hi;
  return p;
}
ParamSpec real(std::string s, std::string k, std::optional<double> def, std::string unit, double lo,
               double hi, bool lo_exclusive, std::string help) {
  std::optional<Value> d;
  if (def) d = Value{*def};
  ParamSpec p =
      spec(std::move(s), std::move(k), ValueType::real, d, std::move(unit), std::move(help));
  p.min = lo;
  p.max = hi;
  p.min_exclusive = lo_exclusive;
  return p;
}
ParamSpec text(std::string s, std::string k, std::optional<std::string> def, std::string help) {
  std::optional<Value> d;
  if (def) d = Value{*def};
  return spec(std::move(s), std::move(k), ValueType::text, d, "", std::move(help));
}
ParamSpec choice(std::string s, std::string k, std::string def, std::vector<std::string> choices,
                 std::string help) {
  ParamSpec p = spec(std::move(s), std::move(k), ValueType::choice, Value{std::move(def)}, "",
                     std::move(help));
  p.choices = std::move(choices);
  return p;
}

template <class Enum>
ParamSpec choice(std::string s, std::string k, Enum def, std::string help) {
  std::vector<std::string> words;
  for (const auto& w : Choices<Enum>::words) words.emplace_back(w.word);
  return choice(std::move(s), std::move(k), std::string(word_of(def)), std::move(words),
                std::move(help));
}

// The table's entries as specs, in its order (which Key follows).
std::vector<ParamSpec> build_schema() {
#define RINGPATCH_REAL_(section, key, def, unit, lo, hi, bound, help) \
  real(#section, #key, def, unit, lo, hi, bound, help),
#define RINGPATCH_OPTIONAL_REAL_(section, key, unit, lo, hi, bound, help) \
  real(#section, #key, std::nullopt, unit, lo, hi, bound, help),
#define RINGPATCH_INTEGER_(section, key, def, unit, lo, hi, help) \
  integer(#section, #key, def, lo, hi, unit, help),
#define RINGPATCH_BOOLEAN_(section, key, def, help) boolean(#section, #key, def, help),
#define RINGPATCH_TEXT_(section, key, def, help) text(#section, #key, def, help),
#define RINGPATCH_OPTIONAL_TEXT_(section, key, help) text(#section, #key, std::nullopt, help),
#define RINGPATCH_CHOICE_(section, key, Enum, def, help) choice(#section, #key, Enum::def, help),
  std::vector<ParamSpec> specs{RINGPATCH_PARAMETERS(
      RINGPATCH_REAL_, RINGPATCH_OPTIONAL_REAL_, RINGPATCH_INTEGER_, RINGPATCH_BOOLEAN_,
      RINGPATCH_TEXT_, RINGPATCH_OPTIONAL_TEXT_, RINGPATCH_CHOICE_)};
#undef RINGPATCH_REAL_
#undef RINGPATCH_OPTIONAL_REAL_
#undef RINGPATCH_INTEGER_
#undef RINGPATCH_BOOLEAN_
#undef RINGPATCH_TEXT_
#undef RINGPATCH_OPTIONAL_TEXT_
#undef RINGPATCH_CHOICE_
  for (std::size_t i = 0; i < specs.size(); ++i)
    if (specs[i].name() != key_names[i])
      throw internal_error("parameter table: " + specs[i].name() + " out of Key order");
  return specs;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string format_real(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (std::isnan(v)) return "nan";
  char buffer[40];
  // Whole numbers of ordinary size read best as 350.0, not 3.5e+02.
  if (v == std::floor(v) && std::abs(v) < 1e15) {
    std::snprintf(buffer, sizeof buffer, "%.1f", v);
    return buffer;
  }
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  // Shortest form that reads back to the same double.
  for (int precision = 1; precision <= 17; ++precision) {
    char trial[40];
    std::snprintf(trial, sizeof trial, "%.*g", precision, v);
    if (std::strtod(trial, nullptr) == v) {
      std::snprintf(buffer, sizeof buffer, "%s", trial);
      break;
    }
  }
  std::string s = buffer;
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}

}  // namespace

const std::vector<ParamSpec>& schema() {
  static const std::vector<ParamSpec> specs = build_schema();
  return specs;
}

const ParamSpec& spec_of(Key key) {
  return schema()[static_cast<std::size_t>(key)];
}

std::size_t index_of(const ParamSpec& spec) {
  return static_cast<std::size_t>(&spec - schema().data());
}

const ParamSpec* find_spec(std::string_view name) {
  for (const auto& s : schema())
    if (s.name() == name) return &s;
  return nullptr;
}

std::string nearest_name(std::string_view name) {
  std::string best;
  std::size_t best_distance = std::string::npos;
  for (const auto& s : schema()) {
    const std::string candidate = s.name();
    std::size_t d = edit_distance(name, candidate);
    // A right key in the wrong section ("run.lx") is close too.
    const auto dot = name.find('.');
    if (dot != std::string_view::npos && name.substr(dot + 1) == s.key)
      d = std::min<std::size_t>(d, 1);
    if (d < best_distance) {
      best_distance = d;
      best = candidate;
    }
  }
  const std::size_t tolerance = std::max<std::size_t>(2, name.size() / 3);
  return best_distance <= tolerance ? best : std::string{};
}

std::string type_name(ValueType type) {
  switch (type) {
    case ValueType::boolean:
      return "boolean";
    case ValueType::integer:
      return "integer";
    case ValueType::real:
      return "real number";
    case ValueType::text:
      return "string";
    case ValueType::choice:
      return "one of";
  }
  return "?";
}

std::string to_toml(const Value& value) {
  struct Visitor {
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(std::int64_t i) const { return std::to_string(i); }
    std::string operator()(double d) const { return format_real(d); }
    std::string operator()(const std::string& s) const {
      std::string out = "\"";
      for (char c : s) {
        if (c == '"' || c == '\\') out += '\\';
        out += c;
      }
      return out + "\"";
    }
  };
  return std::visit(Visitor{}, value);
}

std::string markdown_reference() {
  std::ostringstream out;
  out << "# ringpatch parameters\n\n"
      << "Generated by `ringpatch params --markdown` from the schema in `src/config/schema.cpp`; "
         "do not edit by hand (a test fails when this file is stale).\n\n"
      << "Parameters are read from a TOML file (`[section]` tables) and may be overridden with "
         "`--set section.key=value`. SI units unless stated. Unknown keys are errors.\n";
  std::string section;
  for (const auto& s : schema()) {
    if (s.section != section) {
      section = s.section;
      out << "\n## [" << section << "]\n\n| key | type | default | unit | allowed | meaning |\n"
          << "|---|---|---|---|---|---|\n";
    }
    std::string allowed;
    if (s.type == ValueType::choice) {
      for (const auto& c : s.choices)
        allowed += (allowed.empty() ? "" : ", ") + ("`\"" + c + "\"`");
    } else if (s.type == ValueType::real || s.type == ValueType::integer) {
      const bool has_lo = std::isfinite(s.min), has_hi = std::isfinite(s.max);
      auto num = [&](double v) {
        return s.type == ValueType::integer ? std::to_string(static_cast<long long>(v))
                                            : format_real(v);
      };
      if (has_lo) allowed += (s.min_exclusive ? "> " : ">= ") + num(s.min);
      if (has_hi && s.max < 1e18) allowed += (has_lo ? ", " : "") + ("<= " + num(s.max));
    }
    out << "| `" << s.key << "` | " << (s.type == ValueType::choice ? "string" : type_name(s.type))
        << " | " << (s.default_value ? "`" + to_toml(*s.default_value) + "`" : "(unset)") << " | "
        << s.unit << " | " << allowed << " | " << s.help << " |\n";
  }
  return out.str();
}

}  // namespace ringpatch::config
