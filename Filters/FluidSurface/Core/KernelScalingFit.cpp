// SPDX-License-Identifier: BSD-3-Clause
#include "KernelScalingFit.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace raysuite::fluid
{

void KernelScalingFit::Fit(
  const std::vector<double>& h, const std::vector<double>& ks, int buckets, int degree)
{
  *this = KernelScalingFit();
  std::vector<double> hs, gs;
  for (std::size_t i = 0; i < h.size() && i < ks.size(); ++i)
  {
    const double g = ks[i] * h[i] * h[i];
    if (std::isfinite(h[i]) && h[i] > 0.0 && std::isfinite(g) && g > 0.0)
    {
      hs.push_back(h[i]);
      gs.push_back(g);
    }
  }
  this->Samples = hs.size();
  if (hs.empty())
  {
    return;
  }
  this->HLow = *std::min_element(hs.begin(), hs.end());
  this->HHigh = *std::max_element(hs.begin(), hs.end());
  const double width = this->HHigh - this->HLow;
  buckets = std::max(buckets, 1);
  std::vector<double> sumT(buckets, 0.0), sumG(buckets, 0.0);
  std::vector<std::size_t> count(buckets, 0);
  for (std::size_t i = 0; i < hs.size(); ++i)
  {
    const double t = width > 0.0 ? 2.0 * (hs[i] - this->HLow) / width - 1.0 : 0.0;
    const int b = std::min(buckets - 1, int((t + 1.0) * 0.5 * buckets));
    sumT[b] += t;
    sumG[b] += gs[i];
    ++count[b];
  }
  std::vector<double> t, g;
  for (int b = 0; b < buckets; ++b)
  {
    if (count[b])
    {
      t.push_back(sumT[b] / double(count[b]));
      g.push_back(sumG[b] / double(count[b]));
    }
  }
  degree = std::min<int>(degree, int(t.size()) - 1);
  Eigen::MatrixXd A(t.size(), degree + 1);
  Eigen::VectorXd y(t.size());
  for (std::size_t r = 0; r < t.size(); ++r)
  {
    double p = 1.0;
    for (int c = 0; c <= degree; ++c, p *= t[r])
    {
      A(r, c) = p;
    }
    y(r) = g[r];
  }
  const Eigen::VectorXd x = A.colPivHouseholderQr().solve(y);
  this->Coefficients.assign(x.data(), x.data() + x.size());
  this->Fallback = false;
  // A wild fit (negative or non-finite anywhere in range) is not usable.
  for (int s = 0; s <= 100; ++s)
  {
    const double v = this->Scaling(this->HLow + width * s / 100.0);
    if (!(std::isfinite(v) && v > 0.0))
    {
      this->Coefficients.assign(1, std::accumulate(gs.begin(), gs.end(), 0.0) / double(gs.size()));
      break;
    }
  }
}

double KernelScalingFit::Scaling(double h) const
{
  const double width = this->HHigh - this->HLow;
  const double clamped = std::min(std::max(h, this->HLow), this->HHigh);
  const double t = width > 0.0 ? 2.0 * (clamped - this->HLow) / width - 1.0 : 0.0;
  double g = 0.0;
  for (auto c = this->Coefficients.rbegin(); c != this->Coefficients.rend(); ++c)
  {
    g = g * t + *c;
  }
  return g;
}

double KernelScalingFit::Evaluate(double h) const
{
  const double g = this->Scaling(h);
  return (std::isfinite(g) && g > 0.0 ? g : ContinuumScaling) / (h * h);
}

} // namespace raysuite::fluid
