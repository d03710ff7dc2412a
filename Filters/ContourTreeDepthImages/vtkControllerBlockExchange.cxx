// SPDX-License-Identifier: BSD-3-Clause
#include "vtkControllerBlockExchange.h"

#include "vtkMultiProcessController.h"

#include <cstring>
#include <type_traits>

using raysuite::ctdi::BoundaryVertex;
using raysuite::ctdi::GridBlock;

// Boundary vertices travel as bytes; the ranks run the same build.
static_assert(std::is_trivially_copyable<BoundaryVertex>::value, "sent as bytes");

vtkControllerBlockExchange::vtkControllerBlockExchange(vtkMultiProcessController* controller)
  : Controller(controller)
{
}

int vtkControllerBlockExchange::Rank() const
{
  return this->Controller->GetLocalProcessId();
}

bool vtkControllerBlockExchange::AllSucceeded(bool mine)
{
  int ok = mine ? 1 : 0, all = 0;
  this->Controller->AllReduce(&ok, &all, 1, vtkCommunicator::MIN_OP);
  return all == 1;
}

std::vector<GridBlock> vtkControllerBlockExchange::AllBlocks(const GridBlock& mine)
{
  const int ranks = this->Controller->GetNumberOfProcesses();
  vtkIdType send[9];
  for (int a = 0; a < 3; ++a)
  {
    send[a] = vtkIdType(mine.Whole[a]);
    send[3 + a] = vtkIdType(mine.Offset[a]);
    send[6 + a] = vtkIdType(mine.Dims[a]);
  }
  auto all = std::vector<vtkIdType>(9 * std::size_t(ranks));
  this->Controller->AllGather(send, all.data(), 9);
  auto blocks = std::vector<GridBlock>(std::size_t(ranks));
  for (std::size_t r = 0; r < blocks.size(); ++r)
    for (int a = 0; a < 3; ++a)
    {
      blocks[r].Whole[a] = all[9 * r + std::size_t(a)];
      blocks[r].Offset[a] = all[9 * r + 3 + std::size_t(a)];
      blocks[r].Dims[a] = all[9 * r + 6 + std::size_t(a)];
    }
  return blocks;
}

std::vector<BoundaryVertex> vtkControllerBlockExchange::OthersBoundaries(
  const std::vector<BoundaryVertex>& mine)
{
  const int ranks = this->Controller->GetNumberOfProcesses(), me = this->Rank();
  const vtkIdType bytes = vtkIdType(mine.size() * sizeof(BoundaryVertex));
  auto lengths = std::vector<vtkIdType>(std::size_t(ranks));
  auto offsets = std::vector<vtkIdType>(std::size_t(ranks) + 1, 0);
  this->Controller->AllGather(&bytes, lengths.data(), 1);
  for (int r = 0; r < ranks; ++r)
    offsets[std::size_t(r) + 1] = offsets[std::size_t(r)] + lengths[std::size_t(r)];
  auto all = std::vector<char>(std::size_t(offsets.back()));
  this->Controller->AllGatherV(
    reinterpret_cast<const char*>(mine.data()), all.data(), bytes, lengths.data(), offsets.data());
  // Everyone else's, without a copy of this rank's own.
  const std::size_t own = std::size_t(lengths[std::size_t(me)]);
  auto others = std::vector<BoundaryVertex>((all.size() - own) / sizeof(BoundaryVertex));
  char* out = reinterpret_cast<char*>(others.data());
  std::memcpy(out, all.data(), std::size_t(offsets[std::size_t(me)]));
  std::memcpy(out + offsets[std::size_t(me)], all.data() + offsets[std::size_t(me) + 1],
    all.size() - std::size_t(offsets[std::size_t(me) + 1]));
  return others;
}

void vtkControllerBlockExchange::Sum(std::vector<std::uint64_t>& values)
{
  auto total = std::vector<std::uint64_t>(values.size());
  if (!values.empty())
    this->Controller->AllReduce(
      values.data(), total.data(), vtkIdType(values.size()), vtkCommunicator::SUM_OP);
  values = std::move(total);
}
