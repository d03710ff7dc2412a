// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class vtkControllerBlockExchange
 * @brief The distributed contour tree's collectives over VTK's controller
 * (MPI under pvbatch and pvserver).
 */
#ifndef vtkControllerBlockExchange_h
#define vtkControllerBlockExchange_h

#include "Core/BlockExchange.h"

class vtkMultiProcessController;

class vtkControllerBlockExchange : public raysuite::ctdi::BlockExchange
{
public:
  explicit vtkControllerBlockExchange(vtkMultiProcessController* controller);

  bool AllSucceeded(bool mine) override;
  std::vector<raysuite::ctdi::GridBlock> AllBlocks(const raysuite::ctdi::GridBlock& mine) override;
  std::vector<raysuite::ctdi::BoundaryVertex> OthersBoundaries(
    const std::vector<raysuite::ctdi::BoundaryVertex>& mine) override;
  void Sum(std::vector<std::uint64_t>& values) override;
  int Rank() const override;

private:
  vtkMultiProcessController* Controller;
};

#endif
