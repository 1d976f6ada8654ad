// ringpatch/config/params.hpp — a resolved parameter set: every key of the schema with its value
// and where the value came from (default, file:line, or --set). Built from TOML text plus
// `--set section.key=value` overrides; every error names the file, line and key.
#pragma once

#include <initializer_list>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "ringpatch/config/schema.hpp"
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

  bool has(std::string_view name) const;            // a value exists (set or defaulted)
  bool is_set(std::string_view name) const;         // given by the user
  std::string origin(std::string_view name) const;  // "demo.toml:12", "--set", "default"
  // Given with --set: a key that says on the command line what the file says with another (run
  // length, population) replaces the file's one.
  bool on_command_line(std::string_view name) const { return origin(name).starts_with("--set"); }

  bool boolean(std::string_view name) const;
  std::int64_t integer(std::string_view name) const;
  double real(std::string_view name) const;
  const std::string& text(std::string_view name) const;  // text and choice keys
  // The enumerator that a choice key's value names, e.g.
  // p.choice<Frame>("scene.frame", {{"patch", Frame::patch}, {"inertial", Frame::inertial}}).
  template <class Enum>
  Enum choice(std::string_view name,
              std::initializer_list<std::pair<std::string_view, Enum>> options) const {
    const std::string& value = text(name);
    for (const auto& [word, e] : options)
      if (word == value) return e;
    throw internal_error("parameter '" + std::string(name) + "' = \"" + value +
                         "\" has no enumerator");
  }

  // "section.key" -> value, for /RunParameters; unset keys are left out.
  std::vector<std::pair<std::string, Value>> values() const;
  // The resolved set as TOML with origins in comments (`ringpatch validate`).
  std::string resolved_toml() const;

  const std::string& source_text() const { return source_text_; }
  const std::string& source_name() const { return source_name_; }

  // Sets a value as if given with --set (for tests and programmatic scenes).
  void set(std::string_view name, Value value);  // origin "--set section.key"

 private:
  struct Entry {
    const ParamSpec* spec = nullptr;
    std::optional<Value> value;
    std::string origin = "default";
  };
  const Entry& entry(std::string_view name) const;
  const Value& value_of(std::string_view name, ValueType expected) const;
  void assign(const ParamSpec& spec, Value value, const std::string& origin);

  std::map<std::string, Entry, std::less<>> entries_;
  std::string source_text_;
  std::string source_name_;
};

}  // namespace ringpatch::config
