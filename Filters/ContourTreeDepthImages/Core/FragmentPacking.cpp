// SPDX-License-Identifier: BSD-3-Clause
#include "FragmentPacking.h"

#include <cstring>
#include <stdexcept>

namespace raysuite::ctdi
{

namespace
{
template <typename T>
void Put(std::vector<char>& out, const T* data, std::size_t n)
{
  const std::size_t at = out.size();
  out.resize(at + n * sizeof(T));
  if (n)
    std::memcpy(out.data() + at, data, n * sizeof(T));
}

template <typename T>
void Get(const char*& data, const char* end, T* out, std::size_t n)
{
  if (std::size_t(end - data) < n * sizeof(T))
    throw std::runtime_error("a packet of fragments is truncated");
  if (n)
    std::memcpy(out, data, n * sizeof(T));
  data += n * sizeof(T);
}
constexpr std::uint32_t EntryBit = 0x80000000u;
} // namespace

std::vector<char> FragmentPacking::Pack(const BlockFragments& block)
{
  const ldi::View& v = block.View;
  std::vector<std::uint32_t> pixel, count;
  for (std::size_t p = 0; p < v.Counts.size(); ++p)
    if (v.Counts[p])
    {
      pixel.push_back(std::uint32_t(p));
      count.push_back(v.Counts[p] | (block.Entry.size() > p && block.Entry[p] ? EntryBit : 0u));
    }
  const std::uint64_t header[3] = { pixel.size(), v.Depth.size(), v.Scalars.empty() ? 0u : 1u };
  std::vector<char> out;
  out.reserve(sizeof(header) + 8 * pixel.size() + 14 * v.Depth.size());
  Put(out, header, 3);
  Put(out, pixel.data(), pixel.size());
  Put(out, count.data(), count.size());
  Put(out, v.Depth.data(), v.Depth.size());
  Put(out, v.BranchIds.data(), v.BranchIds.size());
  Put(out, v.Normals.data(), v.Normals.size());
  Put(out, v.Scalars.data(), v.Scalars.size());
  return out;
}

BlockFragments FragmentPacking::Unpack(
  const char* data, std::size_t size, const ldi::Camera& camera)
{
  const char* end = data + size;
  std::uint64_t header[3];
  Get(data, end, header, 3);
  const std::size_t pixels = std::size_t(camera.Width) * std::size_t(camera.Height);
  const std::size_t np = std::size_t(header[0]), nf = std::size_t(header[1]);
  if (np > pixels || np > nf)
    throw std::runtime_error("a packet of fragments does not fit the view");
  std::vector<std::uint32_t> pixel(np), count(np);
  Get(data, end, pixel.data(), np);
  Get(data, end, count.data(), np);
  BlockFragments b;
  b.View.Cam = camera;
  b.View.Counts.assign(pixels, 0);
  b.Entry.assign(pixels, 0);
  std::size_t sum = 0;
  for (std::size_t i = 0; i < np; ++i)
  {
    if (pixel[i] >= pixels)
      throw std::runtime_error("a packet of fragments names a pixel outside the view");
    b.View.Counts[pixel[i]] = count[i] & ~EntryBit;
    b.Entry[pixel[i]] = (count[i] & EntryBit) ? 1 : 0;
    sum += count[i] & ~EntryBit;
  }
  if (sum != nf)
    throw std::runtime_error("a packet's fragment counts do not add up");
  b.View.Depth.resize(nf);
  b.View.BranchIds.resize(nf);
  b.View.Normals.resize(nf);
  Get(data, end, b.View.Depth.data(), nf);
  Get(data, end, b.View.BranchIds.data(), nf);
  Get(data, end, b.View.Normals.data(), nf);
  if (header[2])
  {
    b.View.Scalars.resize(nf);
    Get(data, end, b.View.Scalars.data(), nf);
  }
  return b;
}

} // namespace raysuite::ctdi
