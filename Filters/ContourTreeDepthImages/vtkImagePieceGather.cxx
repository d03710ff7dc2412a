// SPDX-License-Identifier: BSD-3-Clause
#include "vtkImagePieceGather.h"

#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkMultiProcessController.h"
#include "vtkObjectFactory.h"

#include <algorithm>
#include <vector>

vtkStandardNewMacro(vtkImagePieceGather);

vtkSmartPointer<vtkDataArray> vtkImagePieceGather::Gather(vtkMultiProcessController* controller,
  vtkImageData* piece, vtkDataArray* array, const int whole[6], bool toRootOnly)
{
  int local[6];
  piece->GetExtent(local);
  const int ranks = controller ? controller->GetNumberOfProcesses() : 1;
  const int rank = controller ? controller->GetLocalProcessId() : 0;
  if (ranks == 1 && std::equal(local, local + 6, whole))
    return array;
  std::vector<int> extents(6 * std::size_t(ranks));
  vtkSmartPointer<vtkDataArray> all;
  all.TakeReference(array->NewInstance());
  all->SetNumberOfComponents(array->GetNumberOfComponents());
  if (ranks > 1 && toRootOnly)
  {
    controller->Gather(local, extents.data(), 6, 0);
    controller->GatherV(array, all, 0);
    if (rank != 0)
      return nullptr;
  }
  else if (ranks > 1)
  {
    controller->AllGather(local, extents.data(), 6);
    controller->AllGatherV(array, all);
  }
  else
  {
    std::copy(local, local + 6, extents.begin());
    all->DeepCopy(array);
  }
  vtkSmartPointer<vtkDataArray> field;
  field.TakeReference(array->NewInstance());
  field->SetName(array->GetName());
  const vtkIdType nx = whole[1] - whole[0] + 1, ny = whole[3] - whole[2] + 1,
                  nz = whole[5] - whole[4] + 1;
  field->SetNumberOfTuples(nx * ny * nz);
  vtkIdType offset = 0;
  for (int r = 0; r < ranks; ++r)
  {
    const int* e = &extents[6 * std::size_t(r)];
    if (e[1] < e[0] || e[3] < e[2] || e[5] < e[4])
      continue; // an empty piece
    for (int k = e[4]; k <= e[5]; ++k)
      for (int j = e[2]; j <= e[3]; ++j)
        for (int i = e[0]; i <= e[1]; ++i)
          field->SetTuple1((i - whole[0]) + nx * ((j - whole[2]) + ny * (k - whole[4])),
            all->GetTuple1(offset++));
  }
  return field;
}
