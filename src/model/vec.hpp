#pragma once
// Small fixed-size vector math for the whole engine: Eigen's 3-vector, unaligned, no heap.
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

namespace chute {
using Vec3 = Eigen::Vector3d;
}  // namespace chute
