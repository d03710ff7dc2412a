// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class vtkTaskVolumeRepresentation
 * @brief ParaView's volume representation of image data with the Task
 * Volume mapper (blocks x tiles, thesis 5.3) instead of ParaView's own.
 *
 * Colour, opacity, scalar range, shading and the array to render come from
 * the display as for the Volume representation.
 *
 * Across ranks the mapper composites by itself and rank 0 hands ParaView
 * the finished picture with its depth: so this representation asks for
 * depth compositing, not ParaView's ordered compositing, and for empty
 * images to be rendered too (every rank must take part in a frame).
 */
#ifndef vtkTaskVolumeRepresentation_h
#define vtkTaskVolumeRepresentation_h

#include "RaySuiteTaskVolumeRenderingModule.h"
#include "vtkImageVolumeRepresentation.h"

class vtkTaskVolumeMapper;

class RAYSUITETASKVOLUMERENDERING_EXPORT vtkTaskVolumeRepresentation
  : public vtkImageVolumeRepresentation
{
public:
  static vtkTaskVolumeRepresentation* New();
  vtkTypeMacro(vtkTaskVolumeRepresentation, vtkImageVolumeRepresentation);

  void SetBlockSize(int);
  void SetTileSize(int);
  void SetSampleDistance(double);
  void SetSkipEmptyBlocks(bool);
  void SetOpacityCulling(bool);
  void SetPriorityScheduling(bool);
  void SetEarlyTermination(double);
  void SetTraceFile(const char*);
  /// See vtkTaskVolumeMapper::GetFrameCounters.
  vtkIdType* GetFrameCounters() VTK_SIZEHINT(10);

  int ProcessViewRequest(vtkInformationRequestKey* request_type, vtkInformation* inInfo,
    vtkInformation* outInfo) override;

protected:
  vtkTaskVolumeRepresentation();
  ~vtkTaskVolumeRepresentation() override;
  vtkTaskVolumeMapper* TaskMapper() const;

private:
  vtkTaskVolumeRepresentation(const vtkTaskVolumeRepresentation&) = delete;
  void operator=(const vtkTaskVolumeRepresentation&) = delete;
  vtkIdType Counters[10] = {};
};

#endif
