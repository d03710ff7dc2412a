// SPDX-License-Identifier: BSD-3-Clause
// A camera as the renderers take it: the world -> NDC matrix of the tests.
#pragma once

#include <Eigen/Dense>

#include <array>
#include <cmath>

namespace raysuite::fluid::testing
{

// Row-major world -> NDC of a camera at eye looking at target (OpenGL
// conventions, as VTK's composite projection), perspective or parallel.
inline std::array<double, 16> View(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
  bool perspective, double aspect, double n = 0.05)
{
  const Eigen::Vector3d f = (target - eye).normalized();
  const Eigen::Vector3d s = f.cross(Eigen::Vector3d::UnitY()).normalized(), u = s.cross(f);
  Eigen::Matrix4d view = Eigen::Matrix4d::Identity();
  view.block<1, 3>(0, 0) = s.transpose();
  view.block<1, 3>(1, 0) = u.transpose();
  view.block<1, 3>(2, 0) = -f.transpose();
  view(0, 3) = -s.dot(eye);
  view(1, 3) = -u.dot(eye);
  view(2, 3) = f.dot(eye);
  const double fa = 5.0;
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  if (perspective)
  {
    const double t = std::tan(0.5 * 30.0 * M_PI / 180.0);
    p(0, 0) = 1.0 / (t * aspect);
    p(1, 1) = 1.0 / t;
    p(2, 2) = -(fa + n) / (fa - n);
    p(2, 3) = -2.0 * fa * n / (fa - n);
    p(3, 2) = -1.0;
  }
  else
  {
    const double half = 0.2;
    p(0, 0) = 1.0 / (half * aspect);
    p(1, 1) = 1.0 / half;
    p(2, 2) = -2.0 / (fa - n);
    p(2, 3) = -(fa + n) / (fa - n);
    p(3, 3) = 1.0;
  }
  const Eigen::Matrix4d m = p * view;
  std::array<double, 16> out;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      out[4 * r + c] = m(r, c);
  return out;
}

} // namespace raysuite::fluid::testing
