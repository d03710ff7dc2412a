#include "Mp4Fragmenter.h"

#include "LibavError.h"

#include <cstring>
#include <stdexcept>

extern "C"
{
#include <libavcodec/avcodec.h>
#include <libavcodec/bsf.h>
#include <libavformat/avformat.h>
#include <libavutil/mem.h>
}

namespace raysuite::video
{
namespace
{

constexpr int IoBufferBytes = 1 << 16;

// The stream's parameter sets (SPS/PPS, and VPS for HEVC) from a key frame,
// through libavcodec's extract_extradata bitstream filter.
std::vector<std::uint8_t> ParameterSets(Codec codec, const EncodedFrame& keyFrame)
{
  const AVBitStreamFilter* filter = av_bsf_get_by_name("extract_extradata");
  AVBSFContext* bsf = nullptr;
  if (!filter || av_bsf_alloc(filter, &bsf) < 0)
  {
    throw std::runtime_error("libavcodec lacks the extract_extradata filter");
  }
  bsf->par_in->codec_id = codec == Codec::HEVC ? AV_CODEC_ID_HEVC : AV_CODEC_ID_H264;
  std::vector<std::uint8_t> sets;
  AVPacket* packet = av_packet_alloc();
  if (av_bsf_init(bsf) >= 0 && packet &&
    av_new_packet(packet, static_cast<int>(keyFrame.Data.size())) >= 0)
  {
    std::memcpy(packet->data, keyFrame.Data.data(), keyFrame.Data.size());
    if (av_bsf_send_packet(bsf, packet) >= 0 && av_bsf_receive_packet(bsf, packet) >= 0)
    {
      std::size_t size = 0;
      const std::uint8_t* data = av_packet_get_side_data(packet, AV_PKT_DATA_NEW_EXTRADATA, &size);
      if (data)
      {
        sets.assign(data, data + size);
      }
    }
  }
  av_packet_free(&packet);
  av_bsf_free(&bsf);
  if (sets.empty())
  {
    throw std::runtime_error("fMP4: the first frame carries no parameter sets");
  }
  return sets;
}

} // namespace

Mp4Fragmenter::Mp4Fragmenter(const EncoderSettings& stream)
  : Stream(stream)
{
}

Mp4Fragmenter::~Mp4Fragmenter()
{
  if (Output)
  {
    av_freep(&Output->buffer);
    avio_context_free(&Output);
  }
  avformat_free_context(Muxer);
}

int Mp4Fragmenter::Collect(void* opaque, std::uint8_t* data, int size)
{
  auto& bytes = static_cast<Mp4Fragmenter*>(opaque)->Bytes;
  bytes.insert(bytes.end(), data, data + size);
  return size;
}

void Mp4Fragmenter::Start(const EncodedFrame& keyFrame)
{
  if (!keyFrame.KeyFrame)
  {
    throw std::invalid_argument("fMP4: a stream must start with a key frame");
  }
  const std::vector<std::uint8_t> sets = ParameterSets(Stream.Codec, keyFrame);
  if (avformat_alloc_output_context2(&Muxer, nullptr, "mp4", nullptr) < 0)
  {
    throw std::runtime_error("libavformat has no mp4 muxer");
  }
  auto* buffer = static_cast<std::uint8_t*>(av_malloc(IoBufferBytes));
  Output =
    avio_alloc_context(buffer, IoBufferBytes, 1, this, nullptr, &Mp4Fragmenter::Collect, nullptr);
  if (!buffer || !Output)
  {
    throw std::bad_alloc();
  }
  Muxer->pb = Output;
  AVStream* video = avformat_new_stream(Muxer, nullptr);
  video->time_base = AVRational{ 1, Stream.FrameRate };
  AVCodecParameters* p = video->codecpar;
  p->codec_type = AVMEDIA_TYPE_VIDEO;
  p->codec_id = Stream.Codec == Codec::HEVC ? AV_CODEC_ID_HEVC : AV_CODEC_ID_H264;
  p->codec_tag = Stream.Codec == Codec::HEVC ? MKTAG('h', 'v', 'c', '1') : 0;
  p->width = Stream.Width;
  p->height = Stream.Height;
  p->extradata = static_cast<std::uint8_t*>(av_mallocz(sets.size() + AV_INPUT_BUFFER_PADDING_SIZE));
  std::memcpy(p->extradata, sets.data(), sets.size());
  p->extradata_size = static_cast<int>(sets.size());
  AVDictionary* options = nullptr;
  av_dict_set(&options, "movflags", "empty_moov+default_base_moof+frag_every_frame", 0);
  int status = avformat_write_header(Muxer, &options);
  av_dict_free(&options);
  if (status < 0)
  {
    throw std::runtime_error("fMP4 header: " + LibavErrorText(status));
  }
  avio_flush(Output);
}

std::vector<std::uint8_t> Mp4Fragmenter::Wrap(const EncodedFrame& frame)
{
  if (!Muxer)
  {
    Start(frame);
  }
  AVPacket* packet = av_packet_alloc();
  if (!packet || av_new_packet(packet, static_cast<int>(frame.Data.size())) < 0)
  {
    av_packet_free(&packet);
    throw std::bad_alloc();
  }
  std::memcpy(packet->data, frame.Data.data(), frame.Data.size());
  packet->pts = packet->dts = Next++;
  packet->duration = 1;
  packet->flags = frame.KeyFrame ? AV_PKT_FLAG_KEY : 0;
  packet->stream_index = 0;
  av_packet_rescale_ts(packet, AVRational{ 1, Stream.FrameRate }, Muxer->streams[0]->time_base);
  int status = av_write_frame(Muxer, packet);
  av_packet_free(&packet);
  if (status >= 0)
  {
    status = av_write_frame(Muxer, nullptr); // flush: this frame's moof + mdat now
  }
  if (status < 0)
  {
    throw std::runtime_error("fMP4 fragment: " + LibavErrorText(status));
  }
  avio_flush(Output);
  std::vector<std::uint8_t> out;
  out.swap(Bytes);
  return out;
}

} // namespace raysuite::video
