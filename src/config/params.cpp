// src/config/params.cpp — TOML (toml++) and --set into a checked, resolved parameter set.
#include "ringpatch/config/params.hpp"

#include <cmath>
#include <sstream>

#include <toml++/toml.h>

#include "ringpatch/config/aggregate_model.hpp"
#include "ringpatch/core/error.hpp"

namespace ringpatch::config {
namespace {

std::string location(const std::string& source, const toml::source_region& region) {
  return source + ":" + std::to_string(region.begin.line);
}

std::string node_type_name(const toml::node& node) {
  std::ostringstream s;
  s << node.type();
  return s.str();
}

std::string describe_expected(const ParamSpec& spec) {
  if (spec.type == ValueType::choice) {
    std::string s = "one of";
    for (std::size_t i = 0; i < spec.choices.size(); ++i)
      s += (i ? ", \"" : " \"") + spec.choices[i] + "\"";
    return s;
  }
  std::string s = (spec.type == ValueType::integer ? "an " : "a ") + type_name(spec.type);
  if (!spec.unit.empty()) s += " (" + spec.unit + ")";
  return s;
}

std::string unknown_key_message(const std::string& where, const std::string& name) {
  std::string m = where + ": unknown key '" + name + "'";
  const std::string near = nearest_name(name);
  if (!near.empty()) m += " (did you mean '" + near + "'?)";
  return m + "; `ringpatch params` lists every key";
}

// Converts a TOML node to the spec's type, or explains what was expected.
Value convert(const toml::node& node, const ParamSpec& spec, const std::string& where) {
  auto wrong = [&]() {
    return config_error(where + ": key '" + spec.name() + "' expects " + describe_expected(spec) +
                        ", got " + node_type_name(node));
  };
  switch (spec.type) {
    case ValueType::boolean:
      if (auto v = node.value_exact<bool>()) return Value{*v};
      throw wrong();
    case ValueType::integer:
      if (auto v = node.value_exact<std::int64_t>()) return Value{*v};
      throw wrong();
    case ValueType::real:
      if (node.is_floating_point()) return Value{*node.value<double>()};
      if (node.is_integer()) return Value{static_cast<double>(*node.value<std::int64_t>())};
      throw wrong();
    case ValueType::text:
    case ValueType::choice:
      if (auto v = node.value_exact<std::string>()) return Value{*v};
      throw wrong();
  }
  throw wrong();
}

void check_range(const ParamSpec& spec, const Value& value, const std::string& where) {
  if (spec.type == ValueType::choice) {
    const auto& s = std::get<std::string>(value);
    for (const auto& c : spec.choices)
      if (c == s) return;
    throw config_error(where + ": key '" + spec.name() + "' is \"" + s + "\" but must be " +
                       describe_expected(spec));
  }
  double v;
  if (spec.type == ValueType::real)
    v = std::get<double>(value);
  else if (spec.type == ValueType::integer)
    v = static_cast<double>(std::get<std::int64_t>(value));
  else
    return;
  const bool below = spec.min_exclusive ? !(v > spec.min) : !(v >= spec.min);
  if (std::isnan(v) || below || v > spec.max) {
    std::ostringstream m;
    m << where << ": key '" << spec.name() << "' = " << to_toml(value)
      << " is out of range: expected ";
    if (std::isfinite(spec.min)) m << (spec.min_exclusive ? "> " : ">= ") << spec.min;
    if (std::isfinite(spec.min) && std::isfinite(spec.max)) m << " and ";
    if (std::isfinite(spec.max)) m << "<= " << spec.max;
    if (!spec.unit.empty()) m << " " << spec.unit;
    throw config_error(m.str());
  }
}

// A value of the key's type (set() takes a Value of any alternative).
bool value_matches(const ParamSpec& spec, const Value& value) {
  switch (spec.type) {
    case ValueType::boolean:
      return std::holds_alternative<bool>(value);
    case ValueType::integer:
      return std::holds_alternative<std::int64_t>(value);
    case ValueType::real:
      return std::holds_alternative<double>(value);
    case ValueType::text:
    case ValueType::choice:
      return std::holds_alternative<std::string>(value);
  }
  return false;
}

// The enumerator a choice key's word names (the word was checked against the schema).
template <class Enum>
Enum enumerator_of(const std::string& word) {
  for (const auto& w : Choices<Enum>::words)
    if (w.word == word) return w.value;
  throw internal_error("\"" + word + "\" has no enumerator");
}

}  // namespace

Params Params::parse(const std::string& text, const std::string& source_name,
                     const std::vector<std::string>& overrides) {
  Params p;
  p.source_text_ = text;
  p.source_name_ = source_name;
  for (const auto& spec : schema()) p.entries_.push_back(Entry{spec.default_value, "default"});

  toml::table root;
  try {
    root = toml::parse(std::string_view(text), std::string_view(source_name));
  } catch (const toml::parse_error& err) {
    throw config_error(location(source_name, err.source()) +
                       ": TOML syntax error: " + std::string(err.description()));
  }
  for (const auto& [section_key, section_node] : root) {
    const std::string section{section_key.str()};
    const std::string where = location(source_name, section_node.source());
    const toml::table* table = section_node.as_table();
    if (!table) {
      throw config_error(unknown_key_message(where, section) +
                         " (top-level keys must be inside a "
                         "[section])");
    }
    for (const auto& [key, node] : *table) {
      const std::string name = section + "." + std::string(key.str());
      const std::string at = location(source_name, node.source());
      const ParamSpec* spec = find_spec(name);
      if (!spec) throw config_error(unknown_key_message(at, name));
      p.assign(*spec, convert(node, *spec, at), at);
    }
  }

  for (const auto& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos) throw config_error("--set " + o + ": expected section.key=value");
    const std::string name = o.substr(0, eq), raw = o.substr(eq + 1);
    const std::string where = "--set " + name;
    const ParamSpec* spec = find_spec(name);
    if (!spec) throw config_error(unknown_key_message("--set", name));
    Value value;
    if (spec->type == ValueType::text || spec->type == ValueType::choice) {
      // Sweep scripts write --set initial.file=run3.h5 without TOML quotes; accept both.
      value = raw;
      if (raw.size() >= 2 && raw.front() == '"' && raw.back() == '"')
        value = raw.substr(1, raw.size() - 2);
    } else {
      toml::table t;
      try {
        t = toml::parse(std::string_view("v = " + raw), std::string_view("--set"));
      } catch (const toml::parse_error&) {
        throw config_error(where + ": '" + raw + "' is not " + describe_expected(*spec));
      }
      value = convert(*t.get("v"), *spec, where);
    }
    p.assign(*spec, std::move(value), where);
  }
  p.apply_model_defaults();
  p.fill_settings();
  return p;
}

void Params::apply_model_defaults() {
  const auto& model_value = entries_[static_cast<std::size_t>(Key::aggregates_model)].value;
  const auto model = enumerator_of<AggregateModel>(std::get<std::string>(*model_value));
  const std::string origin =
      model == AggregateModel::ringpatch
          ? "default"
          : std::string(model_origin_prefix) + "\"" + std::string(word_of(model)) + "\"";
  for (const ModelDefault& d : model_defaults(model)) {
    Entry& e = entries_[static_cast<std::size_t>(d.key)];
    if (e.origin != "default" && !e.origin.starts_with(model_origin_prefix)) continue;  // given
    e.value = std::string(d.word);
    e.origin = origin;
  }
}

void Params::assign(const ParamSpec& spec, Value value, const std::string& origin) {
  check_range(spec, value, origin);
  Entry& e = entries_.at(index_of(spec));
  e.value = std::move(value);
  e.origin = origin;
}

void Params::set(std::string_view name, Value value) {
  const ParamSpec* spec = find_spec(name);
  if (!spec) throw config_error(unknown_key_message("set", std::string(name)));
  if (spec->type == ValueType::real && std::holds_alternative<std::int64_t>(value))
    value = static_cast<double>(std::get<std::int64_t>(value));
  if (!value_matches(*spec, value))
    throw config_error("set " + spec->name() + ": expected " + describe_expected(*spec));
  assign(*spec, std::move(value), "--set " + std::string(name));
  apply_model_defaults();
  fill_settings();
}

Key Params::key_of(std::string_view name) {
  const ParamSpec* spec = find_spec(name);
  if (!spec) throw internal_error("parameter '" + std::string(name) + "' is not in the schema");
  return static_cast<Key>(index_of(*spec));
}

bool Params::is_set(Key key) const {
  const std::string& origin = entries_.at(static_cast<std::size_t>(key)).origin;
  return origin != "default" && !origin.starts_with(model_origin_prefix);
}
std::string Params::origin(Key key) const {
  return entries_.at(static_cast<std::size_t>(key)).origin;
}

// Every typed field from its entry (the values were checked against the schema on the way in).
void Params::fill_settings() {
  Settings s;
  auto value = [&](Key key) -> const std::optional<Value>& {
    return entries_[static_cast<std::size_t>(key)].value;
  };
#define RINGPATCH_FILL_(section, key, type) \
  s.section.key = std::get<type>(*value(Key::section##_##key));
#define RINGPATCH_REAL_(section, key, ...) RINGPATCH_FILL_(section, key, double)
#define RINGPATCH_INTEGER_(section, key, ...) RINGPATCH_FILL_(section, key, std::int64_t)
#define RINGPATCH_BOOLEAN_(section, key, ...) RINGPATCH_FILL_(section, key, bool)
#define RINGPATCH_TEXT_(section, key, ...) RINGPATCH_FILL_(section, key, std::string)
#define RINGPATCH_OPTIONAL_(section, key, type) \
  if (const auto& v = value(Key::section##_##key)) s.section.key = std::get<type>(*v);
#define RINGPATCH_OPTIONAL_REAL_(section, key, ...) RINGPATCH_OPTIONAL_(section, key, double)
#define RINGPATCH_OPTIONAL_TEXT_(section, key, ...) RINGPATCH_OPTIONAL_(section, key, std::string)
#define RINGPATCH_CHOICE_(section, key, Enum, ...) \
  s.section.key = enumerator_of<Enum>(std::get<std::string>(*value(Key::section##_##key)));
  RINGPATCH_PARAMETERS(RINGPATCH_REAL_, RINGPATCH_OPTIONAL_REAL_, RINGPATCH_INTEGER_,
                       RINGPATCH_BOOLEAN_, RINGPATCH_TEXT_, RINGPATCH_OPTIONAL_TEXT_,
                       RINGPATCH_CHOICE_)
#undef RINGPATCH_FILL_
#undef RINGPATCH_REAL_
#undef RINGPATCH_INTEGER_
#undef RINGPATCH_BOOLEAN_
#undef RINGPATCH_TEXT_
#undef RINGPATCH_OPTIONAL_
#undef RINGPATCH_OPTIONAL_REAL_
#undef RINGPATCH_OPTIONAL_TEXT_
#undef RINGPATCH_CHOICE_
  settings_ = std::move(s);
}

std::vector<std::pair<std::string, Value>> Params::values() const {
  std::vector<std::pair<std::string, Value>> out;
  for (const auto& spec : schema()) {
    const Entry& e = entries_.at(index_of(spec));
    if (e.value) out.emplace_back(spec.name(), *e.value);
  }
  return out;
}

std::string Params::resolved_toml() const {
  std::ostringstream out;
  out << "# resolved parameters of " << source_name_ << "\n";
  std::string section;
  for (const auto& spec : schema()) {
    if (spec.section != section) {
      section = spec.section;
      out << "\n[" << section << "]\n";
    }
    const Entry& e = entries_.at(index_of(spec));
    std::string line =
        e.value ? spec.key + " = " + to_toml(*e.value) : "# " + spec.key + " (unset)";
    if (line.size() < 36) line.resize(36, ' ');
    out << line << "  # " << (spec.unit.empty() ? "" : spec.unit + ", ") << e.origin << "\n";
  }
  return out.str();
}

}  // namespace ringpatch::config
