// ringpatch/config/params.hpp — a resolved parameter set: every key of the schema with its value,
// where the value came from (default, file:line, or --set) and the same values typed (Settings).
// Built from TOML text plus `--set section.key=value` overrides; errors name file, line and key.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "ringpatch/config/schema.hpp"
#include "ringpatch/config/settings.hpp"
#include "ringpatch/core/error.hpp"

namespace ringpatch::config {

class Params {
 public:
  // Parses TOML `text` (its name, usually the file path, is used in messages), then applies
  // overrides of the form "section.key=value". Throws Error(ExitCode::config) on any problem.
  static Params parse(const std::string& text, const std::string& source_name,
                      const std::vector<std::string>& overrides = {});
  // The defaults only (for tests and tools).
  static Params defaults() { return parse("", "<defaults>"); }

  // The typed values (settings().gravity.theta), filled whenever the set changes.
  const Settings& settings() const { return settings_; }

  // Given by the user (a key defaulted by aggregates.model is not: config/aggregate_model.hpp).
  bool is_set(Key key) const;
  std::string origin(Key key) const;  // "demo.toml:12", "--set section.key", "default"
  // Given with --set: a key that says on the command line what the file says with another (run
  // length, population) replaces the file's one.
  bool on_command_line(Key key) const { return origin(key).starts_with("--set"); }
  // The same by name, for tools and tests that hold a "section.key" string.
  bool is_set(std::string_view name) const { return is_set(key_of(name)); }
  std::string origin(std::string_view name) const { return origin(key_of(name)); }

  // "section.key" -> value, for /RunParameters; unset keys are left out.
  std::vector<std::pair<std::string, Value>> values() const;
  // The resolved set as TOML with origins in comments (`ringpatch validate`).
  std::string resolved_toml() const;

  const std::string& source_text() const { return source_text_; }
  const std::string& source_name() const { return source_name_; }

  // Sets a value as if given with --set (for tests and programmatic scenes).
  void set(std::string_view name, Value value);  // origin "--set section.key"
  void set(Key key, Value value) { set(name_of(key), std::move(value)); }

 private:
  struct Entry {
    std::optional<Value> value;
    std::string origin = "default";
  };
  static Key key_of(std::string_view name);
  void assign(const ParamSpec& spec, Value value, const std::string& origin);
  void fill_settings();
  // Keys governed by aggregates.model and not given take the model's default.
  void apply_model_defaults();

  std::vector<Entry> entries_;  // one per key, in Key order
  Settings settings_;
  std::string source_text_;
  std::string source_name_;
};

}  // namespace ringpatch::config
