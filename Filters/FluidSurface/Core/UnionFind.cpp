// SPDX-License-Identifier: BSD-3-Clause
#include "UnionFind.h"

#include <numeric>
#include <utility>

namespace raysuite::fluid
{

UnionFind::UnionFind(std::size_t count)
  : Parent(count)
  , Size(count, 1)
{
  std::iota(this->Parent.begin(), this->Parent.end(), 0u);
}

std::uint32_t UnionFind::Find(std::uint32_t i)
{
  while (this->Parent[i] != i)
  {
    this->Parent[i] = this->Parent[this->Parent[i]];
    i = this->Parent[i];
  }
  return i;
}

void UnionFind::Union(std::uint32_t a, std::uint32_t b)
{
  a = this->Find(a);
  b = this->Find(b);
  if (a == b)
  {
    return;
  }
  if (this->Size[a] < this->Size[b])
  {
    std::swap(a, b);
  }
  this->Parent[b] = a;
  this->Size[a] += this->Size[b];
}

std::vector<std::int32_t> UnionFind::Labels()
{
  std::vector<std::int32_t> rootLabel(this->Parent.size(), -1), labels(this->Parent.size());
  std::int32_t next = 0;
  for (std::uint32_t i = 0; i < this->Parent.size(); ++i)
  {
    const std::uint32_t r = this->Find(i);
    if (rootLabel[r] < 0)
    {
      rootLabel[r] = next++;
    }
    labels[i] = rootLabel[r];
  }
  return labels;
}

} // namespace raysuite::fluid
