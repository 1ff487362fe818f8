#pragma once
// Posts work from any thread to a QObject's own thread, safe against the object going away:
// once detach() has returned, nothing more reaches the target, and work already queued is
// discarded by Qt together with the target.
//
// Used where core code calls back on its worker threads (registry listeners, log sinks).

#include <functional>
#include <memory>
#include <mutex>

#include <QMetaObject>
#include <QObject>

namespace tankside::gui {

class GuiThreadRelay {
 public:
  explicit GuiThreadRelay(QObject* target) : target_(target) {}

  void post(std::function<void()> work) {
    std::lock_guard lock(mutex_);
    if (target_ == nullptr) return;
    QMetaObject::invokeMethod(target_, std::move(work), Qt::QueuedConnection);
  }

  // Call from the target's destructor.
  void detach() {
    std::lock_guard lock(mutex_);
    target_ = nullptr;
  }

 private:
  std::mutex mutex_;
  QObject* target_;  // guarded by mutex_
};

}  // namespace tankside::gui
