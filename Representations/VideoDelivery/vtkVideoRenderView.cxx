// SPDX-License-Identifier: BSD-3-Clause
#include "vtkVideoRenderView.h"

#include "vtkObjectFactory.h"
#include "vtkPVClientServerSynchronizedRenderers.h"
#include "vtkPVSynchronizedRenderer.h"
#include "vtkRenderer.h"
#include "vtkVideoImageCompressor.h"

#include <cstring>

vtkStandardNewMacro(vtkVideoRenderView);

namespace
{
// SetCompressor is protected in vtkPVClientServerSynchronizedRenderers; a
// pointer to it, formed in a derived class, is the sanctioned way in.
struct CompressorAccess : vtkPVClientServerSynchronizedRenderers
{
  static void Install(
    vtkPVClientServerSynchronizedRenderers* target, vtkImageCompressor* compressor)
  {
    (target->*(&CompressorAccess::SetCompressor))(compressor);
  }
};
}

vtkVideoRenderView::vtkVideoRenderView() = default;
vtkVideoRenderView::~vtkVideoRenderView() = default;

bool vtkVideoRenderView::Install()
{
  // Client and server rank 0 have a client-server synchronizer; builtin
  // sessions and the other ranks have none (nothing is delivered there).
  auto* synchronizer = this->SynchronizedRenderers
    ? vtkPVClientServerSynchronizedRenderers::SafeDownCast(
        this->SynchronizedRenderers->GetCSSynchronizer())
    : nullptr;
  if (!synchronizer)
  {
    return false;
  }
  CompressorAccess::Install(synchronizer, this->Compressor);
  this->Installed = true;
  return true;
}

void vtkVideoRenderView::ConfigureCompressor(const char* configuration)
{
  if (configuration && std::strncmp(configuration, "vtkVideoImageCompressor", 23) == 0)
  {
    if (this->Compressor->RestoreConfiguration(configuration))
    {
      this->Install();
    }
    return;
  }
  this->Installed = false;
  this->Superclass::ConfigureCompressor(configuration);
}

void vtkVideoRenderView::Render(bool interactive, bool skipRendering)
{
  double* background = this->GetRenderer()->GetBackground();
  this->Compressor->SetBackground(background[0], background[1], background[2]);
  this->Superclass::Render(interactive, skipRendering);
}

void vtkVideoRenderView::SetVideoCodec(const char* codec)
{
  try
  {
    this->Compressor->SetCodec(codec);
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< e.what());
  }
}

void vtkVideoRenderView::SetVideoBitRate(double megabitsPerSecond)
{
  this->Compressor->SetBitRate(megabitsPerSecond);
}

void vtkVideoRenderView::SetVideoPreset(const char* preset)
{
  this->Compressor->SetPreset(preset);
}

vtkIdType* vtkVideoRenderView::GetVideoFrameCounters()
{
  return this->Installed ? this->Compressor->GetFrameCounters() : this->NoCounters;
}

const char* vtkVideoRenderView::GetVideoCodecInUse()
{
  return this->Compressor->GetCodecInUse();
}

void vtkVideoRenderView::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Video compressor installed: " << this->Installed << "\n";
}
