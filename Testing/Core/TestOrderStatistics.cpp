// SPDX-License-Identifier: BSD-3-Clause
#include "OrderStatistics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

using raysuite::fluid::OrderStatistics;
using raysuite::fluid::RankReduction;

TEST(OrderStatistics, KthSmallestMatchesSort)
{
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0.0, 5.0);
  std::vector<double> values(1001);
  for (auto& v : values)
  {
    v = g(rng);
  }
  values[10] = values[20] = values[30]; // ties
  values[40] = -0.0;
  values[41] = 0.0;
  values[42] = std::numeric_limits<double>::infinity();
  auto sorted = values;
  std::sort(sorted.begin(), sorted.end());
  const RankReduction single;
  for (std::uint64_t k : { 0u, 1u, 250u, 500u, 999u, 1000u })
  {
    auto copy = values;
    EXPECT_EQ(OrderStatistics::KthSmallest(copy, k, single), sorted[k]) << "k " << k;
  }
  auto copy = values;
  EXPECT_EQ(OrderStatistics::Median(copy, single), sorted[500]);
}

TEST(OrderStatistics, EdgeCases)
{
  const RankReduction single;
  std::vector<double> empty;
  EXPECT_TRUE(std::isnan(OrderStatistics::Median(empty, single)));
  std::vector<double> one{ 4.25 };
  EXPECT_EQ(OrderStatistics::Median(one, single), 4.25);
  std::vector<double> two{ 3.0, 1.0 };
  EXPECT_EQ(OrderStatistics::Median(two, single), 1.0); // lower median
  EXPECT_THROW(OrderStatistics::KthSmallest(two, 2, single), std::out_of_range);
  std::vector<double> nan{ 1.0, std::nan("") };
  EXPECT_THROW(OrderStatistics::Median(nan, single), std::invalid_argument);
}
