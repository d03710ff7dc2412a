#include "StreamTransport.h"

namespace raysuite::video {

TcpTransport::TcpTransport(TcpSocket socket, std::size_t frameLimit, std::vector<std::uint8_t> alreadyRead)
  : Socket_(std::move(socket)), Reader_(frameLimit), Peer_(Socket_.PeerAddress()) {
  Reader_.Feed(alreadyRead.data(), alreadyRead.size());
}

void TcpTransport::Send(const std::vector<std::uint8_t>& framed, std::chrono::milliseconds timeout) {
  Socket_.SendAll(framed.data(), framed.size(), timeout);
}

MessageReader::Status TcpTransport::Receive(Message& message, std::string& error, std::chrono::milliseconds timeout) {
  std::uint8_t buffer[65536];
  for (;;) {
    auto status = Reader_.Next(message);
    if (status == MessageReader::Status::Error) {
      error = Reader_.ErrorText();
    }
    if (status != MessageReader::Status::NeedMore) {
      return status;
    }
    std::size_t got = Socket_.Receive(buffer, sizeof(buffer), timeout);
    if (got == 0) {
      return MessageReader::Status::NeedMore;
    }
    Reader_.Feed(buffer, got);
  }
}

}  // namespace raysuite::video
