// SPDX-License-Identifier: BSD-3-Clause
#ifndef vtkControllerRankReduction_h
#define vtkControllerRankReduction_h

#include "Core/RankReduction.h"

class vtkMultiProcessController;

/// raysuite::RankReduction over a vtkMultiProcessController (MPI in pvbatch
/// and pvserver, a single process otherwise). Not a vtkObject: a value the
/// filters hand to their cores.
class vtkControllerRankReduction : public raysuite::RankReduction
{
public:
  explicit vtkControllerRankReduction(vtkMultiProcessController* controller);

  void Sum(std::vector<std::uint64_t>& values) const override;
  double Max(double value) const override;
  double Min(double value) const override;

  /// True on every rank when `ok` is true on every rank, so that all ranks
  /// fail a request together and none produces partial output.
  bool AllTrue(bool ok) const;

  int GetNumberOfRanks() const;

private:
  double Reduce(double value, int operation) const;

  vtkMultiProcessController* Controller;
};

#endif
