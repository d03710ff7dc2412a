// SPDX-License-Identifier: BSD-3-Clause
// raysuite_contour_tree: contour tree and branch decomposition of a raw
// volume, written as JSON in the format of the VTK-m peer
// (Testing/Peers/VtkmContourTree.cpp), so both can be compared and timed.
#include "ContourTreeSegmentation.h"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

using namespace raysuite::ctdi;

namespace
{
template <typename T>
std::vector<T> ReadRaw(const std::string& path, std::size_t count)
{
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in)
    throw std::runtime_error("cannot open " + path);
  const std::size_t bytes = std::size_t(in.tellg());
  if (bytes != count * sizeof(T))
    throw std::runtime_error(path + ": " + std::to_string(bytes) + " bytes, expected " +
      std::to_string(count * sizeof(T)) + " for the given dims and type");
  std::vector<T> values(count);
  in.seekg(0);
  in.read(reinterpret_cast<char*>(values.data()), std::streamsize(bytes));
  return values;
}

template <typename T>
int Run(const std::string& input, const std::string& output, const GridTopology& grid, int repeat,
  const SimplificationOptions& options)
{
  const std::vector<T> values = ReadRaw<T>(input, std::size_t(grid.VertexCount()));
  std::vector<double> total;
  ContourTreeSegmentation s;
  for (int i = 0; i < repeat; ++i)
  {
    const auto t0 = std::chrono::steady_clock::now();
    s = ContourTreeSegmentation::Compute(values.data(), grid, options);
    total.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(total.begin(), total.end());
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);

  const auto& nodes = s.Tree.Supernodes;
  std::vector<std::uint32_t> sortedNodes(nodes.begin(), nodes.end());
  std::sort(sortedNodes.begin(), sortedNodes.end());
  std::vector<std::pair<std::uint32_t, std::uint32_t>> arcs, pairs;
  for (const auto& a : s.Tree.Superarcs)
    arcs.emplace_back(nodes[a.Low], nodes[a.High]);
  std::pair<std::uint32_t, std::uint32_t> root{ 0, 0 };
  for (const auto& b : s.Decomposition.Branches)
  {
    const std::pair<std::uint32_t, std::uint32_t> pair{ nodes[b.Saddle], nodes[b.Extremum] };
    if (b.Parent == -1)
      root = pair;
    else
      pairs.push_back(pair);
  }
  std::sort(arcs.begin(), arcs.end());
  std::sort(pairs.begin(), pairs.end());

  std::ofstream out(output);
  auto list = [&out](const auto& v)
  {
    out << "[";
    for (std::size_t i = 0; i < v.size(); ++i)
      out << (i ? "," : "") << v[i];
    out << "]";
  };
  auto pairList = [&out](const auto& v)
  {
    out << "[";
    for (std::size_t i = 0; i < v.size(); ++i)
      out << (i ? "," : "") << "[" << v[i].first << "," << v[i].second << "]";
    out << "]";
  };
  const auto& dims = grid.Dimensions();
  out << "{\"peer\": \"RaySuite ContourTreeSegmentation\",\n \"dims\": [" << dims[0] << ","
      << dims[1] << "," << dims[2] << "], \"vertices\": " << grid.VertexCount()
      << ",\n \"seconds\": {\"total\": " << total[total.size() / 2];
  for (const auto& [step, seconds] : s.StepSeconds)
    out << ", \"" << step << "\": " << seconds;
  out << "},\n \"peak_rss_bytes\": " << usage.ru_maxrss * 1024
      << ",\n \"branch_count\": " << s.Decomposition.Branches.size()
      << ", \"kept_branches\": " << s.Simplification.KeptCount << ",\n \"supernodes\": ";
  list(sortedNodes);
  out << ",\n \"superarcs\": ";
  pairList(arcs);
  out << ",\n \"branches\": ";
  pairList(pairs);
  out << ",\n \"root\": [" << root.first << "," << root.second << "]}\n";
  return out ? 0 : 1;
}
} // namespace

int main(int argc, char** argv)
{
  std::vector<std::string> args(argv + 1, argv + argc);
  std::int64_t dims[3] = { 0, 0, 0 };
  std::string type = "float32";
  int repeat = 1;
  SimplificationOptions options;
  std::vector<std::string> files;
  try
  {
    for (std::size_t i = 0; i < args.size(); ++i)
    {
      if (args[i] == "--dims" && i + 3 < args.size())
        for (int k = 0; k < 3; ++k)
          dims[k] = std::stoll(args[++i]);
      else if (args[i] == "--type" && i + 1 < args.size())
        type = args[++i];
      else if (args[i] == "--repeat" && i + 1 < args.size())
        repeat = std::max(1, std::stoi(args[++i]));
      else if (args[i] == "--max-branches" && i + 1 < args.size())
        options.MaximumBranches = std::stoul(args[++i]);
      else
        files.push_back(args[i]);
    }
    if (files.size() != 2 || dims[0] < 1)
    {
      std::cerr << "usage: raysuite_contour_tree --dims X Y Z [--type float32|float64|uint8] "
                   "[--repeat N] [--max-branches K] INPUT.raw OUTPUT.json\n";
      return 2;
    }
    const GridTopology grid(dims[0], dims[1], dims[2]);
    if (type == "float32")
      return Run<float>(files[0], files[1], grid, repeat, options);
    if (type == "float64")
      return Run<double>(files[0], files[1], grid, repeat, options);
    if (type == "uint8")
      return Run<std::uint8_t>(files[0], files[1], grid, repeat, options);
    std::cerr << "unknown --type " << type << "\n";
    return 2;
  }
  catch (const std::exception& e)
  {
    std::cerr << "raysuite_contour_tree: " << e.what() << "\n";
    return 1;
  }
}
