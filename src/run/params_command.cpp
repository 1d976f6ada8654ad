// src/run/params_command.cpp — `ringpatch params`: every key of the schema, as a list or as the
// Markdown reference (docs/parameters.md).
#include <iostream>
#include <sstream>

#include "ringpatch/config/schema.hpp"
#include "ringpatch/run/commands.hpp"

namespace ringpatch::run {

int list_params(const parallel::Communicator& comm, bool markdown) {
  if (markdown) {
    if (comm.is_root()) std::cout << config::markdown_reference();
    return 0;
  }
  std::ostringstream s;
  for (const auto& spec : config::schema()) {
    s << spec.name() << "  ("
      << (spec.type == config::ValueType::choice ? "string" : config::type_name(spec.type))
      << (spec.unit.empty() ? "" : ", " + spec.unit) << ")  default "
      << (spec.default_value ? config::to_toml(*spec.default_value) : "(unset)") << "\n    "
      << spec.help << "\n";
  }
  if (comm.is_root()) std::cout << s.str();
  return 0;
}

}  // namespace ringpatch::run
