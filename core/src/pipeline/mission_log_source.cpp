#include "tankside/core/pipeline/mission_log_source.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "tankside/core/log/logged_calibration.h"
#include "tankside/core/log/logged_tank_outline.h"
#include "tankside/core/log/mission_reader.h"
#include "tankside/core/log/mission_topics.h"
#include "tankside/core/log/rblog_reader.h"

namespace tankside::core {

namespace {

using Clock = std::chrono::steady_clock;

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// A late event restarts the clock; `lagging` stays up this long after the last late one, so
// that it does not flicker between two late events.
constexpr auto kLateAfter = std::chrono::milliseconds(100);
constexpr auto kLaggingHold = std::chrono::seconds(1);
constexpr std::size_t kTextEventsPerRead = 256;

std::uint64_t toLogNs(Stamp t) { return t.nanoseconds() > 0 ? static_cast<std::uint64_t>(t.nanoseconds()) : 0; }

}  // namespace

std::unique_ptr<MissionLogSource> MissionLogSource::open(const std::string& path, MissionLogSourceOptions options) {
  std::unique_ptr<MissionLogSource> source(new MissionLogSource());
  source->path_ = path;
  source->options_ = options;
  source->rate_ = std::clamp(options.rate, kMinRate, kMaxRate);
  source->paused_ = options.start_paused;
  SourceDescription& d = source->description_;
  d.name = path;
  d.live = false;
  d.seekable = true;
  if (endsWith(path, ".rblog")) {
    d.kind = "text_log";
    source->text_events_ = readRblogFile(path);
    for (const SensorEvent& e : source->text_events_) {
      const Stamp t = headerOf(e).capture;
      if (!d.first_stamp || t < *d.first_stamp) d.first_stamp = t;
      if (!d.last_stamp || t > *d.last_stamp) d.last_stamp = t;
      if (const auto* truth = std::get_if<GroundTruthPose>(&e); truth != nullptr && !d.initial_pose) {
        d.initial_pose = truth->world_from_body;
      }
    }
    return source;
  }
  if (!endsWith(path, ".mcap")) {
    throw std::runtime_error(path + ": expected a .rblog text log or a .mcap mission log");
  }
  d.kind = "mission_log";
  try {
    source->mcap_ = std::make_unique<log::McapReader>(log::McapReader::open(path));
  } catch (const std::exception& e) {
    // The reader's own errors name the file already; the path is said once.
    const std::string what = e.what();
    throw std::runtime_error(what.rfind(path, 0) == 0 ? what : path + ": " + what);
  }
  const log::McapReader& reader = *source->mcap_;
  for (const log::McapProblem& p : reader.problems()) source->index_problems_.push_back(p.toString());
  d.forward_camera = log::readLoggedCalibration(reader, log::kForwardCalibrationTopic, &source->opening_problems_);
  d.outline_m = log::readLoggedTankOutline(reader, &source->opening_problems_);
  log::McapReadOptions truth_only;
  truth_only.topics = {log::kTruthPoseTopic};
  log::readSensorEvents(reader, truth_only, [&](SensorEvent&& e) {
    if (const auto* truth = std::get_if<GroundTruthPose>(&e)) d.initial_pose = truth->world_from_body;
    return !d.initial_pose;
  });
  std::optional<std::uint64_t> first_ns;
  std::optional<std::uint64_t> last_ns;
  for (const log::McapChunkIndex& chunk : reader.index().chunks) {
    source->chunk_ends_ns_.push_back(chunk.message_end_time_ns);
    first_ns = std::min(first_ns.value_or(chunk.message_start_time_ns), chunk.message_start_time_ns);
    last_ns = std::max(last_ns.value_or(chunk.message_end_time_ns), chunk.message_end_time_ns);
  }
  for (const log::McapLooseMessage& m : reader.index().loose_messages) {
    first_ns = std::min(first_ns.value_or(m.header.log_time_ns), m.header.log_time_ns);
    last_ns = std::max(last_ns.value_or(m.header.log_time_ns), m.header.log_time_ns);
  }
  std::sort(source->chunk_ends_ns_.begin(), source->chunk_ends_ns_.end());
  source->chunk_ends_ns_.erase(std::unique(source->chunk_ends_ns_.begin(), source->chunk_ends_ns_.end()),
                               source->chunk_ends_ns_.end());
  const auto toStamp = [](std::uint64_t ns) {
    return Stamp::fromNanoseconds(static_cast<std::int64_t>(std::min<std::uint64_t>(ns, INT64_MAX)));
  };
  if (first_ns) d.first_stamp = toStamp(*first_ns);
  if (last_ns) d.last_stamp = toStamp(*last_ns);
  if (first_ns) source->cursor_ns_ = *first_ns;
  for (const std::string& p : source->opening_problems_) source->addProblem(p);
  return source;
}

MissionLogSource::~MissionLogSource() = default;

void MissionLogSource::addProblem(const std::string& problem) {
  const std::lock_guard lock(mutex_);
  if (std::find(seen_problems_.begin(), seen_problems_.end(), problem) != seen_problems_.end()) return;
  seen_problems_.push_back(problem);
  status_.problems.push_back(problem);
}

bool MissionLogSource::refill() {
  if (!mcap_) {
    const std::size_t end = std::min(text_events_.size(), text_next_ + kTextEventsPerRead);
    for (; text_next_ < end; ++text_next_) buffer_.push_back(text_events_[text_next_]);
    return !buffer_.empty();
  }
  const auto ahead_ns = static_cast<std::uint64_t>(std::max(0.0, options_.read_ahead_s) * 1e9);
  while (buffer_.empty() && !read_all_) {
    const std::uint64_t wanted_end =
        cursor_ns_ > std::numeric_limits<std::uint64_t>::max() - ahead_ns ? std::numeric_limits<std::uint64_t>::max()
                                                                          : cursor_ns_ + ahead_ns;
    const auto it = std::lower_bound(chunk_ends_ns_.begin(), chunk_ends_ns_.end(), wanted_end);
    const std::uint64_t end = it == chunk_ends_ns_.end() ? std::numeric_limits<std::uint64_t>::max() : *it;
    log::McapReadOptions read;
    read.start_ns = cursor_ns_;
    read.end_ns = end;
    read.topics = options_.topics;
    const log::MissionReadReport report = log::readSensorEvents(*mcap_, read, [this](SensorEvent&& e) {
      buffer_.push_back(std::move(e));
      return true;
    });
    for (const log::McapProblem& p : report.problems) addProblem(p.toString());
    if (end == std::numeric_limits<std::uint64_t>::max()) {
      read_all_ = true;
    } else {
      cursor_ns_ = end + 1;
    }
  }
  return !buffer_.empty();
}

SourceItem MissionLogSource::next(std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  SourceItem item;
  std::optional<Stamp> seek_to;
  {
    const std::lock_guard lock(mutex_);
    seek_to = pending_seek_;
    pending_seek_.reset();
  }
  if (seek_to) {
    buffer_.clear();
    if (mcap_) {
      cursor_ns_ = toLogNs(*seek_to);
      read_all_ = false;
    } else {
      text_next_ = 0;
      while (text_next_ < text_events_.size() && headerOf(text_events_[text_next_]).capture < *seek_to) ++text_next_;
    }
    anchor_stamp_.reset();
    const std::lock_guard lock(mutex_);
    status_.ended = false;
    status_.time = *seek_to;
    item.kind = SourceItem::Kind::kRestart;
    item.restart_pose = description_.initial_pose.value_or(Pose2());
    return item;
  }
  if (buffer_.empty() && !refill()) {
    std::unique_lock lock(mutex_);
    status_.ended = true;
    wake_.wait_until(lock, deadline, [this] { return interrupted_ || pending_seek_.has_value(); });
    interrupted_ = false;
    item.kind = SourceItem::Kind::kEnd;
    return item;
  }
  const Stamp stamp = headerOf(buffer_.front()).capture;
  {
    std::unique_lock lock(mutex_);
    status_.ended = false;
    if (fast_forward_until_ && stamp >= *fast_forward_until_) {
      fast_forward_until_.reset();
      controls_changed_ = true;
    }
    const bool fast = !options_.paced || fast_forward_until_.has_value();
    if (!fast) {
      if (paused_ && steps_ == 0) {
        wake_.wait_until(lock, deadline,
                         [this] { return interrupted_ || pending_seek_ || !paused_ || steps_ > 0; });
        interrupted_ = false;
        return item;  // kNone: the caller comes back and finds what changed
      }
      if (steps_ > 0) {
        --steps_;
        controls_changed_ = true;  // the clock restarts after a step
      } else {
        auto now = Clock::now();
        if (controls_changed_ || !anchor_stamp_) {
          anchor_wall_ = now;
          anchor_stamp_ = stamp;
          controls_changed_ = false;
        }
        const auto due = anchor_wall_ + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
                                            nanosecondsToSeconds(stamp - *anchor_stamp_) / rate_));
        if (now < due) {
          wake_.wait_until(lock, std::min(due, deadline), [this] {
            return interrupted_ || pending_seek_ || paused_ || controls_changed_;
          });
          interrupted_ = false;
          if (Clock::now() < due || pending_seek_ || paused_ || controls_changed_) return item;  // kNone
        } else if (now - due > kLateAfter) {
          status_.lagging = true;
          lagging_until_ = now + kLaggingHold;
          anchor_wall_ = now;
          anchor_stamp_ = stamp;
        }
        if (status_.lagging && Clock::now() > lagging_until_) status_.lagging = false;
      }
    }
    status_.time = stamp;
  }
  item.kind = SourceItem::Kind::kEvent;
  item.event = std::move(buffer_.front());
  buffer_.pop_front();
  return item;
}

SourceStatus MissionLogSource::status() const {
  const std::lock_guard lock(mutex_);
  SourceStatus s = status_;
  s.rate = rate_;
  s.paused = paused_;
  return s;
}

void MissionLogSource::interrupt() {
  {
    const std::lock_guard lock(mutex_);
    interrupted_ = true;
  }
  wake_.notify_all();
}

void MissionLogSource::setPaused(bool paused) {
  {
    const std::lock_guard lock(mutex_);
    if (paused_ == paused) return;
    paused_ = paused;
    controls_changed_ = true;
    if (paused) status_.lagging = false;
  }
  wake_.notify_all();
}

void MissionLogSource::setRate(double rate) {
  {
    const std::lock_guard lock(mutex_);
    rate_ = std::clamp(rate, kMinRate, kMaxRate);
    controls_changed_ = true;
  }
  wake_.notify_all();
}

void MissionLogSource::seek(Stamp to) {
  {
    const std::lock_guard lock(mutex_);
    pending_seek_ = to;
    fast_forward_until_.reset();
    steps_ = 0;
  }
  wake_.notify_all();
}

void MissionLogSource::stepOnce() {
  {
    const std::lock_guard lock(mutex_);
    ++steps_;
  }
  wake_.notify_all();
}

void MissionLogSource::fastForwardTo(Stamp until) {
  {
    const std::lock_guard lock(mutex_);
    fast_forward_until_ = until;
  }
  wake_.notify_all();
}

void MissionLogSource::cancelFastForward() {
  {
    const std::lock_guard lock(mutex_);
    if (!fast_forward_until_) return;
    fast_forward_until_.reset();
    controls_changed_ = true;
  }
  wake_.notify_all();
}

}  // namespace tankside::core
