// ringpatch/config/settings.hpp — the parameters as typed fields (settings.gravity.theta is a
// double), one nested struct per section, and Key, the typed name of every key (for origins),
// both generated from parameter_table.hpp. A default-constructed Settings holds the defaults.
#pragma once

#include <cstddef>
#include <cstdint>
#include <iterator>
#include <optional>
#include <string>
#include <string_view>

#include "ringpatch/config/parameter_table.hpp"

namespace ringpatch::config {

#define RINGPATCH_KEY_(section, key, ...) section##_##key,
// Every key, named section_key, in the table's order (which is the schema's).
enum class Key : std::size_t {
  RINGPATCH_PARAMETERS(RINGPATCH_KEY_, RINGPATCH_KEY_, RINGPATCH_KEY_, RINGPATCH_KEY_,
                       RINGPATCH_KEY_, RINGPATCH_KEY_, RINGPATCH_KEY_)
};
#undef RINGPATCH_KEY_

#define RINGPATCH_NAME_(section, key, ...) #section "." #key,
inline constexpr std::string_view key_names[] = {
    RINGPATCH_PARAMETERS(RINGPATCH_NAME_, RINGPATCH_NAME_, RINGPATCH_NAME_, RINGPATCH_NAME_,
                         RINGPATCH_NAME_, RINGPATCH_NAME_, RINGPATCH_NAME_)};
#undef RINGPATCH_NAME_

inline constexpr std::size_t key_count = std::size(key_names);

// "section.key"
constexpr std::string_view name_of(Key key) {
  return key_names[static_cast<std::size_t>(key)];
}

#define RINGPATCH_REAL_(section, key, def, ...) double key = def;
#define RINGPATCH_OPTIONAL_REAL_(section, key, ...) std::optional<double> key;
#define RINGPATCH_INTEGER_(section, key, def, ...) std::int64_t key = def;
#define RINGPATCH_BOOLEAN_(section, key, def, ...) bool key = def;
#define RINGPATCH_TEXT_(section, key, def, ...) std::string key = def;
#define RINGPATCH_OPTIONAL_TEXT_(section, key, ...) std::optional<std::string> key;
#define RINGPATCH_CHOICE_(section, key, Enum, def, ...) Enum key = Enum::def;
#define RINGPATCH_SECTION_(section)                                                         \
  struct section##_keys {                                                                   \
    RINGPATCH_KEYS_##section(RINGPATCH_REAL_, RINGPATCH_OPTIONAL_REAL_, RINGPATCH_INTEGER_, \
                             RINGPATCH_BOOLEAN_, RINGPATCH_TEXT_, RINGPATCH_OPTIONAL_TEXT_, \
                             RINGPATCH_CHOICE_)                                             \
  } section;

// The resolved parameters, typed; std::optional where a key has no default (unset unless given).
// Filled once from a resolved Params (Params::settings()).
struct Settings {
  RINGPATCH_SECTIONS(RINGPATCH_SECTION_)
};

#undef RINGPATCH_SECTION_
#undef RINGPATCH_REAL_
#undef RINGPATCH_OPTIONAL_REAL_
#undef RINGPATCH_INTEGER_
#undef RINGPATCH_BOOLEAN_
#undef RINGPATCH_TEXT_
#undef RINGPATCH_OPTIONAL_TEXT_
#undef RINGPATCH_CHOICE_

}  // namespace ringpatch::config
