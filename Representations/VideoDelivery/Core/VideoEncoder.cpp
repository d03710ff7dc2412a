#include "VideoEncoder.h"

#include "EncoderSelection.h"
#include "LibavError.h"

#include <algorithm>
#include <map>
#include <stdexcept>
#include <thread>

extern "C"
{
#include <libavcodec/avcodec.h>
#include <libavutil/hwcontext.h>
#include <libavutil/opt.h>
}

namespace raysuite::video
{
namespace
{

// A GOP no stream reaches: IDRs come only on request (new client, loss).
constexpr int InfiniteGop = 1 << 30;

bool StartsWith(const std::string& text, const char* prefix)
{
  return text.rfind(prefix, 0) == 0;
}

// x264/x265 preset names onto NVENC's p1 (fastest) .. p7 (slowest).
const char* NvencPreset(const std::string& preset)
{
  static const std::map<std::string, const char*> map{ { "ultrafast", "p1" }, { "superfast", "p2" },
    { "veryfast", "p3" }, { "faster", "p4" }, { "fast", "p4" }, { "medium", "p5" },
    { "slow", "p6" }, { "slower", "p7" }, { "veryslow", "p7" } };
  auto found = map.find(preset);
  return found == map.end() ? "p1" : found->second;
}

} // namespace

VideoEncoder::VideoEncoder(const EncoderSettings& settings, Warning warn)
  : Settings(settings)
{
  if (settings.Width <= 0 || settings.Height <= 0 || settings.Width % 2 || settings.Height % 2)
  {
    throw std::invalid_argument("video encoder: frame size must be even and positive, got " +
      std::to_string(settings.Width) + "x" + std::to_string(settings.Height));
  }
  if (settings.BitRate <= 0 || settings.FrameRate <= 0)
  {
    throw std::invalid_argument("video encoder: bit rate and frame rate must be positive");
  }
  QuietLibavLogOnce();
  Packet = av_packet_alloc();
  if (!Packet)
  {
    throw std::bad_alloc();
  }
  try
  {
    Name = SelectFirstThatOpens(
      EncoderCandidates(settings.Codec, settings.Encoder),
      [this](const std::string& name, std::string& reason) { return Open(name, reason); },
      [&warn](const std::string& name, const std::string& reason)
      {
        if (warn)
        {
          warn("video encoder " + name + " did not open (" + reason + "), trying the next one");
        }
      });
  }
  catch (...)
  {
    av_packet_free(&Packet);
    throw;
  }
}

VideoEncoder::~VideoEncoder()
{
  Close();
  av_packet_free(&Packet);
}

bool VideoEncoder::IsHardware() const
{
  return !StartsWith(Name, "lib");
}

void VideoEncoder::Close()
{
  avcodec_free_context(&Context);
  av_buffer_unref(&Device);
}

bool VideoEncoder::Open(const std::string& name, std::string& reason)
{
  const AVCodec* codec = avcodec_find_encoder_by_name(name.c_str());
  if (!codec)
  {
    reason = "not compiled in";
    return false;
  }
  Close();
  Context = avcodec_alloc_context3(codec);
  if (!Context)
  {
    throw std::bad_alloc();
  }
  const EncoderSettings& s = Settings;
  AVCodecContext& c = *Context;
  c.width = s.Width;
  c.height = s.Height;
  c.time_base = AVRational{ 1, s.FrameRate };
  c.framerate = AVRational{ s.FrameRate, 1 };
  c.bit_rate = s.BitRate;
  c.rc_max_rate = s.BitRate;
  // A VBV of one frame: a frame never waits behind the previous one's bits.
  c.rc_buffer_size = static_cast<int>(std::max<std::int64_t>(s.BitRate / s.FrameRate, 1));
  c.max_b_frames = 0;
  c.gop_size = InfiniteGop;
  c.thread_type = FF_THREAD_SLICE;
  c.thread_count =
    s.Threads > 0 ? s.Threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  c.pix_fmt = AV_PIX_FMT_YUV420P;
  c.color_range = AVCOL_RANGE_MPEG;
  c.colorspace = AVCOL_SPC_BT470BG;

  AVDictionary* raw = nullptr;
  const bool hevc = s.Codec == Codec::HEVC;
  if (name == "libx264")
  {
    av_dict_set(&raw, "preset", s.Preset.c_str(), 0);
    av_dict_set(&raw, "tune", "zerolatency", 0);
    av_dict_set(&raw, "forced-idr", "1", 0);
    av_dict_set(&raw, "x264-params",
      "scenecut=0:rc-lookahead=0:sync-lookahead=0:bframes=0:sliced-threads=1", 0);
  }
  else if (name == "libx265")
  {
    av_dict_set(&raw, "preset", s.Preset.c_str(), 0);
    av_dict_set(&raw, "tune", "zerolatency", 0);
    av_dict_set(&raw, "forced-idr", "1", 0);
    av_dict_set(&raw, "x265-params",
      "log-level=error:keyint=-1:scenecut=0:rc-lookahead=0:bframes=0:frame-threads=1:repeat-"
      "headers=1",
      0);
  }
  else if (StartsWith(name, hevc ? "hevc_nvenc" : "h264_nvenc"))
  {
    av_dict_set(&raw, "preset", NvencPreset(s.Preset), 0);
    av_dict_set(&raw, "tune", "ull", 0);
    av_dict_set(&raw, "rc", "cbr", 0);
    av_dict_set(&raw, "zerolatency", "1", 0);
    av_dict_set(&raw, "delay", "0", 0); // NVENC holds output back by default
    av_dict_set(&raw, "forced-idr", "1", 0);
  }
  else if (name.find("_vaapi") != std::string::npos || name.find("_qsv") != std::string::npos)
  {
    const bool vaapi = name.find("_vaapi") != std::string::npos;
    int status = av_hwdevice_ctx_create(
      &Device, vaapi ? AV_HWDEVICE_TYPE_VAAPI : AV_HWDEVICE_TYPE_QSV, nullptr, nullptr, 0);
    if (status < 0)
    {
      av_dict_free(&raw);
      reason =
        std::string("no ") + (vaapi ? "VAAPI" : "QSV") + " device: " + LibavErrorText(status);
      return false;
    }
    AVBufferRef* frames = av_hwframe_ctx_alloc(Device);
    if (!frames)
    {
      throw std::bad_alloc();
    }
    auto* framesContext = reinterpret_cast<AVHWFramesContext*>(frames->data);
    framesContext->format = vaapi ? AV_PIX_FMT_VAAPI : AV_PIX_FMT_QSV;
    framesContext->sw_format = AV_PIX_FMT_NV12;
    framesContext->width = s.Width;
    framesContext->height = s.Height;
    framesContext->initial_pool_size = 4;
    status = av_hwframe_ctx_init(frames);
    if (status < 0)
    {
      av_buffer_unref(&frames);
      av_dict_free(&raw);
      reason = "cannot create device frames: " + LibavErrorText(status);
      return false;
    }
    c.hw_frames_ctx = frames;
    c.pix_fmt = framesContext->format;
    if (vaapi)
    {
      av_dict_set(&raw, "rc_mode", "CBR", 0);
    }
    else
    {
      av_dict_set(&raw, "preset", "veryfast", 0);
      av_dict_set(&raw, "look_ahead", "0", 0);
      av_dict_set(&raw, "async_depth", "1", 0);
      av_dict_set(&raw, "forced_idr", "1", 0);
    }
  }
  int status = avcodec_open2(Context, codec, &raw);
  av_dict_free(&raw); // options the encoder did not take
  if (status < 0)
  {
    reason = LibavErrorText(status);
    Close();
    return false;
  }
  InputFormat = Device ? AV_PIX_FMT_NV12 : AV_PIX_FMT_YUV420P;
  return true;
}

EncodedFrame VideoEncoder::Encode(const AVFrame& frame, bool idr)
{
  if (frame.width != Settings.Width || frame.height != Settings.Height ||
    frame.format != InputFormat)
  {
    throw std::invalid_argument(
      "video encoder: frame does not match the stream's size or pixel format");
  }
  VideoFrame input(av_frame_alloc());
  if (!input)
  {
    throw std::bad_alloc();
  }
  int status = 0;
  if (Context->hw_frames_ctx)
  {
    status = av_hwframe_get_buffer(Context->hw_frames_ctx, input.get(), 0);
    if (status >= 0)
    {
      status = av_hwframe_transfer_data(input.get(), &frame, 0);
    }
  }
  else
  {
    status = av_frame_ref(input.get(), &frame);
  }
  if (status < 0)
  {
    throw std::runtime_error("video encoder: cannot take the frame: " + LibavErrorText(status));
  }
  input->pts = Count;
  input->pict_type = idr ? AV_PICTURE_TYPE_I : AV_PICTURE_TYPE_NONE;
  status = avcodec_send_frame(Context, input.get());
  if (status < 0)
  {
    throw std::runtime_error(Name + " refused a frame: " + LibavErrorText(status));
  }
  EncodedFrame out;
  out.Index = Count++;
  while ((status = avcodec_receive_packet(Context, Packet)) >= 0)
  {
    out.Data.insert(out.Data.end(), Packet->data, Packet->data + Packet->size);
    out.KeyFrame = out.KeyFrame || (Packet->flags & AV_PKT_FLAG_KEY);
    av_packet_unref(Packet);
  }
  if (status != AVERROR(EAGAIN) && status != AVERROR_EOF)
  {
    throw std::runtime_error(Name + " failed: " + LibavErrorText(status));
  }
  return out;
}

} // namespace raysuite::video
