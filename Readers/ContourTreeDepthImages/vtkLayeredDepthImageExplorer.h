// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class vtkLayeredDepthImageExplorer
 * @brief Selects, simplifies and composites the branches of a layered depth
 * image (thesis 4.7): the LDI Explorer.
 *
 * Input and output are layered depth images (vtkLayeredDepthImageData), so
 * explorers stack: each applies one step, and ParaView's undo or deleting
 * the last explorer takes a step back. A step selects branches (all, by id,
 * by value range, or the most persistent / largest N) and then shows only
 * them, highlights them, or simplifies: discarded branches are replaced in
 * every fragment by their nearest kept ancestor and a pixel's consecutive
 * fragments of one branch merge into the closest. The picture (`RGBA`) is
 * composited front to back with Phong shading from the stored normals,
 * colours by the branches' mean value and angle-based view-dependent
 * transparency. Output port 1 lists the fragments along the ray of
 * PickPixel (depth, branch, its persistence, value range and volume).
 */
#ifndef vtkLayeredDepthImageExplorer_h
#define vtkLayeredDepthImageExplorer_h

#include "RaySuiteContourTreeDepthImagesReadersModule.h"
#include "vtkImageAlgorithm.h"

#include <memory>
#include <vector>

class RAYSUITECONTOURTREEDEPTHIMAGESREADERS_EXPORT vtkLayeredDepthImageExplorer
  : public vtkImageAlgorithm
{
public:
  static vtkLayeredDepthImageExplorer* New();
  vtkTypeMacro(vtkLayeredDepthImageExplorer, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum SelectionModes
  {
    ALL = 0,
    IDS = 1,
    VALUE_RANGE = 2,
    MOST_PERSISTENT = 3,
    LARGEST = 4
  };
  enum Actions
  {
    SHOW = 0,      ///< selected branches drawn, others hidden
    HIGHLIGHT = 1, ///< selected branches in the highlight colour
    SIMPLIFY = 2   ///< only selected branches (and their ancestors) stay
  };
  vtkSetClampMacro(SelectionMode, int, ALL, LARGEST);
  vtkGetMacro(SelectionMode, int);
  vtkSetClampMacro(Action, int, SHOW, SIMPLIFY);
  vtkGetMacro(Action, int);
  /// Stable branch ids (the bundle's Id column) for SelectionMode IDS.
  void AddBranchId(vtkIdType id);
  void RemoveAllBranchIds();
  vtkSetVector2Macro(ValueRange, double);
  vtkGetVector2Macro(ValueRange, double);
  /// N of MOST_PERSISTENT / LARGEST, the root included.
  vtkSetClampMacro(SelectionCount, int, 1, VTK_INT_MAX);
  vtkGetMacro(SelectionCount, int);

  vtkSetClampMacro(Opacity, double, 0.0, 1.0);
  vtkGetMacro(Opacity, double);
  vtkSetMacro(ViewDependentTransparency, bool);
  vtkGetMacro(ViewDependentTransparency, bool);
  /// The root branch (the region around everything, e.g. the background of a jet) drawn too.
  vtkSetMacro(ShowRootBranch, bool);
  vtkGetMacro(ShowRootBranch, bool);
  /// 0 HSV (thesis), 1 Cool to Warm.
  vtkSetClampMacro(ColorMap, int, 0, 1);
  vtkGetMacro(ColorMap, int);
  /// A colour chosen for one branch (stable id), over the colour map; the
  /// highlight colour still wins for highlighted branches.
  void AddBranchColor(double id, double r, double g, double b);
  void RemoveAllBranchColors();
  vtkSetVector3Macro(HighlightColor, double);
  vtkGetVector3Macro(HighlightColor, double);
  vtkSetVector3Macro(Background, double);
  vtkGetVector3Macro(Background, double);
  vtkSetClampMacro(Ambient, double, 0.0, 1.0);
  vtkGetMacro(Ambient, double);
  vtkSetClampMacro(Diffuse, double, 0.0, 1.0);
  vtkGetMacro(Diffuse, double);
  vtkSetClampMacro(Specular, double, 0.0, 1.0);
  vtkGetMacro(Specular, double);
  vtkSetClampMacro(SpecularPower, double, 1.0, 128.0);
  vtkGetMacro(SpecularPower, double);
  /// Pixel whose ray port 1 lists; (-1, -1) = none.
  vtkSetVector2Macro(PickPixel, int);
  vtkGetVector2Macro(PickPixel, int);

  /// Seconds the last compositing took (benchmarks).
  vtkGetMacro(CompositeSeconds, double);

protected:
  vtkLayeredDepthImageExplorer();
  ~vtkLayeredDepthImageExplorer() override;
  int FillOutputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int SelectionMode = ALL;
  int Action = SHOW;
  std::vector<vtkIdType> BranchIds;
  double ValueRange[2] = { 0, 1 };
  int SelectionCount = 16;
  double Opacity = 0.5;
  bool ViewDependentTransparency = true;
  bool ShowRootBranch = false;
  int ColorMap = 0;
  double HighlightColor[3] = { 1, 1, 0 };
  double Background[3] = { 0.32, 0.34, 0.43 };
  double Ambient = 0.25, Diffuse = 0.7, Specular = 0.25, SpecularPower = 24;
  int PickPixel[2] = { -1, -1 };
  double CompositeSeconds = 0;

private:
  vtkLayeredDepthImageExplorer(const vtkLayeredDepthImageExplorer&) = delete;
  void operator=(const vtkLayeredDepthImageExplorer&) = delete;
  struct Internals;
  std::unique_ptr<Internals> Internal;
};

#endif
