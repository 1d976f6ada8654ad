// ringpatch/config/choices.hpp — the enumerations of the choice keys and the word each value has
// in a parameter file (Choices<E>::words, the first word listed first in docs/parameters.md).
#pragma once

#include <array>
#include <string_view>

namespace ringpatch::config {

template <class Enum>
struct Word {
  Enum value;
  std::string_view word;
};
template <class Enum>
struct Choices;  // specialised below: static constexpr std::array<Word<Enum>, N> words

enum class Frame { patch, inertial, periodic };
enum class AzimuthalWrap { periodic, random };
enum class InitialSource { random, file };
enum class RestitutionLaw { constant, borderies, bridges };
enum class OverlapStrategy { repel, backstep, adjust };
enum class LimitUnits { v_esc, meters_per_second, v_esc_fiducial };
enum class ImpactSpeed { total, normal };
enum class Prediction { quadratic, quartic };
enum class AggregateModel { ringpatch, perrine2011 };
enum class PairDecisions { once_per_step, every_contact };
enum class Remainder { connected_pieces, one_body };
enum class GravityPrecision { double_precision, single_precision };

template <>
struct Choices<Frame> {
  static constexpr std::array<Word<Frame>, 3> words{
      {{Frame::patch, "patch"}, {Frame::inertial, "inertial"}, {Frame::periodic, "periodic"}}};
};
template <>
struct Choices<AzimuthalWrap> {
  static constexpr std::array<Word<AzimuthalWrap>, 2> words{
      {{AzimuthalWrap::periodic, "periodic"}, {AzimuthalWrap::random, "random"}}};
};
template <>
struct Choices<InitialSource> {
  static constexpr std::array<Word<InitialSource>, 2> words{
      {{InitialSource::random, "random"}, {InitialSource::file, "file"}}};
};
template <>
struct Choices<RestitutionLaw> {
  static constexpr std::array<Word<RestitutionLaw>, 3> words{
      {{RestitutionLaw::constant, "constant"},
       {RestitutionLaw::borderies, "borderies"},
       {RestitutionLaw::bridges, "bridges"}}};
};
template <>
struct Choices<OverlapStrategy> {
  static constexpr std::array<Word<OverlapStrategy>, 3> words{
      {{OverlapStrategy::repel, "repel"},
       {OverlapStrategy::backstep, "backstep"},
       {OverlapStrategy::adjust, "adjust"}}};
};
template <>
struct Choices<LimitUnits> {
  static constexpr std::array<Word<LimitUnits>, 3> words{
      {{LimitUnits::v_esc, "v_esc"},
       {LimitUnits::meters_per_second, "m/s"},
       {LimitUnits::v_esc_fiducial, "v_esc_fiducial"}}};
};
template <>
struct Choices<ImpactSpeed> {
  static constexpr std::array<Word<ImpactSpeed>, 2> words{
      {{ImpactSpeed::total, "total"}, {ImpactSpeed::normal, "normal"}}};
};
template <>
struct Choices<Prediction> {
  static constexpr std::array<Word<Prediction>, 2> words{
      {{Prediction::quadratic, "quadratic"}, {Prediction::quartic, "quartic"}}};
};
template <>
struct Choices<GravityPrecision> {
  static constexpr std::array<Word<GravityPrecision>, 2> words{
      {{GravityPrecision::double_precision, "double"},
       {GravityPrecision::single_precision, "float"}}};
};

template <>
struct Choices<AggregateModel> {
  static constexpr std::array<Word<AggregateModel>, 2> words{
      {{AggregateModel::ringpatch, "ringpatch"}, {AggregateModel::perrine2011, "perrine2011"}}};
};
template <>
struct Choices<PairDecisions> {
  static constexpr std::array<Word<PairDecisions>, 2> words{
      {{PairDecisions::once_per_step, "once_per_step"},
       {PairDecisions::every_contact, "every_contact"}}};
};
template <>
struct Choices<Remainder> {
  static constexpr std::array<Word<Remainder>, 2> words{
      {{Remainder::connected_pieces, "connected_pieces"}, {Remainder::one_body, "one_body"}}};
};

// The word of a value, as written in a parameter file.
template <class Enum>
constexpr std::string_view word_of(Enum value) {
  for (const auto& w : Choices<Enum>::words)
    if (w.value == value) return w.word;
  return {};
}

}  // namespace ringpatch::config
