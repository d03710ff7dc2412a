// SPDX-License-Identifier: BSD-3-Clause
#include "vtkVideoImageCompressor.h"

#include "PixelConverter.h"
#include "Premultiplied.h"
#include "VideoDecoder.h"
#include "VideoEncoder.h"

#include "vtkLZ4Compressor.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkUnsignedCharArray.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <set>
#include <sstream>
#include <string>

extern "C"
{
#include <libavutil/pixfmt.h>
}

using namespace raysuite::video;

namespace
{
// Each compressed frame starts with this header (16 bytes).
constexpr std::uint32_t Magic = 0x43565352; // "RSVC"
enum Mode : std::uint8_t
{
  Video = 0,
  Lossless = 1
};
struct FrameHeader
{
  std::uint32_t Magic;
  std::uint8_t Mode, Codec, Key, Reserved;
  std::uint32_t Width, Height;
};
static_assert(sizeof(FrameHeader) == 16, "packed header");

double MsSince(std::chrono::steady_clock::time_point start)
{
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
    .count();
}
}

struct vtkVideoImageCompressor::Internals
{
  std::unique_ptr<VideoEncoder> Encoder;
  std::unique_ptr<PixelConverter> ToYuv;
  std::unique_ptr<VideoDecoder> Decoder;
  Codec DecoderCodec = Codec::H264;
  vtkNew<vtkLZ4Compressor> Lz4;
  std::vector<std::uint8_t> Padded; // even-sized copies for the 4:2:0 codecs
  // Each encoder/decoder warning once: a new image size opens a new stream,
  // which would repeat why the hardware encoder did not open.
  std::set<std::string> Warned;
};

vtkStandardNewMacro(vtkVideoImageCompressor);

vtkVideoImageCompressor::vtkVideoImageCompressor()
  : Internal(new Internals)
{
  this->Internal->Lz4->SetLossLessMode(1);
}

vtkVideoImageCompressor::~vtkVideoImageCompressor() = default;

void vtkVideoImageCompressor::SetCodec(const char* codec)
{
  const std::string name = codec ? codec : "h264";
  if (name != this->CodecName)
  {
    ParseCodec(name); // throws on a name that is neither
    this->CodecName = name;
    this->Internal->Encoder.reset();
    this->Modified();
  }
}

void vtkVideoImageCompressor::SetBitRate(double megabitsPerSecond)
{
  if (megabitsPerSecond > 0 && megabitsPerSecond != this->BitRate)
  {
    this->BitRate = megabitsPerSecond;
    this->Internal->Encoder.reset(); // the rate control restarts with an IDR
    this->Modified();
  }
}

void vtkVideoImageCompressor::SetPreset(const char* preset)
{
  const std::string name = preset && *preset ? preset : "ultrafast";
  if (name != this->Preset)
  {
    this->Preset = name;
    this->Internal->Encoder.reset();
    this->Modified();
  }
}

void vtkVideoImageCompressor::SetBackground(double r, double g, double b)
{
  this->Background[0] = r;
  this->Background[1] = g;
  this->Background[2] = b;
}

void vtkVideoImageCompressor::SetImageResolution(int width, int height)
{
  this->Width = width;
  this->Height = height;
}

vtkIdType* vtkVideoImageCompressor::GetFrameCounters()
{
  return this->Counters;
}

int vtkVideoImageCompressor::Compress()
{
  vtkUnsignedCharArray* input = this->Input;
  const int w = this->Width, h = this->Height;
  if (!input || w <= 0 || h <= 0 || input->GetNumberOfComponents() != 4 ||
    input->GetNumberOfTuples() < static_cast<vtkIdType>(w) * h)
  {
    vtkErrorMacro(<< "video compressor: expected " << w << "x" << h << " RGBA pixels");
    return 0;
  }
  const auto start = std::chrono::steady_clock::now();
  FrameHeader header{ Magic, this->LossLessMode ? Lossless : Video, 0, 0, 0,
    static_cast<std::uint32_t>(w), static_cast<std::uint32_t>(h) };
  Internals& in = *this->Internal;
  std::vector<std::uint8_t> payload;
  try
  {
    if (this->LossLessMode)
    {
      // ParaView's own LZ4 for the still frame: exact, and what users expect.
      vtkNew<vtkUnsignedCharArray> pixels;
      pixels->SetArray(input->GetPointer(0), static_cast<vtkIdType>(w) * h * 4, 1);
      in.Lz4->SetInput(pixels);
      if (in.Lz4->Compress() != VTK_OK)
      {
        vtkErrorMacro(<< "LZ4 compression of the lossless frame failed");
        return 0;
      }
      vtkUnsignedCharArray* out = in.Lz4->GetOutput();
      payload.assign(out->GetPointer(0), out->GetPointer(0) + out->GetNumberOfTuples());
      in.Lz4->SetInput(nullptr);
      ++this->Counters[1];
    }
    else
    {
      const int ew = (w + 1) & ~1, eh = (h + 1) & ~1;
      const Codec codec = ParseCodec(this->CodecName);
      if (!in.Encoder || in.Encoder->GetSettings().Width != ew ||
        in.Encoder->GetSettings().Height != eh)
      {
        EncoderSettings settings;
        settings.Codec = codec;
        settings.Width = ew;
        settings.Height = eh;
        settings.BitRate = static_cast<std::int64_t>(this->BitRate * 1e6);
        settings.Preset = this->Preset;
        in.Encoder = std::make_unique<VideoEncoder>(settings,
          [this](const std::string& warning)
          {
            if (this->Internal->Warned.insert(warning).second)
            {
              vtkWarningMacro(<< warning);
            }
          });
        in.ToYuv =
          std::make_unique<PixelConverter>(ew, eh, AV_PIX_FMT_RGBA, in.Encoder->InputPixelFormat());
        this->InUse = in.Encoder->EncoderName();
      }
      // An even-sized copy (edge pixels repeated), laid over the background.
      in.Padded.resize(static_cast<std::size_t>(ew) * eh * 4);
      const std::uint8_t* pixels = input->GetPointer(0);
      for (int j = 0; j < eh; ++j)
      {
        const std::uint8_t* from = pixels + static_cast<std::size_t>(std::min(j, h - 1)) * w * 4;
        std::uint8_t* to = in.Padded.data() + static_cast<std::size_t>(j) * ew * 4;
        std::memcpy(to, from, static_cast<std::size_t>(w) * 4);
        if (ew != w)
        {
          std::memcpy(to + 4 * w, from + 4 * (w - 1), 4);
        }
      }
      LayOverBackground(in.Padded.data(), ew, eh, ew * 4, this->Background);
      const std::uint8_t* rgba = in.Padded.data();
      VideoFrame source = WrapRgba(const_cast<std::uint8_t*>(rgba), ew, eh, ew * 4);
      VideoFrame yuv = in.ToYuv->Convert(*source);
      EncodedFrame encoded = in.Encoder->Encode(*yuv);
      header.Codec = static_cast<std::uint8_t>(codec);
      header.Key = encoded.KeyFrame;
      payload = std::move(encoded.Data);
      ++this->Counters[0];
      this->Counters[2] += encoded.KeyFrame;
    }
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< "video compression failed: " << e.what());
    return 0;
  }
  this->Output->SetNumberOfComponents(1);
  this->Output->SetNumberOfTuples(static_cast<vtkIdType>(sizeof(header) + payload.size()));
  std::memcpy(this->Output->GetPointer(0), &header, sizeof(header));
  std::memcpy(this->Output->GetPointer(sizeof(header)), payload.data(), payload.size());
  this->Counters[3] += this->Output->GetNumberOfTuples();
  this->Counters[4] = static_cast<vtkIdType>(MsSince(start) * 1000);
  return 1;
}

int vtkVideoImageCompressor::Decompress()
{
  vtkUnsignedCharArray* input = this->Input;
  vtkUnsignedCharArray* output = this->Output;
  FrameHeader header{};
  if (!input || !output || input->GetNumberOfTuples() * input->GetNumberOfComponents() < 16)
  {
    vtkErrorMacro(<< "video decompressor: no frame");
    return 0;
  }
  std::memcpy(&header, input->GetPointer(0), sizeof(header));
  const int w = static_cast<int>(header.Width), h = static_cast<int>(header.Height);
  const vtkIdType bytes = input->GetNumberOfTuples() * input->GetNumberOfComponents();
  if (header.Magic != Magic || header.Mode > Lossless || header.Codec > 1 || w <= 0 || h <= 0 ||
    output->GetNumberOfComponents() != 4 ||
    output->GetNumberOfTuples() < static_cast<vtkIdType>(w) * h)
  {
    vtkErrorMacro(
      << "video decompressor: not a RaySuite video frame, or the image buffer is too small");
    return 0;
  }
  const auto start = std::chrono::steady_clock::now();
  Internals& in = *this->Internal;
  try
  {
    if (header.Mode == Lossless)
    {
      vtkNew<vtkUnsignedCharArray> compressed, pixels;
      compressed->SetArray(input->GetPointer(16), bytes - 16, 1);
      pixels->SetArray(output->GetPointer(0), static_cast<vtkIdType>(w) * h * 4, 1);
      in.Lz4->SetInput(compressed);
      in.Lz4->SetOutput(pixels);
      const int status = in.Lz4->Decompress();
      in.Lz4->SetInput(nullptr);
      if (status != VTK_OK)
      {
        vtkErrorMacro(<< "LZ4 decompression of the lossless frame failed");
        return 0;
      }
      ++this->Counters[1];
    }
    else
    {
      const Codec codec = static_cast<Codec>(header.Codec);
      if (!in.Decoder || in.DecoderCodec != codec)
      {
        in.Decoder = std::make_unique<VideoDecoder>(codec, std::string(),
          [this](const std::string& warning)
          {
            if (this->Internal->Warned.insert(warning).second)
            {
              vtkWarningMacro(<< warning);
            }
          });
        in.DecoderCodec = codec;
        this->InUse = in.Decoder->DecoderName();
      }
      VideoFrame picture =
        in.Decoder->Decode(input->GetPointer(16), static_cast<std::size_t>(bytes - 16));
      if (!picture)
      {
        vtkErrorMacro(<< "video decompressor: the decoder gave no picture for this frame");
        return 0;
      }
      if (picture->width == w && picture->height == h)
      {
        in.Decoder->ToRgba(*picture, output->GetPointer(0), w * 4);
      }
      else
      {
        in.Padded.resize(static_cast<std::size_t>(picture->width) * picture->height * 4);
        in.Decoder->ToRgba(*picture, in.Padded.data(), picture->width * 4);
        for (int j = 0; j < h && j < picture->height; ++j)
        {
          std::memcpy(output->GetPointer(static_cast<vtkIdType>(j) * w * 4),
            in.Padded.data() + static_cast<std::size_t>(j) * picture->width * 4,
            static_cast<std::size_t>(w) * 4);
        }
      }
      ++this->Counters[0];
      this->Counters[2] += header.Key;
    }
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< "video decompression failed: " << e.what());
    return 0;
  }
  this->Counters[3] += bytes;
  this->Counters[4] = static_cast<vtkIdType>(MsSince(start) * 1000);
  return 1;
}

const char* vtkVideoImageCompressor::SaveConfiguration()
{
  std::ostringstream s;
  s << this->GetClassName() << " " << this->LossLessMode << " " << this->CodecName << " "
    << this->BitRate << " " << this->Preset;
  this->SetConfiguration(s.str().c_str());
  return this->Configuration;
}

const char* vtkVideoImageCompressor::RestoreConfiguration(const char* stream)
{
  stream = this->Superclass::RestoreConfiguration(stream);
  if (!stream)
  {
    return nullptr;
  }
  std::istringstream s(stream);
  std::string codec, preset;
  double bitRate = this->BitRate;
  if (s >> codec >> bitRate >> preset)
  {
    try
    {
      this->SetCodec(codec.c_str());
    }
    catch (const std::exception& e)
    {
      vtkErrorMacro(<< e.what());
      return nullptr;
    }
    this->SetBitRate(bitRate);
    this->SetPreset(preset.c_str());
  }
  return stream + (s.tellg() < 0 ? std::strlen(stream) : static_cast<std::size_t>(s.tellg()));
}

void vtkVideoImageCompressor::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Codec: " << this->CodecName << " BitRate: " << this->BitRate
     << " Preset: " << this->Preset << "\n";
}
