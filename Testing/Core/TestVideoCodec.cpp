// Encoder selection, RGBA <-> YUV, H.264/HEVC round trips through libavcodec,
// SSIM/PSNR against analytic values, the fMP4 wrapper.
#include "EncoderSelection.h"
#include "ImageQuality.h"
#include "Mp4Fragmenter.h"
#include "PixelConverter.h"
#include "Premultiplied.h"
#include "VideoDecoder.h"
#include "VideoEncoder.h"
#include "VideoFixtures.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

extern "C"
{
#include <libavformat/avformat.h>
#include <libavutil/pixfmt.h>
#include <libswscale/swscale.h>
}

using namespace raysuite::video;
using raysuite::video::testing::ExpectWrongPicturesFail;
using raysuite::video::testing::RenderedLikeFrame;

TEST(VideoCodec, CandidatesAreHardwareFirstSoftwareLast)
{
  unsetenv("RAYSUITE_VIDEO_ENCODER");
  EXPECT_EQ(EncoderCandidates(Codec::H264),
    (std::vector<std::string>{ "h264_nvenc", "h264_vaapi", "h264_qsv", "libx264" }));
  EXPECT_EQ(EncoderCandidates(Codec::HEVC),
    (std::vector<std::string>{ "hevc_nvenc", "hevc_vaapi", "hevc_qsv", "libx265" }));
  EXPECT_EQ(EncoderCandidates(Codec::H264, "h264_vaapi"),
    (std::vector<std::string>{ "h264_vaapi", "libx264" }));
  EXPECT_EQ(EncoderCandidates(Codec::H264, "libx264"), (std::vector<std::string>{ "libx264" }));
  setenv("RAYSUITE_VIDEO_ENCODER", "h264_qsv", 1);
  EXPECT_EQ(EncoderCandidates(Codec::H264), (std::vector<std::string>{ "h264_qsv", "libx264" }));
  unsetenv("RAYSUITE_VIDEO_ENCODER");
  EXPECT_EQ(DecoderCandidates(Codec::H264), (std::vector<std::string>{ "h264_cuvid", "h264" }));
  EXPECT_EQ(ParseCodec("H265"), Codec::HEVC);
  EXPECT_THROW(ParseCodec("vp9"), std::invalid_argument);
}

TEST(VideoCodec, SelectionSkipsWhatFailsAndReportsIt)
{
  std::vector<std::string> refused;
  const std::string chosen = SelectFirstThatOpens(
    { "a", "b", "c" },
    [](const std::string& name, std::string& reason)
    {
      reason = name == "a" ? "not compiled in" : "no device";
      return name == "c";
    },
    [&](const std::string& name, const std::string&) { refused.push_back(name); });
  EXPECT_EQ(chosen, "c");
  EXPECT_EQ(refused, std::vector<std::string>{ "b" }); // not-compiled-in is no warning
  EXPECT_THROW(SelectFirstThatOpens({ "a" },
                 [](const std::string&, std::string& r)
                 {
                   r = "x";
                   return false;
                 },
                 {}),
    std::runtime_error);
}

// No GPU here: forcing a hardware encoder must fall back to the software one
// with a warning. Where a device exists, the hardware encoder opens instead.
TEST(VideoCodec, HardwareEncoderFallsBackToSoftwareWithAWarning)
{
  for (const char* hardware : { "h264_nvenc", "h264_vaapi", "h264_qsv" })
  {
    EncoderSettings settings;
    settings.Width = 64;
    settings.Height = 48;
    settings.Encoder = hardware;
    std::vector<std::string> warnings;
    VideoEncoder encoder(settings, [&](const std::string& w) { warnings.push_back(w); });
    if (encoder.EncoderName() == hardware)
    {
      EXPECT_TRUE(encoder.IsHardware());
      continue; // a machine with the device
    }
    EXPECT_EQ(encoder.EncoderName(), "libx264");
    EXPECT_FALSE(encoder.IsHardware());
    ASSERT_EQ(warnings.size(), 1u) << hardware;
    EXPECT_NE(warnings[0].find(hardware), std::string::npos);
  }
}

TEST(VideoCodec, BadSettingsAreRefused)
{
  EncoderSettings odd;
  odd.Width = 63;
  odd.Height = 48;
  EXPECT_THROW(VideoEncoder{ odd }, std::invalid_argument);
  EncoderSettings zero;
  EXPECT_THROW(VideoEncoder{ zero }, std::invalid_argument);
}

TEST(VideoCodec, QualityMeasuresMatchAnalyticValues)
{
  const int w = 64, h = 48;
  auto a = RenderedLikeFrame(w, h, 0);
  EXPECT_DOUBLE_EQ(Ssim(a.data(), a.data(), w, h, w * 4), 1.0);
  EXPECT_TRUE(std::isinf(Psnr(a.data(), a.data(), w, h, w * 4)));
  auto b = a;
  for (std::size_t i = 0; i < b.size(); i += 4)
  {
    for (int c = 0; c < 3; ++c)
    {
      b[i + c] = static_cast<std::uint8_t>(std::min(255, a[i + c] + ((i / 4) % 2 ? 4 : -4)));
    }
  }
  // Errors of +-4 everywhere (none clipped here): PSNR = 20 log10(255/4).
  EXPECT_NEAR(Psnr(a.data(), b.data(), w, h, w * 4), 20 * std::log10(255.0 / 4.0), 0.05);
  const double ssim = Ssim(a.data(), b.data(), w, h, w * 4);
  EXPECT_LT(ssim, 1.0);
  EXPECT_GT(ssim, 0.8);
  EXPECT_THROW(Ssim(a.data(), b.data(), 8, 8, w * 4), std::invalid_argument);
}

TEST(VideoCodec, RgbaYuvRoundTripIsClose)
{
  const int w = 128, h = 96;
  auto rgba = RenderedLikeFrame(w, h, 3);
  PixelConverter toYuv(w, h, AV_PIX_FMT_RGBA, AV_PIX_FMT_YUV420P, 2);
  PixelConverter toRgba(w, h, AV_PIX_FMT_YUV420P, AV_PIX_FMT_RGBA, 2);
  VideoFrame source = WrapRgba(rgba.data(), w, h, w * 4);
  VideoFrame yuv = toYuv.Convert(*source);
  std::vector<std::uint8_t> back(rgba.size());
  VideoFrame target = WrapRgba(back.data(), w, h, w * 4);
  toRgba.Convert(*yuv, *target);
  const auto psnr = [&](const std::uint8_t* a, const std::uint8_t* b)
  { return Psnr(a, b, w, h, w * 4); };
  const auto ssim = [&](const std::uint8_t* a, const std::uint8_t* b)
  { return Ssim(a, b, w, h, w * 4); };
  std::printf("RGBA-YUV-RGBA: PSNR %.2f SSIM %.5f\n", psnr(rgba.data(), back.data()),
    ssim(rgba.data(), back.data()));
  // 4:2:0 chroma only. Measured PSNR 34.5 dB, SSIM 0.9990: the bounds allow
  // twice the squared error and three times 1 - SSIM.
  EXPECT_GT(psnr(rgba.data(), back.data()), 32.0);
  EXPECT_GT(ssim(rgba.data(), back.data()), 0.997);
  ExpectWrongPicturesFail(w, h, 3, 32.0, psnr);
  ExpectWrongPicturesFail(
    w, h, 3, 0.997, ssim, { "10% darker" }); // SSIM hardly sees a gain; PSNR does
}

namespace
{
// The peer: libswscale's own conversion (BT.601 limited range, bilinear).
VideoFrame SwscaleConvert(const AVFrame& source, int targetFormat)
{
  VideoFrame target = AllocateVideoFrame(source.width, source.height, targetFormat);
  SwsContext* c = sws_getContext(source.width, source.height,
    static_cast<AVPixelFormat>(source.format), source.width, source.height,
    static_cast<AVPixelFormat>(targetFormat), SWS_BILINEAR, nullptr, nullptr, nullptr);
  EXPECT_NE(c, nullptr);
  EXPECT_GE(sws_scale_frame(c, target.get(), &source), 0);
  sws_freeContext(c);
  return target;
}

struct PlaneDifference
{
  int Largest = 0;
  double Mean = 0;
};

PlaneDifference Compare(const AVFrame& a, const AVFrame& b, int plane, int width, int height)
{
  PlaneDifference d;
  for (int j = 0; j < height; ++j)
  {
    for (int i = 0; i < width; ++i)
    {
      const int e = std::abs(
        a.data[plane][j * a.linesize[plane] + i] - b.data[plane][j * b.linesize[plane] + i]);
      d.Largest = std::max(d.Largest, e);
      d.Mean += e;
    }
  }
  d.Mean /= static_cast<double>(width) * height;
  return d;
}
} // namespace

// RGBA <-> I420/NV12 take libyuv; it must agree with libswscale: luma to
// the rounding, chroma up to its 2x2 siting (box against bilinear) at edges.
TEST(VideoCodec, LibyuvConversionsAgreeWithLibswscale)
{
  const int w = 320, h = 240;
  auto rgba = RenderedLikeFrame(w, h, 5);
  VideoFrame source = WrapRgba(rgba.data(), w, h, w * 4);
  PixelConverter toI420(w, h, AV_PIX_FMT_RGBA, AV_PIX_FMT_YUV420P);
  PixelConverter toNv12(w, h, AV_PIX_FMT_RGBA, AV_PIX_FMT_NV12);
  PixelConverter i420ToNv12(w, h, AV_PIX_FMT_YUV420P, AV_PIX_FMT_NV12);
  PixelConverter toRgba(w, h, AV_PIX_FMT_YUV420P, AV_PIX_FMT_RGBA);
  PixelConverter nv12ToRgba(w, h, AV_PIX_FMT_NV12, AV_PIX_FMT_RGBA);
  for (const PixelConverter* c : { &toI420, &toNv12, &i420ToNv12, &toRgba, &nv12ToRgba })
  {
    EXPECT_STREQ(c->Library(), "libyuv");
  }
  EXPECT_STREQ(PixelConverter(w, h, AV_PIX_FMT_YUVJ420P, AV_PIX_FMT_RGBA).Library(), "libswscale");

  VideoFrame ours = toI420.Convert(*source);
  VideoFrame peer = SwscaleConvert(*source, AV_PIX_FMT_YUV420P);
  EXPECT_LE(Compare(*ours, *peer, 0, w, h).Largest, 1);
  for (int plane : { 1, 2 })
  {
    const PlaneDifference d = Compare(*ours, *peer, plane, w / 2, h / 2);
    EXPECT_LT(d.Mean, 1.0) << "plane " << plane;
    EXPECT_LE(d.Largest, 24) << "plane " << plane;
  }
  // NV12 is the same samples, interleaved, whichever way it is made.
  VideoFrame nv12 = toNv12.Convert(*source);
  VideoFrame viaI420 = i420ToNv12.Convert(*ours);
  EXPECT_EQ(Compare(*nv12, *viaI420, 0, w, h).Largest, 0);
  EXPECT_EQ(Compare(*nv12, *viaI420, 1, w, h / 2).Largest, 0);
  for (int j = 0; j < h / 2; ++j)
  {
    for (int i = 0; i < w / 2; ++i)
    {
      ASSERT_EQ(
        nv12->data[1][j * nv12->linesize[1] + 2 * i], ours->data[1][j * ours->linesize[1] + i]);
      ASSERT_EQ(
        nv12->data[1][j * nv12->linesize[1] + 2 * i + 1], ours->data[2][j * ours->linesize[2] + i]);
    }
  }
  // Back to RGBA: the same picture as libswscale's, from I420 and from NV12.
  std::vector<std::uint8_t> back(rgba.size()), backNv12(rgba.size());
  toRgba.Convert(*ours, *WrapRgba(back.data(), w, h, w * 4));
  nv12ToRgba.Convert(*nv12, *WrapRgba(backNv12.data(), w, h, w * 4));
  VideoFrame peerRgba = SwscaleConvert(*ours, AV_PIX_FMT_RGBA);
  const auto psnr = [&](const std::uint8_t* a, const std::uint8_t* b)
  { return Psnr(a, b, w, h, w * 4); };
  const auto ssim = [&](const std::uint8_t* a, const std::uint8_t* b)
  { return Ssim(a, b, w, h, w * 4); };
  std::printf("libyuv vs libswscale: PSNR %.2f, SSIM to the source %.5f\n",
    psnr(back.data(), peerRgba->data[0]), ssim(rgba.data(), back.data()));
  // Measured PSNR 46.0 dB against libswscale, SSIM 0.9989 to the source.
  EXPECT_GT(psnr(back.data(), peerRgba->data[0]), 43.0);
  EXPECT_EQ(back, backNv12);
  EXPECT_GT(ssim(rgba.data(), back.data()), 0.997);
  ExpectWrongPicturesFail(w, h, 5, 43.0, psnr);
  ExpectWrongPicturesFail(w, h, 5, 0.997, ssim, { "10% darker" });
  // Frames that do not fit are refused, not overrun.
  VideoFrame small = AllocateVideoFrame(w / 2, h, AV_PIX_FMT_YUV420P);
  EXPECT_THROW(toI420.Convert(*source, *small), std::invalid_argument);
}

class VideoRoundTrip : public ::testing::TestWithParam<Codec>
{
};

// Every frame in gives one access unit out (zero delay), the first and the
// requested ones are IDR, the rest are not, and the decoded pictures match
// the source (SSIM 0.985 at 4 Mb/s for 320x240, as 16 Mb/s at 1080p).
TEST_P(VideoRoundTrip, EachFrameDecodesAtOnceAndMatches)
{
  const int w = 320, h = 240;
  EncoderSettings settings;
  settings.Codec = GetParam();
  settings.Width = w;
  settings.Height = h;
  settings.BitRate = 4'000'000;
  settings.Threads = 2;
  VideoEncoder encoder(settings);
  VideoDecoder decoder(settings.Codec, GetParam() == Codec::HEVC ? "hevc" : "h264");
  PixelConverter toYuv(w, h, AV_PIX_FMT_RGBA, encoder.InputPixelFormat(), 2);
  std::vector<std::uint8_t> decoded(static_cast<std::size_t>(w) * h * 4);
  double worst = 1;
  for (int f = 0; f < 12; ++f)
  {
    auto rgba = RenderedLikeFrame(w, h, f);
    VideoFrame yuv = toYuv.Convert(*WrapRgba(rgba.data(), w, h, w * 4));
    const bool idr = f == 7;
    EncodedFrame packet = encoder.Encode(*yuv, idr);
    ASSERT_FALSE(packet.Data.empty()) << "encoder held frame " << f << " back";
    EXPECT_EQ(packet.KeyFrame, f == 0 || idr) << f;
    VideoFrame picture = decoder.Decode(packet.Data.data(), packet.Data.size());
    ASSERT_TRUE(picture) << "decoder held frame " << f << " back";
    decoder.ToRgba(*picture, decoded.data(), w * 4);
    worst = std::min(worst, Ssim(rgba.data(), decoded.data(), w, h, w * 4));
  }
  std::printf("%s round trip: worst SSIM %.5f\n", CodecName(GetParam()), worst);
  // Measured worst SSIM 0.9972 (H.264) and 0.9952 (HEVC).
  EXPECT_GT(worst, 0.985);
  ExpectWrongPicturesFail(w, h, 11, 0.985,
    [&](const std::uint8_t* a, const std::uint8_t* b) { return Ssim(a, b, w, h, w * 4); },
    { "10% darker" });
}

INSTANTIATE_TEST_SUITE_P(Codecs, VideoRoundTrip, ::testing::Values(Codec::H264, Codec::HEVC),
  [](const ::testing::TestParamInfo<Codec>& p) { return std::string(CodecName(p.param)); });

TEST(VideoCodec, CorruptDataIsAnErrorNotACrash)
{
  VideoDecoder decoder(Codec::H264, "h264");
  std::vector<std::uint8_t> garbage(4096);
  for (std::size_t i = 0; i < garbage.size(); ++i)
  {
    garbage[i] = static_cast<std::uint8_t>(i * 7919u >> 3);
  }
  try
  {
    VideoFrame picture = decoder.Decode(garbage.data(), garbage.size());
    EXPECT_FALSE(picture); // no picture out of noise
  }
  catch (const std::runtime_error&)
  {
    SUCCEED();
  }
}

namespace
{
struct MemoryInput
{
  const std::vector<std::uint8_t>* Bytes;
  std::size_t Offset = 0;
  static int Read(void* opaque, std::uint8_t* out, int size)
  {
    auto* self = static_cast<MemoryInput*>(opaque);
    const std::size_t left = self->Bytes->size() - self->Offset;
    if (left == 0)
    {
      return AVERROR_EOF;
    }
    const std::size_t n = std::min(left, static_cast<std::size_t>(size));
    std::copy_n(self->Bytes->data() + self->Offset, n, out);
    self->Offset += n;
    return static_cast<int>(n);
  }
};
} // namespace

// The fMP4 stream, as the browser's MSE fallback receives it, demuxes with
// libavformat: one video stream of the right size and one packet per frame.
TEST(VideoCodec, FragmentedMp4HoldsEveryFrame)
{
  const int w = 160, h = 120, frames = 6;
  EncoderSettings settings;
  settings.Width = w;
  settings.Height = h;
  settings.BitRate = 2'000'000;
  VideoEncoder encoder(settings);
  PixelConverter toYuv(w, h, AV_PIX_FMT_RGBA, AV_PIX_FMT_YUV420P);
  Mp4Fragmenter fragmenter(settings);
  std::vector<std::uint8_t> stream;
  std::size_t firstSize = 0;
  for (int f = 0; f < frames; ++f)
  {
    auto rgba = RenderedLikeFrame(w, h, f);
    EncodedFrame packet = encoder.Encode(*toYuv.Convert(*WrapRgba(rgba.data(), w, h, w * 4)));
    auto bytes = fragmenter.Wrap(packet);
    ASSERT_FALSE(bytes.empty()) << "frame " << f << " waited for the next one";
    if (f == 0)
    {
      firstSize = bytes.size();
      EXPECT_EQ(std::string(bytes.begin() + 4, bytes.begin() + 8), "ftyp");
    }
    else
    {
      EXPECT_EQ(std::string(bytes.begin() + 4, bytes.begin() + 8), "moof");
    }
    stream.insert(stream.end(), bytes.begin(), bytes.end());
  }
  EXPECT_GT(firstSize, 0u);
  MemoryInput input{ &stream };
  auto* buffer = static_cast<std::uint8_t*>(av_malloc(4096));
  AVIOContext* io =
    avio_alloc_context(buffer, 4096, 0, &input, &MemoryInput::Read, nullptr, nullptr);
  AVFormatContext* demuxer = avformat_alloc_context();
  demuxer->pb = io;
  ASSERT_EQ(avformat_open_input(&demuxer, nullptr, av_find_input_format("mp4"), nullptr), 0);
  ASSERT_GE(avformat_find_stream_info(demuxer, nullptr), 0);
  ASSERT_EQ(demuxer->nb_streams, 1u);
  EXPECT_EQ(demuxer->streams[0]->codecpar->width, w);
  EXPECT_EQ(demuxer->streams[0]->codecpar->codec_id, AV_CODEC_ID_H264);
  AVPacket* packet = av_packet_alloc();
  int count = 0;
  while (av_read_frame(demuxer, packet) >= 0)
  {
    ++count;
    av_packet_unref(packet);
  }
  EXPECT_EQ(count, frames);
  av_packet_free(&packet);
  avformat_close_input(&demuxer);
  av_freep(&io->buffer);
  avio_context_free(&io);
}

// Premultiplied pixels over a background: transparent gives the background,
// opaque keeps its colour, half transparent adds half the background.
TEST(VideoCodec, PremultipliedPicturesAreLaidOverTheBackground)
{
  std::vector<std::uint8_t> rgba{ 0, 0, 0, 0, 200, 100, 50, 255, 100, 50, 0, 128 };
  const double background[3] = { 1.0, 0.5, 0.0 };
  LayOverBackground(rgba.data(), 3, 1, 12, background);
  EXPECT_EQ(
    rgba, (std::vector<std::uint8_t>{ 255, 128, 0, 255, 200, 100, 50, 255, 227, 114, 0, 255 }));
}
