// SPDX-License-Identifier: BSD-3-Clause
#include "vtkControllerRankReduction.h"

#include "vtkCommunicator.h"
#include "vtkMultiProcessController.h"

vtkControllerRankReduction::vtkControllerRankReduction(vtkMultiProcessController* controller)
  : Controller(controller && controller->GetNumberOfProcesses() > 1 ? controller : nullptr)
{
}

int vtkControllerRankReduction::GetRank() const
{
  return this->Controller ? this->Controller->GetLocalProcessId() : 0;
}

int vtkControllerRankReduction::GetNumberOfRanks() const
{
  return this->Controller ? this->Controller->GetNumberOfProcesses() : 1;
}

void vtkControllerRankReduction::Or(std::uint8_t* flags, std::size_t count) const
{
  if (!this->Controller || count == 0)
  {
    return;
  }
  const std::vector<unsigned char> in(flags, flags + count);
  this->Controller->AllReduce(in.data(), flags, vtkIdType(count), vtkCommunicator::MAX_OP);
}

void vtkControllerRankReduction::AllGatherBlocks(
  double* values, const std::vector<std::size_t>& offsets) const
{
  if (!this->Controller)
  {
    return;
  }
  const int ranks = this->GetNumberOfRanks();
  std::vector<vtkIdType> lengths(ranks), starts(ranks);
  for (int r = 0; r < ranks; ++r)
  {
    starts[r] = vtkIdType(offsets[r]);
    lengths[r] = vtkIdType(offsets[r + 1] - offsets[r]);
  }
  const int me = this->GetRank();
  // MPI forbids aliasing the send and receive buffers.
  const std::vector<double> mine(values + starts[me], values + starts[me] + lengths[me]);
  this->Controller->AllGatherV(mine.data(), values, lengths[me], lengths.data(), starts.data());
}

std::vector<std::uint32_t> vtkControllerRankReduction::AllGather(
  const std::vector<std::uint32_t>& mine) const
{
  if (!this->Controller)
  {
    return mine;
  }
  std::vector<std::uint32_t> all(mine.size() * std::size_t(this->GetNumberOfRanks()));
  static_assert(sizeof(unsigned int) == sizeof(std::uint32_t), "32-bit unsigned int");
  this->Controller->AllGather(reinterpret_cast<const unsigned int*>(mine.data()),
    reinterpret_cast<unsigned int*>(all.data()), vtkIdType(mine.size()));
  return all;
}

void vtkControllerRankReduction::Sum(std::vector<std::uint64_t>& values) const
{
  if (!this->Controller || values.empty())
  {
    return;
  }
  std::vector<unsigned long long> in(values.begin(), values.end()), out(values.size());
  this->Controller->AllReduce(in.data(), out.data(), vtkIdType(in.size()), vtkCommunicator::SUM_OP);
  values.assign(out.begin(), out.end());
}

double vtkControllerRankReduction::Reduce(double value, int operation) const
{
  double out = value;
  if (this->Controller)
  {
    this->Controller->AllReduce(&value, &out, 1, operation);
  }
  return out;
}

double vtkControllerRankReduction::Max(double value) const
{
  return this->Reduce(value, vtkCommunicator::MAX_OP);
}

double vtkControllerRankReduction::Min(double value) const
{
  return this->Reduce(value, vtkCommunicator::MIN_OP);
}

bool vtkControllerRankReduction::AllTrue(bool ok) const
{
  if (!this->Controller)
  {
    return ok;
  }
  int in = ok ? 1 : 0, out = 0;
  this->Controller->AllReduce(&in, &out, 1, vtkCommunicator::MIN_OP);
  return out == 1;
}
