// SPDX-License-Identifier: BSD-3-Clause
#include "BoxVisibilityOrder.h"

#include <algorithm>
#include <stdexcept>

namespace raysuite::tv
{
namespace
{

void Order(const std::vector<AxisBox>& boxes, const std::array<double, 3>& eye,
  std::vector<int> group, std::vector<int>& out)
{
  if (group.size() <= 1)
  {
    out.insert(out.end(), group.begin(), group.end());
    return;
  }
  for (int a = 0; a < 3; ++a)
  {
    // Sorted by their low side, a split sits where everything so far ends
    // at or before the next box begins.
    std::sort(
      group.begin(), group.end(), [&](int x, int y) { return boxes[x].Low[a] < boxes[y].Low[a]; });
    double reach = boxes[group[0]].High[a];
    for (std::size_t k = 1; k < group.size(); ++k)
    {
      const double next = boxes[group[k]].Low[a];
      if (reach <= next)
      {
        std::vector<int> low(group.begin(), group.begin() + std::ptrdiff_t(k)),
          high(group.begin() + std::ptrdiff_t(k), group.end());
        const bool lowFirst = eye[a] <= next;
        Order(boxes, eye, lowFirst ? low : high, out);
        Order(boxes, eye, lowFirst ? high : low, out);
        return;
      }
      reach = std::max(reach, boxes[group[k]].High[a]);
    }
  }
  throw std::runtime_error(
    "the ranks' pieces of the volume overlap or are not separable by planes");
}

} // namespace

std::vector<int> BoxVisibilityOrder(
  const std::vector<AxisBox>& boxes, const std::array<double, 3>& eye)
{
  std::vector<int> all(boxes.size()), out;
  for (std::size_t i = 0; i < boxes.size(); ++i)
    all[i] = int(i);
  out.reserve(boxes.size());
  Order(boxes, eye, std::move(all), out);
  return out;
}

} // namespace raysuite::tv
