// SPDX-License-Identifier: BSD-3-Clause
#include "LdiFragmentCoding.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <limits>
#include <mutex>
#include <numeric>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>

namespace raysuite::ldi::coding
{
namespace
{
constexpr std::uint64_t None = std::numeric_limits<std::uint64_t>::max();

/// Finds, for a fragment, the fragment of a neighbouring pixel on the same
/// surface: the one with the same branch id and the same rank (how many
/// fragments of that branch lie in front of it in its pixel), together its
/// key. Pixels are visited in pixel order, row by row (StartRow, then Enter
/// or Skip for each pixel of the row); a pixel can be searched once
/// entered. Offsets and keys are kept for the last three rows only, all a
/// prediction looks at.
class SurfaceMatcher
{
public:
  /// The fragments of one pixel and their keys (branch id << 32 | rank).
  struct Pixel
  {
    std::uint64_t Begin = 0;
    std::uint32_t Count = 0;
    std::uint64_t* Keys = nullptr;
    /// More than SmallPixel fragments: their positions in the pixel, by key.
    std::uint32_t* Sorted = nullptr;
  };

  /// mostInRow: the most fragments in one row; first: the first fragment
  /// of the first row.
  SurfaceMatcher(const FragmentGrid& grid, std::uint64_t mostInRow, std::uint64_t first)
    : Ids(grid.BranchIds.data())
    , Next(first)
  {
    for (RowState& row : this->Rows)
    {
      row.Offsets.resize(grid.Width + 1);
      row.Keys.resize(mostInRow);
      row.Sorted.resize(mostInRow);
    }
  }

  /// Row y of those visited (0: the first, which has no row before it).
  void StartRow(std::uint64_t y)
  {
    RowState& row = this->Rows[y % 3];
    this->Current = &row;
    this->Before[0] = y > 0 ? &this->Rows[(y - 1) % 3] : nullptr;
    this->Before[1] = y > 1 ? &this->Rows[(y - 2) % 3] : nullptr;
    row.First = this->Next;
    row.Offsets[0] = this->Next;
  }

  /// Pixels [x, end) of the row, without fragments.
  void Skip(std::uint64_t x, std::uint64_t end)
  {
    std::fill(this->Current->Offsets.begin() + std::ptrdiff_t(x + 1),
      this->Current->Offsets.begin() + std::ptrdiff_t(end + 1), this->Next);
  }

  /// Pixel x of the row, with n > 0 fragments. Key or CopyKeys must follow
  /// before the pixel is searched.
  Pixel Enter(std::uint64_t x, std::uint32_t n)
  {
    const std::uint64_t begin = this->Next;
    this->Next += n;
    this->Current->Offsets[x + 1] = this->Next;
    return Make(*this->Current, begin, n);
  }

  /// Whether two pixels hold the same branch ids, one for one (then they
  /// have the same keys, and fragment k of one matches fragment k of the
  /// other).
  bool SameIds(const Pixel& a, const Pixel& b) const
  {
    if (a.Count != b.Count)
    {
      return false;
    }
    // A loop, not std::equal: pixels hold few fragments, memcmp's call
    // costs more than it saves.
    const std::uint32_t* ia = this->Ids + a.Begin;
    const std::uint32_t* ib = this->Ids + b.Begin;
    for (std::uint32_t k = 0; k < a.Count; ++k)
    {
      if (ia[k] != ib[k])
      {
        return false;
      }
    }
    return true;
  }

  static void CopyKeys(const Pixel& from, const Pixel& to)
  {
    std::copy_n(from.Keys, to.Count, to.Keys);
    if (to.Count > SmallPixel)
    {
      std::copy_n(from.Sorted, to.Count, to.Sorted);
    }
  }

  /// Keys the fragments of a pixel just entered.
  void Key(const Pixel& pixel) const
  {
    const std::uint32_t n = pixel.Count;
    const std::uint32_t* ids = this->Ids + pixel.Begin;
    std::uint64_t* keys = pixel.Keys;
    if (n <= SmallPixel)
    {
      // One more than the rank of the nearest fragment in front of the
      // same branch (surfaces mostly alternate: found within a step or two).
      for (std::uint32_t k = 0; k < n; ++k)
      {
        std::uint32_t rank = 0;
        for (std::uint32_t j = k; j-- > 0;)
        {
          if (ids[j] == ids[k])
          {
            rank = std::uint32_t(keys[j]) + 1;
            break;
          }
        }
        keys[k] = MakeKey(ids[k], rank);
      }
      return;
    }
    std::uint32_t* sorted = pixel.Sorted;
    std::iota(sorted, sorted + n, std::uint32_t(0));
    std::sort(sorted, sorted + n,
      [ids](std::uint32_t a, std::uint32_t b)
      { return ids[a] != ids[b] ? ids[a] < ids[b] : a < b; });
    for (std::uint32_t j = 0, rank = 0; j < n; ++j)
    {
      rank = j > 0 && ids[sorted[j]] == ids[sorted[j - 1]] ? rank + 1 : 0;
      keys[sorted[j]] = MakeKey(ids[sorted[j]], rank);
    }
  }

  /// Pixel x of the row `rowsBack` rows before this one (0: this row),
  /// entered before; an empty pixel outside the image.
  Pixel Look(std::int64_t x, int rowsBack)
  {
    RowState* row = rowsBack == 0 ? this->Current : this->Before[rowsBack - 1];
    if (!row || x < 0)
    {
      return Pixel{};
    }
    const std::uint64_t begin = row->Offsets[std::size_t(x)];
    return Make(*row, begin, std::uint32_t(row->Offsets[std::size_t(x) + 1] - begin));
  }

  /// The fragment of pixel with key, or None; fragment k first, where it
  /// mostly is.
  static std::uint64_t Match(const Pixel& pixel, std::uint32_t k, std::uint64_t key)
  {
    const std::uint64_t* keys = pixel.Keys;
    const std::uint32_t n = pixel.Count;
    if (k < n && keys[k] == key)
    {
      return pixel.Begin + k;
    }
    if (n <= SmallPixel)
    {
      for (std::uint32_t j = 0; j < n; ++j)
      {
        if (keys[j] == key)
        {
          return pixel.Begin + j;
        }
      }
      return None;
    }
    const std::uint32_t* sorted = pixel.Sorted;
    const std::uint32_t* first = std::lower_bound(sorted, sorted + n, key,
      [keys](std::uint32_t local, std::uint64_t value) { return keys[local] < value; });
    return first != sorted + n && keys[*first] == key ? pixel.Begin + *first : None;
  }

  /// Fragment `layer` (0 = front) of pixel, or None.
  static std::uint64_t SameLayer(const Pixel& pixel, std::uint32_t layer)
  {
    return layer < pixel.Count ? pixel.Begin + layer : None;
  }

private:
  /// Pixels with more fragments than this are searched by binary search
  /// over their fragments sorted by key, smaller ones linearly.
  static constexpr std::uint32_t SmallPixel = 16;

  /// One of the last three rows.
  struct RowState
  {
    std::uint64_t First = 0;            ///< its first fragment
    std::vector<std::uint64_t> Offsets; ///< per pixel, then the end
    std::vector<std::uint64_t> Keys;    ///< per fragment of the row
    std::vector<std::uint32_t> Sorted;  ///< per fragment of large pixels
  };

  static std::uint64_t MakeKey(std::uint32_t id, std::uint32_t rank)
  {
    return (std::uint64_t(id) << 32) | rank;
  }

  static Pixel Make(RowState& row, std::uint64_t begin, std::uint32_t n)
  {
    const std::size_t at = std::size_t(begin - row.First);
    return Pixel{ begin, n, row.Keys.data() + at, row.Sorted.data() + at };
  }

  const std::uint32_t* Ids;
  RowState Rows[3];
  RowState* Current = nullptr;
  RowState* Before[2] = { nullptr, nullptr }; ///< the row before, and the one before that
  std::uint64_t Next;                         ///< first fragment of the next pixel
};

/// What one pass over the counts tells: the fragment count, the most in
/// one row, and per band of rows its first fragment and where each layer's
/// fragments of the band start in layer-major order.
struct GridSurvey
{
  struct Band
  {
    std::uint64_t FirstRow = 0, Rows = 0, FirstFragment = 0;
    /// Per layer k below the band's largest count: position of the band's
    /// first fragment k (layer k holds one fragment of every pixel with
    /// more than k, band after band).
    std::vector<std::uint64_t> LayerStart;
  };

  explicit GridSurvey(const FragmentGrid& grid)
  {
    if (grid.Counts.size() != grid.Width * grid.Height)
    {
      this->Fragments = std::numeric_limits<std::uint64_t>::max(); // refused by CheckGrid
      return;
    }
    const std::uint64_t most = grid.BranchIds.size();
    std::vector<std::uint64_t> pixelsBeyond; // per layer k: pixels with more than k fragments
    for (std::uint64_t y0 = 0; y0 < grid.Height; y0 += BandRows)
    {
      Band band;
      band.FirstRow = y0;
      band.Rows = std::min(BandRows, grid.Height - y0);
      band.FirstFragment = this->Fragments;
      // Pixels per count, turned into pixels beyond each layer.
      std::vector<std::uint64_t>& beyond = band.LayerStart;
      beyond.assign(1, 0);
      const std::uint32_t* counts = grid.Counts.data() + y0 * grid.Width;
      for (std::uint64_t y = 0; y < band.Rows; ++y, counts += grid.Width)
      {
        std::uint64_t row = 0;
        for (std::uint64_t x = 0; x < grid.Width; ++x)
        {
          const std::uint32_t c = counts[x];
          if (c == 0)
          {
            continue;
          }
          if (c > most)
          {
            this->Fragments = std::numeric_limits<std::uint64_t>::max(); // refused by CheckGrid
            return;
          }
          if (c >= beyond.size())
          {
            beyond.resize(std::size_t(c) + 1, 0);
          }
          ++beyond[c];
          row += c;
        }
        this->Fragments += row;
        this->MostInRow = std::max(this->MostInRow, row);
      }
      // beyond[k] = pixels with more than k fragments, for k below the
      // band's largest count.
      std::uint64_t deeper = 0;
      for (std::size_t c = beyond.size() - 1; c > 0; --c)
      {
        deeper += beyond[c];
        beyond[c] = deeper;
      }
      beyond.erase(beyond.begin());
      if (beyond.size() > pixelsBeyond.size())
      {
        pixelsBeyond.resize(beyond.size(), 0);
      }
      for (std::size_t k = 0; k < beyond.size(); ++k)
      {
        pixelsBeyond[k] += beyond[k];
      }
      this->Bands.push_back(std::move(band));
    }
    // Layer k starts after all fragments of the layers before it; within
    // it, band after band.
    std::vector<std::uint64_t> next(pixelsBeyond.size());
    for (std::size_t k = 0, start = 0; k < next.size(); start += pixelsBeyond[k], ++k)
    {
      next[k] = start;
    }
    for (Band& band : this->Bands)
    {
      for (std::size_t k = 0; k < band.LayerStart.size(); ++k)
      {
        const std::uint64_t inBand = band.LayerStart[k];
        band.LayerStart[k] = next[k];
        next[k] += inBand;
      }
    }
  }

  std::uint64_t Fragments = 0;
  std::uint64_t MostInRow = 0;
  std::vector<Band> Bands;
};

/// LOCO-I's median edge detector: a, b the neighbours along x and y, c the
/// diagonal one.
std::int64_t MedianEdge(std::int64_t a, std::int64_t b, std::int64_t c)
{
  const std::int64_t lo = std::min(a, b), hi = std::max(a, b);
  return c >= hi ? lo : c <= lo ? hi : a + b - c;
}

void CheckGrid(
  const FragmentGrid& grid, const GridSurvey& survey, std::size_t depth, std::size_t normals)
{
  const std::uint64_t n = grid.BranchIds.size();
  if (grid.Counts.size() != grid.Width * grid.Height || survey.Fragments != n || depth != n ||
    normals != n)
  {
    throw std::invalid_argument("fragment coding: " + std::to_string(grid.Counts.size()) +
      " counts for " + std::to_string(grid.Width) + " x " + std::to_string(grid.Height) +
      " pixels summing to " + std::to_string(survey.Fragments) + ", " + std::to_string(n) +
      " branch ids, " + std::to_string(depth) + " depths, " + std::to_string(normals) + " normals");
  }
}

/// Predicts the depth and normal code of every fragment of a band from
/// fragments of the band before it (Documentation/LdiBundleFormat.md,
/// "Fragment coding") and turns codes into residuals (encoding) or
/// residuals into codes (decoding). Codes are in pixel order, residuals in
/// `order`. A prediction only reads codes of earlier fragments of the band,
/// which decoding has restored by then.
template <typename T, bool Decode>
void CodeBand(const FragmentGrid& grid, const GridSurvey& survey, std::size_t bandIndex,
  ResidualOrder order, const T* depthIn, T* depthOut, const std::uint16_t* normalsIn,
  std::uint16_t* normalsOut)
{
  const GridSurvey::Band& band = survey.Bands[bandIndex];
  const T* depth = Decode ? depthOut : depthIn;
  const std::uint16_t* normals = Decode ? normalsOut : normalsIn;
  auto d = [depth](std::uint64_t f) { return std::int64_t(depth[f]); };
  auto nx = [normals](std::uint64_t f) { return std::int64_t(normals[f] & 0xff); };
  auto ny = [normals](std::uint64_t f) { return std::int64_t(normals[f] >> 8); };
  const bool depthInLayers = order.Depth == FragmentOrder::Layer;
  const bool normalsInLayers = order.Normals == FragmentOrder::Layer;
  std::vector<std::uint64_t> layerNext = band.LayerStart;
  // Fragment f, at layer position at, with its predictions.
  auto code = [&](std::uint64_t f, std::uint64_t at, std::int64_t depthPrediction,
                std::int64_t xPrediction, std::int64_t yPrediction)
  {
    // Modulo 2^bits: conversions to unsigned types wrap.
    const T depthGuess = T(depthPrediction);
    const std::uint8_t xGuess = std::uint8_t(xPrediction), yGuess = std::uint8_t(yPrediction);
    const std::uint64_t depthAt = depthInLayers ? at : f, normalAt = normalsInLayers ? at : f;
    if (Decode)
    {
      const std::uint16_t residual = normalsIn[normalAt];
      const std::uint8_t cx = std::uint8_t(xGuess + UnZigZag(std::uint8_t(residual & 0xff)));
      const std::uint8_t cy = std::uint8_t(yGuess + UnZigZag(std::uint8_t(residual >> 8)));
      depthOut[f] = T(depthGuess + UnZigZag(depthIn[depthAt]));
      normalsOut[f] = std::uint16_t(cx | (cy << 8));
    }
    else
    {
      const std::uint8_t rx = ZigZag(std::uint8_t(std::uint8_t(normalsIn[f] & 0xff) - xGuess));
      const std::uint8_t ry = ZigZag(std::uint8_t(std::uint8_t(normalsIn[f] >> 8) - yGuess));
      depthOut[depthAt] = ZigZag(T(depthIn[f] - depthGuess));
      normalsOut[normalAt] = std::uint16_t(rx | (ry << 8));
    }
  };

  using Pixel = SurfaceMatcher::Pixel;
  SurfaceMatcher matcher(grid, survey.MostInRow, band.FirstFragment);
  const std::int64_t width = std::int64_t(grid.Width);
  const std::uint32_t* counts = grid.Counts.data() + band.FirstRow * grid.Width;
  for (std::uint64_t y = 0; y < band.Rows; ++y, counts += width)
  {
    matcher.StartRow(y);
    for (std::int64_t x = 0; x < width; ++x)
    {
      if (counts[x] == 0)
      {
        const std::int64_t empty = x;
        while (
          x + 4 < width && (counts[x + 1] | counts[x + 2] | counts[x + 3] | counts[x + 4]) == 0)
        {
          x += 4;
        }
        while (x + 1 < width && counts[x + 1] == 0)
        {
          ++x;
        }
        matcher.Skip(std::uint64_t(empty), std::uint64_t(x + 1));
        continue;
      }
      const std::uint32_t count = counts[x];
      const Pixel pixel = matcher.Enter(std::uint64_t(x), count);
      const Pixel left = matcher.Look(x - 1, 0);
      const Pixel below = matcher.Look(x, 1);
      const Pixel diagonal = matcher.Look(x - 1, 1);
      const bool likeLeft = matcher.SameIds(left, pixel);
      const bool likeBelow = matcher.SameIds(below, pixel);
      if (likeLeft || likeBelow)
      {
        SurfaceMatcher::CopyKeys(likeLeft ? left : below, pixel);
      }
      else
      {
        matcher.Key(pixel);
      }
      if (likeLeft && likeBelow && matcher.SameIds(diagonal, pixel))
      {
        // The common case, inside a surface: every fragment's neighbours
        // are at its own layer.
        for (std::uint32_t k = 0; k < count; ++k)
        {
          const std::uint64_t a = left.Begin + k, b = below.Begin + k, c = diagonal.Begin + k;
          code(pixel.Begin + k, layerNext[k]++, d(a) + d(b) - d(c), MedianEdge(nx(a), nx(b), nx(c)),
            MedianEdge(ny(a), ny(b), ny(c)));
        }
        continue;
      }
      Pixel leftLeft, belowBelow;
      bool lookedFurther = false; // at leftLeft and belowBelow
      for (std::uint32_t k = 0; k < count; ++k)
      {
        const std::uint64_t f = pixel.Begin + k;
        const std::uint64_t at = layerNext[k]++;
        const std::uint64_t key = pixel.Keys[k];
        const std::uint64_t a = SurfaceMatcher::Match(left, k, key);
        const std::uint64_t b = SurfaceMatcher::Match(below, k, key);
        const std::uint64_t c =
          a != None && b != None ? SurfaceMatcher::Match(diagonal, k, key) : None;
        if (c != None)
        {
          // The surface as a plane through its three neighbours; normals
          // by the median edge detector (a plane overshoots at edges).
          code(f, at, d(a) + d(b) - d(c), MedianEdge(nx(a), nx(b), nx(c)),
            MedianEdge(ny(a), ny(b), ny(c)));
          continue;
        }
        // The nearest fragment that is likely on the same surface.
        std::uint64_t nearest = b != None ? b : a;
        if (nearest == None)
        {
          nearest = SurfaceMatcher::SameLayer(below, k);
        }
        if (nearest == None)
        {
          nearest = SurfaceMatcher::SameLayer(left, k);
        }
        if (nearest == None && k > 0)
        {
          nearest = f - 1;
        }
        std::int64_t depthPrediction = nearest != None ? d(nearest) : 0;
        // Depth along a line through two fragments in a column or row.
        if (!lookedFurther)
        {
          belowBelow = matcher.Look(x, 2);
          leftLeft = matcher.Look(x - 2, 0);
          lookedFurther = true;
        }
        const std::uint64_t bb = b != None ? SurfaceMatcher::Match(belowBelow, k, key) : None;
        const std::uint64_t aa =
          bb == None && a != None ? SurfaceMatcher::Match(leftLeft, k, key) : None;
        if (bb != None)
        {
          depthPrediction = 2 * d(b) - d(bb);
        }
        else if (aa != None)
        {
          depthPrediction = 2 * d(a) - d(aa);
        }
        code(f, at, depthPrediction, nearest != None ? nx(nearest) : 0,
          nearest != None ? ny(nearest) : 0);
      }
    }
  }
}

/// Codes every band, on up to MaxThreads threads for large views (bands
/// are independent, and each writes its own fragments only).
template <typename T, bool Decode>
void Code(const FragmentGrid& grid, const GridSurvey& survey, ResidualOrder order, const T* depthIn,
  T* depthOut, const std::uint16_t* normalsIn, std::uint16_t* normalsOut)
{
  constexpr unsigned MaxThreads = 8;
  constexpr std::uint64_t FragmentsPerThread = std::uint64_t(1) << 17;
  const std::size_t bands = survey.Bands.size();
  const std::uint64_t threads =
    std::min<std::uint64_t>({ std::max(1u, std::thread::hardware_concurrency()), MaxThreads, bands,
      survey.Fragments / FragmentsPerThread + 1 });
  std::atomic<std::size_t> next{ 0 };
  std::exception_ptr failure;
  std::mutex failureMutex;
  auto work = [&]
  {
    try
    {
      for (std::size_t b = next++; b < bands; b = next++)
      {
        CodeBand<T, Decode>(grid, survey, b, order, depthIn, depthOut, normalsIn, normalsOut);
      }
    }
    catch (...)
    {
      const std::lock_guard<std::mutex> lock(failureMutex);
      failure = failure ? failure : std::current_exception();
    }
  };
  std::vector<std::thread> helpers;
  for (std::uint64_t t = 1; t < threads; ++t)
  {
    try
    {
      helpers.emplace_back(work);
    }
    catch (const std::system_error&)
    {
      break; // no more threads: the others (this one at least) do the rest
    }
  }
  work();
  for (std::thread& helper : helpers)
  {
    helper.join();
  }
  if (failure)
  {
    std::rethrow_exception(failure);
  }
}

/// Checks the grid and codes the inputs (n values each) into the outputs,
/// which must be other arrays.
template <typename T, bool Decode>
void CheckAndCode(const FragmentGrid& grid, ResidualOrder order, const std::vector<T>& depthIn,
  const std::vector<std::uint16_t>& normalsIn, std::vector<T>& depthOut,
  std::vector<std::uint16_t>& normalsOut)
{
  const GridSurvey survey(grid);
  CheckGrid(grid, survey, depthIn.size(), normalsIn.size());
  if (&depthIn == &depthOut || &normalsIn == &normalsOut)
  {
    throw std::invalid_argument("fragment coding: the outputs must not be the inputs");
  }
  depthOut.resize(depthIn.size());
  normalsOut.resize(normalsIn.size());
  Code<T, Decode>(
    grid, survey, order, depthIn.data(), depthOut.data(), normalsIn.data(), normalsOut.data());
}
} // namespace

template <typename DepthCode>
void ToResiduals(const FragmentGrid& grid, const std::vector<DepthCode>& depth,
  const std::vector<std::uint16_t>& normals, ResidualOrder order,
  std::vector<DepthCode>& depthResiduals, std::vector<std::uint16_t>& normalResiduals)
{
  CheckAndCode<DepthCode, false>(grid, order, depth, normals, depthResiduals, normalResiduals);
}

template <typename DepthCode>
void FromResiduals(const FragmentGrid& grid, const std::vector<DepthCode>& depthResiduals,
  const std::vector<std::uint16_t>& normalResiduals, ResidualOrder order,
  std::vector<DepthCode>& depth, std::vector<std::uint16_t>& normals)
{
  CheckAndCode<DepthCode, true>(grid, order, depthResiduals, normalResiduals, depth, normals);
}

// The two depth code widths: quantized16 codes, float32 bit patterns.
#define RAYSUITE_LDI_CODING_FOR(T)                                                                 \
  template void ToResiduals(const FragmentGrid&, const std::vector<T>&,                            \
    const std::vector<std::uint16_t>&, ResidualOrder, std::vector<T>&,                             \
    std::vector<std::uint16_t>&);                                                                  \
  template void FromResiduals(const FragmentGrid&, const std::vector<T>&,                          \
    const std::vector<std::uint16_t>&, ResidualOrder, std::vector<T>&,                             \
    std::vector<std::uint16_t>&);
RAYSUITE_LDI_CODING_FOR(std::uint16_t)
RAYSUITE_LDI_CODING_FOR(std::uint32_t)
#undef RAYSUITE_LDI_CODING_FOR

} // namespace raysuite::ldi::coding
