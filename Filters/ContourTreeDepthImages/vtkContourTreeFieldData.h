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

  static void Store(
    const raysuite::ctdi::ContourTreeSegmentation& s, const std::string& scalars, vtkFieldData* fd);

  /// Rebuilds the segmentation from field data and the whole image's ArcId
  /// array; returns what is missing or inconsistent ("" when all is well).
  static std::string Load(
    vtkFieldData* fd, vtkDataArray* arcIds, raysuite::ctdi::ContourTreeSegmentation& s);

  /// The same for one block of a distributed image: the tree from field
  /// data (global, as on every rank) and VertexArc for the points of
  /// blockExtent only, read from arcIds, the ArcId array of the rank's piece
  /// (pieceExtent). Extents are inclusive point indices as VTK's; the block
  /// lies in the piece (an empty blockExtent gives an empty VertexArc).
  static std::string LoadBlock(vtkFieldData* fd, vtkDataArray* arcIds, const int pieceExtent[6],
    const int blockExtent[6], const int wholeExtent[6], raysuite::ctdi::ContourTreeSegmentation& s);

protected:
  vtkContourTreeFieldData() = default;
  ~vtkContourTreeFieldData() override = default;

private:
  struct BlockExtents
  {
    int Piece[6], Block[6], Whole[6];
  };
  static std::string LoadTree(vtkFieldData* fd, vtkDataArray* arcIds, const BlockExtents* block,
    raysuite::ctdi::ContourTreeSegmentation& s);
  vtkContourTreeFieldData(const vtkContourTreeFieldData&) = delete;
  void operator=(const vtkContourTreeFieldData&) = delete;
};

#endif
