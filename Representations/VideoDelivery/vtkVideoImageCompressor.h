// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class vtkVideoImageCompressor
 * @brief ParaView image compressor that delivers remote-rendered frames as
 * H.264/HEVC video while the user interacts, and a lossless (LZ4) frame when
 * interaction stops.
 *
 * ParaView calls Compress on the server's rank 0 and Decompress on the
 * client, once per delivered frame and in order, with LossLessMode set for
 * still renders. The encoder and decoder keep their state between frames (a
 * video stream), are re-created when the image size changes (image reduction
 * while interacting) and skip lossless frames, which travel as LZ4.
 * Configuration string: "vtkVideoImageCompressor LOSSLESS CODEC BITRATE_MBPS
 * PRESET", e.g. "vtkVideoImageCompressor 0 h264 16 ultrafast".
 */
#ifndef vtkVideoImageCompressor_h
#define vtkVideoImageCompressor_h

#include "RaySuiteVideoDeliveryModule.h"
#include "vtkImageCompressor.h"

#include <memory>
#include <string>

class RAYSUITEVIDEODELIVERY_EXPORT vtkVideoImageCompressor : public vtkImageCompressor
{
public:
  static vtkVideoImageCompressor* New();
  vtkTypeMacro(vtkVideoImageCompressor, vtkImageCompressor);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  int Compress() override;
  int Decompress() override;
  void SetImageResolution(int width, int height) override;

  ///@{ "h264" or "hevc"; Mb/s at 60 Hz; x264 preset (NVENC maps it).
  void SetCodec(const char* codec);
  const char* GetCodec() const { return this->CodecName.c_str(); }
  void SetBitRate(double megabitsPerSecond);
  vtkGetMacro(BitRate, double);
  void SetPreset(const char* preset);
  ///@}

  /// The colour the picture is laid over before a video encode: video has no
  /// alpha, and ParaView's server pictures leave the background transparent
  /// for the client to fill (lossless frames keep their alpha).
  void SetBackground(double r, double g, double b);

  /// Video frames, lossless frames, key frames, bytes out (or in, on the
  /// client), and the last frame's encode or decode milliseconds x 1000.
  vtkIdType* GetFrameCounters() VTK_SIZEHINT(5);
  /// The encoder (server) or decoder (client) in use.
  const char* GetCodecInUse() const { return this->InUse.c_str(); }

  using vtkImageCompressor::RestoreConfiguration;
  using vtkImageCompressor::SaveConfiguration;
  const char* SaveConfiguration() override;
  const char* RestoreConfiguration(const char* stream) override;

protected:
  vtkVideoImageCompressor();
  ~vtkVideoImageCompressor() override;

private:
  vtkVideoImageCompressor(const vtkVideoImageCompressor&) = delete;
  void operator=(const vtkVideoImageCompressor&) = delete;

  struct Internals;
  std::unique_ptr<Internals> Internal;
  std::string CodecName = "h264";
  std::string Preset = "ultrafast";
  double BitRate = 16;
  int Width = 0, Height = 0;
  double Background[3] = { 0, 0, 0 };
  vtkIdType Counters[5] = {};
  std::string InUse;
};

#endif
