// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class vtkTaskVolumeRepresentation
 * @brief ParaView's volume representation of image data with the Task
 * Volume mapper (blocks x tiles, thesis 5.3) instead of ParaView's own.
 *
 * Colour, opacity, scalar range, shading and the array to render come from
 * the display as for the Volume representation.
 */
#ifndef vtkTaskVolumeRepresentation_h
#define vtkTaskVolumeRepresentation_h

#include "RaySuiteTaskVolumeRenderingModule.h"
#include "vtkImageVolumeRepresentation.h"

class vtkTaskVolumeMapper;

class RAYSUITETASKVOLUMERENDERING_EXPORT vtkTaskVolumeRepresentation : public vtkImageVolumeRepresentation
{
public:
  static vtkTaskVolumeRepresentation* New();
  vtkTypeMacro(vtkTaskVolumeRepresentation, vtkImageVolumeRepresentation);

  void SetBlockSize(int);
  void SetTileSize(int);
  void SetTaskSampleDistance(double);
  void SetSkipEmptyBlocks(bool);
  void SetOpacityCulling(bool);
  void SetPriorityScheduling(bool);
  void SetEarlyTermination(double);
  void SetTraceFile(const char*);
  /// See vtkTaskVolumeMapper::GetFrameCounters.
  vtkIdType* GetFrameCounters() VTK_SIZEHINT(7);

protected:
  vtkTaskVolumeRepresentation();
  ~vtkTaskVolumeRepresentation() override;
  vtkTaskVolumeMapper* TaskMapper() const;

private:
  vtkTaskVolumeRepresentation(const vtkTaskVolumeRepresentation&) = delete;
  void operator=(const vtkTaskVolumeRepresentation&) = delete;
  vtkIdType Counters[7] = { 0, 0, 0, 0, 0, 0, 0 };
};

#endif
