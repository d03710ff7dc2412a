// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class vtkFluidSurfaceRankCounters
 * @brief Every rank's share and work of a Fluid Surface display's last
 * frame, read where the rendering happened.
 *
 * A display's own properties are read on the client; in a client-server
 * session the server ranks render, so this probe lives on the server only
 * (its proxy has no client part) and answers from the server's first rank,
 * which gathers every rank's counters each frame. In pvpython:
 *   probe = servermanager.misc.FluidSurfaceRankCounters(Display=display)
 *   probe.UpdatePropertyInformation()
 *   json.loads(probe.GetProperty("RankCounters").GetData())
 */
#ifndef vtkFluidSurfaceRankCounters_h
#define vtkFluidSurfaceRankCounters_h

#include "RaySuiteFluidSurfaceRenderingModule.h"
#include "vtkObject.h"
#include "vtkWeakPointer.h"

class RAYSUITEFLUIDSURFACERENDERING_EXPORT vtkFluidSurfaceRankCounters : public vtkObject
{
public:
  static vtkFluidSurfaceRankCounters* New();
  vtkTypeMacro(vtkFluidSurfaceRankCounters, vtkObject);

  /// The display: a vtkFluidSurfaceRepresentation or a composite
  /// representation whose active one is.
  void SetDisplay(vtkObject* display);
  /// See vtkFluidSurfaceMapper::GetRankCounters; "[]" while the display is
  /// not rendered as Fluid Surface.
  const char* GetRankCounters();

protected:
  vtkFluidSurfaceRankCounters() = default;
  ~vtkFluidSurfaceRankCounters() override = default;

private:
  vtkFluidSurfaceRankCounters(const vtkFluidSurfaceRankCounters&) = delete;
  void operator=(const vtkFluidSurfaceRankCounters&) = delete;
  vtkWeakPointer<vtkObject> Display;
};

#endif
