// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class vtkTaskVolumeBrickReader
 * @brief Opens a Task Volume brick file (.tvb) for offline rendering.
 *
 * The output is the file's preview, the volume at the bricks' corners (one
 * vertex per brick corner, over the same bounds as the volume), with the
 * volume's array name, so any representation can show it; field data
 * "TaskVolumeBrickFile" names the file. Rendered as Task Volume, the
 * full-resolution bricks are read on demand while rendering (I/O tasks
 * overlapping render tasks), and only the visible non-empty ones; with
 * several ranks each reads the bricks of its piece of the preview. No brick
 * is read here. ValueRange: the finite range of the whole volume (for the
 * transfer function; NaN and infinite voxels never widen it, they render as
 * in memory: NaN transparent, infinities at the transfer function's ends);
 * NonFiniteValues: how many voxels are NaN or infinite.
 */
#ifndef vtkTaskVolumeBrickReader_h
#define vtkTaskVolumeBrickReader_h

#include "RaySuiteTaskVolumeRenderingModule.h"
#include "vtkImageAlgorithm.h"

#include <memory>

class RAYSUITETASKVOLUMERENDERING_EXPORT vtkTaskVolumeBrickReader : public vtkImageAlgorithm
{
public:
  static vtkTaskVolumeBrickReader* New();
  vtkTypeMacro(vtkTaskVolumeBrickReader, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  vtkSetStringMacro(FileName);
  vtkGetStringMacro(FileName);
  /// Finite range of the whole volume (after the information pass).
  vtkGetVector2Macro(ValueRange, double);
  /// NaN and infinite voxels of the whole volume (-1: the file predates the
  /// count).
  vtkGetMacro(NonFiniteValues, vtkIdType);
  /// Name of the field data array that carries the file name.
  static const char* FileArrayName() { return "TaskVolumeBrickFile"; }

protected:
  vtkTaskVolumeBrickReader();
  ~vtkTaskVolumeBrickReader() override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  char* FileName = nullptr;
  double ValueRange[2] = { 0, 1 };
  vtkIdType NonFiniteValues = -1;

private:
  vtkTaskVolumeBrickReader(const vtkTaskVolumeBrickReader&) = delete;
  void operator=(const vtkTaskVolumeBrickReader&) = delete;
  struct Internals;
  std::unique_ptr<Internals> Internal;
};

#endif
