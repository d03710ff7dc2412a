// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class vtkTaskVolumeFrameCounters
 * @brief The last frame's work of a Task Volume display, read where the
 * rendering happened.
 *
 * A display's own FrameCounters property is read on the client; in a
 * client-server session the client renders nothing, so this probe lives on
 * the server only (its proxy has no client part) and its FrameCounters
 * come from the server's first rank, which holds the totals over all ranks.
 * In pvpython:
 *   probe = servermanager.misc.TaskVolumeFrameCounters(Display=display)
 *   probe.UpdatePropertyInformation(); probe.FrameCounters
 */
#ifndef vtkTaskVolumeFrameCounters_h
#define vtkTaskVolumeFrameCounters_h

#include "RaySuiteTaskVolumeRenderingModule.h"
#include "vtkObject.h"
#include "vtkWeakPointer.h"

class RAYSUITETASKVOLUMERENDERING_EXPORT vtkTaskVolumeFrameCounters : public vtkObject
{
public:
  static vtkTaskVolumeFrameCounters* New();
  vtkTypeMacro(vtkTaskVolumeFrameCounters, vtkObject);

  /// The display: a vtkTaskVolumeRepresentation or a composite
  /// representation whose active one is.
  void SetDisplay(vtkObject* display);
  /// See vtkTaskVolumeMapper::GetFrameCounters; zeros while the display is
  /// not rendered as Task Volume.
  vtkIdType* GetFrameCounters() VTK_SIZEHINT(10);

protected:
  vtkTaskVolumeFrameCounters() = default;
  ~vtkTaskVolumeFrameCounters() override = default;

private:
  vtkTaskVolumeFrameCounters(const vtkTaskVolumeFrameCounters&) = delete;
  void operator=(const vtkTaskVolumeFrameCounters&) = delete;
  vtkWeakPointer<vtkObject> Display;
  vtkIdType Counters[10] = {};
};

#endif
