// SPDX-License-Identifier: BSD-3-Clause
#pragma once

namespace raysuite::fluid
{

/// P(x) = 1 - (6x^5 - 15x^4 + 10x^3) on [0, 1], 0 beyond: the reversed
/// smootherstep of thesis 3.4.2 (C2 at both ends, support [0, 1]); in
/// float too, for the ray caster's field samples.
template <typename Real>
inline Real ReversedSmootherstep(Real x)
{
  if (!(x < Real(1)))
  {
    return Real(0);
  }
  if (x <= Real(0))
  {
    return Real(1);
  }
  return Real(1) - x * x * x * (x * (Real(6) * x - Real(15)) + Real(10));
}

/// dP/dx = -30 x^2 (1 - x)^2 on [0, 1], 0 beyond (for surface normals).
inline double ReversedSmootherstepDerivative(double x)
{
  if (!(x < 1.0) || x <= 0.0)
  {
    return 0.0;
  }
  const double y = x * (1.0 - x);
  return -30.0 * y * y;
}

} // namespace raysuite::fluid
