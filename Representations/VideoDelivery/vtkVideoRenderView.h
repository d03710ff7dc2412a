// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class vtkVideoRenderView
 * @brief A render view whose server-to-client image delivery is video
 * (vtkVideoImageCompressor): lossy H.264/HEVC while interacting, lossless
 * LZ4 when interaction stops.
 *
 * ParaView creates its image compressors by a fixed list of class names in
 * vtkPVClientServerSynchronizedRenderers, so this view installs its own
 * compressor into the client-server synchronizer itself, on the client and on
 * the server's rank 0, whenever the CompressorConfig names it.
 */
#ifndef vtkVideoRenderView_h
#define vtkVideoRenderView_h

#include "RaySuiteVideoDeliveryModule.h"
#include "vtkNew.h"
#include "vtkPVRenderView.h"

#include <string>

class vtkVideoImageCompressor;

class RAYSUITEVIDEODELIVERY_EXPORT vtkVideoRenderView : public vtkPVRenderView
{
public:
  static vtkVideoRenderView* New();
  vtkTypeMacro(vtkVideoRenderView, vtkPVRenderView);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// "vtkVideoImageCompressor ..." installs the video compressor; any other
  /// configuration goes to ParaView's own compressors.
  void ConfigureCompressor(const char* configuration);

  ///@{ Video settings, on both sides of the connection.
  void SetVideoCodec(const char* codec);
  void SetVideoBitRate(double megabitsPerSecond);
  void SetVideoPreset(const char* preset);
  ///@}

  /// Hands the background colour to the compressor, then renders.
  void Render(bool interactive, bool skipRendering) override;

  /// See vtkVideoImageCompressor::GetFrameCounters (this side's).
  vtkIdType* GetVideoFrameCounters() VTK_SIZEHINT(5);
  /// The encoder (server side) or decoder (client side) in use.
  const char* GetVideoCodecInUse();

protected:
  vtkVideoRenderView();
  ~vtkVideoRenderView() override;

private:
  vtkVideoRenderView(const vtkVideoRenderView&) = delete;
  void operator=(const vtkVideoRenderView&) = delete;
  bool Install();

  vtkNew<vtkVideoImageCompressor> Compressor;
  vtkIdType NoCounters[5] = {};
  bool Installed = false;
};

#endif
