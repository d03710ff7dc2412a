// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "RankGroup.h"

#include <tbb/concurrent_queue.h>

#include <cstdint>
#include <functional>
#include <list>
#include <vector>

namespace raysuite::tv
{

/// A frame's messages between ranks: any thread queues one (Post), the
/// rendering thread sends them non-blocking and receives what arrives
/// (Progress), so MPI is only ever called from one thread. Messages on the
/// Data tag are counted by the receiver beforehand (it knows its tree);
/// hints (Cancel tag) are counted at the end of the frame with one
/// reduce-scatter, so none is left over for the next frame.
class RankExchange
{
public:
  enum Tag : int
  {
    Data = 101,
    Hint = 102
  };

  /// Message memory kept from frame to frame (TaskVolumeRenderer::FrameMemory):
  /// sent buffers come back for the next messages, one buffer receives.
  struct Buffers
  {
    tbb::concurrent_queue<std::vector<char>> Spent;
    std::vector<char> Incoming;
  };

  RankExchange(const RankGroup& ranks, Buffers& buffers);

  /// An empty buffer with room for capacity bytes, with the memory of a
  /// sent one where there is one. Thread-safe.
  std::vector<char> Buffer(std::size_t capacity);
  /// Thread-safe.
  void Post(int destination, Tag tag, std::vector<char> bytes);

  using Receiver = std::function<void(int source, Tag tag, std::vector<char>& bytes)>;
  /// Rendering thread: send what was posted, receive what arrived. Returns
  /// whether anything happened.
  bool Progress(const Receiver& receive);
  /// Data messages received so far.
  std::size_t DataReceived() const { return Received; }
  /// Rendering thread, collective: all sends complete, every hint received.
  void Finish(const Receiver& receive);

  std::uint64_t BytesSent() const { return Bytes; }

private:
  struct Outgoing
  {
    int Destination;
    Tag MessageTag;
    std::vector<char> Bytes;
  };
  bool ReceiveOne(Tag tag, bool wait, const Receiver& receive);

  const RankGroup& Ranks;
  Buffers& Memory;
  tbb::concurrent_queue<Outgoing> Queue;
  std::list<std::pair<Outgoing, MPI_Request>> InFlight; ///< buffers live until sent
  std::vector<int> HintsSentTo;
  std::size_t Received = 0;
  int HintsReceived = 0;
  std::uint64_t Bytes = 0;
};

} // namespace raysuite::tv
