// SPDX-License-Identifier: BSD-3-Clause
#include "FluidSurfaceRayCaster.h"

#include "SpatialPartition.h"

#include "SmootherstepKernel.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>
#include <string>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define RAYSUITE_X86 1
#endif

namespace raysuite::fluid
{

/// The query context of one all-hit traversal. RTCIntersectContext must
/// stay first: Embree hands the callbacks a pointer to it.
struct FluidSurfaceRayCaster::Query
{
  RTCIntersectContext Context;
  const FluidSurfaceRayCaster* Caster = nullptr;
  double O[3], D[3]; // the ray in local double coordinates
  double TMin = 0.0, End = 0.0;
  bool Cull = false;
  double Offset = 0.0;
  std::vector<Interval>* Out = nullptr;
};

namespace
{
// Where |a + t b| <= 1, as the interval's entry and exit and its closest
// approach (C, R, S); false when the line misses. No division or square
// root for a miss (most of the boxes a ray meets), and no cancellation for
// grazing or far rays: the roots are C -+ sqrt((1 - R) / S).
inline bool UnitSphereCrossing(const double a[3], const double b[3], double& t0, double& t1,
  FluidSurfaceRayCaster::Interval& out)
{
  const double bb = b[0] * b[0] + b[1] * b[1] + b[2] * b[2];
  const double ab = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  const double aa = a[0] * a[0] + a[1] * a[1] + a[2] * a[2];
  const double slack = bb - (aa * bb - ab * ab); // bb (1 - R)
  if (!(slack >= 0.0) || !(bb > 0.0))
  {
    return false;
  }
  const double inverse = 1.0 / bb;
  const double c = -ab * inverse;
  const double half = std::sqrt(slack) * inverse;
  t0 = c - half;
  t1 = c + half;
  out.C = float(c);
  out.R = float(std::max(0.0, aa + ab * c));
  out.S = float(bb);
  return true;
}

template <typename Matrix>
void Mul(const Matrix* g, const double v[3], double out[3])
{
  for (int r = 0; r < 3; ++r)
  {
    out[r] = g[3 * r] * v[0] + g[3 * r + 1] * v[1] + g[3 * r + 2] * v[2];
  }
}

float Down(double v)
{
  return std::nextafter(float(v), -std::numeric_limits<float>::infinity());
}

float Up(double v)
{
  return std::nextafter(float(v), std::numeric_limits<float>::infinity());
}

// A float above (below) v, at least one float step: cheaper than nextafter
// for the bounds of every candidate, which only need to be conservative.
inline float UpFast(double v)
{
  const float f = float(v);
  return f + std::abs(f) * 0x1p-22f + 0x1p-126f;
}

inline float DownFast(double v)
{
  const float f = float(v);
  return f - std::abs(f) * 0x1p-22f - 0x1p-126f;
}

// A float box that contains centre +- half size whatever the rounding.
template <typename Real>
void Box(RTCBounds* b, const Real* p, const Real* e)
{
  b->lower_x = Down(p[0] - e[0]);
  b->lower_y = Down(p[1] - e[1]);
  b->lower_z = Down(p[2] - e[2]);
  b->upper_x = Up(p[0] + e[0]);
  b->upper_y = Up(p[1] + e[1]);
  b->upper_z = Up(p[2] + e[2]);
}

// Records a candidate entered at t0 and left at t1 (closest approach and
// coefficient already in it); true when it shortened a culled ray.
inline bool Record(FluidSurfaceRayCaster::Query* q, unsigned int prim, double t0, double t1,
  FluidSurfaceRayCaster::Interval& interval)
{
  if (t1 < q->TMin || t0 > q->End)
  {
    return false; // before the ray starts, or behind its (culled) end
  }
  // Field by field into the list: copying the struct whole read back the
  // stores of its parts just made (a store-forwarding stall).
  FluidSurfaceRayCaster::Interval& out = q->Out->emplace_back();
  out.T0 = DownFast(t0);
  out.T1 = UpFast(t1);
  out.C = interval.C;
  out.R = interval.R;
  out.S = interval.S;
  out.W = interval.W;
  out.Prim = prim;
  if (!q->Cull)
  {
    return false;
  }
  // Offset culling (listing 3.1): clamp the ray to entry + offset, so the
  // search converges to the frontmost candidates.
  q->End = std::min(q->End, std::max(t0, q->TMin) + q->Offset);
  return true;
}

// Record() from an Embree callback: a culled ray's tfar follows its end.
inline void Record(FluidSurfaceRayCaster::Query* q, const RTCIntersectFunctionNArguments* args,
  double t0, double t1, FluidSurfaceRayCaster::Interval& interval)
{
  if (Record(q, args->primID, t0, t1, interval))
  {
    RTCRayHit* rh = reinterpret_cast<RTCRayHit*>(args->rayhit);
    rh->ray.tfar = UpFast(q->End);
    rh->hit.geomID = args->geomID;
    rh->hit.primID = args->primID;
  }
}
} // namespace

/// Sorts candidates by entry. Embree's traversal visits boxes about front
/// to back, so a short list is nearly sorted already and insertion sort
/// beats std::sort on it; long lists (whole-ray gathers) go to std::sort.
void SortByEntry(std::vector<FluidSurfaceRayCaster::Interval>::iterator begin,
  std::vector<FluidSurfaceRayCaster::Interval>::iterator end)
{
  if (end - begin > 256)
  {
    std::sort(begin, end, [](const auto& p, const auto& q) { return p.T0 < q.T0; });
    return;
  }
  for (auto i = begin + (begin != end); i < end; ++i)
  {
    const FluidSurfaceRayCaster::Interval moving = *i;
    auto j = i;
    for (; j != begin && moving.T0 < (j - 1)->T0; --j)
    {
      *j = *(j - 1);
    }
    *j = moving;
  }
}

/// The float ray Embree traverses, for the double ray o + t d, t in [tMin, tMax].
RTCRay EmbreeRay(const double o[3], const double d[3], double tMin, double tMax)
{
  RTCRay ray;
  ray.org_x = float(o[0]);
  ray.org_y = float(o[1]);
  ray.org_z = float(o[2]);
  ray.dir_x = float(d[0]);
  ray.dir_y = float(d[1]);
  ray.dir_z = float(d[2]);
  ray.tnear = std::max(0.0f, Down(tMin));
  ray.tfar = std::isfinite(tMax) ? Up(tMax) : std::numeric_limits<float>::infinity();
  ray.mask = 0xFFFFFFFFu;
  ray.flags = 0;
  ray.time = 0.0f;
  return ray;
}

/// A query of the caster's scenes along the local double ray o + t d.
void StartQuery(FluidSurfaceRayCaster::Query& q, const FluidSurfaceRayCaster* caster,
  const double o[3], const double d[3], double tMin, double tMax)
{
  rtcInitIntersectContext(&q.Context);
  q.Caster = caster;
  std::copy_n(o, 3, q.O);
  std::copy_n(d, 3, q.D);
  q.TMin = tMin;
  q.End = tMax;
}

/// The Embree callbacks, friends of the caster.
/// Vector walks where the CPU has AVX2, unless switched off.
static std::atomic<bool> VectorWalks{
#ifdef RAYSUITE_X86
  __builtin_cpu_supports("avx2") != 0
#else
  false
#endif
};

struct CallbackAccess
{
  static void KernelBounds(const RTCBoundsFunctionArguments* args)
  {
    const auto* c = static_cast<const FluidSurfaceRayCaster*>(args->geometryUserPtr);
    const auto& k = c->Kernels[args->primID];
    Box(args->bounds_o, k.Center, k.Extent);
  }

  static void KernelIntersect(const RTCIntersectFunctionNArguments* args)
  {
    if (!args->valid[0])
    {
      return;
    }
    auto* q = reinterpret_cast<FluidSurfaceRayCaster::Query*>(args->context);
    double t0, t1;
    FluidSurfaceRayCaster::Interval interval;
    if (KernelCrossing(q, args->primID, t0, t1, interval))
    {
      Record(q, args, t0, t1, interval);
    }
  }

  // Where the query's ray crosses the ellipsoid of kernel i.
  static bool KernelCrossing(const FluidSurfaceRayCaster::Query* q, unsigned int i, double& t0,
    double& t1, FluidSurfaceRayCaster::Interval& interval)
  {
    const auto& k = q->Caster->Kernels[i];
    const double rel[3] = { q->O[0] - k.Center[0], q->O[1] - k.Center[1], q->O[2] - k.Center[2] };
    double a[3], b[3];
    Mul(k.G, rel, a);
    Mul(k.G, q->D, b);
    interval.W = k.W;
    return UnitSphereCrossing(a, b, t0, t1, interval);
  }

  // The largest key bound a walk still takes: the query's end, with slack
  // for the keys' float rounding.
  static double KeyLimit(
    const FluidSurfaceRayCaster::Query* q, const FluidSurfaceRayCaster::FrontList& front)
  {
    return q->End + 1e-6 * (std::abs(q->End) + std::abs(front.Shift) + 1e-30);
  }

  static bool Beyond(
    const FluidSurfaceRayCaster::FrontList& front, const ScreenTileBins::Entry* e, double limit)
  {
    return double(e->Key) - front.Shift > limit;
  }

  static bool Covers(const ScreenTileBins::Entry* e, std::int16_t x, std::int16_t y)
  {
    // (& rather than &&: one unpredictable branch instead of four)
    return (x >= e->X0) & (x <= e->X1) & (y >= e->Y0) & (y <= e->Y1);
  }

  // A gather over a tile's front-to-back list: the entries are ordered by
  // a lower bound of their entry distance, so the walk ends once that
  // bound passes the query's (culled) end, as the BVH traversal would.
  static void WalkFront(
    FluidSurfaceRayCaster::Query* q, const FluidSurfaceRayCaster::FrontList& front)
  {
#ifdef RAYSUITE_X86
    if (VectorWalks.load(std::memory_order_relaxed))
    {
      WalkFrontAvx2(q, front);
      return;
    }
#endif
    const std::int16_t x = std::int16_t(front.X), y = std::int16_t(front.Y);
    for (const ScreenTileBins::Entry* e = front.Begin; e != front.End; ++e)
    {
      if (Beyond(front, e, KeyLimit(q, front)))
      {
        break;
      }
      if (!Covers(e, x, y))
      {
        continue;
      }
      double t0, t1;
      FluidSurfaceRayCaster::Interval interval;
      if (KernelCrossing(q, e->Kernel, t0, t1, interval))
      {
        Record(q, e->Kernel, t0, t1, interval);
      }
    }
  }

#ifdef RAYSUITE_X86
  // WalkFront with the ellipsoid tests of four listed kernels at a time:
  // the entries whose rectangle holds the pixel are picked without a
  // branch, their records transposed into lanes, and the crossings
  // recorded in list order as the scalar walk does. The arithmetic is
  // KernelCrossing's, operation for operation in double and without fused
  // multiply-adds, so the candidates are the same to the bit.
  __attribute__((target("avx2"))) static void WalkFrontAvx2(
    FluidSurfaceRayCaster::Query* q, const FluidSurfaceRayCaster::FrontList& front)
  {
    const float* records = reinterpret_cast<const float*>(q->Caster->Kernels.data());
    constexpr int stride = int(sizeof(FluidSurfaceRayCaster::KernelRecord) / sizeof(float));
    static_assert(stride >= 16, "a record holds centre, W, G and extent: 16 floats");
    const std::int16_t x = std::int16_t(front.X), y = std::int16_t(front.Y);
    const __m256d o[3] = { _mm256_set1_pd(q->O[0]), _mm256_set1_pd(q->O[1]),
      _mm256_set1_pd(q->O[2]) };
    const __m256d d[3] = { _mm256_set1_pd(q->D[0]), _mm256_set1_pd(q->D[1]),
      _mm256_set1_pd(q->D[2]) };
    const __m256d zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0);
    const __m256d sign = _mm256_set1_pd(-0.0);
    const ScreenTileBins::Entry* e = front.Begin;
    double limit = KeyLimit(q, front); // (again after every record: the end only shrinks)
    bool last = false;
    while (!last && e != front.End)
    {
      // Up to four entries over the pixel, before the first whose key is
      // past the (culled) end; the end only shrinks, so it is checked again.
      const ScreenTileBins::Entry* pick[4];
      int n = 0;
      for (; e != front.End && n < 4; ++e)
      {
        if (Beyond(front, e, limit))
        {
          last = true;
          break;
        }
        pick[n] = e;
        n += Covers(e, x, y);
      }
      if (n == 0)
      {
        continue;
      }
      // Lanes: centre x y z and W, G 0-3, G 4-7, G 8 and the extent.
      __m128 rows[4][4];
      for (int j = 0; j < 4; ++j)
      {
        const float* r = records + std::size_t(pick[j < n ? j : 0]->Kernel) * std::size_t(stride);
        for (int g = 0; g < 4; ++g)
        {
          rows[g][j] = _mm_loadu_ps(r + 4 * g);
        }
      }
      for (int g = 0; g < 4; ++g)
      {
        _MM_TRANSPOSE4_PS(rows[g][0], rows[g][1], rows[g][2], rows[g][3]);
      }
      // (Macros, not lambdas: a lambda would not inherit the target.)
#define RAYSUITE_LANES(g, f) _mm256_cvtps_pd(rows[g][f])
      const __m256d center[3] = { RAYSUITE_LANES(0, 0), RAYSUITE_LANES(0, 1),
        RAYSUITE_LANES(0, 2) };
      const __m256d gm[9] = { RAYSUITE_LANES(1, 0), RAYSUITE_LANES(1, 1), RAYSUITE_LANES(1, 2),
        RAYSUITE_LANES(1, 3), RAYSUITE_LANES(2, 0), RAYSUITE_LANES(2, 1), RAYSUITE_LANES(2, 2),
        RAYSUITE_LANES(2, 3), RAYSUITE_LANES(3, 0) };
#undef RAYSUITE_LANES
      const __m256d rel[3] = { _mm256_sub_pd(o[0], center[0]), _mm256_sub_pd(o[1], center[1]),
        _mm256_sub_pd(o[2], center[2]) };
      __m256d a[3], b[3];
      for (int r = 0; r < 3; ++r)
      {
        a[r] = _mm256_add_pd(
          _mm256_add_pd(_mm256_mul_pd(gm[3 * r], rel[0]), _mm256_mul_pd(gm[3 * r + 1], rel[1])),
          _mm256_mul_pd(gm[3 * r + 2], rel[2]));
        b[r] = _mm256_add_pd(
          _mm256_add_pd(_mm256_mul_pd(gm[3 * r], d[0]), _mm256_mul_pd(gm[3 * r + 1], d[1])),
          _mm256_mul_pd(gm[3 * r + 2], d[2]));
      }
#define RAYSUITE_DOT(u, v)                                                                         \
  _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(u[0], v[0]), _mm256_mul_pd(u[1], v[1])),               \
    _mm256_mul_pd(u[2], v[2]))
      const __m256d bb = RAYSUITE_DOT(b, b), ab = RAYSUITE_DOT(a, b), aa = RAYSUITE_DOT(a, a);
#undef RAYSUITE_DOT
      const __m256d slack =
        _mm256_sub_pd(bb, _mm256_sub_pd(_mm256_mul_pd(aa, bb), _mm256_mul_pd(ab, ab)));
      const int ok = _mm256_movemask_pd(
        _mm256_and_pd(_mm256_cmp_pd(slack, zero, _CMP_GE_OQ), _mm256_cmp_pd(bb, zero, _CMP_GT_OQ)));
      if (!(ok & ((1 << n) - 1)))
      {
        continue;
      }
      const __m256d inverse = _mm256_div_pd(one, bb);
      const __m256d c = _mm256_mul_pd(_mm256_xor_pd(ab, sign), inverse);
      const __m256d half = _mm256_mul_pd(_mm256_sqrt_pd(slack), inverse);
      alignas(32) double t0[4], t1[4], cc[4], rr[4], ss[4];
      _mm256_store_pd(t0, _mm256_sub_pd(c, half));
      _mm256_store_pd(t1, _mm256_add_pd(c, half));
      _mm256_store_pd(cc, c);
      _mm256_store_pd(rr, _mm256_max_pd(_mm256_add_pd(aa, _mm256_mul_pd(ab, c)), zero));
      _mm256_store_pd(ss, bb);
      alignas(16) float w[4];
      _mm_store_ps(w, rows[0][3]);
      for (int j = 0; j < n; ++j)
      {
        if (j > 0 && Beyond(front, pick[j], limit))
        {
          last = true;
          break;
        }
        if (ok & (1 << j))
        {
          FluidSurfaceRayCaster::Interval interval;
          interval.C = float(cc[j]);
          interval.R = float(rr[j]);
          interval.S = float(ss[j]);
          interval.W = w[j];
          if (Record(q, pick[j]->Kernel, t0[j], t1[j], interval))
          {
            limit = KeyLimit(q, front);
          }
        }
      }
    }
  }
#endif

  static void SphereBounds(const RTCBoundsFunctionArguments* args)
  {
    const auto* c = static_cast<const FluidSurfaceRayCaster*>(args->geometryUserPtr);
    const double r = c->SphereRadius[args->primID];
    const double e[3] = { r, r, r };
    Box(args->bounds_o, &c->SphereCenter[3 * args->primID], e);
  }

  // Ray interval of inner sphere i (the sphere mapped to the unit sphere).
  static bool SphereRoots(const FluidSurfaceRayCaster::Query* q, unsigned int i, double& t0,
    double& t1, FluidSurfaceRayCaster::Interval& interval)
  {
    const FluidSurfaceRayCaster* c = q->Caster;
    const double r = c->SphereRadius[i];
    const double a[3] = { (q->O[0] - c->SphereCenter[3 * i]) / r,
      (q->O[1] - c->SphereCenter[3 * i + 1]) / r, (q->O[2] - c->SphereCenter[3 * i + 2]) / r };
    const double b[3] = { q->D[0] / r, q->D[1] / r, q->D[2] / r };
    return UnitSphereCrossing(a, b, t0, t1, interval);
  }

  // Occlusion by inner spheres: any overlap of the ray's range ends it.
  static void SphereOccluded(const RTCOccludedFunctionNArguments* args)
  {
    const auto* q = reinterpret_cast<FluidSurfaceRayCaster::Query*>(args->context);
    double t0, t1;
    FluidSurfaceRayCaster::Interval interval;
    if (args->valid[0] && SphereRoots(q, args->primID, t0, t1, interval) && t1 >= q->TMin &&
      t0 <= q->End)
    {
      RTCRayN_tfar(args->ray, args->N, 0) = -std::numeric_limits<float>::infinity();
    }
  }

  static void SphereIntersect(const RTCIntersectFunctionNArguments* args)
  {
    auto* q = reinterpret_cast<FluidSurfaceRayCaster::Query*>(args->context);
    double t0, t1;
    FluidSurfaceRayCaster::Interval interval;
    if (args->valid[0] && SphereRoots(q, args->primID, t0, t1, interval))
    {
      Record(q, args, t0, t1, interval);
    }
  }
};

void FluidSurfaceRayCaster::SetVectorWalks(bool on)
{
#ifdef RAYSUITE_X86
  VectorWalks = on && __builtin_cpu_supports("avx2");
#else
  (void)on;
#endif
}

bool FluidSurfaceRayCaster::GetVectorWalks()
{
  return VectorWalks;
}

FluidSurfaceRayCaster::FluidSurfaceRayCaster() = default;

FluidSurfaceRayCaster::~FluidSurfaceRayCaster()
{
  this->Release();
}

void FluidSurfaceRayCaster::Release()
{
  if (this->KernelScene)
  {
    rtcReleaseScene(this->KernelScene);
  }
  if (this->SphereScene)
  {
    rtcReleaseScene(this->SphereScene);
  }
  if (this->Device)
  {
    rtcReleaseDevice(this->Device);
  }
  this->KernelScene = this->SphereScene = nullptr;
  this->Device = nullptr;
}

void FluidSurfaceRayCaster::Build(const SurfaceKernels& k, const SurfaceSettings& settings)
{
  this->BuildFrom(k, settings, nullptr);
}

void FluidSurfaceRayCaster::Build(SurfaceKernels&& k, const SurfaceSettings& settings)
{
  this->BuildFrom(k, settings, &k);
}

namespace
{
// The kernels and spheres with finite parameters (indices into k), and the
// bounds [lo, hi] of those kernels' centres.
void SelectFinite(const SurfaceKernels& k, std::vector<std::size_t>& kernels,
  std::vector<std::size_t>& spheres, std::array<double, 3>& lo, std::array<double, 3>& hi)
{
  auto finite = [](const double* v, int n)
  { return std::all_of(v, v + n, [](double x) { return std::isfinite(x); }); };
  for (std::size_t i = 0; i < k.GetNumberOfKernels(); ++i)
  {
    if (finite(&k.Center[3 * i], 3) && finite(&k.G[9 * i], 9) && finite(&k.Extent[3 * i], 3) &&
      std::isfinite(k.Coefficient[i]) && k.Coefficient[i] > 0.0)
    {
      kernels.push_back(i);
      for (int a = 0; a < 3; ++a)
      {
        lo[a] = std::min(lo[a], k.Center[3 * i + a]);
        hi[a] = std::max(hi[a], k.Center[3 * i + a]);
      }
    }
  }
  for (std::size_t i = 0; i < k.GetNumberOfSpheres(); ++i)
  {
    if (finite(&k.SphereCenter[3 * i], 3) && std::isfinite(k.SphereRadius[i]) &&
      k.SphereRadius[i] > 0.0)
    {
      spheres.push_back(i);
    }
  }
}

// Kernels in Morton order of their centres: the ones a ray meets one
// after the other sit next to each other in memory.
void MortonOrder(const SurfaceKernels& k, std::vector<std::size_t>& kernels,
  const std::array<double, 3>& lo, const std::array<double, 3>& hi)
{
  auto morton = [&](const double* c)
  {
    std::uint64_t code = 0;
    std::uint64_t q[3];
    for (int a = 0; a < 3; ++a)
    {
      const double span = hi[a] - lo[a];
      const double f = span > 0.0 ? (c[a] - lo[a]) / span : 0.0;
      q[a] = std::uint64_t(std::clamp(f, 0.0, 1.0) * 2097151.0);
    }
    for (int bit = 20; bit >= 0; --bit)
    {
      for (int a = 0; a < 3; ++a)
      {
        code = (code << 1) | ((q[a] >> bit) & 1u);
      }
    }
    return code;
  };
  {
    std::vector<std::pair<std::uint64_t, std::size_t>> keyed(kernels.size());
    for (std::size_t n = 0; n < kernels.size(); ++n)
    {
      keyed[n] = { morton(&k.Center[3 * kernels[n]]), kernels[n] };
    }
    std::sort(keyed.begin(), keyed.end());
    for (std::size_t n = 0; n < kernels.size(); ++n)
    {
      kernels[n] = keyed[n].second;
    }
  }
}
} // namespace

void FluidSurfaceRayCaster::BuildFrom(
  const SurfaceKernels& k, const SurfaceSettings& settings, SurfaceKernels* release)
{
  this->Release();
  this->Settings = settings;
  this->AverageH = k.AverageH > 0.0 && std::isfinite(k.AverageH) ? k.AverageH : 1.0;

  // Keep finite kernels only, shifted to the centre of their bounds.
  std::array<double, 3> lo{ std::numeric_limits<double>::infinity(),
    std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity() };
  std::array<double, 3> hi{ -lo[0], -lo[1], -lo[2] };
  std::vector<std::size_t> kernels, spheres;
  SelectFinite(k, kernels, spheres, lo, hi);
  for (int a = 0; a < 3; ++a)
  {
    this->Origin[a] = kernels.empty() ? 0.0 : 0.5 * (lo[a] + hi[a]);
  }
  MortonOrder(k, kernels, lo, hi);
  this->CopyKernels(k, kernels, spheres);
  this->ComputeBounds();
  if (release)
  {
    *release = SurfaceKernels(); // copied: freed before the BVHs are built
  }
  this->BuildScenes(kernels.size(), spheres.size());
}

void FluidSurfaceRayCaster::CopyKernels(const SurfaceKernels& k,
  const std::vector<std::size_t>& kernels, const std::vector<std::size_t>& spheres)
{
  this->Kernels.resize(kernels.size());
  this->AttributeComponents = std::min(3, std::max(0, k.AttributeComponents));
  if (k.Attribute.size() < std::size_t(k.AttributeComponents) * k.GetNumberOfKernels())
  {
    this->AttributeComponents = 0;
  }
  const int nc = this->AttributeComponents;
  this->Attribute.assign(std::size_t(nc) * kernels.size(), 0.0);
  for (std::size_t n = 0; n < kernels.size(); ++n)
  {
    for (int c = 0; c < nc; ++c)
    {
      this->Attribute[nc * n + c] =
        k.Attribute[std::size_t(k.AttributeComponents) * kernels[n] + c];
    }
    const std::size_t i = kernels[n];
    KernelRecord& r = this->Kernels[n];
    for (int c = 0; c < 9; ++c)
    {
      r.G[c] = float(k.G[9 * i + c]);
    }
    for (int a = 0; a < 3; ++a)
    {
      r.Center[a] = float(k.Center[3 * i + a] - this->Origin[a]);
      // Grown by more than the float rounding of centre and G can move
      // the ellipsoid: the box still holds all of it.
      r.Extent[a] = Up(k.Extent[3 * i + a] * (1.0 + 1e-6));
    }
    r.W = float(k.Coefficient[i]);
  }
  this->SphereCenter.resize(3 * spheres.size());
  this->SphereRadius.resize(spheres.size());
  for (std::size_t n = 0; n < spheres.size(); ++n)
  {
    for (int a = 0; a < 3; ++a)
    {
      this->SphereCenter[3 * n + a] = k.SphereCenter[3 * spheres[n] + a] - this->Origin[a];
    }
    this->SphereRadius[n] = k.SphereRadius[spheres[n]];
  }
}

void FluidSurfaceRayCaster::ComputeBounds()
{
  this->Bounds = { std::numeric_limits<double>::infinity(),
    -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
    -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
    -std::numeric_limits<double>::infinity() };
  auto grow = [this](const auto* c, const auto* e)
  {
    for (int a = 0; a < 3; ++a)
    {
      this->Bounds[2 * a] = std::min(this->Bounds[2 * a], double(c[a]) - double(e[a]));
      this->Bounds[2 * a + 1] = std::max(this->Bounds[2 * a + 1], double(c[a]) + double(e[a]));
    }
  };
  for (const KernelRecord& r : this->Kernels)
  {
    grow(r.Center, r.Extent);
  }
  for (std::size_t n = 0; n < this->SphereRadius.size(); ++n)
  {
    const double r = this->SphereRadius[n];
    const double e[3] = { r, r, r };
    grow(&this->SphereCenter[3 * n], e);
  }
}

void FluidSurfaceRayCaster::BuildScenes(std::size_t kernelCount, std::size_t sphereCount)
{
  this->Device = rtcNewDevice(nullptr);
  if (!this->Device)
  {
    throw std::runtime_error("Embree: cannot create a device (error " +
      std::to_string(int(rtcGetDeviceError(nullptr))) + ")");
  }
  auto scene = [this](std::size_t count, RTCBoundsFunction bounds, RTCIntersectFunctionN intersect,
                 RTCOccludedFunctionN occluded)
  {
    RTCScene s = rtcNewScene(this->Device);
    rtcSetSceneBuildQuality(s, RTC_BUILD_QUALITY_HIGH);
    if (count > 0)
    {
      RTCGeometry geometry = rtcNewGeometry(this->Device, RTC_GEOMETRY_TYPE_USER);
      rtcSetGeometryUserPrimitiveCount(geometry, unsigned(count));
      rtcSetGeometryUserData(geometry, this);
      rtcSetGeometryBoundsFunction(geometry, bounds, this);
      rtcSetGeometryIntersectFunction(geometry, intersect);
      if (occluded)
      {
        rtcSetGeometryOccludedFunction(geometry, occluded);
      }
      rtcCommitGeometry(geometry);
      rtcAttachGeometry(s, geometry);
      rtcReleaseGeometry(geometry);
    }
    rtcCommitScene(s);
    return s;
  };
  this->KernelScene =
    scene(kernelCount, CallbackAccess::KernelBounds, CallbackAccess::KernelIntersect, nullptr);
  this->SphereScene = scene(sphereCount, CallbackAccess::SphereBounds,
    CallbackAccess::SphereIntersect, CallbackAccess::SphereOccluded);
}

bool FluidSurfaceRayCaster::MeetsBounds(
  const double o[3], const double d[3], double tMin, double tMax) const
{
  return SpatialPartition::Clip(this->Bounds, o, d, tMin, tMax);
}

double FluidSurfaceRayCaster::KernelSpace(unsigned int prim, const double x[3], double u[3]) const
{
  const float* p = this->Kernels[prim].Center;
  const double r[3] = { x[0] - p[0], x[1] - p[1], x[2] - p[2] };
  Mul(this->Kernels[prim].G, r, u);
  return std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
}

double FluidSurfaceRayCaster::FieldAt(
  const CandidateColumns& candidates, double t, RayCounters& counters) const
{
  return double(candidates.Field(float(t), counters.KernelEvaluations));
}

std::array<double, 3> FluidSurfaceRayCaster::Gradient(
  const double x[3], const std::vector<Interval>& candidates, double t) const
{
  std::array<double, 3> grad{ 0.0, 0.0, 0.0 };
  for (const Interval& c : candidates)
  {
    if (t < c.T0)
    {
      break; // sorted by entry: none of the rest has begun
    }
    if (t > c.T1)
    {
      continue;
    }
    const float* g = this->Kernels[c.Prim].G;
    double u[3];
    const double len = this->KernelSpace(c.Prim, x, u);
    if (len > 0.0 && len < 1.0)
    {
      const double w = this->Kernels[c.Prim].W * ReversedSmootherstepDerivative(len) / len;
      for (int a = 0; a < 3; ++a) // grad = w G^T u
      {
        grad[a] += w * (g[a] * u[0] + g[3 + a] * u[1] + g[6 + a] * u[2]);
      }
    }
  }
  return grad;
}

std::array<double, 3> FluidSurfaceRayCaster::InterpolateAttribute(
  const double x[3], const std::vector<Interval>& candidates, double t) const
{
  std::array<double, 3> sum{ 0.0, 0.0, 0.0 };
  double weights = 0.0;
  const int nc = this->AttributeComponents;
  for (const Interval& c : candidates)
  {
    if (t < c.T0)
    {
      break; // sorted by entry: none of the rest has begun
    }
    if (t > c.T1)
    {
      continue;
    }
    double u[3];
    const double w =
      this->Kernels[c.Prim].W * ReversedSmootherstep(this->KernelSpace(c.Prim, x, u));
    weights += w;
    for (int k = 0; k < nc; ++k)
    {
      sum[k] += w * this->Attribute[std::size_t(nc) * c.Prim + k];
    }
  }
  if (weights > 0.0)
  {
    for (int k = 0; k < nc; ++k)
    {
      sum[k] /= weights;
    }
  }
  return sum;
}

double FluidSurfaceRayCaster::FieldBruteForce(const double xWorld[3]) const
{
  const double x[3] = { xWorld[0] - this->Origin[0], xWorld[1] - this->Origin[1],
    xWorld[2] - this->Origin[2] };
  double phi = 0.0;
  for (unsigned int i = 0; i < this->Kernels.size(); ++i)
  {
    double u[3];
    phi += this->Kernels[i].W * ReversedSmootherstep(this->KernelSpace(i, x, u));
  }
  return phi;
}

bool FluidSurfaceRayCaster::Contains(const double xWorld[3]) const
{
  if (!this->KernelScene || !this->SphereScene)
  {
    return false;
  }
  // The kernels and spheres that hold x: those a ray of no length from x
  // meets (the BVHs find them), then the inside test of value(t) at x.
  const double o[3] = { xWorld[0] - this->Origin[0], xWorld[1] - this->Origin[1],
    xWorld[2] - this->Origin[2] };
  const double dir[3] = { 1.0, 0.0, 0.0 };
  const double reach = 1e-9 * this->AverageH;
  std::vector<Interval> found;
  auto gather = [&](RTCScene scene)
  {
    found.clear();
    Query q;
    StartQuery(q, this, o, dir, 0.0, reach);
    q.Out = &found;
    RTCRayHit rh;
    rh.ray = EmbreeRay(o, dir, 0.0, reach);
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene, &q.Context, &rh);
  };
  gather(this->SphereScene);
  for (const Interval& s : found)
  {
    if (s.T0 <= 0.0f && s.T1 >= 0.0f)
    {
      return true;
    }
  }
  gather(this->KernelScene);
  double phi = 0.0;
  for (const Interval& c : found)
  {
    double u[3];
    phi += this->Kernels[c.Prim].W * ReversedSmootherstep(this->KernelSpace(c.Prim, o, u));
  }
  return phi >= this->Settings.SurfaceThreshold;
}

SurfaceHit FluidSurfaceRayCaster::Trace(const double origin[3], const double dir[3], double tMin,
  double tMax, RayCounters& counters, bool startsOutside) const
{
  ++counters.PrimaryRays;
  return this->TraceImpl(origin, dir, tMin, tMax, counters, startsOutside, false);
}

SurfaceHit FluidSurfaceRayCaster::Trace(const double origin[3], const double dir[3], double tMin,
  double tMax, RayCounters& counters, bool startsOutside, const FrontList& front) const
{
  ++counters.PrimaryRays;
  return this->TraceImpl(origin, dir, tMin, tMax, counters, startsOutside, false, &front);
}

SurfaceHit FluidSurfaceRayCaster::TraceFromDomainFace(const double origin[3], const double dir[3],
  double tMin, double tMax, RayCounters& counters, const FrontList* front, bool exitsVisible) const
{
  ++counters.PrimaryRays;
  return this->TraceImpl(origin, dir, tMin, tMax, counters, true, false, front,
    exitsVisible ? FaceStart::EntriesAndExits : FaceStart::EntriesOnly);
}

SurfaceHit FluidSurfaceRayCaster::Continue(const double origin[3], const double dir[3], double tMin,
  double tMax, RayCounters& counters, bool startsOutside) const
{
  ++counters.ContinuationRays;
  return this->TraceImpl(origin, dir, tMin, tMax, counters, startsOutside, false);
}

bool FluidSurfaceRayCaster::Occluded(const double originWorld[3], const double dir[3], double tMin,
  double tMax, RayCounters& counters) const
{
  const double o[3] = { originWorld[0] - this->Origin[0], originWorld[1] - this->Origin[1],
    originWorld[2] - this->Origin[2] };
  if (!this->MeetsBounds(o, dir, tMin, tMax))
  {
    return false;
  }
  Query q;
  StartQuery(q, this, o, dir, tMin, tMax);
  RTCRay ray = EmbreeRay(o, dir, tMin, tMax);
  rtcOccluded1(this->SphereScene, &q.Context, &ray);
  if (ray.tfar < 0.0f)
  {
    return true;
  }
  return this->TraceImpl(originWorld, dir, tMin, tMax, counters, true, true).Hit;
}

/// One ray's search for the first crossing of the level set
/// (FluidSurfaceRayCaster::TraceImpl): the candidate kernels and inner
/// spheres along the part of the ray being searched, and the hit.
class FluidSurfaceRayCaster::RaySearch
{
public:
  RaySearch(const FluidSurfaceRayCaster& caster, const double o[3], const double dir[3],
    RayCounters& counters, bool secondary, const FrontList* front)
    : C(caster)
    , O(o)
    , Dir(dir)
    , Counters(counters)
    , Secondary(secondary)
    , Front(front)
    , Step(caster.Settings.SamplingStep * caster.AverageH)
    , Threshold(caster.Settings.SurfaceThreshold)
  {
    Candidates.clear();
    Inner.clear();
    Merged.clear();
  }

  /// The culled first pass of a primary ray: true when it decides the ray
  /// (Hit set, or nothing along it); else the full traversal goes on from
  /// resume, first the culled pass's start, mayStartInside narrowed.
  bool CulledPass(
    double tMin, double tMax, bool fromFace, double& first, double& resume, bool& mayStartInside);
  /// The full traversal from resume to tMax (listing 3.2), segment by segment.
  void FullTraversal(double tMin, double tMax, double first, double resume, bool startsOutside,
    bool mayStartInside, FaceStart face);

  SurfaceHit Hit;

private:
  /// Intervals of the kernels (or spheres) of scene along [from, to].
  void Gather(RTCScene scene, bool cull, std::vector<Interval>& out, double from, double to);
  bool InsideInner(double t) const
  {
    for (const Interval& s : Inner)
    {
      if (t >= s.T0 && t <= s.T1)
      {
        return true;
      }
    }
    return false;
  }
  /// phi - threshold, +infinity inside an inner sphere (inside by construction).
  double Value(double t)
  {
    ++Counters.Samples;
    if (!Inner.empty() && InsideInner(t))
    {
      return std::numeric_limits<double>::infinity();
    }
    return C.FieldAt(Columns, t, Counters) - Threshold;
  }
  double Refine(double a, double fa, double b, double fb);
  void Finish(double t);
  bool March(double tStart, double tEnd, bool sorted);
  /// The next kernel entry behind a gap at to (infinity: none).
  double NextEntry(double to, double tMax);
  /// Inner intervals sorted and merged; the candidates sorted, into Columns.
  void SortSegment();

  const FluidSurfaceRayCaster& C;
  const double* O;
  const double* Dir;
  RayCounters& Counters;
  const bool Secondary;
  const FrontList* Front;
  const double Step, Threshold;
  // Per-thread buffers: no heap traffic per ray once they have grown.
  struct Buffers
  {
    std::vector<Interval> Candidates, Inner, Merged;
    CandidateColumns Columns; // the candidates again, for sampling phi
  };
  static Buffers& ThreadBuffers()
  {
    thread_local Buffers buffers;
    return buffers;
  }
  Buffers& Held = ThreadBuffers();
  std::vector<Interval>& Candidates = Held.Candidates;
  std::vector<Interval>& Inner = Held.Inner;
  std::vector<Interval>& Merged = Held.Merged;
  CandidateColumns& Columns = Held.Columns;
};

void FluidSurfaceRayCaster::RaySearch::Gather(
  RTCScene scene, bool cull, std::vector<Interval>& out, double from, double to)
{
  Query q;
  StartQuery(q, &C, O, Dir, from, to);
  q.Cull = cull;
  q.Offset = C.Settings.CullingOffset * C.AverageH;
  q.Out = &out;
  if (Front && scene == C.KernelScene)
  {
    // A camera ray: its kernels, culled or not, from its tile's list.
    CallbackAccess::WalkFront(&q, *Front);
  }
  else
  {
    RTCRayHit rh;
    rh.ray = EmbreeRay(O, Dir, from, to);
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene, &q.Context, &rh);
  }
  if (cull)
  {
    // Kept before the culled end grew short: entered behind it, so
    // neither the first pass nor a gap's next entry needs them.
    const float end = UpFast(q.End);
    out.erase(
      std::remove_if(out.begin(), out.end(), [end](const Interval& c) { return c.T0 > end; }),
      out.end());
  }
  Counters.KernelCandidates += cull || scene == C.KernelScene ? out.size() : 0;
}

double FluidSurfaceRayCaster::RaySearch::Refine(double a, double fa, double b, double fb)
{
  // Value-weighted bisection (regula falsi, Illinois variant) between a and b.
  for (int i = 0; !Secondary && i < C.Settings.BisectionSteps; ++i)
  {
    const double m =
      std::isfinite(fa) && std::isfinite(fb) ? a + (b - a) * fa / (fa - fb) : 0.5 * (a + b);
    const double fm = Value(m);
    ++Counters.BisectionSteps;
    if ((fm >= 0.0) == (fa >= 0.0))
    {
      a = m;
      fa = fm;
      fb *= 0.5;
    }
    else
    {
      b = m;
      fb = fm;
      fa *= 0.5;
    }
  }
  return std::isfinite(fa) && std::isfinite(fb) && fa != fb ? a + (b - a) * fa / (fa - fb)
                                                            : 0.5 * (a + b);
}

void FluidSurfaceRayCaster::RaySearch::Finish(double t)
{
  Hit.Hit = true;
  Hit.T = t;
  if (Secondary)
  {
    return; // occlusion needs neither normal nor attribute
  }
  const double x[3] = { O[0] + t * Dir[0], O[1] + t * Dir[1], O[2] + t * Dir[2] };
  const auto g = C.Gradient(x, Candidates, t);
  const double len = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
  if (len > 0.0)
  {
    Hit.Normal = { -g[0] / len, -g[1] / len, -g[2] / len };
  }
  if (C.AttributeComponents > 0) // only when colour mapping asks for it
  {
    Hit.Attribute = C.InterpolateAttribute(x, Candidates, t);
    ++Counters.AttributeInterpolations;
  }
}

bool FluidSurfaceRayCaster::RaySearch::March(double tStart, double tEnd, bool sorted)
{
  // Uniform samples from tStart to tEnd, jumping over gaps between kernels
  // (sorted candidates); true on a crossing.
  const std::vector<Interval>& candidates = Candidates;
  double t = tStart, f = Value(t);
  const bool startInside = f >= 0.0;
  std::size_t next = 0;
  while (t < tEnd)
  {
    double tn = std::min(t + Step, tEnd);
    if (sorted)
    {
      // No kernel covers tn and no inner interval: jump to the next entry.
      while (next < candidates.size() && candidates[next].T1 < tn)
      {
        ++next;
      }
      bool covered = false;
      for (std::size_t c = next; c < candidates.size() && candidates[c].T0 <= tn && !covered; ++c)
      {
        covered = candidates[c].T1 >= tn;
      }
      if (!covered && !startInside && !InsideInner(tn))
      {
        std::size_t c = next;
        while (c < candidates.size() && candidates[c].T0 <= tn)
        {
          ++c;
        }
        if (c == candidates.size())
        {
          return false;
        }
        t = candidates[c].T0;
        f = Value(t);
        continue;
      }
    }
    const double fn = Value(tn);
    if ((fn >= 0.0) != startInside)
    {
      Finish(Refine(t, f, tn, fn));
      return true;
    }
    t = tn;
    f = fn;
  }
  return false;
}

bool FluidSurfaceRayCaster::RaySearch::CulledPass(
  double tMin, double tMax, bool fromFace, double& first, double& resume, bool& mayStartInside)
{
  Gather(C.KernelScene, true, Candidates, tMin, tMax);
  if (Candidates.empty())
  {
    return true;
  }
  // Sorted like the full pass, so both sample at the same places.
  SortByEntry(Candidates.begin(), Candidates.end());
  // A ray that enters a domain inside a kernel's support or an inner
  // sphere may start inside the fluid, where the culled pass (no inner
  // spheres) cannot tell: it takes the full traversal from the face. One
  // that enters in empty space is culled as a ray from the near plane is.
  mayStartInside = fromFace && double(Candidates.front().T0) < tMin;
  if (fromFace && !mayStartInside)
  {
    Gather(C.SphereScene, true, Inner, tMin, tMax);
    mayStartInside =
      std::any_of(Inner.begin(), Inner.end(), [tMin](const Interval& c) { return c.T0 < tMin; });
    Inner.clear();
  }
  if (mayStartInside)
  {
    return false;
  }
  Columns.Assign(Candidates);
  first = std::max(double(Candidates.front().T0), tMin);
  const double culledEnd = std::min(tMax, first + C.Settings.CullingOffset * C.AverageH);
  if (March(first, culledEnd, true))
  {
    Counters.FirstPassHits += !Secondary; // primary rays only
    return true;
  }
  Counters.FullTraversals += !Secondary;
  // Up to culledEnd the culled candidates were every kernel there (all
  // that begin before the culled end), and phi did not cross: the full
  // traversal goes on from there instead of sampling it again.
  resume = culledEnd;
  return false;
}

double FluidSurfaceRayCaster::RaySearch::NextEntry(double to, double tMax)
{
  // A gap: on to the next kernel entry, found by a culled query.
  Gather(C.KernelScene, true, Candidates, to, tMax);
  Gather(C.SphereScene, true, Inner, to, tMax);
  double next = std::numeric_limits<double>::infinity();
  for (const auto* list : { &Candidates, &Inner })
  {
    for (const Interval& c : *list)
    {
      next = std::min(next, std::max(double(c.T0), to));
    }
  }
  return next;
}

void FluidSurfaceRayCaster::RaySearch::SortSegment()
{
  SortByEntry(Candidates.begin(), Candidates.end());
  Columns.Assign(Candidates);
  SortByEntry(Inner.begin(), Inner.end());
  for (const Interval& c : Inner)
  {
    if (!Merged.empty() && c.T0 <= Merged.back().T1)
    {
      Merged.back().T1 = std::max(Merged.back().T1, c.T1);
    }
    else
    {
      Merged.push_back(c);
    }
  }
  Inner.swap(Merged);
}

void FluidSurfaceRayCaster::RaySearch::FullTraversal(double tMin, double tMax, double first,
  double resume, bool startsOutside, bool mayStartInside, FaceStart face)
{
  // Kernels and merged inner intervals, one segment of the ray after the
  // other: a segment gathers only what overlaps it, so a crossing a few h
  // behind the first entry no longer costs every kernel along the whole
  // ray. The state at a segment's end (inside or outside) carries over to
  // the next. 0: the whole ray at once.
  const double length = C.Settings.TraversalSegment > 0.0 ? C.Settings.TraversalSegment * C.AverageH
                                                          : std::numeric_limits<double>::infinity();
  for (double from = resume; from < tMax;)
  {
    const double to = std::min(tMax, from + length);
    Candidates.clear();
    Inner.clear();
    Merged.clear();
    Gather(C.KernelScene, false, Candidates, from, to);
    Gather(C.SphereScene, false, Inner, from, to);
    if (Candidates.empty() && Inner.empty())
    {
      if (!startsOutside && from == tMin)
      {
        return; // nothing at all along a ray from inside: no exit to find
      }
      from = NextEntry(to, tMax);
      if (!std::isfinite(from))
      {
        return;
      }
      continue;
    }
    SortSegment();
    if (mayStartInside && face == FaceStart::EntriesOnly && from == tMin && Value(tMin) >= 0.0)
    {
      return; // inside at the face: the entry is a nearer domain's
    }
    double last = from;
    for (const auto* list : { &Candidates, &Inner })
    {
      for (const Interval& c : *list)
      {
        last = std::max(last, double(c.T1));
      }
    }
    if (startsOutside && from == first && !Candidates.empty())
    {
      from = std::max(from,
        std::min(double(Candidates.front().T0), Inner.empty() ? tMax : double(Inner.front().T0)));
    }
    const double end = std::isfinite(length) ? to : std::min(tMax, last + Step);
    if (March(from, end, true) || !std::isfinite(length))
    {
      return;
    }
    from = to;
  }
}

SurfaceHit FluidSurfaceRayCaster::TraceImpl(const double originWorld[3], const double dir[3],
  double tMin, double tMax, RayCounters& counters, bool startsOutside, bool secondary,
  const FrontList* front, FaceStart face) const
{
  const bool fromFace = face != FaceStart::None;
  const double o[3] = { originWorld[0] - this->Origin[0], originWorld[1] - this->Origin[1],
    originWorld[2] - this->Origin[2] };
  if (!this->MeetsBounds(o, dir, tMin, tMax))
  {
    return SurfaceHit();
  }
  RaySearch search(*this, o, dir, counters, secondary, front);
  double first = tMin, resume = tMin;
  bool mayStartInside = fromFace; // narrowed by the culled pass below
  // Offset culling for primary rays only: a secondary ray starts at the
  // surface, inside the supports of the kernels around it, where the first
  // entry says nothing about the crossing; the culled pass then fails
  // nearly always and is paid twice (AO + shadows 1.16x faster without it).
  if (this->Settings.OffsetCulling && startsOutside && !secondary &&
    search.CulledPass(tMin, tMax, fromFace, first, resume, mayStartInside))
  {
    return search.Hit;
  }
  search.FullTraversal(tMin, tMax, first, resume, startsOutside, mayStartInside, face);
  return search.Hit;
}

} // namespace raysuite::fluid
