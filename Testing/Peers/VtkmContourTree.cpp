// raysuite_vtkm_contour_tree: a peer for RaySuite's contour tree.
//
// Computes the fully augmented contour tree of a raw scalar volume with
// VTK-m's worklet-level API (vtkm::worklet::ContourTreeAugmented, Freudenthal
// mesh, serial device) and its height branch decomposition
// (ProcessContourTree::ComputeHeightBranchDecomposition), and writes both as
// JSON in grid vertex ids, so that RaySuite's own contour tree can be checked
// and timed against it. The worklet is header-only: it is compiled here at
// -O3, although Debian's VTK-m libraries (vtkm_cont) are built -O0.
//
// Usage: raysuite_vtkm_contour_tree --dims X Y Z --type float32|float64|uint8
//          INPUT.raw OUTPUT.json [--repeat N] [--verbose]
// (raw little endian, x fastest, then y, then z; 2-D grids have Z = 1.)

#include <vtkm/cont/ArrayHandle.h>
#include <vtkm/cont/DeviceAdapterTag.h>
#include <vtkm/cont/Logging.h>
#include <vtkm/cont/RuntimeDeviceTracker.h>
#include <vtkm/cont/serial/DeviceAdapterSerial.h>
#include <vtkm/filter/scalar_topology/worklet/ContourTreeUniformAugmented.h>
#include <vtkm/filter/scalar_topology/worklet/contourtree_augmented/ProcessContourTree.h>

#include <sys/resource.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace
{
namespace ct = vtkm::worklet::contourtree_augmented;

struct Options
{
  vtkm::Id Dims[3] = { 0, 0, 0 };
  std::string Type;
  std::string Input;
  std::string Output;
  int Repeat = 1;
  bool Verbose = false;
};

[[noreturn]] void Usage(const std::string& message)
{
  std::cerr << "raysuite_vtkm_contour_tree: " << message << "\n"
            << "usage: raysuite_vtkm_contour_tree --dims X Y Z --type float32|float64|uint8 "
               "INPUT.raw OUTPUT.json [--repeat N] [--verbose]\n"
               "  --verbose: print VTK-m's own per-stage timings of each run to stderr\n";
  std::exit(2);
}

long long ParsePositive(const char* text, const char* what)
{
  char* end = nullptr;
  errno = 0;
  const long long value = std::strtoll(text, &end, 10);
  if (errno != 0 || end == text || *end != '\0' || value < 1)
  {
    Usage(std::string(what) + " must be a positive integer, got '" + text + "'");
  }
  return value;
}

Options ParseOptions(int argc, char** argv)
{
  Options options;
  std::vector<std::string> positional;
  bool haveDims = false;
  for (int i = 1; i < argc; ++i)
  {
    const std::string arg = argv[i];
    if (arg == "--dims")
    {
      if (i + 3 >= argc)
      {
        Usage("--dims needs three integers");
      }
      for (int d = 0; d < 3; ++d)
      {
        options.Dims[d] = static_cast<vtkm::Id>(ParsePositive(argv[++i], "each of --dims"));
      }
      haveDims = true;
    }
    else if (arg == "--type")
    {
      if (i + 1 >= argc)
      {
        Usage("--type needs a value");
      }
      options.Type = argv[++i];
      if (options.Type != "float32" && options.Type != "float64" && options.Type != "uint8")
      {
        Usage("--type must be float32, float64 or uint8, got '" + options.Type + "'");
      }
    }
    else if (arg == "--repeat")
    {
      if (i + 1 >= argc)
      {
        Usage("--repeat needs a value");
      }
      options.Repeat = static_cast<int>(ParsePositive(argv[++i], "--repeat"));
    }
    else if (arg == "--verbose")
    {
      options.Verbose = true;
    }
    else if (arg == "-h" || arg == "--help")
    {
      Usage("help");
    }
    else if (arg.size() > 1 && arg[0] == '-')
    {
      Usage("unknown option '" + arg + "'");
    }
    else
    {
      positional.push_back(arg);
    }
  }
  if (!haveDims)
  {
    Usage("--dims X Y Z is required");
  }
  if (options.Type.empty())
  {
    Usage("--type is required");
  }
  if (positional.size() != 2)
  {
    Usage("expected INPUT.raw and OUTPUT.json");
  }
  options.Input = positional[0];
  options.Output = positional[1];
  return options;
}

template <typename T>
void ConvertLittleEndian(const std::vector<char>& bytes, std::vector<vtkm::Float64>& values)
{
  static_assert(sizeof(T) == 1 || sizeof(T) == 4 || sizeof(T) == 8, "unexpected size");
  const std::size_t n = values.size();
  for (std::size_t i = 0; i < n; ++i)
  {
    unsigned char raw[sizeof(T)];
    std::memcpy(raw, bytes.data() + i * sizeof(T), sizeof(T));
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
    std::reverse(raw, raw + sizeof(T));
#endif
    T value;
    std::memcpy(&value, raw, sizeof(T));
    values[i] = static_cast<vtkm::Float64>(value);
  }
}

std::vector<vtkm::Float64> ReadRaw(const Options& options, std::size_t count)
{
  const std::size_t elementSize = options.Type == "uint8" ? 1 : options.Type == "float32" ? 4 : 8;
  std::ifstream in(options.Input, std::ios::binary | std::ios::ate);
  if (!in)
  {
    throw std::runtime_error("cannot open '" + options.Input + "'");
  }
  const std::streamoff size = in.tellg();
  const std::size_t expected = count * elementSize;
  if (size < 0 || static_cast<std::size_t>(size) != expected)
  {
    throw std::runtime_error("'" + options.Input + "' has " + std::to_string(size) +
      " bytes, but --dims and --type need " + std::to_string(expected));
  }
  in.seekg(0);
  std::vector<char> bytes(expected);
  if (!in.read(bytes.data(), static_cast<std::streamsize>(expected)))
  {
    throw std::runtime_error("cannot read '" + options.Input + "'");
  }
  std::vector<vtkm::Float64> values(count);
  if (options.Type == "uint8")
  {
    ConvertLittleEndian<std::uint8_t>(bytes, values);
  }
  else if (options.Type == "float32")
  {
    ConvertLittleEndian<float>(bytes, values);
  }
  else
  {
    ConvertLittleEndian<double>(bytes, values);
  }
  for (std::size_t i = 0; i < count; ++i)
  {
    if (!(values[i] == values[i]))
    {
      throw std::runtime_error(
        "value " + std::to_string(i) + " is NaN; the contour tree needs a total order");
    }
  }
  return values;
}

double Median(std::vector<double> samples)
{
  std::sort(samples.begin(), samples.end());
  const std::size_t n = samples.size();
  return n % 2 == 1 ? samples[n / 2] : 0.5 * (samples[n / 2 - 1] + samples[n / 2]);
}

using Pair = std::pair<vtkm::Id, vtkm::Id>;

void WritePairs(std::ostream& out, const std::vector<Pair>& pairs)
{
  out << "[";
  for (std::size_t i = 0; i < pairs.size(); ++i)
  {
    out << (i ? ", " : "") << "[" << pairs[i].first << ", " << pairs[i].second << "]";
  }
  out << "]";
}

struct Result
{
  std::vector<vtkm::Id> Supernodes;
  std::vector<Pair> Superarcs;
  std::vector<Pair> Branches;
  Pair Root{ -1, -1 };
};

// Converts VTK-m's supernode / sort indices to grid vertex ids.
Result Collect(const ct::ContourTree& tree, const ct::IdArrayType& sortOrder,
  const ct::IdArrayType& branchMinimum, const ct::IdArrayType& branchMaximum,
  const ct::IdArrayType& branchSaddle)
{
  Result result;
  const auto supernodes = tree.Supernodes.ReadPortal();
  const auto superarcs = tree.Superarcs.ReadPortal();
  const auto order = sortOrder.ReadPortal();
  const vtkm::Id nSupernodes = supernodes.GetNumberOfValues();
  // Supernode index -> sort index (= rank in the simulation-of-simplicity order).
  auto sortIndexOf = [&](vtkm::Id supernode) { return ct::MaskedIndex(supernodes.Get(supernode)); };
  auto vertexOf = [&](vtkm::Id supernode) { return order.Get(sortIndexOf(supernode)); };

  result.Supernodes.reserve(static_cast<std::size_t>(nSupernodes));
  int roots = 0;
  for (vtkm::Id s = 0; s < nSupernodes; ++s)
  {
    result.Supernodes.push_back(vertexOf(s));
    const vtkm::Id to = superarcs.Get(s);
    if (ct::NoSuchElement(to))
    {
      ++roots;
      continue;
    }
    const vtkm::Id t = ct::MaskedIndex(to);
    // Lower end first: the lower sort index is the lower vertex (value, then vertex id).
    if (sortIndexOf(s) < sortIndexOf(t))
    {
      result.Superarcs.emplace_back(vertexOf(s), vertexOf(t));
    }
    else
    {
      result.Superarcs.emplace_back(vertexOf(t), vertexOf(s));
    }
  }
  std::sort(result.Supernodes.begin(), result.Supernodes.end());
  std::sort(result.Superarcs.begin(), result.Superarcs.end());
  const auto duplicate = std::adjacent_find(result.Superarcs.begin(), result.Superarcs.end());
  if (roots != 1 || duplicate != result.Superarcs.end() ||
    result.Superarcs.size() + 1 != result.Supernodes.size())
  {
    std::cerr << "raysuite_vtkm_contour_tree: warning: VTK-m's superarcs do not form a tree ("
              << roots << " roots, " << result.Superarcs.size() << " superarcs for "
              << result.Supernodes.size() << " supernodes)\n";
  }

  const auto bMin = branchMinimum.ReadPortal();
  const auto bMax = branchMaximum.ReadPortal();
  const auto bSaddle = branchSaddle.ReadPortal();
  int rootBranches = 0;
  for (vtkm::Id b = 0; b < bMin.GetNumberOfValues(); ++b)
  {
    const vtkm::Id minimum = ct::MaskedIndex(bMin.Get(b));
    const vtkm::Id maximum = ct::MaskedIndex(bMax.Get(b));
    const vtkm::Id saddle = bSaddle.Get(b);
    if (ct::NoSuchElement(saddle))
    {
      // The root branch: neither end hangs off a saddle.
      result.Root = Pair(vertexOf(minimum), vertexOf(maximum));
      ++rootBranches;
      continue;
    }
    const vtkm::Id s = ct::MaskedIndex(saddle);
    // BranchSaddleParentSet: when the branch maximum has a bestUpward, the saddle
    // is above the branch and its leaf extremum is the minimum; otherwise the
    // saddle is below and the leaf is the maximum. The saddle belongs to the
    // parent branch, so it lies strictly outside [minimum, maximum].
    const vtkm::Id extremum = sortIndexOf(s) > sortIndexOf(maximum) ? minimum : maximum;
    result.Branches.emplace_back(vertexOf(s), vertexOf(extremum));
  }
  std::sort(result.Branches.begin(), result.Branches.end());
  if (rootBranches != 1)
  {
    std::cerr << "raysuite_vtkm_contour_tree: warning: " << rootBranches
              << " branches without a saddle (expected 1)\n";
  }
  return result;
}

// VTK-m's ProcessContourTree::ComputeHeightBranchDecomposition (ParaView 5.11's
// VTK-m, ProcessContourTree.h), unchanged but for one guard. VTK-m's fixPath()
// loops `for (auto i = path.size() - 2; i > 0; i--)`: when the contour tree's
// root supernode is the global minimum or maximum itself (every tree with two
// supernodes, e.g. a monotone field), that path has one entry, size() - 2
// wraps around to SIZE_MAX and the loop reads far out of bounds (SIGSEGV).
// A one-entry path needs no fixing (the extremum is already the root of its
// hypersweep), so fixPath is skipped for it. Used only in that case; every
// other tree goes through VTK-m's own function (see main).
// Copyright (c) 2018, The Regents of the University of California, through
// Lawrence Berkeley National Laboratory; Copyright (c) Kitware, Inc. (BSD
// license, see VTK-m's LICENSE.txt).
void HeightBranchDecompositionRootAtExtremum(const ct::ContourTree& contourTree,
  const vtkm::cont::ArrayHandle<vtkm::Float64> fieldValues, const ct::IdArrayType& ctSortOrder,
  const vtkm::Id nIterations, ct::IdArrayType& whichBranch, ct::IdArrayType& branchMinimum,
  ct::IdArrayType& branchMaximum, ct::IdArrayType& branchSaddle, ct::IdArrayType& branchParent)
{
  using ct::IdArrayType;
  using ct::MaskedIndex;
  using vtkm::Id;
  using PCT = ct::ProcessContourTree;
  namespace inc = ct::process_contourtree_inc;

  const Id nSupernodes = contourTree.Supernodes.GetNumberOfValues();
  auto noSuchElementArray =
    vtkm::cont::ArrayHandleConstant<Id>((Id)ct::NO_SUCH_ELEMENT, nSupernodes);

  IdArrayType bestUpward, bestDownward;
  vtkm::cont::ArrayCopy(noSuchElementArray, bestUpward);
  vtkm::cont::ArrayCopy(noSuchElementArray, bestDownward);

  IdArrayType minValues, maxValues;
  vtkm::cont::ArrayCopy(contourTree.Supernodes, maxValues);
  vtkm::cont::ArrayCopy(contourTree.Supernodes, minValues);

  IdArrayType minParents, maxParents;
  vtkm::cont::ArrayCopy(contourTree.Superarcs, minParents);
  vtkm::cont::ArrayCopy(contourTree.Superarcs, maxParents);

  auto minParentsPortal = minParents.WritePortal();
  auto maxParentsPortal = maxParents.WritePortal();

  Id minSuperNode = MaskedIndex(contourTree.Superparents.ReadPortal().Get(0));
  Id maxSuperNode = MaskedIndex(
    contourTree.Superparents.ReadPortal().Get(contourTree.Nodes.GetNumberOfValues() - 1));

  auto minPath = PCT::findSuperPathToRoot(contourTree.Superarcs.ReadPortal(), minSuperNode);
  auto maxPath = PCT::findSuperPathToRoot(contourTree.Superarcs.ReadPortal(), maxSuperNode);

  for (std::size_t i = 1; i < minPath.size(); i++)
  {
    minParentsPortal.Set(minPath[i], minPath[i - 1]);
  }
  minParentsPortal.Set(minPath[0], 0);

  for (std::size_t i = 1; i < maxPath.size(); i++)
  {
    maxParentsPortal.Set(maxPath[i], maxPath[i - 1]);
  }
  maxParentsPortal.Set(maxPath[0], 0);

  vtkm::cont::Invoker invoke;
  inc::UnmaskArray unmaskArrayWorklet;
  invoke(unmaskArrayWorklet, minValues);
  invoke(unmaskArrayWorklet, maxValues);

  vtkm::cont::ArrayHandle<Id> minHyperarcs, maxHyperarcs;
  vtkm::cont::ArrayCopy(contourTree.Hyperarcs, minHyperarcs);
  vtkm::cont::ArrayCopy(contourTree.Hyperarcs, maxHyperarcs);

  vtkm::cont::ArrayHandle<Id> minHyperparents, maxHyperparents;
  vtkm::cont::ArrayCopy(contourTree.Hyperparents, minHyperparents);
  vtkm::cont::ArrayCopy(contourTree.Hyperparents, maxHyperparents);

  auto minHyperparentsPortal = minHyperparents.WritePortal();
  auto maxHyperparentsPortal = maxHyperparents.WritePortal();

  for (std::size_t i = 0; i < minPath.size(); i++)
  {
    minHyperparentsPortal.Set(minPath[i], contourTree.Hypernodes.GetNumberOfValues() + minPath[i]);
  }
  for (std::size_t i = 0; i < maxPath.size(); i++)
  {
    maxHyperparentsPortal.Set(maxPath[i], contourTree.Hypernodes.GetNumberOfValues() + maxPath[i]);
  }

  vtkm::cont::ArrayHandle<Id> minHowManyUsed, maxHowManyUsed;
  vtkm::cont::ArrayCopy(
    vtkm::cont::ArrayHandleConstant<Id>(0, maxHyperarcs.GetNumberOfValues()), minHowManyUsed);
  vtkm::cont::ArrayCopy(
    vtkm::cont::ArrayHandleConstant<Id>(0, maxHyperarcs.GetNumberOfValues()), maxHowManyUsed);

  // The min and the max hypersweep: cut the hyperarcs at the path from the
  // global extremum to the root, sweep, then prefix-combine along the path.
  auto hypersweep = [&](auto op, const std::vector<Id>& path,
                      vtkm::cont::ArrayHandle<Id>& hyperarcs,
                      const vtkm::cont::ArrayHandle<Id>& hyperparents,
                      vtkm::cont::ArrayHandle<Id>& howManyUsed, IdArrayType& values)
  {
    PCT::editHyperarcs(contourTree.Hyperparents.ReadPortal(), path, hyperarcs.WritePortal(),
      howManyUsed.WritePortal());
    PCT::hyperarcScan<decltype(op)>(contourTree.Supernodes, contourTree.Hypernodes, hyperarcs,
      contourTree.Hyperparents, hyperparents, contourTree.WhenTransferred, howManyUsed, nIterations,
      op, values);
    if (path.size() >= 2) // the guard: VTK-m calls fixPath unconditionally
    {
      PCT::fixPath(op, path, values.WritePortal());
    }
  };
  const auto minOperator = vtkm::Minimum();
  const auto maxOperator = vtkm::Maximum();
  hypersweep(minOperator, minPath, minHyperarcs, minHyperparents, minHowManyUsed, minValues);
  hypersweep(maxOperator, maxPath, maxHyperarcs, maxHyperparents, maxHowManyUsed, maxValues);

  inc::IncorporateParent<decltype(vtkm::Minimum())> incorporateParentMinimumWorklet(minOperator);
  invoke(incorporateParentMinimumWorklet, minParents, contourTree.Supernodes, minValues);
  inc::IncorporateParent<decltype(vtkm::Maximum())> incorporateParentMaximumWorklet(maxOperator);
  invoke(incorporateParentMaximumWorklet, maxParents, contourTree.Supernodes, maxValues);

  vtkm::cont::ArrayHandle<ct::EdgeDataHeight> arcs;
  arcs.Allocate(contourTree.Superarcs.GetNumberOfValues() * 2 - 2);
  inc::InitialiseArcs initArcs(
    0, contourTree.Arcs.GetNumberOfValues() - 1, minPath[minPath.size() - 1]);
  invoke(initArcs, minParents, maxParents, minValues, maxValues, contourTree.Superarcs, arcs);

  inc::ComputeSubtreeHeight computeSubtreeHeight;
  invoke(computeSubtreeHeight, fieldValues, ctSortOrder, contourTree.Supernodes, arcs);

  vtkm::cont::Algorithm::Sort(arcs, vtkm::SortLess());

  inc::SetBestUpDown setBestUpDown;
  invoke(setBestUpDown, bestUpward, bestDownward, arcs);

  PCT::ComputeBranchData(contourTree, whichBranch, branchMinimum, branchMaximum, branchSaddle,
    branchParent, bestUpward, bestDownward);
}

// True when VTK-m's ComputeHeightBranchDecomposition would crash: the root
// supernode (the one without a superarc) is the supernode of the global
// minimum (sort index 0) or of the global maximum (sort index N - 1).
bool RootIsGlobalExtremum(const ct::ContourTree& tree)
{
  const auto superparents = tree.Superparents.ReadPortal();
  const auto superarcs = tree.Superarcs.ReadPortal();
  const vtkm::Id n = tree.Nodes.GetNumberOfValues();
  const vtkm::Id minSuper = ct::MaskedIndex(superparents.Get(0));
  const vtkm::Id maxSuper = ct::MaskedIndex(superparents.Get(n - 1));
  // findSuperPathToRoot stops at a superarc whose masked target is 0.
  return ct::MaskedIndex(superarcs.Get(minSuper)) == 0 ||
    ct::MaskedIndex(superarcs.Get(maxSuper)) == 0;
}

} // namespace

int main(int argc, char** argv)
{
  const Options options = ParseOptions(argc, argv);
  try
  {
    const vtkm::Id3 meshSize{ options.Dims[0], options.Dims[1], options.Dims[2] };
    const std::size_t count = static_cast<std::size_t>(meshSize[0] * meshSize[1] * meshSize[2]);
    if (count < 2)
    {
      throw std::runtime_error(
        "the grid has a single vertex; VTK-m's contour tree needs at least 2");
    }
    std::vector<vtkm::Float64> values = ReadRaw(options, count);

    // Serial device only (Debian's VTK-m has no TBB/OpenMP back-end anyway).
    vtkm::cont::GetRuntimeDeviceTracker().ForceDevice(vtkm::cont::DeviceAdapterTagSerial{});
    const vtkm::cont::ArrayHandle<vtkm::Float64> field =
      vtkm::cont::make_ArrayHandle(values, vtkm::CopyFlag::Off);

    std::vector<double> ctSeconds, bdSeconds;
    ct::ContourTree tree;
    ct::IdArrayType sortOrder;
    ct::IdArrayType whichBranch, branchMinimum, branchMaximum, branchSaddle, branchParent;
    vtkm::Id nIterations = 0;
    bool rootAtExtremum = false;
    using Clock = std::chrono::steady_clock;
    for (int run = 0; run < options.Repeat; ++run)
    {
      // Release the previous run's arrays first, so that peak RSS is one run's.
      tree = ct::ContourTree();
      sortOrder = ct::IdArrayType();
      // (One new handle each: ArrayHandles assigned from one another share storage.)
      for (ct::IdArrayType* array :
        { &whichBranch, &branchMinimum, &branchMaximum, &branchSaddle, &branchParent })
      {
        *array = ct::IdArrayType();
      }
      vtkm::worklet::ContourTreeAugmented worklet;
      worklet.TimingsLogLevel = vtkm::cont::LogLevel::Off;
      const auto t0 = Clock::now();
      // Builds the Freudenthal mesh (2-D when Z == 1), sorts the values
      // (simulation of simplicity: value, then vertex id) and computes the
      // contour tree augmented with every vertex (computeRegularStructure = 1).
      worklet.Run(field, tree, sortOrder, nIterations, meshSize, /*useMarchingCubes=*/false,
        /*computeRegularStructure=*/1u);
      const auto t1 = Clock::now();
      if (options.Verbose)
      {
        std::cerr << "run " << run + 1 << ": VTK-m contour tree stages\n"
                  << worklet.TimingsLogString;
      }
      rootAtExtremum = RootIsGlobalExtremum(tree);
      if (rootAtExtremum)
      {
        HeightBranchDecompositionRootAtExtremum(tree, field, sortOrder, nIterations, whichBranch,
          branchMinimum, branchMaximum, branchSaddle, branchParent);
      }
      else
      {
        ct::ProcessContourTree::ComputeHeightBranchDecomposition(tree, field, sortOrder,
          nIterations, whichBranch, branchMinimum, branchMaximum, branchSaddle, branchParent);
      }
      const auto t2 = Clock::now();
      ctSeconds.push_back(std::chrono::duration<double>(t1 - t0).count());
      bdSeconds.push_back(std::chrono::duration<double>(t2 - t1).count());
    }

    const Result result = Collect(tree, sortOrder, branchMinimum, branchMaximum, branchSaddle);

    struct rusage usage;
    getrusage(RUSAGE_SELF, &usage);
    const long long peakRss = static_cast<long long>(usage.ru_maxrss) * 1024; // KiB on Linux

    std::ofstream out(options.Output);
    if (!out)
    {
      throw std::runtime_error("cannot write '" + options.Output + "'");
    }
    out.precision(6);
    out << "{\"peer\": \"VTK-m ContourTreeAugmented, Freudenthal, serial, compiled -O3\",\n"
        << " \"dims\": [" << meshSize[0] << ", " << meshSize[1] << ", " << meshSize[2] << "],"
        << " \"vertices\": " << count << ",\n"
        << " \"seconds\": {\"contour_tree\": " << Median(ctSeconds)
        << ", \"branch_decomposition\": " << Median(bdSeconds) << "},"
        << " \"repeat\": " << options.Repeat << ", \"iterations\": " << nIterations << ",\n"
        << " \"root_is_global_extremum\": " << (rootAtExtremum ? "true" : "false") << ",\n"
        << " \"peak_rss_bytes\": " << peakRss << ",\n"
        << " \"supernodes\": [";
    for (std::size_t i = 0; i < result.Supernodes.size(); ++i)
    {
      out << (i ? ", " : "") << result.Supernodes[i];
    }
    out << "],\n \"superarcs\": ";
    WritePairs(out, result.Superarcs);
    out << ",\n \"branches\": ";
    WritePairs(out, result.Branches);
    out << ",\n \"root\": [" << result.Root.first << ", " << result.Root.second << "]\n}\n";
    out.close();
    if (!out)
    {
      throw std::runtime_error("cannot write '" + options.Output + "'");
    }
    std::cout << "contour tree " << Median(ctSeconds) << " s, branch decomposition "
              << Median(bdSeconds) << " s, " << result.Supernodes.size() << " supernodes, "
              << result.Branches.size() + 1 << " branches, peak RSS " << peakRss << " bytes\n";
  }
  catch (const std::exception& error)
  {
    std::cerr << "raysuite_vtkm_contour_tree: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
