// ringpatch/gravity/replicas.hpp — the displacements of the sheared periodic replicas that give
// gravity its boundary conditions (Perrine (2011) §1.3, Fig. 1.1): `rings` rings of patches around
// the central one. The radial neighbour i is offset azimuthally by -i s(t), exactly as the wrap of
// the boundary (ShearedBoundary), folded into [-ly/2, ly/2) so each ring is centred on the patch.
#pragma once

#include <vector>

#include "ringpatch/core/vector.hpp"
#include "ringpatch/scene/scene.hpp"

namespace ringpatch::gravity {

// (2 rings + 1)^2 offsets for the patch and periodic frames, the central (0, 0, 0) first; only the
// central one in the inertial frame.
std::vector<Vec3> replica_offsets(const Scene& scene, double time, int rings);

}  // namespace ringpatch::gravity
