// SPDX-License-Identifier: BSD-3-Clause
// phi along a ray from the candidates' columns (AVX2 where the CPU has it)
// against the plain sum over every candidate.
#include "CandidateColumns.h"
#include "SmootherstepKernel.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

using namespace raysuite::fluid;

namespace
{
struct Candidate
{
  float T0, T1, C, R, S, W;
};
} // namespace

TEST(CandidateColumns, FieldEqualsTheSumOverCoveringCandidates)
{
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  // Counts that fill whole lanes, leave a tail, or are empty.
  for (const std::size_t n : { 0u, 1u, 7u, 8u, 9u, 23u, 64u, 100u })
  {
    std::vector<Candidate> list(n);
    for (Candidate& c : list)
    {
      c.C = 10.0f * u(rng);
      c.S = 0.5f + 4.0f * u(rng);
      c.R = 0.9f * u(rng);
      const float half = std::sqrt((1.0f - c.R) / c.S);
      c.T0 = c.C - half;
      c.T1 = c.C + half;
      c.W = 0.1f + u(rng);
    }
    std::sort(
      list.begin(), list.end(), [](const Candidate& a, const Candidate& b) { return a.T0 < b.T0; });
    CandidateColumns columns;
    columns.Assign(list);
    for (int k = 0; k <= 240; ++k)
    {
      const float t = -1.0f + 0.05f * float(k); // before, among and after all of them
      double expected = 0.0;
      std::uint64_t covering = 0;
      for (const Candidate& c : list)
      {
        if (t >= c.T0 && t <= c.T1)
        {
          const double d = double(t) - c.C;
          expected += c.W * ReversedSmootherstep(std::sqrt(c.R + c.S * d * d));
          ++covering;
        }
      }
      std::uint64_t evaluations = 0;
      const float phi = columns.Field(t, evaluations);
      EXPECT_EQ(evaluations, covering) << "n " << n << " t " << t;
      EXPECT_NEAR(phi, expected, 1e-5 * (1.0 + expected)) << "n " << n << " t " << t;
    }
  }
}
