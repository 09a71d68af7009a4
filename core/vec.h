#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace rockcut {

using Vec3 = Eigen::Vector3d;

}  // namespace rockcut
