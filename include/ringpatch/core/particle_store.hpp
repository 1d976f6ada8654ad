// ringpatch/core/particle_store.hpp — the particles a rank owns, as structure-of-arrays columns,
// and ParticleRecord, the trivially copyable form one particle takes in MPI messages.
//
// Conventions (docs/file_formats.md): SI units; positions and velocities in the frame of the scene
// (patch frame: x radial, y azimuthal, z vertical, origin at the patch centre); spins in the space
// frame (rad/s); momentum_y is the canonical momentum P_y = v_y + 2 Omega x of Quinn et al. (2010),
// kept consistent at every step boundary; aggregate_id = -1 for a free particle.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "ringpatch/core/vector.hpp"

namespace ringpatch {

struct ParticleRecord {
  std::uint64_t id;
  std::int64_t aggregate_id;
  double mass;
  double radius;
  double position[3];
  double velocity[3];
  double spin[3];
  double momentum_y;
};
static_assert(std::is_trivially_copyable_v<ParticleRecord>);

class ParticleStore {
 public:
  using Column = std::vector<double>;
  using VectorColumns = std::array<Column, 3>;

  std::vector<std::uint64_t> id;
  std::vector<std::int64_t> aggregate_id;
  Column mass;
  Column radius;
  VectorColumns position;
  VectorColumns velocity;
  VectorColumns spin;
  Column momentum_y;

  std::size_t size() const { return id.size(); }
  bool empty() const { return id.empty(); }

  void resize(std::size_t n);
  void reserve(std::size_t n);
  void clear() { resize(0); }

  void append(const ParticleRecord& r);
  ParticleRecord record(std::size_t i) const;
  void set(std::size_t i, const ParticleRecord& r);

  // Removes the particles at `indices` (ascending) by moving the last particles into their
  // places: O(removed), but it reorders the rest.
  void remove_unordered(const std::vector<std::size_t>& indices);
  // Reorders so that the particles are sorted by id.
  void sort_by_id();
  // Reorders so that neighbours in the patch plane are neighbours in memory (cells of `cell`
  // metres, row by row), which keeps neighbour searches in cache.
  void sort_by_cell(double cell);

  Vec3 position_of(std::size_t i) const { return {position[0][i], position[1][i], position[2][i]}; }
  Vec3 velocity_of(std::size_t i) const { return {velocity[0][i], velocity[1][i], velocity[2][i]}; }

 private:
  void permute(const std::vector<std::size_t>& order);
  // Applies f to every column, so that resize/reserve/permute cannot forget one.
  template <class F>
  void for_each_column(F&& f) {
    f(id);
    f(aggregate_id);
    f(mass);
    f(radius);
    for (auto& c : position) f(c);
    for (auto& c : velocity) f(c);
    for (auto& c : spin) f(c);
    f(momentum_y);
  }
};

}  // namespace ringpatch
