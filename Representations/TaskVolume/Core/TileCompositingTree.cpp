// SPDX-License-Identifier: BSD-3-Clause
#include "TileCompositingTree.h"

#include <algorithm>

namespace raysuite::tv
{

void TileCompositingTree::Build()
{
  const std::size_t n = Blocks.size();
  Images.resize(n);
  Empty.assign(n, 0);
  std::atomic_store(&Front, std::shared_ptr<const FrontOpacity>());
  LevelOffset.clear();
  std::size_t nodes = 0;
  for (std::size_t width = n;; width = (width + 1) / 2)
  {
    LevelOffset.push_back(nodes);
    nodes += width;
    if (width <= 1)
      break;
  }
  Arrivals.reset(new std::atomic<int>[std::max<std::size_t>(1, nodes)]);
  for (std::size_t k = 0; k < nodes; ++k)
    Arrivals[k] = 0;
}

void TileCompositingTree::Drop(std::size_t position, const Handlers& h)
{
  if (Images[position] && h.Release)
    h.Release(std::move(Images[position]));
  Images[position].reset();
  Empty[position] = 1;
}

void TileCompositingTree::CancelFrom(std::size_t covered)
{
  std::size_t current = Cancelled.load();
  while (covered < current && !Cancelled.compare_exchange_weak(current, covered))
  {
  }
}

void TileCompositingTree::Publish(std::size_t end)
{
  // A copy: Images[0] changes as the tree climbs on, in other threads.
  const TileImage& img = *Images[0];
  auto f = std::make_shared<FrontOpacity>();
  f->X0 = img.X0, f->Y0 = img.Y0, f->Width = img.Width, f->Height = img.Height, f->End = end;
  f->Alpha.resize(img.Depth.size());
  for (std::size_t p = 0; p < f->Alpha.size(); ++p)
    f->Alpha[p] = img.Rgba[4 * p + 3];
  std::atomic_store(&Front, std::shared_ptr<const FrontOpacity>(std::move(f)));
}

std::size_t TileCompositingTree::ExpectedMessages(int rank) const
{
  std::size_t count = 0;
  const std::size_t n = Blocks.size();
  for (std::size_t span = 1; span < n; span *= 2)
    for (std::size_t front = 0; front + span < n; front += 2 * span)
      count += Owner[front] == rank && Owner[front + span] != rank;
  return count;
}

void TileCompositingTree::Arrive(std::size_t level, std::size_t index, int rank, const Handlers& h,
  bool culling, float cullingOpacity)
{
  std::size_t width = (Blocks.size() + (std::size_t(1) << level) - 1) >> level;
  for (; width > 1; ++level, width = (width + 1) / 2, index /= 2)
  {
    const std::size_t span = std::size_t(1) << level, first = index & ~std::size_t(1),
                      second = first + 1;
    const std::size_t front = first * span, back = second * span;
    // The front part of the tile [0, span) is complete here: opaque? Then
    // everything from span on is hidden.
    if (culling && index == 0 && Cancelled.load() > span && !Empty[0])
    {
      if (Images[0]->Saturated(cullingOpacity, X0, Y0, Width, Height))
      {
        CancelFrom(span);
        if (h.Cancel)
          h.Cancel(span);
      }
      else if (span < Blocks.size())
        Publish(span); // (until the partner's input comes, nobody else touches Images[0])
    }
    if (second >= width)
      continue; // no partner at this level: the result moves up as it is
    if (index == second && Owner[front] != rank)
    {
      h.Send(level, back); // the receiver counts it as its back input
      return;
    }
    // A front input whose back is cancelled does not wait for it.
    const int add = index == first && Cancelled.load() <= back ? 2 : 1;
    const int before = Arrivals[LevelOffset[level + 1] + index / 2].fetch_add(add);
    if (index == second)
    {
      if (before >= 2) // the front went on without this input
      {
        Drop(back, h);
        return;
      }
      if (before == 0)
        return; // the front input is not there yet
    }
    else if (before == 0 && add == 1)
      return; // the back input is not there yet
    // Both inputs are in, or the front goes on alone (add == 2).
    const bool backHere = index == second || before == 1;
    if (backHere)
    {
      if (add == 2 || Empty[back])
      {
        // Hidden or nothing: dropped.
      }
      else if (Empty[front])
      {
        std::swap(Images[front], Images[back]);
        Empty[front] = 0;
      }
      else
        h.Composite(*Images[front], *Images[back], Blocks[back]);
      Drop(back, h);
    }
    index = first;
  }
  h.Complete();
}

} // namespace raysuite::tv
