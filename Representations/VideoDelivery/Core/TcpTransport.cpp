#include "StreamTransport.h"

namespace raysuite::video {

TcpTransport::TcpTransport(TcpSocket socket, std::size_t frameLimit, std::vector<std::uint8_t> alreadyRead)
  : Socket_(std::move(socket)), Reader_(frameLimit), Peer_(Socket_.PeerAddress()) {
  Reader_.Feed(alreadyRead.data(), alreadyRead.size());
}

void TcpTransport::Send(const std::vector<std::uint8_t>& framed, std::chrono::milliseconds timeout) {
  Socket_.SendAll(framed.data(), framed.size(), timeout);
}

MessageReader::Status StreamTransport::NextMessage(MessageReader& reader, Message& message, std::string& error,
  const std::function<bool(std::string&)>& more) {
  for (;;) {
    auto status = reader.Next(message);
    if (status == MessageReader::Status::Error) {
      error = reader.ErrorText();
    }
    if (status != MessageReader::Status::NeedMore) {
      return status;
    }
    if (!more(error)) {
      return error.empty() ? MessageReader::Status::NeedMore : MessageReader::Status::Error;
    }
  }
}

MessageReader::Status TcpTransport::Receive(Message& message, std::string& error, std::chrono::milliseconds timeout) {
  return NextMessage(Reader_, message, error, [&](std::string&) {
    std::uint8_t buffer[65536];
    const std::size_t got = Socket_.Receive(buffer, sizeof(buffer), timeout);
    Reader_.Feed(buffer, got);
    return got > 0;
  });
}

}  // namespace raysuite::video
