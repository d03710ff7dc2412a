// SPDX-License-Identifier: BSD-3-Clause
#include "DomainKernels.h"

#include <algorithm>
#include <stdexcept>

namespace raysuite::fluid
{

namespace
{
// Per kernel: centre 3, G 9, coefficient 1, extent 3, then the attribute.
constexpr std::size_t KernelFields = 16;
constexpr std::size_t SphereFields = 4; // centre 3, radius 1
constexpr std::size_t HeaderFields = 2; // kernel count, sphere count

void PutKernel(const SurfaceKernels& k, std::size_t i, std::vector<double>& out)
{
  const std::size_t nc = std::size_t(k.AttributeComponents);
  out.insert(out.end(), &k.Center[3 * i], &k.Center[3 * i] + 3);
  out.insert(out.end(), &k.G[9 * i], &k.G[9 * i] + 9);
  out.push_back(k.Coefficient[i]);
  out.insert(out.end(), &k.Extent[3 * i], &k.Extent[3 * i] + 3);
  if (nc)
  {
    out.insert(out.end(), &k.Attribute[nc * i], &k.Attribute[nc * i] + nc);
  }
}
} // namespace

namespace
{
// Whether [lo, hi] grown by margin meets box.
bool Meets(const double* c, const double* half, double margin, const SpatialPartition::Box& b)
{
  for (int a = 0; a < 3; ++a)
  {
    if (c[a] + half[a] + margin < b[2 * a] || c[a] - half[a] - margin > b[2 * a + 1])
    {
      return false;
    }
  }
  return true;
}
} // namespace

void DomainKernels::KeepOverlapping(
  SurfaceKernels& k, const SpatialPartition::Box& box, double margin)
{
  const std::size_t nc = std::size_t(k.AttributeComponents);
  std::size_t kept = 0;
  for (std::size_t i = 0; i < k.GetNumberOfKernels(); ++i)
  {
    if (Meets(&k.Center[3 * i], &k.Extent[3 * i], margin, box))
    {
      std::copy_n(&k.Center[3 * i], 3, &k.Center[3 * kept]);
      std::copy_n(&k.G[9 * i], 9, &k.G[9 * kept]);
      k.Coefficient[kept] = k.Coefficient[i];
      std::copy_n(&k.Extent[3 * i], 3, &k.Extent[3 * kept]);
      std::copy_n(k.Attribute.data() + nc * i, nc, k.Attribute.data() + nc * kept);
      ++kept;
    }
  }
  k.Center.resize(3 * kept);
  k.G.resize(9 * kept);
  k.Coefficient.resize(kept);
  k.Extent.resize(3 * kept);
  k.Attribute.resize(nc * kept);
  std::size_t spheres = 0;
  for (std::size_t i = 0; i < k.GetNumberOfSpheres(); ++i)
  {
    const double r[3] = { k.SphereRadius[i], k.SphereRadius[i], k.SphereRadius[i] };
    if (Meets(&k.SphereCenter[3 * i], r, margin, box))
    {
      std::copy_n(&k.SphereCenter[3 * i], 3, &k.SphereCenter[3 * spheres]);
      k.SphereRadius[spheres++] = k.SphereRadius[i];
    }
  }
  k.SphereCenter.resize(3 * spheres);
  k.SphereRadius.resize(spheres);
}

std::vector<std::vector<double>> DomainKernels::Split(
  const SurfaceKernels& k, const SpatialPartition& partition, double margin, int skip)
{
  const int domains = partition.GetNumberOfDomains();
  using Lists = std::vector<std::vector<std::size_t>>;
  Lists kernelsOf = Lists(std::size_t(domains)), spheresOf = Lists(std::size_t(domains));
  for (std::size_t i = 0; i < k.GetNumberOfKernels(); ++i)
  {
    double lo[3], hi[3];
    for (int a = 0; a < 3; ++a)
    {
      lo[a] = k.Center[3 * i + a] - k.Extent[3 * i + a] - margin;
      hi[a] = k.Center[3 * i + a] + k.Extent[3 * i + a] + margin;
    }
    partition.ForEachOverlapping(lo, hi,
      [&](int d)
      {
        if (d != skip)
        {
          kernelsOf[std::size_t(d)].push_back(i);
        }
      });
  }
  for (std::size_t i = 0; i < k.GetNumberOfSpheres(); ++i)
  {
    double lo[3], hi[3];
    for (int a = 0; a < 3; ++a)
    {
      lo[a] = k.SphereCenter[3 * i + a] - k.SphereRadius[i] - margin;
      hi[a] = k.SphereCenter[3 * i + a] + k.SphereRadius[i] + margin;
    }
    partition.ForEachOverlapping(lo, hi,
      [&](int d)
      {
        if (d != skip)
        {
          spheresOf[std::size_t(d)].push_back(i);
        }
      });
  }
  const std::size_t perKernel = KernelFields + std::size_t(k.AttributeComponents);
  auto buffers = std::vector<std::vector<double>>(std::size_t(domains));
  for (std::size_t d = 0; d < buffers.size(); ++d)
  {
    std::vector<double>& out = buffers[d];
    out.reserve(
      HeaderFields + perKernel * kernelsOf[d].size() + SphereFields * spheresOf[d].size());
    out.push_back(double(kernelsOf[d].size()));
    out.push_back(double(spheresOf[d].size()));
    for (const std::size_t i : kernelsOf[d])
    {
      PutKernel(k, i, out);
    }
    for (const std::size_t i : spheresOf[d])
    {
      out.insert(out.end(), &k.SphereCenter[3 * i], &k.SphereCenter[3 * i] + 3);
      out.push_back(k.SphereRadius[i]);
    }
  }
  return buffers;
}

void DomainKernels::Append(const double* buffer, std::size_t size, SurfaceKernels& into)
{
  if (size < HeaderFields)
  {
    throw std::runtime_error("DomainKernels: a buffer without its header");
  }
  const std::size_t nc = std::size_t(into.AttributeComponents);
  const std::size_t perKernel = KernelFields + nc;
  const std::size_t kernels = std::size_t(buffer[0]), spheres = std::size_t(buffer[1]);
  if (size != HeaderFields + perKernel * kernels + SphereFields * spheres)
  {
    throw std::runtime_error(
      "DomainKernels: a buffer of the wrong size (attribute components differ?)");
  }
  const double* p = buffer + HeaderFields;
  for (std::size_t i = 0; i < kernels; ++i, p += perKernel)
  {
    into.Center.insert(into.Center.end(), p, p + 3);
    into.G.insert(into.G.end(), p + 3, p + 12);
    into.Coefficient.push_back(p[12]);
    into.Extent.insert(into.Extent.end(), p + 13, p + 16);
    into.Attribute.insert(into.Attribute.end(), p + 16, p + 16 + nc);
  }
  for (std::size_t i = 0; i < spheres; ++i, p += SphereFields)
  {
    into.SphereCenter.insert(into.SphereCenter.end(), p, p + 3);
    into.SphereRadius.push_back(p[3]);
  }
}

std::size_t DomainKernels::CountOutside(const SurfaceKernels& k, const SpatialPartition::Box& box)
{
  std::size_t outside = 0;
  for (std::size_t i = 0; i < k.GetNumberOfKernels(); ++i)
  {
    const double* c = &k.Center[3 * i];
    outside += c[0] < box[0] || c[0] > box[1] || c[1] < box[2] || c[1] > box[3] || c[2] < box[4] ||
      c[2] > box[5];
  }
  return outside;
}

} // namespace raysuite::fluid
