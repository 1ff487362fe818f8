#pragma once
// Reads a state's camera pictures back from its mission log (architecture.md, "The station's
// spine"). The state history keeps pictures only for its newest picture window; an older
// state keeps the capture stamps of the pictures it was computed from, and this reads exactly
// those messages again through the log's chunk index: one chunk per camera, decoded only for
// the message whose publish time (the capture stamp, as the recorder writes it) matches.
//
// read() works on the calling thread. request()/take() do the same on the recall's own
// thread, newest request only (an older one not yet started is replaced), so that the
// station's GUI thread never waits on the disk or a JPEG decoder.

#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "tankside/core/log/mcap_reader.h"
#include "tankside/core/model/sensor_event.h"
#include "tankside/core/model/stamp.h"

namespace tankside::core {

struct PictureRequest {
  std::optional<Stamp> forward;   // capture stamps wanted; nullopt: not wanted
  std::optional<Stamp> downward;
  bool operator==(const PictureRequest&) const = default;
};

struct RecalledPictures {
  PictureRequest request;
  std::shared_ptr<const ForwardFrame> forward;    // null when not asked for or not found
  std::shared_ptr<const DownwardFrame> downward;
  std::vector<std::string> problems;  // a picture asked for and not found, and why
};

class PictureRecall {
 public:
  // How long after its capture a frame may have been logged (the link's latency).
  static constexpr std::int64_t kLatestLoggingNs = 2'000'000'000;

  // Opens its own reader of `mcap_path` (the summary only). Throws std::runtime_error naming
  // the file when it cannot be opened.
  explicit PictureRecall(const std::string& mcap_path);
  ~PictureRecall();  // stops and joins its thread
  PictureRecall(const PictureRecall&) = delete;
  PictureRecall& operator=(const PictureRecall&) = delete;

  RecalledPictures read(const PictureRequest& request) const;

  void request(const PictureRequest& request);
  // The result of the newest request once it is read; each result is taken once.
  std::optional<RecalledPictures> take();

 private:
  void run();

  std::string path_;
  log::McapReader reader_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<PictureRequest> pending_;    // guarded by mutex_
  std::optional<RecalledPictures> done_;     // guarded by mutex_
  bool stop_ = false;                        // guarded by mutex_
  std::thread thread_;
};

}  // namespace tankside::core
