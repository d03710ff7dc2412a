// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Checks that a counter struct's operator+= adds every counter: the struct
// is taken as the array of 64-bit counters it is (a counter added to the
// struct but not to operator+= fails), each filled with its own values.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace raysuite::testing
{

template <class Counters>
void ExpectSumAddsEveryCounter()
{
  static_assert(
    std::is_trivially_copyable_v<Counters> && sizeof(Counters) % sizeof(std::uint64_t) == 0,
    "only for structs of 64-bit counters");
  constexpr std::size_t n = sizeof(Counters) / sizeof(std::uint64_t);
  std::array<std::uint64_t, n> a{}, b{}, sum{};
  for (std::size_t i = 0; i < n; ++i)
  {
    a[i] = 1000 * (i + 1), b[i] = i + 7;
  }
  Counters x, y;
  // Trivially copyable (its default member initialisers make the default
  // constructor non-trivial, not the copy): memcpy is well defined.
  std::memcpy(static_cast<void*>(&x), a.data(), sizeof(x));
  std::memcpy(static_cast<void*>(&y), b.data(), sizeof(y));
  Counters& result = (x += y);
  EXPECT_EQ(&result, &x);
  std::memcpy(sum.data(), &x, sizeof(x));
  for (std::size_t i = 0; i < n; ++i)
  {
    EXPECT_EQ(sum[i], a[i] + b[i]) << "counter " << i << " of " << n << " not added";
  }
}

} // namespace raysuite::testing
