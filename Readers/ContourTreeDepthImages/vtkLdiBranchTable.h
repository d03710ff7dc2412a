// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class vtkLdiBranchTable
 * @brief The branches of a layered depth image as rows for a user interface
 * (the GUI's "LDI Branches" panel, thesis 4.7), and which of them are
 * selected.
 *
 * Load() reads the `LdiBranch*` field arrays of an LDI Reader or LDI
 * Explorer output (vtkLayeredDepthImageData). Rows keep the stored
 * depth-first order, so a branch's parent row always comes before it. Per
 * row: the stable id, the parent row (-1 for the root), the depth, the
 * colour the explorer gives the branch (by the mean of saddle and extremum
 * value, ColorMap 0 HSV / 1 Cool to Warm), persistence, value range
 * [min(saddle, extremum), max] and volume (vertices).
 *
 * The selection is a set of rows; GetSelectedIds() lists their stable ids in
 * row order, which is what the explorer's BranchIds property takes. No Qt:
 * the panel is a thin view of this class.
 */
#ifndef vtkLdiBranchTable_h
#define vtkLdiBranchTable_h

#include "RaySuiteContourTreeDepthImagesReadersModule.h"
#include "vtkObject.h"

#include <memory>
#include <string>

class vtkDataObject;
class vtkIdList;

class RAYSUITECONTOURTREEDEPTHIMAGESREADERS_EXPORT vtkLdiBranchTable : public vtkObject
{
public:
  static vtkLdiBranchTable* New();
  vtkTypeMacro(vtkLdiBranchTable, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Colour map of the row colours: 0 HSV (the explorer's default), 1 Cool
  /// to Warm. Takes effect at the next Load().
  void SetColorMap(int map);
  int GetColorMap() const { return this->ColorMap; }
  /// Colours chosen for single branches, as the explorer's BranchColors
  /// property holds them (id, r, g, b per branch). Take effect at the next Load().
  void SetBranchColors(const double* idRgb, int count);

  /// Reads the branches of data (a vtkImageData from the LDI Reader or
  /// Explorer). Returns false, with no rows and GetError() saying why, when
  /// data is not a layered depth image. No row is selected afterwards.
  bool Load(vtkDataObject* data);
  /// Why the last Load() failed ("" after a successful one).
  const char* GetError() const;
  /// No rows, no selection.
  void Clear();

  vtkIdType GetNumberOfRows() const;
  vtkIdType GetId(vtkIdType row) const;
  vtkIdType GetParentRow(vtkIdType row) const;
  int GetDepth(vtkIdType row) const;
  /// RGB in [0, 1].
  void GetColor(vtkIdType row, double rgb[3]) const;
  double GetPersistence(vtkIdType row) const;
  double GetMinimumValue(vtkIdType row) const;
  double GetMaximumValue(vtkIdType row) const;
  vtkIdType GetVolume(vtkIdType row) const;
  /// The row of a stable id, -1 if the image has no such branch.
  vtkIdType FindRow(vtkIdType id) const;

  void ClearSelection();
  void SetRowSelected(vtkIdType row, bool selected);
  bool IsRowSelected(vtkIdType row) const;
  /// Selects the rows of ids (unknown ids are ignored); returns how many
  /// rows were selected.
  vtkIdType SelectIds(vtkIdList* ids);
  vtkIdType GetNumberOfSelectedRows() const;
  /// The stable ids of the selected rows, in row order.
  void GetSelectedIds(vtkIdList* ids) const;

protected:
  vtkLdiBranchTable();
  ~vtkLdiBranchTable() override;

private:
  vtkLdiBranchTable(const vtkLdiBranchTable&) = delete;
  void operator=(const vtkLdiBranchTable&) = delete;

  int ColorMap = 0;
  struct Internals;
  std::unique_ptr<Internals> Internal;
};

#endif
