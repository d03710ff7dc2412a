// SPDX-License-Identifier: BSD-3-Clause
#include "vtkControllerRankReduction.h"

#include "vtkCommunicator.h"
#include "vtkMultiProcessController.h"

vtkControllerRankReduction::vtkControllerRankReduction(vtkMultiProcessController* controller)
  : Controller(controller && controller->GetNumberOfProcesses() > 1 ? controller : nullptr)
{
}

int vtkControllerRankReduction::GetNumberOfRanks() const
{
  return this->Controller ? this->Controller->GetNumberOfProcesses() : 1;
}

void vtkControllerRankReduction::Sum(std::vector<std::uint64_t>& values) const
{
  if (!this->Controller || values.empty())
  {
    return;
  }
  std::vector<unsigned long long> in(values.begin(), values.end()), out(values.size());
  this->Controller->AllReduce(
    in.data(), out.data(), vtkIdType(in.size()), vtkCommunicator::SUM_OP);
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
