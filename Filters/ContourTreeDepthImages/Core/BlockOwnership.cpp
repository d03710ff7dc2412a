// SPDX-License-Identifier: BSD-3-Clause
#include "BlockOwnership.h"

#include <algorithm>

namespace raysuite::ctdi
{

namespace
{
CellBox Intersect(const CellBox& a, const CellBox& b)
{
  CellBox c;
  for (int k = 0; k < 3; ++k)
  {
    c.Lo[k] = std::max(a.Lo[k], b.Lo[k]);
    c.Hi[k] = std::min(a.Hi[k], b.Hi[k]);
  }
  return c;
}

/// box minus cut (cut inside box) when that is a box: cut spans box in two
/// axes and reaches one end in the third.
bool Subtract(CellBox& box, const CellBox& cut)
{
  int partial = -1;
  for (int k = 0; k < 3; ++k)
    if (cut.Lo[k] != box.Lo[k] || cut.Hi[k] != box.Hi[k])
    {
      if (partial >= 0)
        return false;
      partial = k;
    }
  if (partial < 0)
  {
    box.Hi = box.Lo; // all of it
    return true;
  }
  if (cut.Lo[partial] == box.Lo[partial])
    box.Lo[partial] = cut.Hi[partial];
  else if (cut.Hi[partial] == box.Hi[partial])
    box.Hi[partial] = cut.Lo[partial];
  else
    return false; // a slab through the middle
  return true;
}
} // namespace

std::vector<CellBox> BlockOwnership::Assign(
  const std::vector<std::array<std::int64_t, 6>>& extents, std::string& error)
{
  error.clear();
  const std::size_t n = extents.size();
  std::vector<CellBox> held(n), owned(n);
  for (std::size_t r = 0; r < n; ++r)
  {
    for (int k = 0; k < 3; ++k)
    {
      held[r].Lo[k] = extents[r][2 * k];
      held[r].Hi[k] = extents[r][2 * k + 1]; // cells end one before the last point
    }
    if (held[r].Empty())
      held[r] = CellBox();
  }
  for (std::size_t r = 0; r < n; ++r)
  {
    CellBox box = held[r];
    // Trim the lower ranks' cells off, those that leave a box first; a
    // corner overlap usually vanishes once the face neighbours are off.
    for (bool changed = true; changed && !box.Empty();)
    {
      changed = false;
      for (std::size_t q = 0; q < r && !box.Empty(); ++q)
      {
        const CellBox cut = Intersect(box, held[q]);
        if (!cut.Empty() && Subtract(box, cut))
          changed = true;
      }
    }
    for (std::size_t q = 0; q < r && !box.Empty(); ++q)
      if (!Intersect(box, held[q]).Empty())
      {
        error = "the cells of rank " + std::to_string(r) +
          " not held by a lower rank are not one box (rank " + std::to_string(q) +
          "'s piece overlaps it)";
        return {};
      }
    owned[r] = box.Empty() ? CellBox() : box;
  }
  return owned;
}

} // namespace raysuite::ctdi
