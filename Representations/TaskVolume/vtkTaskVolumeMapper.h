// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class vtkTaskVolumeMapper
 * @brief Volume mapper of image data by task-based ray casting (blocks x
 * tiles, tree compositing, culling, priority scheduling: thesis 5.3).
 *
 * Uses the volume property's colour and scalar opacity functions (and its
 * unit distance, shading and Phong coefficients), the renderer's camera and
 * size. Of a multi-component array it renders what ParaView's Volume does:
 * the colour map's vector component or the magnitude (components mapped
 * together are refused with an error). The picture is drawn with the depth of each pixel's first
 * significant sample, so opaque geometry in the view hides it and is hidden
 * by it.
 *
 * Under MPI (pvbatch, pvserver) every rank renders the blocks of its own
 * piece and the tiles composite across ranks in visibility order; rank 0
 * draws the finished picture, the others draw nothing, so ParaView's depth
 * compositing (IceT) hands it on unchanged. Render is then collective:
 * every rank must enter it (the representation asks ParaView to render
 * empty images, turns Distributed on only where the view renders on all
 * ranks, and hands the bounds of the whole volume so no rank culls its
 * volume away).
 */
#ifndef vtkTaskVolumeMapper_h
#define vtkTaskVolumeMapper_h

#include "RaySuiteTaskVolumeRenderingModule.h"
#include "vtkVolumeMapper.h"

#include <memory>

namespace raysuite
{
namespace tv // (VTK's wrapper parses no nested namespace definition)
{
struct TaskVolumeOptions;
}
}

class RAYSUITETASKVOLUMERENDERING_EXPORT vtkTaskVolumeMapper : public vtkVolumeMapper
{
public:
  static vtkTaskVolumeMapper* New();
  vtkTypeMacro(vtkTaskVolumeMapper, vtkVolumeMapper);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Cells per block edge (offline: the brick file's); 0: automatic, per
  /// frame one of AutomaticBlockSizes (AutomaticBlockSize).
  vtkSetClampMacro(BlockSize, int, 0, 4096);
  vtkGetMacro(BlockSize, int);
  ///@{
  /// The knobs of raysuite::tv::TaskVolumeOptions (and its RayCastOptions),
  /// whose defaults are theirs: pixels per tile edge (1-8192); world units
  /// between samples, 0: the smallest spacing; skip blocks empty under the
  /// transfer function; cancel blocks behind saturated tiles; nearest tasks
  /// first; stop a ray at this accumulated opacity (0.5-1, 1: never).
  void SetTileSize(int value);
  int GetTileSize() const;
  void SetSampleDistance(double value);
  double GetSampleDistance() const;
  void SetSkipEmptyBlocks(bool value);
  bool GetSkipEmptyBlocks() const;
  void SetOpacityCulling(bool value);
  bool GetOpacityCulling() const;
  void SetPriorityScheduling(bool value);
  bool GetPriorityScheduling() const;
  void SetEarlyTermination(double value);
  double GetEarlyTermination() const;
  ///@}
  /// Chrome trace of every task of each frame to this file ("" or null: none).
  vtkSetStringMacro(TraceFile);
  vtkGetStringMacro(TraceFile);

  /// The last frame's work, totals over the ranks: blocks visible, blocks
  /// skipped empty, render tasks run, cancelled, samples, gradient
  /// evaluations, composite steps, bytes sent between ranks, and offline
  /// (input from the Task Volume Brick Reader) bricks read and their bytes.
  const vtkIdType* GetFrameCounters() const { return this->FrameCounters; }
  static constexpr int NumberOfFrameCounters = 10;

  /// Render across the ranks of ParaView's MPI controller (set by the
  /// representation where the view renders distributed), else alone.
  vtkSetMacro(Distributed, bool);
  vtkGetMacro(Distributed, bool);

  /// The bounds of the whole (distributed) volume, reported by GetBounds so
  /// that the renderer never culls one rank's piece (Render is collective).
  void SetWholeBounds(const double bounds[6]);
  using Superclass::GetBounds;
  double* GetBounds() override;

  void Render(vtkRenderer* renderer, vtkVolume* volume) override;
  void ReleaseGraphicsResources(vtkWindow*) override;

protected:
  vtkTaskVolumeMapper();
  ~vtkTaskVolumeMapper() override;

  int BlockSize = 0; ///< the one knob the core does not know: VolumeBlocks take a size
  /// The frame's knobs with the core's defaults; behind a pointer: the
  /// wrapped header sees no core header.
  std::unique_ptr<raysuite::tv::TaskVolumeOptions> Options;
  char* TraceFile = nullptr;
  vtkIdType FrameCounters[NumberOfFrameCounters] = {};
  double WholeBounds[6] = { 1, -1, 1, -1, 1, -1 };
  bool Distributed = false;

private:
  vtkTaskVolumeMapper(const vtkTaskVolumeMapper&) = delete;
  void operator=(const vtkTaskVolumeMapper&) = delete;
  struct Internals;
  std::unique_ptr<Internals> Internal;
};

#endif
