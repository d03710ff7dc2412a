// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class vtkContourTreeFieldData
 * @brief The contour tree and its branches as arrays: field data of the
 * segmented image (so that writers downstream need nothing else) and
 * columns of the branch table.
 *
 * Field arrays: ContourTreeSupernodes (vertex ids, increasing value order),
 * ContourTreeSupernodeValues, ContourTreeSupernodeBranch, ContourTreeSuperarcLow /
 * High (supernode indices) / Branch, and per branch Branch<column> for every
 * column of BranchColumns; ContourTreeScalars names the segmented array.
 */
#ifndef vtkContourTreeFieldData_h
#define vtkContourTreeFieldData_h

#include "vtkObject.h"
#include "vtkSmartPointer.h"

#include <string>
#include <vector>

class vtkAbstractArray;
class vtkDataArray;
class vtkFieldData;

namespace raysuite::ctdi
{
struct ContourTreeSegmentation;
}

class vtkContourTreeFieldData : public vtkObject
{
public:
  static vtkContourTreeFieldData* New();
  vtkTypeMacro(vtkContourTreeFieldData, vtkObject);

  /// One array per branch property (BranchId, Parent, SaddleVertex, ...).
  static std::vector<vtkSmartPointer<vtkAbstractArray>> BranchColumns(
    const raysuite::ctdi::ContourTreeSegmentation& s);

  static void Store(const raysuite::ctdi::ContourTreeSegmentation& s, const std::string& scalars,
    vtkFieldData* fd);

  /// Rebuilds the segmentation from field data and the whole image's ArcId
  /// array; returns what is missing or inconsistent ("" when all is well).
  static std::string Load(vtkFieldData* fd, vtkDataArray* arcIds, raysuite::ctdi::ContourTreeSegmentation& s);

protected:
  vtkContourTreeFieldData() = default;
  ~vtkContourTreeFieldData() override = default;

private:
  vtkContourTreeFieldData(const vtkContourTreeFieldData&) = delete;
  void operator=(const vtkContourTreeFieldData&) = delete;
};

#endif
