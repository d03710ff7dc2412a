#include "ClientSession.h"

#include "GrabbedTile.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <thread>

namespace raysuite::video {

Endpoint ParseEndpoint(const std::string& text) {
  Endpoint e;
  const auto colon = text.rfind(':');
  try {
    if (colon == std::string::npos) {
      e.port = std::stoi(text);
    } else {
      e.host = text.substr(0, colon);
      e.port = std::stoi(text.substr(colon + 1));
    }
  } catch (const std::exception&) {
    throw std::invalid_argument("not a server address (host:port): " + text);
  }
  if (e.port <= 0 || e.port > 65535) {
    throw std::invalid_argument("port out of range: " + text);
  }
  return e;
}

ClientSession::ClientSession(std::vector<Endpoint> endpoints, StreamClientOptions options, bool reconnect)
  : Endpoints_(std::move(endpoints)), Options_(std::move(options)), Reconnect_(reconnect),
    Clients_(Endpoints_.size()), RetryAt_(Endpoints_.size()), EverConnected_(Endpoints_.size(), false),
    Bitstreams_(Endpoints_.size(), nullptr) {
  if (Endpoints_.empty()) {
    throw std::invalid_argument("no server to connect to");
  }
  for (std::size_t i = 0; i < Endpoints_.size(); ++i) {
    if (!Reconnect(i) && !Reconnect_) {
      throw std::runtime_error("cannot connect to " + Endpoints_[i].host + ":" + std::to_string(Endpoints_[i].port));
    }
  }
}

ClientSession::~ClientSession() {
  Clients_.clear();
  for (std::FILE* f : Bitstreams_) {
    if (f) {
      std::fclose(f);
    }
  }
}

bool ClientSession::Reconnect(std::size_t index) {
  StreamClientOptions options = Options_;
  options.host = Endpoints_[index].host;
  options.port = Endpoints_[index].port;
  try {
    auto client = std::make_unique<TileStreamClient>(options);
    if (Bitstreams_[index]) {
      std::FILE* file = Bitstreams_[index];
      client->SetBitstreamSink([file](const TileFrameMessage& tile) {
        if (!tile.data.empty()) {
          std::fwrite(tile.data.data(), 1, tile.data.size(), file);
        }
      });
    }
    if (EverConnected_[index]) {
      ++Reconnections_;
    }
    EverConnected_[index] = true;
    Clients_[index] = std::move(client);
    return true;
  } catch (const std::exception& e) {
    if (Options_.log) {
      Options_.log(e.what());
    }
    RetryAt_[index] = std::chrono::steady_clock::now() + std::chrono::milliseconds(500);
    return false;
  }
}

void ClientSession::WriteBitstreams(const std::string& path) {
  for (std::size_t i = 0; i < Endpoints_.size(); ++i) {
    std::string name = path;
    if (i > 0) {
      const auto dot = path.rfind('.');
      name = dot == std::string::npos ? path + ".tile" + std::to_string(i)
                                      : path.substr(0, dot) + ".tile" + std::to_string(i) + path.substr(dot);
    }
    Bitstreams_[i] = std::fopen(name.c_str(), "wb");
    if (!Bitstreams_[i]) {
      throw std::runtime_error("cannot write " + name);
    }
    std::FILE* file = Bitstreams_[i];
    if (Clients_[i]) {
      Clients_[i]->SetBitstreamSink([file](const TileFrameMessage& tile) {
        if (!tile.data.empty()) {
          std::fwrite(tile.data.data(), 1, tile.data.size(), file);
        }
      });
    }
  }
}

int ClientSession::Connected() const {
  int n = 0;
  for (const auto& c : Clients_) {
    n += c && c->Connected();
  }
  return n;
}

void ClientSession::Poll(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  bool received = false;
  do {
    for (std::size_t i = 0; i < Clients_.size(); ++i) {
      auto& client = Clients_[i];
      if (!client || !client->Connected()) {
        if (client) {
          Gone_ += client->Counters();
          if (!Reconnect_) {
            throw std::runtime_error("stream ended: " + client->CloseReason());
          }
          client.reset();
          RetryAt_[i] = std::chrono::steady_clock::now();
        }
        if (std::chrono::steady_clock::now() >= RetryAt_[i]) {
          Reconnect(i);
        }
        continue;
      }
      // One server: wait on it; several: poll each briefly.
      const auto wait = Clients_.size() == 1 ? std::chrono::milliseconds(20) : std::chrono::milliseconds(1);
      if (auto tile = client->Next(wait)) {
        if (!Assembler_) {
          const std::size_t expected = LocalTiles_.empty() ? Clients_.size() : static_cast<std::size_t>(tile->config.tileCount);
          if (tile->config.tileCount != expected) {
            throw std::runtime_error("the servers stream " + std::to_string(tile->config.tileCount) +
              " tiles, but " + std::to_string(Clients_.size()) + " were given");
          }
          Assembler_ = std::make_unique<FrameAssembler>(tile->config.tileCount, LocalTiles_);
        }
        Assembler_->Add(std::move(*tile));
        received = true;
      }
    }
    if (Connected() == 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  } while (!received && std::chrono::steady_clock::now() < deadline);
}

std::optional<std::uint64_t> ClientSession::NewestComplete() const {
  return Assembler_ ? Assembler_->NewestComplete() : std::nullopt;
}

bool ClientSession::IsComplete(std::uint64_t frame) const { return Assembler_ && Assembler_->IsComplete(frame); }

bool ClientSession::Take(std::uint64_t frameNumber, std::vector<std::uint8_t>& rgba, int& width, int& height) {
  if (!Assembler_ || !Assembler_->Take(frameNumber, rgba, width, height)) {
    return false;
  }
  const std::int64_t now = NowNs();
  std::int64_t grabbed = now;
  bool decoded = false;  // frames of only unchanged tiles cost no latency
  for (const DecodedTile& t : Assembler_->LastTiles()) {
    grabbed = std::min(grabbed, t.server.grabbed);
    decoded = decoded || !t.unchanged;
  }
  if (decoded) {
    FrameLatency_.Add("frame.grab_to_displayable", static_cast<double>(now - grabbed) * 1e-6);
  }
  return true;
}

bool ClientSession::NextFrame(std::vector<std::uint8_t>& rgba, int& width, int& height, std::uint64_t& frameNumber,
  std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  do {
    Poll(std::chrono::milliseconds(0));
    if (auto ready = NewestComplete()) {
      frameNumber = *ready;
      return Take(*ready, rgba, width, height);
    }
  } while (std::chrono::steady_clock::now() < deadline);
  return false;
}

void ClientSession::SendInput(const InputEventMessage& event) {
  for (auto& c : Clients_) {
    if (c && c->Connected()) {
      try {
        c->SendInput(event);
      } catch (const std::exception&) {
        // the connection is going; the receive side notices and reconnects
      }
    }
  }
}

double ClientSession::StageMedian(const std::string& stage) const {
  std::vector<double> medians;
  for (const auto& c : Clients_) {
    if (c) {
      const double m = c->Statistics().Median(stage);
      if (!std::isnan(m)) {
        medians.push_back(m);
      }
    }
  }
  if (medians.empty()) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  std::sort(medians.begin(), medians.end());
  return medians[medians.size() / 2];
}

std::vector<std::string> ClientSession::Stages() const {
  for (const auto& c : Clients_) {
    if (c) {
      return c->Statistics().Stages();
    }
  }
  return {};
}

ClientCounters ClientSession::Totals() const {
  ClientCounters t = Gone_;
  for (const auto& c : Clients_) {
    if (c) {
      t += c->Counters();
    }
  }
  return t;
}

}  // namespace raysuite::video
