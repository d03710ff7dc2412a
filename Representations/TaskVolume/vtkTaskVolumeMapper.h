// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class vtkTaskVolumeMapper
 * @brief Volume mapper of image data by task-based ray casting (blocks x
 * tiles, tree compositing, culling, priority scheduling: thesis 5.3).
 *
 * Uses the volume property's colour and scalar opacity functions (and its
 * unit distance, shading and Phong coefficients), the renderer's camera and
 * size. The picture is drawn with the depth of each pixel's first
 * significant sample, so opaque geometry in the view hides it and is hidden
 * by it. One process: the blocks of the local piece.
 */
#ifndef vtkTaskVolumeMapper_h
#define vtkTaskVolumeMapper_h

#include "RaySuiteTaskVolumeRenderingModule.h"
#include "vtkVolumeMapper.h"

#include <memory>


class RAYSUITETASKVOLUMERENDERING_EXPORT vtkTaskVolumeMapper : public vtkVolumeMapper
{
public:
  static vtkTaskVolumeMapper* New();
  vtkTypeMacro(vtkTaskVolumeMapper, vtkVolumeMapper);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Cells per block edge.
  vtkSetClampMacro(BlockSize, int, 1, 4096);
  vtkGetMacro(BlockSize, int);
  /// Pixels per tile edge.
  vtkSetClampMacro(TileSize, int, 1, 8192);
  vtkGetMacro(TileSize, int);
  /// World units between samples; 0: the smallest spacing.
  vtkSetClampMacro(SampleDistance, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(SampleDistance, double);
  vtkSetMacro(SkipEmptyBlocks, bool);
  vtkGetMacro(SkipEmptyBlocks, bool);
  vtkSetMacro(OpacityCulling, bool);
  vtkGetMacro(OpacityCulling, bool);
  vtkSetMacro(PriorityScheduling, bool);
  vtkGetMacro(PriorityScheduling, bool);
  /// Stop a ray at this accumulated opacity (1: never).
  vtkSetClampMacro(EarlyTermination, double, 0.5, 1.0);
  vtkGetMacro(EarlyTermination, double);
  /// Chrome trace of every task of each frame to this file ("" or null: none).
  vtkSetStringMacro(TraceFile);
  vtkGetStringMacro(TraceFile);

  /// The last frame's work: blocks visible, blocks skipped empty, render
  /// tasks run, cancelled, samples, gradient evaluations, composite steps.
  const vtkIdType* GetFrameCounters() const { return this->FrameCounters; }

  void Render(vtkRenderer* renderer, vtkVolume* volume) override;
  void ReleaseGraphicsResources(vtkWindow*) override;

protected:
  vtkTaskVolumeMapper();
  ~vtkTaskVolumeMapper() override;

  int BlockSize = 32;
  int TileSize = 64;
  double SampleDistance = 0.0;
  bool SkipEmptyBlocks = true;
  bool OpacityCulling = true;
  bool PriorityScheduling = true;
  double EarlyTermination = 0.99;
  char* TraceFile = nullptr;
  vtkIdType FrameCounters[7] = { 0, 0, 0, 0, 0, 0, 0 };

private:
  vtkTaskVolumeMapper(const vtkTaskVolumeMapper&) = delete;
  void operator=(const vtkTaskVolumeMapper&) = delete;
  struct Internals;
  std::unique_ptr<Internals> Internal;
};

#endif
