// SPDX-License-Identifier: BSD-3-Clause
#include "BlockRayCaster.h"

#include "TileImage.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define RAYSUITE_X86 1
#endif

namespace raysuite::tv
{

double SampleDistanceOf(double requested, const std::array<double, 3>& spacing)
{
  if (!(requested >= 0) || !std::isfinite(requested))
    throw std::invalid_argument("sample distance must be positive, or 0 for the smallest spacing");
  const double d = requested > 0 ? requested : std::min({ spacing[0], spacing[1], spacing[2] });
  if (!(d > 0) || !std::isfinite(d))
    throw std::invalid_argument("sample distance must be positive (the volume's spacing is not)");
  return d;
}

BlockRayCaster::BlockRayCaster(const ScalarVolume& volume, const TransferFunction& tf,
  const RayCastOptions& options, const std::array<std::int64_t, 3>* wholeCells,
  const std::vector<std::array<float, 4>>* table)
  : Volume(volume)
  , Tf(tf)
  , Options(options)
{
  Options.SampleDistance = SampleDistanceOf(options.SampleDistance, volume.Spacing);
  Table = table ? *table : tf.ForStep(Options.SampleDistance);
  for (int a = 0; a < 3; ++a)
  {
    InverseSpacing[a] = 1.0 / volume.Spacing[a];
    Flat[a] = volume.Dims[a] < 2;
    Stride[a] = a == 0 ? 1 : (a == 1 ? volume.Dims[0] : volume.Dims[0] * volume.Dims[1]);
    Step[a] = Flat[a] ? 0 : Stride[a];
    Cells[a] = std::max<std::int64_t>(1, volume.Dims[a] - 1);
    WholeCells[a] = wholeCells ? (*wholeCells)[a] : volume.Offset[a] + Cells[a];
  }
  if (options.Leap && !options.Leap->Min.empty())
  {
    if (options.Leap->Dims != volume.Dims)
      throw std::invalid_argument("macro cells of another volume");
    MacroTransparent = options.Leap->Transparent(tf);
    if (std::find(MacroTransparent.begin(), MacroTransparent.end(), 1) != MacroTransparent.end())
      Macro = options.Leap;
    else
      MacroTransparent.clear(); // nothing to leap over
  }
  Options.Leap = nullptr; // Macro from here on
}

namespace
{

/// A ray in the piece's grid coordinates at its first sample, the step
/// between samples, and its direction (for shading).
struct Ray
{
  double Start[3], Step[3];
  float Direction[3];
};

struct MarchResult
{
  std::uint64_t Samples = 0, Nans = 0, Gradients = 0;
};

/// What one march needs, taken out of the caster once per block.
struct MarchConstants
{
  const float* Values;
  std::int64_t Stride[3], Step[3], Cells[3];
  bool Flat[3];
  const float* Table; ///< 4 floats per entry, premultiplied
  float TableLow, TableScale;
  int TableLast;
  float SignificantOpacity;
  float InverseSpacing[3];
  float Ambient, Diffuse, Specular, SpecularPower;
};

/// Front to back along one ray through one block: samples kBegin..kEnd-1,
/// until the opacity reaches stop.
/// Only the samples kBegin + [seg[2 s], seg[2 s + 1]) for s < segments are
/// taken (space leaping); the positions of those skipped are stepped over
/// as the full march steps them, so the samples taken are the same to the
/// bit.
template <bool Shade>
MarchResult March(const MarchConstants& c, const VolumeBlocks::Block& block, const Ray& ray,
  std::int64_t kBegin, const std::int32_t* seg, std::size_t segments, float stop, double dt,
  float& r, float& g, float& b, float& a, float& depth)
{
  MarchResult out;
  // Trilinear in the block's cells: cell index clamped to the block (the
  // samples are in it up to rounding), weights to [0, 1].
  // Cells are at least 0, so truncation is floor once clamped (no floor
  // call per sample).
  double cellLow[3], cellEnd[3];
  std::int64_t cellLast[3];
  for (int d = 0; d < 3; ++d)
  {
    cellLast[d] = std::min(block.Cell1[d], c.Cells[d]) - 1;
    cellLow[d] = double(block.Cell0[d]);
    cellEnd[d] = double(cellLast[d] + 1);
  }
  const std::int64_t s0 = c.Step[0], s1 = c.Step[1], s2 = c.Step[2];
  double q[3] = { ray.Start[0], ray.Start[1], ray.Start[2] };
  std::int64_t k = kBegin;
  for (std::size_t run = 0; run < segments && a < stop; ++run)
  {
    for (const std::int64_t runBegin = kBegin + seg[2 * run]; k < runBegin; ++k)
      for (int d = 0; d < 3; ++d)
        q[d] += ray.Step[d];
    for (const std::int64_t kEnd = kBegin + seg[2 * run + 1]; k < kEnd && a < stop; ++k)
    {
      std::int64_t index = 0;
      float l[3];
      for (int d = 0; d < 3; ++d)
      {
        const double at = std::min(std::max(q[d], cellLow[d]), cellEnd[d]);
        const std::int64_t cell = std::min(std::int64_t(at), cellLast[d]);
        l[d] = c.Flat[d] ? 0.f : std::min(float(at - double(cell)), 1.f);
        index += cell * c.Stride[d];
        q[d] += ray.Step[d];
      }
      const float* v = c.Values + index;
      const float v000 = v[0], v100 = v[s0], v010 = v[s1], v110 = v[s1 + s0];
      const float v001 = v[s2], v101 = v[s2 + s0], v011 = v[s2 + s1], v111 = v[s2 + s1 + s0];
      const float f00 = v000 + l[0] * (v100 - v000), f10 = v010 + l[0] * (v110 - v010);
      const float f01 = v001 + l[0] * (v101 - v001), f11 = v011 + l[0] * (v111 - v011);
      const float f0 = f00 + l[1] * (f10 - f00), f1 = f01 + l[1] * (f11 - f01);
      const float value = f0 + l[2] * (f1 - f0);
      ++out.Samples;
      if (std::isnan(value))
      {
        ++out.Nans; // NaN voxels are transparent
        continue;
      }
      const float x = (value - c.TableLow) * c.TableScale;
      const int entry = x <= 0.f ? 0 : (x >= float(c.TableLast) ? c.TableLast : int(x + 0.5f));
      const float* s = c.Table + 4 * entry;
      const float w = 1.f - a;
      if (Shade && s[3] > 0)
      {
        // The trilinear interpolant's gradient from the same corners.
        ++out.Gradients;
        const float d0 = (v100 - v000) + l[1] * ((v110 - v010) - (v100 - v000));
        const float d1 = (v101 - v001) + l[1] * ((v111 - v011) - (v101 - v001));
        const float gx = (d0 + l[2] * (d1 - d0)) * c.InverseSpacing[0];
        const float gy = ((f10 - f00) + l[2] * ((f11 - f01) - (f10 - f00))) * c.InverseSpacing[1];
        const float gz = (f1 - f0) * c.InverseSpacing[2];
        const float norm = std::sqrt(gx * gx + gy * gy + gz * gz);
        // Headlight: light and view along the ray; two-sided.
        const float cosine = norm > 0
          ? std::abs(gx * ray.Direction[0] + gy * ray.Direction[1] + gz * ray.Direction[2]) / norm
          : 1.f;
        const float light = c.Ambient + c.Diffuse * cosine;
        const float spec = c.Specular * std::pow(cosine, c.SpecularPower) * s[3];
        r += w * std::min(s[3], s[0] * light + spec), g += w * std::min(s[3], s[1] * light + spec),
          b += w * std::min(s[3], s[2] * light + spec), a += w * s[3];
      }
      else
        r += w * s[0], g += w * s[1], b += w * s[2], a += w * s[3];
      // The first sample that is itself significant: the same sample
      // whichever block renders it.
      if (!(depth < INFINITY) && s[3] >= c.SignificantOpacity)
        depth = float(double(k) * dt);
    }
  }
  return out;
}

/// One pixel's ray through one block, ready to march: samples kBegin..kEnd-1
/// until its opacity reaches Stop.
struct BlockRay
{
  Ray R;
  std::int64_t KBegin = 0, KEnd = 0;
  float Stop = 1.f;
  /// Space leaping: the samples KBegin + [RunBegin, RunEnd) that cross the
  /// block's visible macro cells' box.
  std::int64_t RunBegin = 0, RunEnd = 0;
};

#ifdef RAYSUITE_X86
/// Rays of the 4 pixels x..x+3 of row y and their interval in the box
/// [low, high): PixelCamera::RaysOf4 (PixelCamera::Ray's bits) and the slab
/// test of the scalar setup, operation for operation in the same order (no
/// fused multiply-add), so the intervals are the scalar ones to the bit and
/// neighbouring blocks still split every ray exactly. false: a direction
/// component is 0 in some lane (the scalar setup handles that case).
__attribute__((target("avx2"))) bool RaysOf4(const PixelCamera& camera, const PixelCamera::Frame& f,
  int x, int y, const double low[3], const double high[3], double o[3][4], double d[3][4],
  double t0[4], double t1[4])
{
  __m256d vo[3], vd[3];
  camera.RaysOf4(f, x, y, vo, vd);
  __m256d vt0 = _mm256_setzero_pd(), vt1 = _mm256_set1_pd(INFINITY);
  for (int a = 0; a < 3; ++a)
  {
    if (_mm256_movemask_pd(_mm256_cmp_pd(vd[a], _mm256_setzero_pd(), _CMP_EQ_OQ)))
      return false;
    const __m256d inverse = _mm256_div_pd(_mm256_set1_pd(1.0), vd[a]);
    const __m256d a0 = _mm256_mul_pd(_mm256_sub_pd(_mm256_set1_pd(low[a]), vo[a]), inverse);
    const __m256d a1 = _mm256_mul_pd(_mm256_sub_pd(_mm256_set1_pd(high[a]), vo[a]), inverse);
    vt0 = _mm256_max_pd(vt0, _mm256_min_pd(a0, a1));
    vt1 = _mm256_min_pd(vt1, _mm256_max_pd(a0, a1));
    _mm256_storeu_pd(o[a], vo[a]);
    _mm256_storeu_pd(d[a], vd[a]);
  }
  _mm256_storeu_pd(t0, vt0);
  _mm256_storeu_pd(t1, vt1);
  return true;
}

/// The pixel a streamed ray belongs to, and what it starts from (the
/// tile's pixel, or transparent in a blank tile).
struct StreamedRay
{
  BlockRay Ray;
  std::size_t Pixel;
  /// Space leaping: runs Segment .. Segment + Segments - 1 of the stream's
  /// run list (sample offsets from KBegin, begin and end); 0: the whole ray.
  std::uint32_t Segment = 0, Segments = 0;
};

/// The 8 lanes of MarchStream: each lane's ray (its index in the stream,
/// -1: none), its sample index and count, colour, depth and stop opacity,
/// spilled here only when a lane changes rays.
struct StreamLanes
{
  alignas(32) float Q0[3][8] = {}, Step[3][8] = {}, R[8] = {}, G[8] = {}, B[8] = {}, A[8] = {},
                    Depth[8] = {}, Stop[8] = {};
  alignas(32) std::int32_t Index[8] = {}, Count[8] = {};
  std::int64_t Ray[8];
  std::uint32_t Run[8] = {}, RunEnd[8] = {}; // a lane's run and the end of its ray's runs
  std::size_t Next = 0;                      ///< the stream's next ray

  /// Lane j takes the stream's next ray that is not opaque already.
  void Load(int j, const StreamedRay* rays, std::size_t n, const VolumeBlocks::Block& block,
    const TileImage& tile, bool blank, const std::int32_t* runs)
  {
    Ray[j] = -1;
    Count[j] = 0;
    Index[j] = 0;
    while (Next < n)
    {
      const StreamedRay& sr = rays[Next];
      const std::size_t p = sr.Pixel;
      if (blank)
        R[j] = G[j] = B[j] = A[j] = 0.f, Depth[j] = INFINITY;
      else
        R[j] = tile.Rgba[4 * p], G[j] = tile.Rgba[4 * p + 1], B[j] = tile.Rgba[4 * p + 2],
        A[j] = tile.Rgba[4 * p + 3], Depth[j] = tile.Depth[p];
      Ray[j] = std::int64_t(Next++);
      Stop[j] = sr.Ray.Stop;
      if (!(A[j] < Stop[j]))
      {
        // Opaque already: nothing to add (the scalar march takes no sample).
        Ray[j] = -1;
        continue;
      }
      Count[j] = std::int32_t(sr.Ray.KEnd - sr.Ray.KBegin);
      Run[j] = RunEnd[j] = 0;
      if (sr.Segments)
      {
        Run[j] = sr.Segment, RunEnd[j] = sr.Segment + sr.Segments;
        Index[j] = runs[2 * Run[j]], Count[j] = runs[2 * Run[j] + 1];
      }
      for (int d = 0; d < 3; ++d)
      {
        Q0[d][j] = float(sr.Ray.R.Start[d] - double(block.Cell0[d]));
        Step[d][j] = float(sr.Ray.R.Step[d]);
      }
      return;
    }
  }

  /// Lane j's result into its ray's pixel.
  void Store(int j, const StreamedRay* rays, TileImage& tile) const
  {
    if (Ray[j] < 0)
      return;
    const std::size_t p = rays[Ray[j]].Pixel;
    tile.Rgba[4 * p] = R[j], tile.Rgba[4 * p + 1] = G[j], tile.Rgba[4 * p + 2] = B[j],
                  tile.Rgba[4 * p + 3] = A[j];
    tile.Depth[p] = Depth[j];
  }

  /// The lanes not in liveBits: their ray's next run (space leaping: same
  /// lane, same colour, the samples between skipped), or their result out
  /// and the stream's next ray in. false: no lane has a ray any more.
  bool Refill(int liveBits, const StreamedRay* rays, std::size_t n,
    const VolumeBlocks::Block& block, TileImage& tile, bool blank, const std::int32_t* runs)
  {
    bool any = false;
    for (int j = 0; j < 8; ++j)
      if (!(liveBits & (1 << j)))
      {
        if (Ray[j] >= 0 && A[j] < Stop[j] && Run[j] + 1 < RunEnd[j])
        {
          ++Run[j];
          Index[j] = runs[2 * Run[j]], Count[j] = runs[2 * Run[j] + 1];
          any = true;
          continue;
        }
        Store(j, rays, tile);
        Load(j, rays, n, block, tile, blank, runs);
        any = any || Ray[j] >= 0;
      }
    return liveBits || any;
  }
};

/// The 8 corners of each lane's cell (index: of its first corner, relative
/// to base). pairs: x-neighbours are adjacent, so per lane two 8-byte loads
/// give the four corners of a cell face, and a transpose makes 4 vectors of
/// 8 lanes (cheaper than 8 gathers of 8); else gathers.
__attribute__((target("avx2,fma"), always_inline)) inline void Corners(const float* base,
  __m256i index, bool pairs, std::int64_t rowStep, std::int64_t sliceStep, const __m256i s[7],
  __m256 v[8])
{
  if (pairs)
  {
    alignas(32) std::int32_t ix[8];
    _mm256_store_si256(reinterpret_cast<__m256i*>(ix), index);
#define RAYSUITE_FACE(j, dz)                                                                       \
  _mm_loadh_pi(_mm_castpd_ps(_mm_load_sd(reinterpret_cast<const double*>(base + ix[j] + (dz)))),   \
    reinterpret_cast<const __m64*>(base + ix[j] + (dz) + rowStep))
#define RAYSUITE_LANES(j, dz)                                                                      \
  _mm256_insertf128_ps(_mm256_castps128_ps256(RAYSUITE_FACE(j, dz)), RAYSUITE_FACE(j + 4, dz), 1)
#define RAYSUITE_TRANSPOSE(dz, a, b, e, f)                                                         \
  do                                                                                               \
  {                                                                                                \
    const __m256 w0 = RAYSUITE_LANES(0, dz), w1 = RAYSUITE_LANES(1, dz);                           \
    const __m256 w2 = RAYSUITE_LANES(2, dz), w3 = RAYSUITE_LANES(3, dz);                           \
    const __m256 x0 = _mm256_unpacklo_ps(w0, w1), x1 = _mm256_unpackhi_ps(w0, w1);                 \
    const __m256 x2 = _mm256_unpacklo_ps(w2, w3), x3 = _mm256_unpackhi_ps(w2, w3);                 \
    a = _mm256_shuffle_ps(x0, x2, _MM_SHUFFLE(1, 0, 1, 0));                                        \
    b = _mm256_shuffle_ps(x0, x2, _MM_SHUFFLE(3, 2, 3, 2));                                        \
    e = _mm256_shuffle_ps(x1, x3, _MM_SHUFFLE(1, 0, 1, 0));                                        \
    f = _mm256_shuffle_ps(x1, x3, _MM_SHUFFLE(3, 2, 3, 2));                                        \
  } while (false)
    // v: 000, 100, 010, 110, 001, 101, 011, 111
    RAYSUITE_TRANSPOSE(0, v[0], v[1], v[2], v[3]);
    RAYSUITE_TRANSPOSE(sliceStep, v[4], v[5], v[6], v[7]);
#undef RAYSUITE_TRANSPOSE
#undef RAYSUITE_LANES
#undef RAYSUITE_FACE
    return;
  }
  // s: the offsets of corners 100, 010, 110, 001, 101, 011, 111
  v[0] = _mm256_i32gather_ps(base, index, 4);
  for (int c = 0; c < 7; ++c)
    v[c + 1] = _mm256_i32gather_ps(base, _mm256_add_epi32(index, s[c]), 4);
}

/// The premultiplied table entries (entry: 4 times the row, per lane) as
/// r, g, b, a vectors: a row is 4 adjacent floats, so 8 loads and a
/// transpose beat 4 gathers of 8.
__attribute__((target("avx2,fma"), always_inline)) inline void TableRows(
  const float* table, __m256i entry, __m256& tr, __m256& tg, __m256& tb, __m256& ta)
{
  alignas(32) std::int32_t e[8];
  _mm256_store_si256(reinterpret_cast<__m256i*>(e), entry);
#define RAYSUITE_PAIR(j)                                                                           \
  _mm256_insertf128_ps(                                                                            \
    _mm256_castps128_ps256(_mm_loadu_ps(table + e[j])), _mm_loadu_ps(table + e[j + 4]), 1)
  const __m256 t0 = RAYSUITE_PAIR(0), t1 = RAYSUITE_PAIR(1), t2 = RAYSUITE_PAIR(2),
               t3 = RAYSUITE_PAIR(3);
#undef RAYSUITE_PAIR
  const __m256 u0 = _mm256_unpacklo_ps(t0, t1), u1 = _mm256_unpackhi_ps(t0, t1);
  const __m256 u2 = _mm256_unpacklo_ps(t2, t3), u3 = _mm256_unpackhi_ps(t2, t3);
  tr = _mm256_shuffle_ps(u0, u2, _MM_SHUFFLE(1, 0, 1, 0));
  tg = _mm256_shuffle_ps(u0, u2, _MM_SHUFFLE(3, 2, 3, 2));
  tb = _mm256_shuffle_ps(u1, u3, _MM_SHUFFLE(1, 0, 1, 0));
  ta = _mm256_shuffle_ps(u1, u3, _MM_SHUFFLE(3, 2, 3, 2));
}

/// Trilinear interpolation of the 8 corners at the lanes' cell
/// coordinates l.
__attribute__((target("avx2,fma"), always_inline)) inline __m256 Trilinear(
  const __m256 v[8], const __m256 l[3])
{
  const __m256 f00 = _mm256_fmadd_ps(l[0], _mm256_sub_ps(v[1], v[0]), v[0]);
  const __m256 f10 = _mm256_fmadd_ps(l[0], _mm256_sub_ps(v[3], v[2]), v[2]);
  const __m256 f01 = _mm256_fmadd_ps(l[0], _mm256_sub_ps(v[5], v[4]), v[4]);
  const __m256 f11 = _mm256_fmadd_ps(l[0], _mm256_sub_ps(v[7], v[6]), v[6]);
  const __m256 f0 = _mm256_fmadd_ps(l[1], _mm256_sub_ps(f10, f00), f00);
  const __m256 f1 = _mm256_fmadd_ps(l[1], _mm256_sub_ps(f11, f01), f01);
  return _mm256_fmadd_ps(l[2], _mm256_sub_ps(f1, f0), f0);
}

/// March<false> for a stream of rays, 8 lanes with AVX2: once half the
/// lanes' rays are done (no samples left, or opaque) those lanes take the
/// stream's next rays, so the lanes stay busy however the rays' lengths
/// differ. Corners come as 8-byte pairs and table entries as 16-byte rows,
/// transposed into lanes (cheaper than gathers); a flat x axis gathers. The
/// arithmetic is the scalar march's, in float relative to the block's
/// first cell (a block spans few cells: float keeps 1e-6 of a cell where
/// the scalar march keeps double). Results go into the tile at each ray's
/// pixel; blank: the tile's pixels start transparent instead of as stored.
__attribute__((target("avx2,fma"))) MarchResult MarchStream(const MarchConstants& c,
  const VolumeBlocks::Block& block, const StreamedRay* rays, std::size_t n, double dt,
  TileImage& tile, bool blank, const std::int32_t* runs)
{
  MarchResult out;
  std::int64_t cellLast[3], cellBase = 0;
  for (int d = 0; d < 3; ++d)
  {
    cellLast[d] = std::min(block.Cell1[d], c.Cells[d]) - 1;
    cellBase += block.Cell0[d] * c.Stride[d];
  }
  StreamLanes lanes;
  for (int j = 0; j < 8; ++j)
    lanes.Load(j, rays, n, block, tile, blank, runs);

  __m256 vhigh[3], vlastf[3], vflat[3];
  __m256i vstride[3];
  for (int d = 0; d < 3; ++d)
  {
    vhigh[d] = _mm256_set1_ps(float(cellLast[d] + 1 - block.Cell0[d]));
    vlastf[d] = _mm256_set1_ps(float(cellLast[d] - block.Cell0[d]));
    vflat[d] = _mm256_set1_ps(c.Flat[d] ? 0.f : 1.f);
    vstride[d] = _mm256_set1_epi32(std::int32_t(c.Stride[d]));
  }
  // In registers, not re-read through c after every store of the loop.
  const float* base = c.Values + cellBase;
  const float* table = c.Table;
  const std::int64_t rowStep = c.Step[1], sliceStep = c.Step[2];
  std::uint64_t samples = 0, nans = 0;
  const bool pairs = c.Step[0] == 1;
  const __m256i s0 = _mm256_set1_epi32(std::int32_t(c.Step[0])),
                s1 = _mm256_set1_epi32(std::int32_t(c.Step[1])),
                s2 = _mm256_set1_epi32(std::int32_t(c.Step[2]));
  const __m256i s21 = _mm256_add_epi32(s2, s1);
  const __m256i corner[7] = { s0, s1, _mm256_add_epi32(s1, s0), s2, _mm256_add_epi32(s2, s0), s21,
    _mm256_add_epi32(s21, s0) };
  const __m256 zero = _mm256_setzero_ps(), one = _mm256_set1_ps(1.f), half = _mm256_set1_ps(0.5f);
  const __m256 low = _mm256_set1_ps(c.TableLow), scale = _mm256_set1_ps(c.TableScale);
  const __m256 last = _mm256_set1_ps(float(c.TableLast));
  const __m256 significant = _mm256_set1_ps(c.SignificantOpacity);
  const __m256i oneI = _mm256_set1_epi32(1);
  __m256 vq0[3], vstep[3], vr, vg, vb, va, vstop, noDepth;
  __m256i vi, vcount;
  // (Not lambdas: they would not inherit this function's target.)
#define RAYSUITE_RELOAD()                                                                          \
  do                                                                                               \
  {                                                                                                \
    for (int d = 0; d < 3; ++d)                                                                    \
      vq0[d] = _mm256_load_ps(lanes.Q0[d]), vstep[d] = _mm256_load_ps(lanes.Step[d]);              \
    vr = _mm256_load_ps(lanes.R), vg = _mm256_load_ps(lanes.G), vb = _mm256_load_ps(lanes.B);      \
    va = _mm256_load_ps(lanes.A);                                                                  \
    vstop = _mm256_load_ps(lanes.Stop);                                                            \
    noDepth = _mm256_cmp_ps(_mm256_load_ps(lanes.Depth), _mm256_set1_ps(INFINITY), _CMP_NLT_UQ);   \
    vi = _mm256_load_si256(reinterpret_cast<const __m256i*>(lanes.Index));                         \
    vcount = _mm256_load_si256(reinterpret_cast<const __m256i*>(lanes.Count));                     \
  } while (false)
  RAYSUITE_RELOAD();
  for (;;)
  {
    // A lane's next sample position depends only on its count, not on its
    // opacity: the loads of the next samples need not wait for this blend
    // (one dependency chain per iteration made the march latency-bound).
    __m256i inRange = _mm256_cmpgt_epi32(vcount, vi);
    __m256 live = _mm256_and_ps(_mm256_castsi256_ps(inRange), _mm256_cmp_ps(va, vstop, _CMP_LT_OQ));
    int liveBits = _mm256_movemask_ps(live);
    // Refilled once half the lanes are idle: refilling on every finished
    // ray costs more than the idle lanes (rays take about 9 samples a block).
    if (__builtin_popcount(unsigned(liveBits)) <= 4)
    {
      // Lanes done: their ray's result out, the stream's next ray in.
      _mm256_store_ps(lanes.R, vr), _mm256_store_ps(lanes.G, vg), _mm256_store_ps(lanes.B, vb),
        _mm256_store_ps(lanes.A, va);
      _mm256_store_si256(reinterpret_cast<__m256i*>(lanes.Index), vi);
      if (!lanes.Refill(liveBits, rays, n, block, tile, blank, runs))
        break;
      RAYSUITE_RELOAD();
      inRange = _mm256_cmpgt_epi32(vcount, vi);
      live = _mm256_and_ps(_mm256_castsi256_ps(inRange), _mm256_cmp_ps(va, vstop, _CMP_LT_OQ));
      liveBits = _mm256_movemask_ps(live);
    }
    const __m256 fi = _mm256_cvtepi32_ps(vi);
    __m256 l[3];
    __m256i index = _mm256_setzero_si256();
    for (int d = 0; d < 3; ++d)
    {
      const __m256 at =
        _mm256_min_ps(_mm256_max_ps(_mm256_fmadd_ps(fi, vstep[d], vq0[d]), zero), vhigh[d]);
      const __m256 cell =
        _mm256_min_ps(_mm256_round_ps(at, _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC), vlastf[d]);
      l[d] = _mm256_mul_ps(_mm256_min_ps(_mm256_sub_ps(at, cell), one), vflat[d]);
      index = _mm256_add_epi32(index, _mm256_mullo_epi32(_mm256_cvttps_epi32(cell), vstride[d]));
    }
    // Lanes past their ray's end read the block's first vertex (always
    // valid); saturated lanes go on reading their own ray's samples.
    index = _mm256_and_si256(index, inRange);
    __m256 v[8];
    Corners(base, index, pairs, rowStep, sliceStep, corner, v);
    const __m256 value = Trilinear(v, l);
    const __m256 number = _mm256_cmp_ps(value, value, _CMP_ORD_Q); // NaN voxels are transparent
    const __m256 use = _mm256_and_ps(live, number);
    samples += std::uint64_t(__builtin_popcount(unsigned(liveBits)));
    nans += std::uint64_t(__builtin_popcount(unsigned(liveBits & ~_mm256_movemask_ps(number))));
    const __m256 x =
      _mm256_min_ps(_mm256_max_ps(_mm256_mul_ps(_mm256_sub_ps(value, low), scale), zero), last);
    const __m256i entry = _mm256_and_si256(
      _mm256_slli_epi32(_mm256_cvttps_epi32(_mm256_add_ps(x, half)), 2), _mm256_castps_si256(use));
    __m256 tr, tg, tb, ta;
    TableRows(table, entry, tr, tg, tb, ta);
    const __m256 w = _mm256_and_ps(_mm256_sub_ps(one, va), use);
    vr = _mm256_fmadd_ps(w, tr, vr);
    vg = _mm256_fmadd_ps(w, tg, vg);
    vb = _mm256_fmadd_ps(w, tb, vb);
    va = _mm256_fmadd_ps(w, ta, va);
    // The first sample that is itself significant: the same sample
    // whichever block renders it (k dt in double, as the scalar march).
    const __m256 first =
      _mm256_and_ps(_mm256_and_ps(use, noDepth), _mm256_cmp_ps(ta, significant, _CMP_GE_OQ));
    if (const int firstBits = _mm256_movemask_ps(first))
    {
      _mm256_store_si256(reinterpret_cast<__m256i*>(lanes.Index), vi);
      for (int j = 0; j < 8; ++j)
        if (firstBits & (1 << j))
          lanes.Depth[j] = float(double(rays[lanes.Ray[j]].Ray.KBegin + lanes.Index[j]) * dt);
      noDepth = _mm256_andnot_ps(first, noDepth);
    }
    vi = _mm256_add_epi32(vi, _mm256_and_si256(oneI, inRange));
  }
#undef RAYSUITE_RELOAD
  out.Samples = samples, out.Nans = nans;
  return out;
}
#endif

} // namespace

/// One block's rays through one tile (BlockRayCaster::Render): what they
/// share is set up once; then each pixel's ray is clipped to the block,
/// cut into runs outside transparent macro cells and marched, one ray at a
/// time or all of the tile's in one stream (AVX2 packets).
class BlockRayCaster::TileCaster
{
public:
  TileCaster(const BlockRayCaster& caster, const PixelCamera& camera,
    const PixelCamera::Frame& frame, const VolumeBlocks::Block& block, TileImage& tile, bool blank,
    const FrontOpacity* front, std::vector<std::int32_t>& runs)
    : C(caster)
    , Camera(camera)
    , View(frame)
    , Block(block)
    , Tile(tile)
    , Blank(blank)
    , Front(front)
    , Runs(runs)
    , Dt(caster.Options.SampleDistance)
    , InverseDt(1.0 / caster.Options.SampleDistance)
  {
    SetUpMarch();
    SetUpLeaping();
  }

  /// Pixels [xBegin, xEnd) x [yBegin, yEnd) of the tile, one ray at a time.
  void CastOneByOne(int xBegin, int xEnd, int yBegin, int yEnd)
  {
    for (int y = yBegin; y < yEnd; ++y)
      for (int x = xBegin; x < xEnd; ++x)
      {
        BlockRay ray;
        Setup(x, y, ray) ? One(x, y, ray) : None(x, y);
      }
  }
#ifdef RAYSUITE_X86
  /// Whether packets can address the block (32-bit gather offsets).
  bool PacketsFit() const;
  /// The same pixels as one stream of packets.
  void CastStreamed(int xBegin, int xEnd, int yBegin, int yEnd);
#endif

  std::uint64_t Samples = 0, Nans = 0, Gradients = 0;

private:
  void SetUpMarch();
  void SetUpLeaping();
  std::uint32_t Split(const BlockRay& ray);
  bool Finish(const double o[3], const double dir[3], double t0, double t1, BlockRay& out) const;
  bool Leaped(const double o[3], const double dir[3], double t0, double t1, BlockRay& out) const;

  float StopAt(int x, int y) const
  {
    const float t = C.Options.EarlyTermination;
    return Front ? Front->StopOpacity(Tile.X0 + x, Tile.Y0 + y, t) : t;
  }

  /// The pixel's ray in the block: false when it misses or takes no sample
  /// (or the pixel is opaque in front of the block).
  bool Setup(int x, int y, BlockRay& out) const
  {
    out.Stop = StopAt(x, y);
    if (!(out.Stop > 0.f))
      return false;
    double o[3], dir[3];
    Camera.Ray(View, Tile.X0 + x, Tile.Y0 + y, o, dir);
    // Half-open interval of the ray inside the block's box.
    double t0 = 0, t1 = INFINITY;
    for (int a = 0; a < 3; ++a)
    {
      if (dir[a] == 0)
      {
        // Half-open along the axis too; the last block owns the far face.
        const bool last = C.Volume.Offset[a] + Block.Cell1[a] >= C.WholeCells[a];
        if (o[a] < Block.Low[a] || o[a] > Block.High[a] || (o[a] == Block.High[a] && !last))
          return false;
        continue;
      }
      const double inverse = 1.0 / dir[a];
      double a0 = (Block.Low[a] - o[a]) * inverse, a1 = (Block.High[a] - o[a]) * inverse;
      if (a0 > a1)
        std::swap(a0, a1);
      t0 = std::max(t0, a0);
      t1 = std::min(t1, a1);
    }
    return Finish(o, dir, t0, t1, out);
  }

  /// A pixel of a blank tile whose ray takes no sample here.
  void None(int x, int y)
  {
    if (!Blank)
      return;
    const std::size_t p = std::size_t(y) * std::size_t(Tile.Width) + std::size_t(x);
    std::fill_n(&Tile.Rgba[4 * p], 4, 0.f);
    Tile.Depth[p] = INFINITY;
  }

  void One(int x, int y, const BlockRay& ray)
  {
    const std::size_t p = std::size_t(y) * std::size_t(Tile.Width) + std::size_t(x);
    float r = 0, g = 0, bl = 0, al = 0, depth = INFINITY;
    if (!Blank)
      r = Tile.Rgba[4 * p], g = Tile.Rgba[4 * p + 1], bl = Tile.Rgba[4 * p + 2],
      al = Tile.Rgba[4 * p + 3], depth = Tile.Depth[p];
    std::int32_t whole[2] = { 0, std::int32_t(ray.KEnd - ray.KBegin) };
    const std::int32_t* seg = whole;
    std::size_t segments = 1;
    if (Leap)
    {
      Runs.clear();
      if (!(segments = Split(ray)))
        return None(x, y); // every sample in transparent macro cells
      seg = Runs.data();
    }
    const MarchResult m = C.Options.Shading ? March<true>(Constants, Block, ray.R, ray.KBegin, seg,
                                                segments, ray.Stop, Dt, r, g, bl, al, depth)
                                            : March<false>(Constants, Block, ray.R, ray.KBegin, seg,
                                                segments, ray.Stop, Dt, r, g, bl, al, depth);
    Samples += m.Samples, Nans += m.Nans, Gradients += m.Gradients;
    Tile.Rgba[4 * p] = r, Tile.Rgba[4 * p + 1] = g, Tile.Rgba[4 * p + 2] = bl,
                  Tile.Rgba[4 * p + 3] = al;
    Tile.Depth[p] = depth;
  }

  const BlockRayCaster& C;
  const PixelCamera& Camera;
  const PixelCamera::Frame& View;
  const VolumeBlocks::Block& Block;
  TileImage& Tile;
  const bool Blank;
  const FrontOpacity* Front;
  std::vector<std::int32_t>& Runs; ///< (begin, end) sample offsets from KBegin
  const double Dt, InverseDt;
  MarchConstants Constants{};
  // Space leaping: the macro cells the block's cells lie in.
  std::int64_t MacroSize = 1, CellFirst[3] = {}, CellLastHere[3] = {}, MacroStride[3] = {};
  bool Leap = false;
  /// The box of the block's macro cells that are not transparent: rays
  /// sample only where they cross it (one sample of margin on either side).
  double TightLow[3] = { 0, 0, 0 }, TightHigh[3] = { 0, 0, 0 };
  bool Nothing = false; ///< every macro cell of the block transparent
};

void BlockRayCaster::TileCaster::SetUpMarch()
{
  const BlockRayCaster& c = C;
  Constants.Values = c.Volume.Values;
  for (int d = 0; d < 3; ++d)
  {
    Constants.Stride[d] = c.Stride[d], Constants.Step[d] = c.Step[d],
    Constants.Cells[d] = c.Cells[d], Constants.Flat[d] = c.Flat[d];
    Constants.InverseSpacing[d] = float(c.InverseSpacing[d]);
  }
  Constants.Table = c.Table.front().data();
  Constants.TableLow = float(c.Tf.GetLow());
  Constants.TableScale = float(c.Tf.GetScale());
  Constants.TableLast = c.Tf.GetSize() - 1;
  Constants.SignificantOpacity = c.Options.SignificantOpacity;
  Constants.Ambient = c.Options.Ambient, Constants.Diffuse = c.Options.Diffuse,
  Constants.Specular = c.Options.Specular, Constants.SpecularPower = c.Options.SpecularPower;
}

void BlockRayCaster::TileCaster::SetUpLeaping()
{
  const MacroCells* macro = C.Macro;
  if (!macro)
    return;
  // Leaping only where some macro cell of the block is transparent.
  MacroSize = macro->Size;
  std::int64_t m0[3], m1[3];
  for (int d = 0; d < 3; ++d)
  {
    CellFirst[d] = Block.Cell0[d], CellLastHere[d] = std::min(Block.Cell1[d], C.Cells[d]) - 1;
    m0[d] = CellFirst[d] / MacroSize, m1[d] = CellLastHere[d] / MacroSize;
  }
  MacroStride[0] = 1, MacroStride[1] = macro->Count[0],
  MacroStride[2] = macro->Count[0] * macro->Count[1];
  for (std::int64_t k = m0[2]; k <= m1[2] && !Leap; ++k)
    for (std::int64_t j = m0[1]; j <= m1[1] && !Leap; ++j)
      for (std::int64_t i = m0[0]; i <= m1[0] && !Leap; ++i)
        Leap = C.MacroTransparent[macro->Index(i, j, k)] != 0;
  if (!Leap)
    return;
  std::array<std::int64_t, 3> lo{}, hi{};
  Nothing = !macro->VisibleCells(C.MacroTransparent, Block.Cell0, Block.Cell1, lo, hi);
  const ScalarVolume& v = C.Volume;
  for (int d = 0; d < 3 && !Nothing; ++d)
  {
    TightLow[d] = v.Origin[d] + v.Spacing[d] * double(v.Offset[d] + lo[d]);
    TightHigh[d] =
      v.Origin[d] + v.Spacing[d] * double(v.Offset[d] + std::min(hi[d], v.Dims[d] - 1));
  }
}

std::uint32_t BlockRayCaster::TileCaster::Split(const BlockRay& ray)
{
  // Appends the ray's runs of samples outside transparent macro cells
  // (walking the macro cells it crosses, Amanatides-Woo in units of samples;
  // where this puts a sample on a macro cell face differently from the
  // march, the macro cells' one vertex of margin covers it); returns how many.
  const std::int64_t n = ray.RunEnd, macro = MacroSize;
  const std::size_t first = Runs.size();
  double next[3], delta[3];
  std::int64_t m[3], mEnd[3], mStep[3], index = 0;
  const double j0 = double(ray.RunBegin);
  for (int d = 0; d < 3; ++d)
  {
    const double p = ray.R.Start[d] + j0 * ray.R.Step[d], s = ray.R.Step[d];
    // The cell of the first sample, clamped into the block as the march does.
    const std::int64_t cell =
      C.Flat[d] ? 0 : std::min(std::int64_t(std::max(p, double(CellFirst[d]))), CellLastHere[d]);
    m[d] = cell / macro;
    index += m[d] * MacroStride[d];
    next[d] = INFINITY, delta[d] = INFINITY, mStep[d] = 0, mEnd[d] = m[d];
    // The sample (as a real index) where the ray crosses into the next
    // macro cell along d, for macro cells that lie in the block.
    if (s > 0 && (m[d] + 1) * macro <= CellLastHere[d])
    {
      next[d] = j0 + (double((m[d] + 1) * macro) - p) / s, delta[d] = double(macro) / s,
      mStep[d] = 1;
      mEnd[d] = CellLastHere[d] / macro;
    }
    else if (s < 0 && m[d] * macro > CellFirst[d])
    {
      next[d] = j0 + (double(m[d] * macro) - p) / s, delta[d] = -double(macro) / s, mStep[d] = -1;
      mEnd[d] = CellFirst[d] / macro;
    }
  }
  for (std::int64_t j = ray.RunBegin; j < n;)
  {
    const int d = next[0] <= next[1] ? (next[0] <= next[2] ? 0 : 2) : (next[1] <= next[2] ? 1 : 2);
    // Samples up to the crossing stay in this macro cell.
    const std::int64_t end = next[d] < double(n) ? std::max(j, std::int64_t(next[d]) + 1) : n;
    if (end > j && !C.MacroTransparent[std::size_t(index)])
    {
      if (Runs.size() > first && Runs.back() == j)
        Runs.back() = std::int32_t(end);
      else
        Runs.push_back(std::int32_t(j)), Runs.push_back(std::int32_t(end));
    }
    j = end;
    if (j >= n)
      break;
    m[d] += mStep[d];
    index += mStep[d] * MacroStride[d];
    next[d] = m[d] == mEnd[d] ? INFINITY : next[d] + delta[d];
  }
  return std::uint32_t((Runs.size() - first) / 2);
}

bool BlockRayCaster::TileCaster::Finish(
  const double o[3], const double dir[3], double t0, double t1, BlockRay& out) const
{
  // The ray o + t dir inside the block for t in [t0, t1): its samples, or
  // false when it takes none.
  if (!(t1 > t0))
    return false;
  // The ray in the piece's grid coordinates: grid(t) = start + t * step.
  const ScalarVolume& v = C.Volume;
  double start[3], step[3];
  for (int a = 0; a < 3; ++a)
  {
    start[a] = (o[a] - v.Origin[a]) * C.InverseSpacing[a] - double(v.Offset[a]);
    step[a] = dir[a] * C.InverseSpacing[a];
  }
  // Samples k * dt in [t0, t1): the same test as k * dt < t1, so every
  // sample belongs to exactly one block.
  // A first guess (truncation: t >= 0), made exact by the loops below;
  // no ceil call per pixel and block.
  const double dt = Dt;
  std::int64_t kBegin = std::int64_t(t0 * InverseDt), kEnd = std::int64_t(t1 * InverseDt);
  // The first k with k dt >= t0 and the first with k dt >= t1, exactly:
  // the neighbour block's t0 is this one's t1, bit for bit.
  while (double(kBegin - 1) * dt >= t0)
    --kBegin;
  while (double(kBegin) * dt < t0)
    ++kBegin;
  while (double(kEnd - 1) * dt >= t1)
    --kEnd;
  while (double(kEnd) * dt < t1)
    ++kEnd;
  if (kEnd <= kBegin)
    return false;
  out.R = Ray{ { start[0] + double(kBegin) * dt * step[0], start[1] + double(kBegin) * dt * step[1],
                 start[2] + double(kBegin) * dt * step[2] },
    { dt * step[0], dt * step[1], dt * step[2] }, { float(dir[0]), float(dir[1]), float(dir[2]) } };
  out.KBegin = kBegin;
  out.KEnd = kEnd;
  out.RunBegin = 0, out.RunEnd = kEnd - kBegin;
  return !Leap || Leaped(o, dir, t0, t1, out);
}

bool BlockRayCaster::TileCaster::Leaped(
  const double o[3], const double dir[3], double t0, double t1, BlockRay& out) const
{
  // The samples of out that cross the visible macro cells' box.
  if (Nothing)
    return false;
  double ta = t0, tb = t1;
  for (int a = 0; a < 3; ++a)
    if (dir[a] != 0)
    {
      const double inverse = 1.0 / dir[a];
      double a0 = (TightLow[a] - o[a]) * inverse, a1 = (TightHigh[a] - o[a]) * inverse;
      if (a0 > a1)
        std::swap(a0, a1);
      ta = std::max(ta, a0), tb = std::min(tb, a1);
    }
  if (!(tb >= ta))
    return false; // the ray misses the visible part
  // One sample of margin on either side.
  out.RunBegin = std::max<std::int64_t>(0, std::int64_t(ta * InverseDt) - 1 - out.KBegin);
  out.RunEnd =
    std::min<std::int64_t>(out.KEnd - out.KBegin, std::int64_t(tb * InverseDt) + 2 - out.KBegin);
  return out.RunEnd > out.RunBegin;
}

#ifdef RAYSUITE_X86
bool BlockRayCaster::TileCaster::PacketsFit() const
{
  std::int64_t reach = 0;
  for (int d = 0; d < 3; ++d)
    reach += (std::min(Block.Cell1[d], C.Cells[d]) - Block.Cell0[d] + 1) * C.Stride[d];
  return reach < std::int64_t(std::numeric_limits<std::int32_t>::max());
}

void BlockRayCaster::TileCaster::CastStreamed(int xBegin, int xEnd, int yBegin, int yEnd)
{
  // Every ray of the tile that takes a sample here, then one stream.
  thread_local std::vector<StreamedRay> stream;
  stream.clear();
  auto add = [&](int x, int y, bool found, StreamedRay& sr)
  {
    if (found && Leap)
    {
      sr.Segment = std::uint32_t(Runs.size() / 2);
      found = (sr.Segments = Split(sr.Ray)) > 0;
    }
    if (found)
    {
      stream.push_back(sr);
      stream.back().Pixel = std::size_t(y) * std::size_t(Tile.Width) + std::size_t(x);
    }
    else
      None(x, y);
  };
  for (int y = yBegin; y < yEnd; ++y)
  {
    int x = xBegin;
    // Four rays at a time up to the directions and the box (the divisions
    // and square roots), each finished alone.
    for (; x + 4 <= xEnd; x += 4)
    {
      double o[3][4], d[3][4], t0[4], t1[4];
      if (!RaysOf4(Camera, View, Tile.X0 + x, Tile.Y0 + y, Block.Low.data(), Block.High.data(), o,
            d, t0, t1))
      {
        for (int j = 0; j < 4; ++j)
        {
          StreamedRay sr;
          add(x + j, y, Setup(x + j, y, sr.Ray), sr);
        }
        continue;
      }
      for (int j = 0; j < 4; ++j)
      {
        const double oj[3] = { o[0][j], o[1][j], o[2][j] }, dj[3] = { d[0][j], d[1][j], d[2][j] };
        StreamedRay sr;
        sr.Ray.Stop = StopAt(x + j, y);
        add(x + j, y, sr.Ray.Stop > 0.f && Finish(oj, dj, t0[j], t1[j], sr.Ray), sr);
      }
    }
    for (; x < xEnd; ++x)
    {
      StreamedRay sr;
      add(x, y, Setup(x, y, sr.Ray), sr);
    }
  }
  const MarchResult m =
    MarchStream(Constants, Block, stream.data(), stream.size(), Dt, Tile, Blank, Runs.data());
  Samples += m.Samples, Nans += m.Nans;
}
#endif

void BlockRayCaster::Render(const PixelCamera& camera, const PixelCamera::Frame& frame,
  const VolumeBlocks::Block& block, TileImage& tile, VolumeCounters& counters,
  const std::array<int, 4>* pixels, bool blank, const FrontOpacity* front) const
{
  if (blank && pixels)
    throw std::invalid_argument("a blank tile is written whole: no pixel rectangle");
  int xBegin = 0, xEnd = tile.Width, yBegin = 0, yEnd = tile.Height;
  if (pixels)
  {
    xBegin = std::max(0, (*pixels)[0] - tile.X0),
    xEnd = std::min(tile.Width, (*pixels)[1] - tile.X0);
    yBegin = std::max(0, (*pixels)[2] - tile.Y0),
    yEnd = std::min(tile.Height, (*pixels)[3] - tile.Y0);
  }
  thread_local std::vector<std::int32_t> runs;
  runs.clear();
  TileCaster rays(*this, camera, frame, block, tile, blank, front, runs);
#ifdef RAYSUITE_X86
  // Packets where gathers can address the block with 32-bit offsets.
  if (Options.Packets && !Options.Shading && TileImage::HasAvx2() && rays.PacketsFit())
    rays.CastStreamed(xBegin, xEnd, yBegin, yEnd);
  else
#endif
    rays.CastOneByOne(xBegin, xEnd, yBegin, yEnd);
  counters.Samples += rays.Samples;
  counters.NanSamples += rays.Nans;
  counters.GradientEvaluations += rays.Gradients;
}

} // namespace raysuite::tv
