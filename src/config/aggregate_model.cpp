// src/config/aggregate_model.cpp — the aggregate choices of each aggregates.model (docs/physics.md
// argues ringpatch's; the dissertation's are cited by section).
#include "ringpatch/config/aggregate_model.hpp"

namespace ringpatch::config {

std::vector<ModelDefault> model_defaults(AggregateModel model) {
  if (model == AggregateModel::perrine2011)
    return {
        // §3.1: fixed limits, M x 0.53 mm/s, the escape speed of the fiducial 1 m particle.
        {Key::aggregates_limit_units, word_of(LimitUnits::v_esc_fiducial)},
        // §4.5: the shear speed (a grazing, all-tangential speed) is the floor of impact speeds.
        {Key::aggregates_impact_speed, word_of(ImpactSpeed::total)},
        // §2.2: every collision outcome decided as it comes; no per-step rule.
        {Key::aggregates_pair_decisions, word_of(PairDecisions::every_contact)},
        // §2.2: "fragmentation is limited to removing individual particles", no splits.
        {Key::aggregates_remainder, word_of(Remainder::one_body)},
    };
  return {
      {Key::aggregates_limit_units, word_of(LimitUnits::v_esc)},
      {Key::aggregates_impact_speed, word_of(ImpactSpeed::total)},
      {Key::aggregates_pair_decisions, word_of(PairDecisions::once_per_step)},
      {Key::aggregates_remainder, word_of(Remainder::connected_pieces)},
  };
}

}  // namespace ringpatch::config
