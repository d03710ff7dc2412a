// SPDX-License-Identifier: BSD-3-Clause
#ifndef vtkControllerRankReduction_h
#define vtkControllerRankReduction_h

#include "Core/RankReduction.h"

class vtkMultiProcessController;

/// raysuite::fluid::RankReduction over a vtkMultiProcessController (MPI in pvbatch
/// and pvserver, a single process otherwise). Not a vtkObject: a value the
/// filters hand to their cores.
class vtkControllerRankReduction : public raysuite::fluid::RankReduction
{
public:
  explicit vtkControllerRankReduction(vtkMultiProcessController* controller);

  int GetRank() const override;
  int GetNumberOfRanks() const override;
  void Sum(std::vector<std::uint64_t>& values) const override;
  double Max(double value) const override;
  double Min(double value) const override;
  void Or(std::uint8_t* flags, std::size_t count) const override;
  void AllGatherBlocks(double* values, const std::vector<std::size_t>& offsets) const override;
  std::vector<std::uint32_t> AllGather(const std::vector<std::uint32_t>& mine) const override;

  /// True on every rank when `ok` is true on every rank, so that all ranks
  /// fail a request together and none produces partial output.
  bool AllTrue(bool ok) const;

private:
  double Reduce(double value, int operation) const;

  vtkMultiProcessController* Controller;
};

#endif
