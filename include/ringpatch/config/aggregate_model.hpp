// ringpatch/config/aggregate_model.hpp — the one place that maps aggregates.model to the default
// of each aggregate choice it governs (the keys marked "(model)" in parameter_table.hpp).
#pragma once

#include <string_view>
#include <vector>

#include "ringpatch/config/settings.hpp"

namespace ringpatch::config {

// A governed key and the word it defaults to under a model.
struct ModelDefault {
  Key key;
  std::string_view word;
};

// Every key the model governs with its default under `model`. "ringpatch" gives the schema's own
// defaults; "perrine2011" the dissertation's choices (Perrine (2011) §2.2, §2.3.4, §3.1, §4.5).
std::vector<ModelDefault> model_defaults(AggregateModel model);

// How a key that takes its value from the model is shown as its origin (`ringpatch validate`).
inline constexpr std::string_view model_origin_prefix = "default of aggregates.model = ";

}  // namespace ringpatch::config
