// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>
#include <vector>

namespace raysuite::fluid
{

/// The automatic kernel scaling k_s(h) of thesis 3.4.2: (h, k_s) samples of
/// inner particles averaged into buckets of h and fitted by least squares
/// with a polynomial of degree 4.
///
/// k_s has units 1/length^2 (k_s = det(C)^(-1/3)), so the fit is done on the
/// dimensionless g = k_s h^2 over h mapped to [-1, 1]: the result is then
/// scale invariant and the normal equations stay well conditioned at any h.
/// With fewer distinct buckets than the degree needs, the degree drops (one
/// constant h gives a constant); without samples, g is the value of a
/// continuous uniform fluid, 1 / 0.15 (the weighted covariance of a ball of
/// radius h with weights 1 - (r/h)^3 is 0.15 h^2 I).
class KernelScalingFit
{
public:
  static constexpr double ContinuumScaling = 1.0 / 0.15;

  /// Fits from samples; non-finite or non-positive samples are ignored.
  void Fit(
    const std::vector<double>& h, const std::vector<double>& ks, int buckets = 20, int degree = 4);

  /// k_s at h (h outside the sampled range is clamped to it: a polynomial
  /// must not be extrapolated). Always finite and positive.
  double Evaluate(double h) const;

  int GetDegree() const { return int(this->Coefficients.size()) - 1; }
  std::size_t GetNumberOfSamples() const { return this->Samples; }
  bool UsedFallback() const { return this->Fallback; }
  const std::vector<double>& GetCoefficients() const { return this->Coefficients; }

private:
  double Scaling(double h) const; // the fitted g = k_s h^2, unchecked

  std::vector<double> Coefficients{ ContinuumScaling }; // of g over t in [-1, 1]
  double HLow = 0.0, HHigh = 0.0;
  std::size_t Samples = 0;
  bool Fallback = true;
};

} // namespace raysuite::fluid
