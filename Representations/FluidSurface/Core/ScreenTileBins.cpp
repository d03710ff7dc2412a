// SPDX-License-Identifier: BSD-3-Clause
#include "ScreenTileBins.h"

#include "PixelCamera.h"

#include "FluidSurfaceRayCaster.h"

#include <Eigen/Dense>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace raysuite::fluid
{

namespace
{
// Kernels whose box reaches behind the eye cover the whole image; a few
// are cheap (camera just outside a splash), many mean the eye is in the
// fluid, where primary rays do not cull anyway.
constexpr std::size_t MaximumStraddling = 64;

// A float at most v.
float FloorFloat(double v)
{
  const float f = float(v);
  return double(f) > v ? std::nextafter(f, -std::numeric_limits<float>::infinity()) : f;
}

// The normalized device x (y) range of kernel k's ellipsoid: the planes
// x_ndc = s of the view, (row0 - s row3) . (x, 1) = 0, that touch it,
// |G^-T n|^2 = (n . p + d)^2, a quadratic in s. False when the ellipsoid
// reaches behind the eye plane (or G is singular).
bool EllipseBounds(const FluidSurfaceRayCaster& caster, std::size_t k, const Eigen::Matrix4d& m,
  double& x0, double& x1, double& y0, double& y1)
{
  double p[3], g[9];
  caster.GetKernel(k, p, g);
  const Eigen::Matrix3d gm = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(g);
  const Eigen::Vector3d center(p[0], p[1], p[2]);
  bool invertible = false;
  Eigen::Matrix3d inverse;
  gm.computeInverseWithCheck(inverse, invertible);
  if (!invertible)
  {
    return false;
  }
  const Eigen::Matrix3d git = inverse.transpose();
  const Eigen::Vector3d g3 = git * m.block<1, 3>(3, 0).transpose();
  const double h3 = m.block<1, 3>(3, 0).dot(center) + m(3, 3);
  if (!(h3 > 0.0) || !(h3 * h3 > g3.squaredNorm() * (1.0 + 1e-9)))
  {
    return false;
  }
  for (int axis = 0; axis < 2; ++axis)
  {
    const Eigen::Vector3d g0 = git * m.block<1, 3>(axis, 0).transpose();
    const double h0 = m.block<1, 3>(axis, 0).dot(center) + m(axis, 3);
    // a s^2 - 2 b s + c = 0 with a < 0: the roots bound the silhouette.
    const double a = g3.squaredNorm() - h3 * h3, b = g0.dot(g3) - h0 * h3,
                 c = g0.squaredNorm() - h0 * h0;
    const double disc = b * b - a * c;
    if (!(disc >= 0.0) || !std::isfinite(disc))
    {
      return false;
    }
    const double r = std::sqrt(disc);
    double lo = (b + r) / a, hi = (b - r) / a; // a < 0: (b + r) / a is the smaller
    if (lo > hi)
    {
      std::swap(lo, hi);
    }
    // Grown by far more than the rounding of the coefficients.
    const double grow = 1e-9 * (std::abs(lo) + std::abs(hi) + 1.0);
    (axis == 0 ? x0 : y0) = lo - grow;
    (axis == 0 ? x1 : y1) = hi + grow;
  }
  return true;
}

// The normalized device rectangle of the box's corners in front of the
// eye; returns how many corners are not.
int ProjectedBox(const Eigen::Matrix4d& m, const double lo[3], const double hi[3], double& x0,
  double& x1, double& y0, double& y1)
{
  x0 = y0 = std::numeric_limits<double>::infinity();
  x1 = y1 = -x0;
  int behind = 0;
  for (int c = 0; c < 8; ++c)
  {
    const Eigen::Vector4d p =
      m * Eigen::Vector4d(c & 1 ? hi[0] : lo[0], c & 2 ? hi[1] : lo[1], c & 4 ? hi[2] : lo[2], 1.0);
    if (!(p(3) > 0.0))
    {
      ++behind;
      continue;
    }
    x0 = std::min(x0, p(0) / p(3));
    x1 = std::max(x1, p(0) / p(3));
    y0 = std::min(y0, p(1) / p(3));
    y1 = std::max(y1, p(1) / p(3));
  }
  return behind;
}

} // namespace

bool ScreenTileBins::Build(const FluidSurfaceRayCaster& caster, const double worldToNdc[16],
  int width, int height, int tileSize)
{
  // The buffers keep their memory from the last build: a page new to the
  // process costs a fault, some 10 us on these machines.
  this->Valid = false;
  this->Straddling = 0;
  this->Offsets.clear();
  if (width <= 0 || height <= 0 || width > 32767 || height > 32767 || tileSize <= 0)
  {
    return false;
  }
  if (!this->LocateViewer(worldToNdc))
  {
    return false;
  }
  this->BinKernels(caster, worldToNdc, width, height);
  if (!this->SortVisible() || !this->FillTiles(width, height, tileSize))
  {
    return false;
  }
  this->Valid = true;
  return true;
}

bool ScreenTileBins::LocateViewer(const double worldToNdc[16])
{
  const Eigen::Matrix4d m =
    Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(worldToNdc);
  // A parallel projection keeps w = 1 (bottom row 0 0 0 1); otherwise all
  // rays meet at the eye, the point that maps to w = 0, x = y = 0.
  this->Perspective = !(m(3, 0) == 0.0 && m(3, 1) == 0.0 && m(3, 2) == 0.0);
  const Eigen::Vector4d h = m.inverse() * Eigen::Vector4d(0.0, 0.0, 1.0, 0.0);
  if (this->Perspective)
  {
    if (!(std::abs(h(3)) > 0.0))
    {
      return false;
    }
    for (int a = 0; a < 3; ++a)
    {
      this->Eye[a] = h(a) / h(3);
    }
  }
  else
  {
    const double n = h.head<3>().norm();
    if (!(n > 0.0))
    {
      return false;
    }
    for (int a = 0; a < 3; ++a)
    {
      this->Direction[a] = h(a) / n;
    }
  }
  return std::all_of(this->Eye, this->Eye + 3, [](double v) { return std::isfinite(v); }) &&
    std::all_of(this->Direction, this->Direction + 3, [](double v) { return std::isfinite(v); });
}

void ScreenTileBins::BinKernels(
  const FluidSurfaceRayCaster& caster, const double worldToNdc[16], int width, int height)
{
  const Eigen::Matrix4d m =
    Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(worldToNdc);
  const std::size_t n = caster.GetNumberOfKernels();
  std::vector<Binned>& binned = this->Binning;
  binned.assign(n, Binned{});
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n),
    [&](const tbb::blocked_range<std::size_t>& r)
    {
      for (std::size_t k = r.begin(); k < r.end(); ++k)
      {
        double lo[3], hi[3];
        caster.GetKernelBox(k, lo, hi);
        Binned& b = binned[k];
        // Lower bound of the distance along any pixel ray to the box: from
        // the eye (perspective), or along the common direction (parallel).
        double key = 0.0;
        for (int a = 0; a < 3; ++a)
        {
          if (this->Perspective)
          {
            const double gap = std::max({ lo[a] - this->Eye[a], 0.0, this->Eye[a] - hi[a] });
            key += gap * gap;
          }
          else
          {
            key += std::min(lo[a] * this->Direction[a], hi[a] * this->Direction[a]);
          }
        }
        b.Key = this->Perspective ? std::sqrt(key) : key;
        double x0, x1, y0, y1;
        const int behind =
          EllipseBounds(caster, k, m, x0, x1, y0, y1) ? 0 : ProjectedBox(m, lo, hi, x0, x1, y0, y1);
        if (behind == 8)
        {
          continue; // all behind the eye: no ray from the near plane on meets it
        }
        if (behind > 0)
        {
          b.Straddles = true;
          b.X0 = 0;
          b.X1 = width - 1;
          b.Y0 = 0;
          b.Y1 = height - 1;
          continue;
        }
        // Pixel i's ray goes through its centre, PixelCenterNdc(i): the pixels
        // whose centres fall in the rectangle, give or take far more than the
        // rounding of either side.
        auto first = [](double v, int size) { return std::ceil(NdcToPixel(v, size) - 0.5 - 1e-3); };
        auto last = [](double v, int size) { return std::floor(NdcToPixel(v, size) - 0.5 + 1e-3); };
        const double i0 = std::max(0.0, first(x0, width)),
                     i1 = std::min(double(width - 1), last(x1, width));
        const double j0 = std::max(0.0, first(y0, height)),
                     j1 = std::min(double(height - 1), last(y1, height));
        if (i0 <= i1 && j0 <= j1)
        {
          b.X0 = int(i0);
          b.X1 = int(i1);
          b.Y0 = int(j0);
          b.Y1 = int(j1);
        }
      }
    });
}

bool ScreenTileBins::SortVisible()
{
  const std::vector<Binned>& binned = this->Binning;
  const std::size_t n = binned.size();
  // Front to back over the visible kernels, keys relative to the nearest;
  // ties in kernel order, so the lists are the same whatever the threads did.
  std::size_t straddling = 0, visible = 0;
  this->KeyBase = std::numeric_limits<double>::infinity();
  for (const Binned& b : binned)
  {
    if (b.X0 <= b.X1)
    {
      ++visible;
      straddling += b.Straddles;
      this->KeyBase = std::min(this->KeyBase, b.Key);
    }
  }
  if (straddling > MaximumStraddling)
  {
    return false;
  }
  this->Straddling = straddling;
  std::vector<Entry>& order = this->Order;
  order.clear();
  order.reserve(visible);
  for (std::size_t k = 0; k < n; ++k)
  {
    const Binned& b = binned[k];
    if (b.X0 <= b.X1)
    {
      order.push_back({ FloorFloat(b.Key - this->KeyBase), std::uint32_t(k), std::int16_t(b.X0),
        std::int16_t(b.X1), std::int16_t(b.Y0), std::int16_t(b.Y1) });
    }
  }
  tbb::parallel_sort(order.begin(), order.end(),
    [](const Entry& p, const Entry& q)
    { return p.Key < q.Key || (p.Key == q.Key && p.Kernel < q.Kernel); });
  return true;
}

bool ScreenTileBins::FillTiles(int width, int height, int tileSize)
{
  const std::vector<Entry>& order = this->Order;
  this->TileSize = tileSize;
  this->TilesX = (width + tileSize - 1) / tileSize;
  this->TilesY = (height + tileSize - 1) / tileSize;
  const std::size_t tiles = std::size_t(this->TilesX) * std::size_t(this->TilesY);
  // Counted, then filled, by bands of tile rows: each band reads every
  // entry in order and writes only its own tiles, so lists stay sorted.
  this->Offsets.assign(tiles + 1, 0);
  std::uint32_t* offsets = this->Offsets.data();
  auto byBands = [&](auto&& visit)
  {
    tbb::parallel_for(tbb::blocked_range<int>(0, this->TilesY, std::max(1, this->TilesY / 8)),
      [&](const tbb::blocked_range<int>& rows)
      {
        for (const Entry& e : order)
        {
          const int ty0 = std::max(int(e.Y0) / tileSize, rows.begin());
          const int ty1 = std::min(int(e.Y1) / tileSize, rows.end() - 1);
          for (int ty = ty0; ty <= ty1; ++ty)
          {
            const std::size_t row = std::size_t(ty) * std::size_t(this->TilesX);
            for (int tx = e.X0 / tileSize; tx <= e.X1 / tileSize; ++tx)
            {
              visit(row + std::size_t(tx), e);
            }
          }
        }
      });
  };
  byBands([&](std::size_t t, const Entry&) { ++offsets[t + 1]; });
  for (std::size_t t = 0; t < tiles; ++t)
  {
    if (offsets[t + 1] > std::numeric_limits<std::uint32_t>::max() - offsets[t])
    {
      return false;
    }
    offsets[t + 1] += offsets[t];
  }
  if (offsets[tiles] > this->EntryCapacity)
  {
    this->Entries.reset(new Entry[offsets[tiles]]); // no zeroing: every slot is written below
    this->EntryCapacity = offsets[tiles];
  }
  std::vector<std::uint32_t>& cursor = this->Cursor;
  cursor.assign(this->Offsets.begin(), this->Offsets.end() - 1);
  Entry* entries = this->Entries.get();
  byBands([&](std::size_t t, const Entry& e) { entries[cursor[t]++] = e; });
  return true;
}

double ScreenTileBins::Shift(const double o[3]) const
{
  if (this->Perspective)
  {
    const double d[3] = { o[0] - this->Eye[0], o[1] - this->Eye[1], o[2] - this->Eye[2] };
    return std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) - this->KeyBase;
  }
  return o[0] * this->Direction[0] + o[1] * this->Direction[1] + o[2] * this->Direction[2] -
    this->KeyBase;
}

} // namespace raysuite::fluid
