// SPDX-License-Identifier: BSD-3-Clause
#include "TileImagePool.h"

#include <utility>

namespace raysuite::tv
{

std::unique_ptr<TileImage> TileImagePool::Take(std::size_t pixels)
{
  std::unique_ptr<TileImage> image;
  auto& mine = Local.local();
  if (!mine.empty())
  {
    image = std::move(mine.back());
    mine.pop_back();
  }
  else
  {
    tbb::spin_mutex::scoped_lock hold(Lock);
    if (!Shared.empty())
    {
      image = std::move(Shared.back());
      Shared.pop_back();
    }
    else
      ++Allocated;
  }
  if (!image)
    image = std::make_unique<TileImage>();
  image->Reserve(pixels);
  return image;
}

void TileImagePool::Give(std::unique_ptr<TileImage> image)
{
  if (!image)
    return;
  auto& mine = Local.local();
  if (mine.size() < LocalCapacity)
  {
    mine.push_back(std::move(image));
    return;
  }
  tbb::spin_mutex::scoped_lock hold(Lock);
  Shared.push_back(std::move(image));
}

std::size_t TileImagePool::Size() const
{
  std::size_t n = 0;
  for (const auto& list : Local)
    n += list.size();
  tbb::spin_mutex::scoped_lock hold(Lock);
  return n + Shared.size();
}

} // namespace raysuite::tv
