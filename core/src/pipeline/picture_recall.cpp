#include "tankside/core/pipeline/picture_recall.h"

#include <limits>

#include "tankside/core/log/event_codec.h"
#include "tankside/core/log/mission_topics.h"

namespace tankside::core {

namespace {

// The frame of `topic` captured at `capture`, decoded; nullopt with `why` otherwise.
std::optional<SensorEvent> readFrame(const log::McapReader& reader, const char* topic, Stamp capture,
                                     std::string& why) {
  if (capture.nanoseconds() < 0) {
    why = std::string(topic) + ": no picture before the log's time zero";
    return std::nullopt;
  }
  const auto capture_ns = static_cast<std::uint64_t>(capture.nanoseconds());
  log::McapReadOptions options;
  options.start_ns = capture_ns;  // logged when received: never before its capture
  options.end_ns = capture_ns > std::numeric_limits<std::uint64_t>::max() - PictureRecall::kLatestLoggingNs
                       ? std::numeric_limits<std::uint64_t>::max()
                       : capture_ns + PictureRecall::kLatestLoggingNs;
  options.topics = {topic};
  std::optional<SensorEvent> found;
  const log::McapReadReport report = reader.readMessages(options, [&](const log::McapMessageView& m) {
    if (m.header.publish_time_ns != capture_ns) return true;  // another frame: not decoded
    const log::McapSchema* schema = reader.schemaOf(*m.channel);
    if (schema == nullptr) {
      why = std::string(topic) + " at " + capture.toString() + " s: its channel has no schema";
      return false;
    }
    log::DecodedEvent decoded =
        log::decodeEvent(schema->name, m.channel->topic, m.data, m.size, m.header.log_time_ns, m.header.sequence);
    if (decoded.event) {
      found = std::move(decoded.event);
    } else {
      why = std::string(topic) + " at " + capture.toString() + " s: " + decoded.why;
    }
    return false;
  });
  if (!found && why.empty()) {
    why = std::string(topic) + ": no frame captured at " + capture.toString() + " s in the log";
    if (!report.problems.empty()) why += " (" + report.problems.front().toString() + ")";
  }
  return found;
}

}  // namespace

PictureRecall::PictureRecall(const std::string& mcap_path)
    : path_(mcap_path), reader_(log::McapReader::open(mcap_path)), thread_([this] { run(); }) {}

PictureRecall::~PictureRecall() {
  {
    const std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

RecalledPictures PictureRecall::read(const PictureRequest& request) const {
  RecalledPictures out;
  out.request = request;
  std::string why;
  if (request.forward) {
    if (auto e = readFrame(reader_, log::kForwardImageTopic, *request.forward, why)) {
      if (auto* frame = std::get_if<ForwardFrame>(&*e)) out.forward = std::make_shared<const ForwardFrame>(std::move(*frame));
    }
    if (!why.empty()) out.problems.push_back(path_ + ": " + why);
  }
  why.clear();
  if (request.downward) {
    if (auto e = readFrame(reader_, log::kDownwardImageTopic, *request.downward, why)) {
      if (auto* frame = std::get_if<DownwardFrame>(&*e)) {
        out.downward = std::make_shared<const DownwardFrame>(std::move(*frame));
      }
    }
    if (!why.empty()) out.problems.push_back(path_ + ": " + why);
  }
  return out;
}

void PictureRecall::request(const PictureRequest& request) {
  {
    const std::lock_guard lock(mutex_);
    pending_ = request;
  }
  wake_.notify_all();
}

std::optional<RecalledPictures> PictureRecall::take() {
  const std::lock_guard lock(mutex_);
  std::optional<RecalledPictures> out = std::move(done_);
  done_.reset();
  return out;
}

void PictureRecall::run() {
  std::unique_lock lock(mutex_);
  while (true) {
    wake_.wait(lock, [this] { return stop_ || pending_.has_value(); });
    if (stop_) return;
    const PictureRequest request = *pending_;
    pending_.reset();
    lock.unlock();
    RecalledPictures pictures;
    try {
      pictures = read(request);
    } catch (const std::exception& e) {  // an I/O error of the system: said, not thrown across threads
      pictures.request = request;
      pictures.problems.push_back(path_ + ": " + e.what());
    }
    lock.lock();
    done_ = std::move(pictures);
  }
}

}  // namespace tankside::core
