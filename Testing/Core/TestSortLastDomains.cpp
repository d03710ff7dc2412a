// SPDX-License-Identifier: BSD-3-Clause
// Sort-last rendering of the Fluid Surface: the k-d domains tile space, and
// the images of domains (own kernels plus the ghosts that reach in, rays
// clipped to the domain) composited by depth equal the image of all kernels.
// Negative controls: without ghosts, or with one domain left out, the
// composite fails the same threshold. Transparent domains are blended by
// TransparentBands' direct send, checked the same way, and against the
// plausible mistakes (nearest fragment wins, back-to-front order).
#include "DomainKernels.h"
#include "FluidBlock.h"
#include "FluidSurfaceRayCaster.h"
#include "OccluderGrid.h"
#include "SpatialPartition.h"
#include "SurfaceImageRenderer.h"
#include "TransparentBands.h"
#include "ViewMatrix.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <random>
#include <thread>

using namespace raysuite::fluid;
using raysuite::fluid::testing::View;

namespace
{
// Kernels of two jittered blocks side by side, apart by a gap thinner than
// their supports in places: fluid that crosses every cut of a 2-4 way split.
SurfaceKernels Scene()
{
  SurfaceKernels a = raysuite::fluid::testing::FluidBlock(12, 0.0);
  const SurfaceKernels b = raysuite::fluid::testing::FluidBlock(8, 0.25);
  raysuite::fluid::testing::AppendKernels(a, b);
  return a;
}

std::vector<double> Centres(const SurfaceKernels& k)
{
  std::vector<double> xyz(k.Center);
  xyz.insert(xyz.end(), k.SphereCenter.begin(), k.SphereCenter.end());
  return xyz;
}

SpatialPartition::Box BoundsOf(const SurfaceKernels& k, double margin)
{
  SpatialPartition::Box b{ 1e300, -1e300, 1e300, -1e300, 1e300, -1e300 };
  for (std::size_t i = 0; i < k.GetNumberOfKernels(); ++i)
  {
    for (int a = 0; a < 3; ++a)
    {
      b[2 * a] = std::min(b[2 * a], k.Center[3 * i + a] - k.Extent[3 * i + a] - margin);
      b[2 * a + 1] = std::max(b[2 * a + 1], k.Center[3 * i + a] + k.Extent[3 * i + a] + margin);
    }
  }
  return b;
}

// What domain d holds: every kernel that reaches into it, or (no ghosts)
// only those whose centre lies in it.
SurfaceKernels DomainOf(const SurfaceKernels& all, const SpatialPartition& p, int d, bool ghosts)
{
  const std::vector<double> buffer = DomainKernels::Split(all, p)[std::size_t(d)];
  SurfaceKernels mine;
  mine.AverageH = all.AverageH;
  DomainKernels::Append(buffer.data(), buffer.size(), mine);
  if (ghosts)
  {
    return mine;
  }
  SurfaceKernels own;
  own.AverageH = all.AverageH;
  const SpatialPartition::Box& b = p.GetBox(d);
  auto inside = [&b](const double* c)
  {
    return c[0] >= b[0] && c[0] < b[1] && c[1] >= b[2] && c[1] < b[3] && c[2] >= b[4] &&
      c[2] < b[5];
  };
  for (std::size_t i = 0; i < mine.GetNumberOfKernels(); ++i)
  {
    if (inside(&mine.Center[3 * i]))
    {
      own.Center.insert(own.Center.end(), &mine.Center[3 * i], &mine.Center[3 * i] + 3);
      own.G.insert(own.G.end(), &mine.G[9 * i], &mine.G[9 * i] + 9);
      own.Coefficient.push_back(mine.Coefficient[i]);
      own.Extent.insert(own.Extent.end(), &mine.Extent[3 * i], &mine.Extent[3 * i] + 3);
    }
  }
  for (std::size_t i = 0; i < mine.GetNumberOfSpheres(); ++i)
  {
    if (inside(&mine.SphereCenter[3 * i]))
    {
      own.SphereCenter.insert(
        own.SphereCenter.end(), &mine.SphereCenter[3 * i], &mine.SphereCenter[3 * i] + 3);
      own.SphereRadius.push_back(mine.SphereRadius[i]);
    }
  }
  return own;
}

/// Ranks as threads of one process: Sum adds every thread's values, as
/// MPI's all-reduce would, so a collective core runs over "ranks" here.
class ThreadRanks : public RankReduction
{
public:
  struct Shared
  {
    explicit Shared(int ranks)
      : Ranks(ranks)
    {
    }
    const int Ranks;
    std::mutex Mutex;
    std::condition_variable Done;
    int Arrived = 0, Contributions = 0;
    long Generation = 0;
    std::vector<std::uint64_t> Sum;
  };

  ThreadRanks(Shared& shared, int rank)
    : S(shared)
    , Rank(rank)
  {
  }
  int GetRank() const override { return this->Rank; }
  int GetNumberOfRanks() const override { return this->S.Ranks; }
  void Sum(std::vector<std::uint64_t>& values) const override
  {
    {
      std::lock_guard<std::mutex> lock(this->S.Mutex);
      if (this->S.Contributions++ == 0)
      {
        this->S.Sum.assign(values.size(), 0);
      }
      for (std::size_t i = 0; i < values.size(); ++i)
      {
        this->S.Sum[i] += values[i];
      }
    }
    this->Barrier([] {});
    {
      std::lock_guard<std::mutex> lock(this->S.Mutex);
      values = this->S.Sum;
    }
    this->Barrier([this] { this->S.Contributions = 0; });
  }

private:
  template <typename F>
  void Barrier(F last) const
  {
    std::unique_lock<std::mutex> lock(this->S.Mutex);
    const long generation = this->S.Generation;
    if (++this->S.Arrived == this->S.Ranks)
    {
      last();
      this->S.Arrived = 0;
      ++this->S.Generation;
      this->S.Done.notify_all();
      return;
    }
    this->S.Done.wait(lock, [&] { return generation != this->S.Generation; });
  }

  Shared& S;
  const int Rank;
};

/// SpatialPartition::Build on one thread per rank, rank r holding pieces[r].
std::vector<SpatialPartition> BuildOnRanks(
  const std::vector<std::vector<double>>& pieces, const SpatialPartition::Box& bounds)
{
  const int ranks = int(pieces.size());
  ThreadRanks::Shared shared(ranks);
  std::vector<SpatialPartition> out(pieces.size());
  std::vector<std::thread> threads;
  for (int r = 0; r < ranks; ++r)
  {
    threads.emplace_back(
      [&, r]
      {
        const ThreadRanks mine(shared, r);
        out[std::size_t(r)] = SpatialPartition::Build(
          pieces[std::size_t(r)].data(), pieces[std::size_t(r)].size() / 3, bounds, ranks, mine);
      });
  }
  for (std::thread& t : threads)
  {
    t.join();
  }
  return out;
}

struct Camera
{
  std::array<double, 16> WorldToNdc;
  bool InsideFluid = false;
};

constexpr int Width = 64, Height = 48;

// The depth composite of the domains' images (IceT's rule: nearest wins).
SurfaceImage Composite(const SurfaceKernels& all, const SpatialPartition& p, const Camera& camera,
  bool ghosts, int leaveOut = -1, std::size_t* busiest = nullptr)
{
  SurfaceImage out;
  for (int d = 0; d < p.GetNumberOfDomains(); ++d)
  {
    if (d == leaveOut)
    {
      continue;
    }
    FluidSurfaceRayCaster caster;
    caster.Build(DomainOf(all, p, d, ghosts));
    const SurfaceImage image = SurfaceImageRenderer::Render(caster, camera.WorldToNdc.data(), Width,
      Height, SurfaceShading(), camera.InsideFluid, nullptr, 0, 1, &p.GetBox(d));
    if (out.RGBA.empty())
    {
      out.RGBA.assign(image.RGBA.size(), 0);
      out.Depth.assign(image.Depth.size(), 1.0f);
    }
    for (std::size_t q = 0; q < image.Depth.size(); ++q)
    {
      if (image.Depth[q] < out.Depth[q])
      {
        out.Depth[q] = image.Depth[q];
        std::copy_n(&image.RGBA[4 * q], 4, &out.RGBA[4 * q]);
      }
    }
    out.Counters += image.Counters;
    if (busiest)
    {
      *busiest = std::max(*busiest, image.Counters.Samples);
    }
  }
  return out;
}

// Pixels whose colour differs by more than 8 levels or whose depth differs
// by more than 1e-3 (the bisection brackets the crossing far closer).
std::size_t BadPixels(const SurfaceImage& a, const SurfaceImage& b)
{
  std::size_t bad = 0;
  for (std::size_t q = 0; q < a.Depth.size(); ++q)
  {
    int diff = 0;
    for (int c = 0; c < 4; ++c)
    {
      diff = std::max(diff, std::abs(int(a.RGBA[4 * q + c]) - int(b.RGBA[4 * q + c])));
    }
    bad += diff > 8 || std::abs(a.Depth[q] - b.Depth[q]) > 1e-3f;
  }
  return bad;
}

// How the transparent ranks' fragments are put together (negative controls
// are the plausible mistakes).
enum class Blending
{
  DirectSend,  // TransparentBands: each band's fragments blended by depth
  NearestWins, // depth compositing as for opaque surfaces
  BackToFront, // the right blend in the wrong order
};

// The transparent composite of the domains' images: each "rank" splits its
// image into bands, and the band's rank blends what it receives.
SurfaceImage TransparentComposite(const SurfaceKernels& all, const SpatialPartition& p,
  const Camera& camera, const SurfaceShading& shading, Blending blending, int leaveOut = -1)
{
  const int ranks = p.GetNumberOfDomains();
  std::vector<SurfaceImage> images;
  for (int d = 0; d < ranks; ++d)
  {
    FluidSurfaceRayCaster caster;
    caster.Build(d == leaveOut ? SurfaceKernels() : DomainOf(all, p, d, true));
    images.push_back(SurfaceImageRenderer::Render(caster, camera.WorldToNdc.data(), Width, Height,
      shading, camera.InsideFluid, nullptr, 0, 1, &p.GetBox(d)));
    if (blending == Blending::BackToFront)
    {
      for (float& z : images.back().Depth)
      {
        z = z < 1.0f ? 1.0f - z : z;
      }
    }
  }
  if (blending == Blending::NearestWins)
  {
    SurfaceImage out = images[0];
    for (const SurfaceImage& image : images)
    {
      for (std::size_t q = 0; q < image.Depth.size(); ++q)
      {
        if (image.Depth[q] < out.Depth[q])
        {
          out.Depth[q] = image.Depth[q];
          std::copy_n(&image.RGBA[4 * q], 4, &out.RGBA[4 * q]);
        }
      }
    }
    return out;
  }
  std::vector<std::vector<std::vector<double>>> sent;
  for (int d = 0; d < ranks; ++d)
  {
    sent.push_back(TransparentBands::Split(images[std::size_t(d)], ranks, d));
  }
  SurfaceImage out = images[0];
  for (int b = 0; b < ranks; ++b)
  {
    std::vector<double> received;
    for (int d = 0; d < ranks; ++d)
    {
      const std::vector<double>& part = sent[std::size_t(d)][std::size_t(b)];
      received.insert(received.end(), part.begin(), part.end());
    }
    SurfaceImage band = images[std::size_t(b)];
    TransparentBands::Blend(
      band, ranks, b, received.data(), received.size() / TransparentBands::FragmentSize);
    const std::array<int, 2> rows = TransparentBands::Rows(Height, ranks, b);
    for (std::size_t q = std::size_t(rows[0]) * Width; q < std::size_t(rows[1]) * Width; ++q)
    {
      out.Depth[q] = band.Depth[q];
      std::copy_n(&band.RGBA[4 * q], 4, &out.RGBA[4 * q]);
    }
    for (std::size_t q = 0; q < band.Depth.size(); ++q)
    {
      EXPECT_TRUE((q >= std::size_t(rows[0]) * Width && q < std::size_t(rows[1]) * Width) ||
        band.RGBA[4 * q + 3] == 0)
        << "band " << b << " drew outside its rows";
    }
  }
  if (blending == Blending::BackToFront)
  {
    for (float& z : out.Depth)
    {
      z = z < 1.0f ? 1.0f - z : z;
    }
  }
  return out;
}

std::vector<Camera> Cameras()
{
  const Eigen::Vector3d target(0.2, 0.11, 0.11);
  return {
    { View(Eigen::Vector3d(-0.3, 0.45, 0.7), target, true, double(Width) / Height), false },
    { View(Eigen::Vector3d(0.6, -0.2, -0.5), target, false, double(Width) / Height), false },
    // The eye among the kernels of the gap between the blocks, inside a domain.
    { View(Eigen::Vector3d(0.24, 0.3, 0.05), Eigen::Vector3d(0.1, 0.1, 0.1), true,
        double(Width) / Height, 0.001),
      false },
    // The eye inside the fluid of the large block: it sees the exit.
    { View(Eigen::Vector3d(0.11, 0.11, 0.11), Eigen::Vector3d(0.4, 0.15, 0.1), true,
        double(Width) / Height, 0.001),
      true },
  };
}

// Measured at 64x48 (default settings) over the 4 cameras at 1-4 domains:
// at most 2 bad pixels with ghosts (a thin film sampled from a face instead
// of from the first kernel entry); without ghosts 47-868, a domain left
// out 167-3072.
constexpr std::size_t MaxBadPixels = 4;
} // namespace

TEST(SpatialPartition, DomainsTileTheBoundsAndShareThePoints)
{
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<double> xyz;
  for (int i = 0; i < 20000; ++i)
  {
    // A dense cluster and a sparse halo: medians, not midpoints.
    const double s = i % 4 == 0 ? 3.0 : 0.3;
    xyz.insert(xyz.end(), { s * n(rng) + 1.0, 0.5 * s * n(rng), 0.2 * s * n(rng) });
  }
  const SpatialPartition::Box bounds{ -15, 17, -8, 8, -4, 4 };
  const double volume = 32.0 * 16.0 * 8.0;
  for (int domains = 1; domains <= 5; ++domains)
  {
    const SpatialPartition p =
      SpatialPartition::Build(xyz.data(), xyz.size() / 3, bounds, domains, RankReduction());
    ASSERT_EQ(p.GetNumberOfDomains(), domains);
    double sum = 0.0;
    std::vector<int> count(std::size_t(domains), 0);
    for (int d = 0; d < domains; ++d)
    {
      const auto& b = p.GetBox(d);
      sum += (b[1] - b[0]) * (b[3] - b[2]) * (b[5] - b[4]);
      for (int e = d + 1; e < domains; ++e)
      {
        const auto& c = p.GetBox(e);
        const double overlap = std::max(0.0, std::min(b[1], c[1]) - std::max(b[0], c[0])) *
          std::max(0.0, std::min(b[3], c[3]) - std::max(b[2], c[2])) *
          std::max(0.0, std::min(b[5], c[5]) - std::max(b[4], c[4]));
        EXPECT_EQ(overlap, 0.0) << domains << " domains: " << d << " and " << e << " overlap";
      }
    }
    EXPECT_NEAR(sum, volume, 1e-9 * volume) << domains << " domains leave a gap";
    for (std::size_t i = 0; i < xyz.size() / 3; ++i)
    {
      int holders = 0;
      const double* x = &xyz[3 * i];
      for (int d = 0; d < domains; ++d)
      {
        const auto& b = p.GetBox(d);
        const bool in =
          x[0] >= b[0] && x[0] < b[1] && x[1] >= b[2] && x[1] < b[3] && x[2] >= b[4] && x[2] < b[5];
        holders += in;
        count[std::size_t(d)] += in;
      }
      EXPECT_EQ(holders, 1);
    }
    const auto [lo, hi] = std::minmax_element(count.begin(), count.end());
    // Cuts fall on the edges of refined histogram bins: even shares.
    EXPECT_LT(double(*hi) / double(*lo), 1.01) << domains << " domains";
  }
}

TEST(SpatialPartition, RanksAgreeAndASplitInSpaceIsKept)
{
  // A long box along z split by the "simulation" into slabs along x: the
  // ranks' histograms give every rank the same boxes, cut along x where
  // each rank's slab already is, though z is the longest axis.
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const SpatialPartition::Box bounds{ 0, 4, 0, 1, 0, 12 };
  for (const int ranks : { 2, 3, 4 })
  {
    using Pieces = std::vector<std::vector<double>>;
    Pieces slabs = Pieces(std::size_t(ranks)), random = Pieces(std::size_t(ranks));
    for (int i = 0; i < 30000; ++i)
    {
      const double p[3] = { 4.0 * u(rng), u(rng), 12.0 * u(rng) };
      const int slab = std::min(ranks - 1, int(p[0] / 4.0 * ranks));
      slabs[std::size_t(slab)].insert(slabs[std::size_t(slab)].end(), p, p + 3);
      auto& any = random[std::size_t(i % ranks)];
      any.insert(any.end(), p, p + 3);
    }
    const std::vector<SpatialPartition> kept = BuildOnRanks(slabs, bounds);
    for (int r = 0; r < ranks; ++r)
    {
      for (int d = 0; d < ranks; ++d)
      {
        EXPECT_EQ(kept[std::size_t(r)].GetBox(d), kept[0].GetBox(d))
          << ranks << " ranks: rank " << r << " differs";
      }
      std::size_t away = 0;
      const auto& mine = kept[0].GetBox(r);
      const auto& points = slabs[std::size_t(r)];
      for (std::size_t i = 0; i < points.size(); i += 3)
      {
        away += points[i] < mine[0] || points[i] > mine[1] || points[i + 2] < mine[4] ||
          points[i + 2] > mine[5];
      }
      // Only points within a histogram bin of a slab border may move.
      EXPECT_LT(double(away), 0.01 * double(points.size()))
        << ranks << " ranks: rank " << r << "'s slab moves";
    }
    // Interleaved pieces: whatever the axes, the shares stay even.
    const std::vector<SpatialPartition> mixed = BuildOnRanks(random, bounds);
    std::vector<std::size_t> share(std::size_t(ranks), 0);
    for (const auto& piece : random)
    {
      for (std::size_t i = 0; i < piece.size(); i += 3)
      {
        for (int d = 0; d < ranks; ++d)
        {
          const auto& b = mixed[0].GetBox(d);
          share[std::size_t(d)] +=
            piece[i] >= b[0] && piece[i] < b[1] && piece[i + 2] >= b[4] && piece[i + 2] < b[5];
        }
      }
    }
    const auto [lo, hi] = std::minmax_element(share.begin(), share.end());
    EXPECT_LT(double(*hi) / double(*lo), 1.01) << ranks << " ranks";
  }
}

TEST(SpatialPartition, ClipsRaysToTheBox)
{
  const SpatialPartition::Box b{ 0, 1, 0, 1, 0, 1 };
  const double o[3] = { -1.0, 0.5, 0.5 }, d[3] = { 1.0, 0.0, 0.0 };
  double t0 = 0.0, t1 = 10.0;
  ASSERT_TRUE(SpatialPartition::Clip(b, o, d, t0, t1));
  EXPECT_DOUBLE_EQ(t0, 1.0);
  EXPECT_DOUBLE_EQ(t1, 2.0);
  const double above[3] = { -1.0, 1.5, 0.5 };
  t0 = 0.0;
  t1 = 10.0;
  EXPECT_FALSE(SpatialPartition::Clip(b, above, d, t0, t1));
}

TEST(SortLastDomains, CompositeOfDomainsEqualsTheWholeImage)
{
  const SurfaceKernels all = Scene();
  FluidSurfaceRayCaster whole;
  whole.Build(all);
  const SpatialPartition::Box bounds = BoundsOf(all, 0.3);
  const std::vector<double> centres = Centres(all);
  const std::vector<Camera> cameras = Cameras();
  for (std::size_t c = 0; c < cameras.size(); ++c)
  {
    const Camera& camera = cameras[c];
    const SurfaceImage reference = SurfaceImageRenderer::Render(
      whole, camera.WorldToNdc.data(), Width, Height, SurfaceShading(), camera.InsideFluid);
    std::size_t covered = 0;
    for (std::size_t q = 0; q < reference.Depth.size(); ++q)
    {
      covered += reference.Depth[q] < 1.0f;
    }
    ASSERT_GT(covered, reference.Depth.size() / 10)
      << "camera " << c << " sees too little fluid to test";
    for (int domains = 1; domains <= 4; ++domains)
    {
      const SpatialPartition p = SpatialPartition::Build(
        centres.data(), centres.size() / 3, bounds, domains, RankReduction());
      // Each domain casts only through its box: none takes more samples
      // than the whole image (together they take more: a domain behind the
      // visible surface still finds its own, hidden one).
      std::size_t busiest = 0;
      const SurfaceImage composite = Composite(all, p, camera, true, -1, &busiest);
      EXPECT_LE(BadPixels(composite, reference), MaxBadPixels)
        << "camera " << c << ", " << domains << " domains";
      EXPECT_LE(busiest, reference.Counters.Samples)
        << "camera " << c << ", " << domains << " domains";
      if (domains == 1)
      {
        continue;
      }
      // Negative controls: a domain left out loses its part; without
      // ghosts phi misses kernels near every cut (seams). From inside the
      // fluid at 2 domains the rays meet no cut at the surface they see.
      EXPECT_GT(BadPixels(Composite(all, p, camera, true, domains - 1), reference), 100u)
        << "camera " << c << ", " << domains << " domains";
      if (!camera.InsideFluid)
      {
        EXPECT_GT(BadPixels(Composite(all, p, camera, false), reference), 10 * MaxBadPixels)
          << "camera " << c << ", " << domains << " domains";
      }
    }
  }
}

TEST(SortLastDomains, ADropletExactlyOnAFaceIsRenderedOnce)
{
  // The scene split in two along x, and an isolated droplet centred on the
  // face: both boxes hold it, the composite shows it as one rank does.
  SurfaceKernels all = Scene();
  all.Center.insert(all.Center.end(), { 0.11, 0.36, 0.11 });
  all.G.insert(all.G.end(), { 40, 0, 0, 0, 40, 0, 0, 0, 40 });
  all.Coefficient.push_back(1.0);
  all.Extent.insert(all.Extent.end(), { 0.025, 0.025, 0.025 });
  // Two points give one cut along x; the droplet is then centred on it.
  const SpatialPartition::Box bounds = BoundsOf(all, 0.3);
  const std::vector<double> two = { 0.0, 0.2, 0.1, 0.22, 0.2, 0.1 };
  const SpatialPartition p = SpatialPartition::Build(two.data(), 2, bounds, 2, RankReduction(), 2);
  ASSERT_EQ(p.GetBox(0)[1], p.GetBox(1)[0]);
  all.Center[all.Center.size() - 3] = p.GetBox(0)[1];
  FluidSurfaceRayCaster whole;
  whole.Build(all);
  int holders = 0;
  for (const auto& b : DomainKernels::Split(all, p))
  {
    SurfaceKernels k;
    DomainKernels::Append(b.data(), b.size(), k);
    holders += !k.Center.empty() && k.Center[3 * (k.GetNumberOfKernels() - 1) + 1] == 0.36;
  }
  EXPECT_EQ(holders, 2) << "both boxes hold the droplet on their face";
  const Camera camera{ View(Eigen::Vector3d(-0.3, 0.6, 0.7), Eigen::Vector3d(0.11, 0.3, 0.11), true,
                         double(Width) / Height),
    false };
  const SurfaceImage reference = SurfaceImageRenderer::Render(
    whole, camera.WorldToNdc.data(), Width, Height, SurfaceShading(), false);
  const SurfaceImage composite = Composite(all, p, camera, true);
  EXPECT_LE(BadPixels(composite, reference), MaxBadPixels);
  // Negative control: the droplet left out of both boxes.
  SurfaceKernels dry = all;
  dry.Center.resize(dry.Center.size() - 3);
  dry.G.resize(dry.G.size() - 9);
  dry.Coefficient.pop_back();
  dry.Extent.resize(dry.Extent.size() - 3);
  EXPECT_GT(BadPixels(Composite(dry, p, camera, true), reference), 2 * MaxBadPixels);
}

TEST(SortLastDomains, KeepingInPlaceKeepsWhatSplitSends)
{
  const SurfaceKernels all = Scene();
  const std::vector<double> centres = Centres(all);
  const SpatialPartition p = SpatialPartition::Build(
    centres.data(), centres.size() / 3, BoundsOf(all, 0.3), 3, RankReduction());
  for (const double margin : { 0.0, 0.05 })
  {
    const auto buffers = DomainKernels::Split(all, p, margin);
    for (int d = 0; d < 3; ++d)
    {
      SurfaceKernels kept = all;
      DomainKernels::KeepOverlapping(kept, p.GetBox(d), margin);
      SurfaceKernels sent;
      DomainKernels::Append(buffers[std::size_t(d)].data(), buffers[std::size_t(d)].size(), sent);
      EXPECT_EQ(kept.Center, sent.Center) << "domain " << d << ", margin " << margin;
      EXPECT_EQ(kept.G, sent.G);
      EXPECT_EQ(kept.SphereCenter, sent.SphereCenter);
      EXPECT_EQ(kept.SphereRadius, sent.SphereRadius);
      EXPECT_LT(kept.GetNumberOfKernels(), all.GetNumberOfKernels());
    }
    EXPECT_EQ(DomainKernels::Split(all, p, margin, 1)[1].size(), 2u)
      << "the skipped domain gets its header only";
  }
}

TEST(SortLastDomains, AKernelStraddlingThreeDomainsReachesEach)
{
  // Three domains of a plane of points: they meet on a line, where the
  // second cut ends on the first.
  const std::vector<double> xyz = { -1, 0, 0, -1, 0.1, 0, 1, -1, 0, 1, 1, 0 };
  const SpatialPartition p = SpatialPartition::Build(
    xyz.data(), 4, SpatialPartition::Box{ -2, 2, -2, 2, -2, 2 }, 3, RankReduction(), 8);
  // A corner of one box where three boxes meet.
  std::array<double, 3> meet{ 0, 0, 0 };
  int most = 0;
  for (int d = 0; d < p.GetNumberOfDomains(); ++d)
  {
    const auto& b = p.GetBox(d);
    for (int c = 0; c < 8; ++c)
    {
      const double corner[3] = { b[c & 1], b[2 + ((c >> 1) & 1)], 0.0 };
      int touching = 0;
      p.ForEachOverlapping(corner, corner, [&touching](int) { ++touching; });
      if (touching > most)
      {
        most = touching;
        meet = { corner[0], corner[1], corner[2] };
      }
    }
  }
  ASSERT_EQ(most, 3);
  const double x = meet[0], y = meet[1];
  SurfaceKernels one;
  one.Center = { x, y, 0.0 };
  one.G = { 4, 0, 0, 0, 4, 0, 0, 0, 4 };
  one.Coefficient = { 1.0 };
  one.Extent = { 0.25, 0.25, 0.25 };
  one.AverageH = 0.25;
  int holders = 0;
  for (const auto& b : DomainKernels::Split(one, p))
  {
    holders += b[0] == 1.0;
  }
  EXPECT_EQ(holders, 3);
}

TEST(TransparentBands, BandsCoverEveryRowOnce)
{
  for (const int height : { 0, 1, 7, 48, 1081 })
  {
    for (int bands = 1; bands <= 9; ++bands)
    {
      int next = 0;
      for (int b = 0; b < bands; ++b)
      {
        const std::array<int, 2> rows = TransparentBands::Rows(height, bands, b);
        EXPECT_EQ(rows[0], next);
        EXPECT_LE(rows[1] - rows[0], height / bands + 1);
        next = rows[1];
      }
      EXPECT_EQ(next, height);
    }
  }
}

TEST(TransparentBands, BlendsFragmentsFrontToBackWhateverTheirOrder)
{
  // One pixel, three fragments: half-transparent red at depth 0.2, green at
  // 0.5 and blue at 0.8. The closed form of "over": red 0.5, green 0.25,
  // blue 0.125, alpha 0.875, depth of the nearest.
  SurfaceImage image;
  image.Width = 1;
  image.Height = 1;
  image.RGBA = { 0, 0, 128, 128 }; // this rank's own fragment: the blue one
  image.Depth = { 0.8f };
  SurfaceImage red = image, green = image;
  red.RGBA = { 128, 0, 0, 128 };
  red.Depth = { 0.2f };
  green.RGBA = { 0, 128, 0, 128 };
  green.Depth = { 0.5f };
  std::vector<double> received = TransparentBands::Split(green, 1, -1)[0];
  const std::vector<double> fromRed = TransparentBands::Split(red, 1, -1)[0];
  received.insert(received.end(), fromRed.begin(), fromRed.end());
  TransparentBands::Blend(image, 1, 0, received.data(), 2);
  const double a = 128.0 / 255.0;
  EXPECT_NEAR(image.RGBA[0], 255.0 * a, 1.0);
  EXPECT_NEAR(image.RGBA[1], 255.0 * (1 - a) * a, 1.0);
  EXPECT_NEAR(image.RGBA[2], 255.0 * (1 - a) * (1 - a) * a, 1.0);
  EXPECT_NEAR(image.RGBA[3], 255.0 * (1 - (1 - a) * (1 - a) * (1 - a)), 1.0);
  EXPECT_EQ(image.Depth[0], 0.2f);
}

// Measured at 64x48, opacity 0.5, over the 4 cameras at 1-4 domains: at
// most 12 of 3,072 pixels off (a layer more or less where a thin film, two
// crossings within a sampling step, is sampled from a face; all are behind
// the first layer, where more of them show than in an opaque picture).
// Nearest-wins compositing: 179-2,860 off, back to front 179-2,860, a
// domain left out 346-3,072.
constexpr std::size_t MaxTransparentBadPixels = 16;
TEST(SortLastDomains, TransparentDomainsBlendedInBandsEqualTheWholeImage)
{
  const SurfaceKernels all = Scene();
  FluidSurfaceRayCaster whole;
  whole.Build(all);
  const std::vector<double> centres = Centres(all);
  SurfaceShading shading;
  shading.Opacity = 0.5;
  std::size_t worstGood = 0, leastWrong = std::size_t(-1);
  const std::vector<Camera> cameras = Cameras();
  for (std::size_t c = 0; c < cameras.size(); ++c)
  {
    const Camera& camera = cameras[c];
    const SurfaceImage reference = SurfaceImageRenderer::Render(
      whole, camera.WorldToNdc.data(), Width, Height, shading, camera.InsideFluid);
    for (int domains = 1; domains <= 4; ++domains)
    {
      const SpatialPartition p = SpatialPartition::Build(
        centres.data(), centres.size() / 3, BoundsOf(all, 0.3), domains, RankReduction());
      const SurfaceImage mine = TransparentComposite(all, p, camera, shading, Blending::DirectSend);
      const std::size_t bad = BadPixels(mine, reference);
      EXPECT_LE(bad, MaxTransparentBadPixels) << "camera " << c << ", " << domains << " domains";
      worstGood = std::max(worstGood, bad);
      if (domains == 1)
      {
        continue;
      }
      // From inside the fluid at 2 domains no visible layer lies behind the
      // cut: every pixel has one fragment, and no order can be wrong.
      for (const Blending wrong : { Blending::NearestWins, Blending::BackToFront })
      {
        if (camera.InsideFluid && domains == 2)
        {
          continue;
        }
        const std::size_t off =
          BadPixels(TransparentComposite(all, p, camera, shading, wrong), reference);
        EXPECT_GT(off, 4 * MaxTransparentBadPixels)
          << "camera " << c << ", " << domains << " domains, blending " << int(wrong);
        leastWrong = std::min(leastWrong, off);
      }
      const std::size_t off =
        BadPixels(TransparentComposite(all, p, camera, shading, Blending::DirectSend, domains - 1),
          reference);
      EXPECT_GT(off, 4 * MaxTransparentBadPixels)
        << "camera " << c << ", " << domains << " domains, one left out";
      leastWrong = std::min(leastWrong, off);
    }
  }
  std::printf("transparent bands: at most %zu bad pixels; wrong composites at least %zu\n",
    worstGood, leastWrong);
}

namespace
{
// The shadows of domains (own kernels, ghosts out to margin, rays clipped
// to the box) composited by depth, each domain's shadow rays also testing
// an occluder grid of `cells` along the longest axis (0: no grid).
SurfaceImage ShadowComposite(const SurfaceKernels& all, const SpatialPartition& p,
  const Camera& camera, const SurfaceShading& shading, int cells, double minCell)
{
  const double margin =
    cells > 0 ? 1.001 * OccluderGrid::CellSize(BoundsOf(all, 0.0), cells, minCell) : 0.0;
  const int domains = p.GetNumberOfDomains();
  std::vector<SurfaceKernels> kernels;
  for (int d = 0; d < domains; ++d)
  {
    const std::vector<double> buffer = DomainKernels::Split(all, p, margin)[std::size_t(d)];
    kernels.emplace_back();
    kernels.back().AverageH = all.AverageH;
    DomainKernels::Append(buffer.data(), buffer.size(), kernels.back());
  }
  // The ranks' marks combined by a maximum, as the mapper's all-reduce.
  const SpatialPartition::Box bounds = BoundsOf(all, 0.0);
  std::vector<std::uint8_t> combined;
  for (int d = 0; cells > 0 && d < domains; ++d)
  {
    OccluderGrid grid;
    grid.Reset(bounds, cells, minCell);
    grid.MarkCentres(kernels[std::size_t(d)], p.GetBox(d));
    combined.resize(grid.GetNumberOfCells(), 0);
    std::transform(combined.begin(), combined.end(), grid.GetMarks().begin(), combined.begin(),
      [](std::uint8_t a, std::uint8_t b) { return std::max(a, b); });
  }
  SurfaceImage out;
  for (int d = 0; d < domains; ++d)
  {
    OccluderGrid grid;
    SurfaceShading mine = shading;
    if (cells > 0)
    {
      grid.Reset(bounds, cells, minCell);
      grid.GetMarks() = combined;
      SpatialPartition::Box exact = p.GetBox(d);
      for (int a = 0; a < 3; ++a)
      {
        exact[2 * a] -= margin;
        exact[2 * a + 1] += margin;
      }
      grid.DropInside(exact);
      mine.ShadowOccluders = &grid;
    }
    FluidSurfaceRayCaster caster;
    caster.Build(kernels[std::size_t(d)]);
    const SurfaceImage image = SurfaceImageRenderer::Render(caster, camera.WorldToNdc.data(), Width,
      Height, mine, camera.InsideFluid, nullptr, 0, 1, &p.GetBox(d));
    if (out.RGBA.empty())
    {
      out = image;
      continue;
    }
    for (std::size_t q = 0; q < image.Depth.size(); ++q)
    {
      if (image.Depth[q] < out.Depth[q])
      {
        out.Depth[q] = image.Depth[q];
        std::copy_n(&image.RGBA[4 * q], 4, &out.RGBA[4 * q]);
      }
    }
  }
  return out;
}
} // namespace

TEST(SortLastDomains, AnOccluderGridGivesShadowsFromOtherDomains)
{
  // A tall block, and a low one 0.28 further along x in another box: the
  // light, low from -x, puts the low block's facing side in the tall one's
  // shadow, which that box's kernels cannot see.
  SurfaceKernels all = raysuite::fluid::testing::FluidBlock(12, 0.0);
  raysuite::fluid::testing::AppendKernels(all, raysuite::fluid::testing::FluidBlock(8, 0.5));
  FluidSurfaceRayCaster whole;
  whole.Build(all);
  const SpatialPartition::Box bounds = BoundsOf(all, 0.3);
  const std::vector<double> two = { 0.3, 0.1, 0.1, 0.42, 0.1, 0.1 };
  const SpatialPartition p = SpatialPartition::Build(two.data(), 2, bounds, 2, RankReduction(), 2);
  ASSERT_GT(p.GetBox(0)[1], 0.25);
  ASSERT_LT(p.GetBox(0)[1], 0.45);
  SurfaceShading shading;
  shading.ShadowLights = { { -0.989, 0.148, 0.0 } };
  shading.ShadowLightIntensities = { 1.0 };
  shading.HeadlightIntensity = 0.3;
  shading.ShadowStart = 0.3 * all.AverageH;
  shading.ShadowReach = 2.0;
  const Camera camera{ View(Eigen::Vector3d(0.3, 0.35, 0.6), Eigen::Vector3d(0.55, 0.07, 0.07),
                         true, double(Width) / Height),
    false };
  const SurfaceImage reference =
    SurfaceImageRenderer::Render(whole, camera.WorldToNdc.data(), Width, Height, shading, false);
  SurfaceShading unshadowed = shading;
  unshadowed.ShadowReach = 0.2; // the tall block lies further
  const std::size_t shadowed = BadPixels(reference,
    SurfaceImageRenderer::Render(
      whole, camera.WorldToNdc.data(), Width, Height, unshadowed, false));
  // Measured: 231 of the 231 pixels the far block shadows are wrong with
  // no grid (Own Box Only), at most 2 with the grid at 16-128 cells (cubes
  // of at least h/2); cubes finer than the particle spacing leak (128
  // cells, no floor: 133).
  EXPECT_GT(shadowed, 150u) << "the far block must shadow enough of the view to test";
  EXPECT_GT(BadPixels(ShadowComposite(all, p, camera, shading, 0, 0.0), reference), shadowed / 2)
    << "without the grid the far shadow is lost";
  EXPECT_GT(BadPixels(ShadowComposite(all, p, camera, shading, 128, 0.0), reference), shadowed / 4)
    << "cubes finer than the particles leak";
  for (const int cells : { 16, 128 })
  {
    EXPECT_LE(BadPixels(ShadowComposite(all, p, camera, shading, cells,
                          OccluderGrid::MinCellOverH * all.AverageH),
                reference),
      4u)
      << cells << " cells";
  }
}

TEST(SortLastDomains, ADomainKnowsWhetherAPointInItsBoxIsInsideTheFluid)
{
  // What the mapper asks of the box holding the eye: its own and ghost
  // kernels answer as all kernels do for any point of the box (near the
  // faces too, where the fluid goes on in the next box).
  const SurfaceKernels all = Scene();
  FluidSurfaceRayCaster whole;
  whole.Build(all);
  const std::vector<double> centres = Centres(all);
  std::mt19937 random(11);
  int inside = 0, tested = 0;
  for (int domains = 2; domains <= 4; ++domains)
  {
    const SpatialPartition p = SpatialPartition::Build(
      centres.data(), centres.size() / 3, BoundsOf(all, 0.3), domains, RankReduction());
    for (int d = 0; d < domains; ++d)
    {
      FluidSurfaceRayCaster mine;
      mine.Build(DomainOf(all, p, d, true));
      const SpatialPartition::Box& b = p.GetBox(d);
      // Points of the fluid's part of the box, and the box's faces.
      std::uniform_real_distribution<double> ux(std::max(b[0], -0.05), std::min(b[1], 0.45));
      std::uniform_real_distribution<double> uy(std::max(b[2], -0.05), std::min(b[3], 0.3));
      std::uniform_real_distribution<double> uz(std::max(b[4], -0.05), std::min(b[5], 0.3));
      for (int i = 0; i < 300; ++i)
      {
        double x[3] = { ux(random), uy(random), uz(random) };
        if (i % 3 == 0)
        {
          x[0] = i % 2 ? std::max(b[0], -0.05) : std::min(b[1], 0.45); // on a face
        }
        const bool expected = whole.Contains(x);
        EXPECT_EQ(mine.Contains(x), expected) << domains << " domains, domain " << d;
        inside += expected;
        ++tested;
      }
    }
  }
  EXPECT_GT(inside, tested / 10);
  EXPECT_LT(inside, tested - tested / 10);
}
