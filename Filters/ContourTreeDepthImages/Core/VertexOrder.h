// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <tbb/parallel_sort.h>

namespace raysuite::ctdi
{

/// The total order of the vertices that every later step uses, computed once:
/// by value, ties broken by vertex index (simulation of simplicity, as VTK-m
/// and TTK do), so plateaus and integer data behave like a generic field.
struct VertexOrder
{
  std::vector<std::uint32_t> Sorted; ///< rank -> vertex
  std::vector<std::uint32_t> Rank;   ///< vertex -> rank

  /// Throws std::invalid_argument naming how many values are NaN or infinite.
  template <typename T>
  static VertexOrder Compute(const T* values, std::size_t count);
};

namespace detail
{
/// Unsigned integer whose order is the order of the values (-0 == +0).
template <typename T>
auto OrderedBits(T value)
{
  if constexpr (std::is_floating_point_v<T>)
  {
    using U = std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>;
    if (value == T(0))
      value = T(0);
    U bits;
    std::memcpy(&bits, &value, sizeof bits);
    const U sign = U(1) << (8 * sizeof(U) - 1);
    return (bits & sign) ? U(~bits) : U(bits | sign);
  }
  else
  {
    using U = std::make_unsigned_t<T>;
    U bits = U(value);
    if constexpr (std::is_signed_v<T>)
      bits ^= U(U(1) << (8 * sizeof(U) - 1));
    return bits;
  }
}
} // namespace detail

template <typename T>
VertexOrder VertexOrder::Compute(const T* values, std::size_t count)
{
  if (count > std::size_t(UINT32_MAX) - 1)
    throw std::invalid_argument("more than 2^32 - 2 vertices");
  if constexpr (std::is_floating_point_v<T>)
  {
    const std::size_t bad = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, count), std::size_t(0),
      [&](const tbb::blocked_range<std::size_t>& r, std::size_t n)
      {
        for (std::size_t i = r.begin(); i != r.end(); ++i)
          n += !std::isfinite(values[i]);
        return n;
      },
      std::plus<>());
    if (bad)
      throw std::invalid_argument(std::to_string(bad) + " of " + std::to_string(count) +
        " scalar values are NaN or infinite; the contour tree needs finite values");
  }
  VertexOrder order;
  order.Sorted.resize(count);
  order.Rank.resize(count);
  if constexpr (sizeof(T) <= 4)
  {
    // One 64-bit key per vertex: value bits above the index.
    std::vector<std::uint64_t> keys(count);
    tbb::parallel_for(std::size_t(0), count,
      [&](std::size_t i) { keys[i] = (std::uint64_t(detail::OrderedBits(values[i])) << 32) | i; });
    tbb::parallel_sort(keys.begin(), keys.end());
    tbb::parallel_for(std::size_t(0), count,
      [&](std::size_t r)
      {
        const auto v = std::uint32_t(keys[r]);
        order.Sorted[r] = v;
        order.Rank[v] = std::uint32_t(r);
      });
  }
  else
  {
    struct Key
    {
      std::uint64_t Bits;
      std::uint32_t Vertex;
      bool operator<(const Key& o) const
      {
        return Bits < o.Bits || (Bits == o.Bits && Vertex < o.Vertex);
      }
    };
    std::vector<Key> keys(count);
    tbb::parallel_for(std::size_t(0), count,
      [&](std::size_t i) {
        keys[i] = { std::uint64_t(detail::OrderedBits(values[i])), std::uint32_t(i) };
      });
    tbb::parallel_sort(keys.begin(), keys.end());
    tbb::parallel_for(std::size_t(0), count,
      [&](std::size_t r)
      {
        order.Sorted[r] = keys[r].Vertex;
        order.Rank[keys[r].Vertex] = std::uint32_t(r);
      });
  }
  return order;
}

} // namespace raysuite::ctdi
