// SPDX-License-Identifier: BSD-3-Clause
// A VTK array filled from a function of the index: the columns of the
// branch table, the tree's field data and its polydata arrays.
#ifndef vtkArrayColumn_h
#define vtkArrayColumn_h

#include "vtkSmartPointer.h"

#include <cstddef>

template <typename T, typename Value>
vtkSmartPointer<T> vtkArrayColumn(const char* name, std::size_t n, Value&& value)
{
  auto a = vtkSmartPointer<T>::New();
  a->SetName(name);
  a->SetNumberOfTuples(vtkIdType(n));
  for (std::size_t i = 0; i < n; ++i)
    a->SetValue(vtkIdType(i), value(i));
  return a;
}

#endif
