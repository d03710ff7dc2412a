// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class vtkContourTreeSegmentation
 * @brief Contour tree, branch decomposition and simplification of an image's
 * point scalars (thesis 4.4), as a segmentation.
 *
 * Input: vtkImageData with a one-component point scalar array of any numeric
 * type (input array 0). The contour tree is that of the piecewise-linear
 * interpolant on the Freudenthal triangulation, ties broken by vertex index.
 * Outputs:
 * - port 0: the image with point arrays `BranchId` (after simplification;
 *   the smallest unsigned type that holds the largest id), `UnsimplifiedBranchId`
 *   and `ArcId` (superarc), and the tree in field data (`ContourTree*`,
 *   `Branch*` arrays) so that a writer downstream needs nothing else;
 * - port 1: a table with one row per branch (id, parent, saddle and extremum
 *   vertex, value and position, persistence, volume, depth, kept);
 * - port 2: the tree as polydata: critical points as vertices at their
 *   positions, superarcs as lines.
 * With data split over MPI ranks, each rank keeps only its own piece: it
 * reduces its piece's join and split trees to its boundary and critical
 * vertices, the ranks exchange those, and each glues them to its piece to
 * get the global tree and its own vertices' labels (equal to one rank's;
 * Documentation/ContourTreeDepthImages.md). Field data array
 * `ContourTreeRankCounters` gives per rank what it held and exchanged.
 * Ports 1 and 2 are filled on rank 0 only, so ParaView's reduction does not
 * repeat rows.
 */
#ifndef vtkContourTreeSegmentation_h
#define vtkContourTreeSegmentation_h

#include "RaySuiteContourTreeDepthImagesModule.h"
#include "vtkImageAlgorithm.h"

#include <string>

class vtkDataArray;
class vtkMultiProcessController;

class RAYSUITECONTOURTREEDEPTHIMAGES_EXPORT vtkContourTreeSegmentation : public vtkImageAlgorithm
{
public:
  static vtkContourTreeSegmentation* New();
  vtkTypeMacro(vtkContourTreeSegmentation, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum Measures
  {
    PERSISTENCE = 0,
    VOLUME = 1
  };
  enum ThresholdModes
  {
    ABSOLUTE = 0, ///< in scalar units
    RELATIVE = 1  ///< fraction of the scalar range
  };

  ///@{
  /// Branches kept at most, the root included (thesis: 256); 0 = all.
  vtkSetClampMacro(MaximumBranches, int, 0, VTK_INT_MAX);
  vtkGetMacro(MaximumBranches, int);
  ///@}
  ///@{
  /// Order in which branches are kept: by persistence or by volume (vertices
  /// of the branch and its descendants). Equal keys: shallower first.
  vtkSetClampMacro(SortBy, int, PERSISTENCE, VOLUME);
  vtkGetMacro(SortBy, int);
  ///@}
  ///@{
  /// Branches less persistent are discarded; in scalar units (ABSOLUTE) or
  /// as a fraction of the scalar range (RELATIVE).
  vtkSetClampMacro(PersistenceThreshold, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(PersistenceThreshold, double);
  vtkSetClampMacro(PersistenceThresholdMode, int, ABSOLUTE, RELATIVE);
  vtkGetMacro(PersistenceThresholdMode, int);
  ///@}
  ///@{
  /// Branches with fewer vertices (with their descendants) are discarded.
  vtkSetClampMacro(VolumeThreshold, vtkIdType, 0, VTK_ID_MAX);
  vtkGetMacro(VolumeThreshold, vtkIdType);
  ///@}
  ///@{
  /// Keep only branches whose saddle-extremum range meets ValueRange.
  vtkSetMacro(SelectValueRange, bool);
  vtkGetMacro(SelectValueRange, bool);
  vtkBooleanMacro(SelectValueRange, bool);
  vtkSetVector2Macro(ValueRange, double);
  vtkGetVector2Macro(ValueRange, double);
  ///@}

  ///@{
  /// Ranks to gather pieces over (default: the global controller).
  void SetController(vtkMultiProcessController*);
  vtkGetObjectMacro(Controller, vtkMultiProcessController);
  ///@}

protected:
  vtkContourTreeSegmentation();
  ~vtkContourTreeSegmentation() override;

  int FillOutputPortInformation(int port, vtkInformation* info) override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  /// The scalars to segment, or the error message that rejects the input.
  std::string CheckInput(
    vtkImageData* input, vtkInformationVector** inputVector, vtkDataArray*& scalars);

  // The simplification's knobs take their defaults from the core's
  // SimplificationOptions in the constructor (one default per knob).
  int MaximumBranches;
  int SortBy = PERSISTENCE;
  double PersistenceThreshold;
  int PersistenceThresholdMode = ABSOLUTE;
  vtkIdType VolumeThreshold;
  bool SelectValueRange;
  double ValueRange[2] = { 0.0, 1.0 };
  vtkMultiProcessController* Controller = nullptr;

private:
  vtkContourTreeSegmentation(const vtkContourTreeSegmentation&) = delete;
  void operator=(const vtkContourTreeSegmentation&) = delete;
};

#endif
