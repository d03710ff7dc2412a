// SPDX-License-Identifier: BSD-3-Clause
#include "RankExchange.h"

namespace raysuite::tv
{

RankExchange::RankExchange(const RankGroup& ranks, Buffers& buffers)
  : Ranks(ranks)
  , Memory(buffers)
  , HintsSentTo(std::size_t(ranks.Size()), 0)
{
}

std::vector<char> RankExchange::Buffer(std::size_t capacity)
{
  std::vector<char> bytes;
  Memory.Spent.try_pop(bytes);
  bytes.clear();
  bytes.reserve(capacity);
  return bytes;
}

void RankExchange::Post(int destination, Tag tag, std::vector<char> bytes)
{
  Queue.push({ destination, tag, std::move(bytes) });
}

bool RankExchange::ReceiveOne(Tag tag, bool wait, const Receiver& receive)
{
  int flag = 0;
  MPI_Status status;
  if (wait)
  {
    MPI_Probe(MPI_ANY_SOURCE, tag, Ranks.Comm(), &status);
    flag = 1;
  }
  else
    MPI_Iprobe(MPI_ANY_SOURCE, tag, Ranks.Comm(), &flag, &status);
  if (!flag)
    return false;
  int count = 0;
  MPI_Get_count(&status, MPI_BYTE, &count);
  std::vector<char>& bytes = Memory.Incoming;
  bytes.resize(static_cast<std::size_t>(count));
  MPI_Recv(bytes.data(), count, MPI_BYTE, status.MPI_SOURCE, tag, Ranks.Comm(), MPI_STATUS_IGNORE);
  if (tag == Data)
    ++Received;
  else
    ++HintsReceived;
  receive(status.MPI_SOURCE, tag, bytes);
  return true;
}

bool RankExchange::Progress(const Receiver& receive)
{
  bool any = false;
  Outgoing out;
  while (Queue.try_pop(out))
  {
    InFlight.emplace_back(std::move(out), MPI_REQUEST_NULL);
    auto& [message, request] = InFlight.back();
    Bytes += message.Bytes.size();
    if (message.MessageTag == Hint)
      ++HintsSentTo[std::size_t(message.Destination)];
    MPI_Isend(message.Bytes.data(), int(message.Bytes.size()), MPI_BYTE, message.Destination,
      message.MessageTag, Ranks.Comm(), &request);
    any = true;
  }
  while (ReceiveOne(Data, false, receive))
    any = true;
  while (ReceiveOne(Hint, false, receive))
    any = true;
  for (auto it = InFlight.begin(); it != InFlight.end();)
  {
    int done = 0;
    MPI_Test(&it->second, &done, MPI_STATUS_IGNORE);
    if (done)
    {
      Memory.Spent.push(std::move(it->first.Bytes));
      it = InFlight.erase(it);
    }
    else
      ++it;
  }
  return any;
}

void RankExchange::Finish(const Receiver& receive)
{
  Progress(receive); // everything posted is sent
  // How many hints each rank was sent, and so how many it still expects.
  int expected = 0;
  MPI_Reduce_scatter_block(HintsSentTo.data(), &expected, 1, MPI_INT, MPI_SUM, Ranks.Comm());
  while (HintsReceived < expected)
    ReceiveOne(Hint, true, receive);
  // Every data message was expected, so received: these complete.
  for (auto& [message, request] : InFlight)
  {
    MPI_Wait(&request, MPI_STATUS_IGNORE);
    Memory.Spent.push(std::move(message.Bytes));
  }
  InFlight.clear();
}

} // namespace raysuite::tv
