// ringpatch/core/vector.hpp — the 3-vector type used at interfaces (Eigen). Bulk particle data
// lives in structure-of-arrays columns (particle_store.hpp); Vec3 is for per-particle algebra.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

namespace ringpatch {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

}  // namespace ringpatch
