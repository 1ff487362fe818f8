#pragma once
// The registry of every tunable parameter, by dotted name.
//
// Thread-safe: the station edits it on the GUI thread while the pipeline reads it on its
// worker thread. A change is visible to the next read; the pipeline watches revision() and,
// when it has moved, takes a snapshot() (one consistent set, never torn by a preset loaded
// mid-read) and rebuilds its options structs from that at the next frame.

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "tankside/core/params/parameter_spec.h"

namespace tankside::core {

class ParameterRegistry {
 public:
  using Listener = std::function<void(const std::string& name, const ParameterValue& value)>;

  ParameterRegistry() = default;
  ParameterRegistry(const ParameterRegistry&) = delete;
  ParameterRegistry& operator=(const ParameterRegistry&) = delete;

  // Adds a parameter at its default. Throws std::logic_error for a malformed name, a
  // duplicate or a default that its own spec refuses: those are programming errors.
  void define(ParameterSpec spec);

  bool contains(std::string_view name) const;
  // Throws ParameterError for an unknown name (with the closest known name when there is one).
  ParameterSpec spec(std::string_view name) const;
  std::vector<std::string> names() const;  // sorted
  std::vector<ParameterSpec> specs() const;  // sorted by name

  ParameterValue value(std::string_view name) const;
  double real(std::string_view name) const;
  std::int64_t integer(std::string_view name) const;
  bool flag(std::string_view name) const;
  std::string text(std::string_view name) const;  // kText and kChoice

  // Why `value` would be refused for `name`, or nullopt when set() would accept it.
  std::optional<std::string> check(std::string_view name, const ParameterValue& value) const;

  // Throws ParameterError with check()'s reason; the stored value is then unchanged.
  void set(std::string_view name, const ParameterValue& value);
  void setFromText(std::string_view name, std::string_view text);
  // "laser.threshold=40", as given to --set.
  void applyAssignment(std::string_view assignment);
  // Sets several values at once: all are checked first, and none is applied if any is refused.
  void setAll(const std::vector<std::pair<std::string, ParameterValue>>& values);

  void resetToDefaults();
  std::map<std::string, ParameterValue> values() const;

  // Increases on every change that altered a value.
  std::uint64_t revision() const;

  // A copy of every spec and value and the revision, taken under one lock: readers of the
  // copy see one consistent set. The copy has no listeners.
  std::unique_ptr<ParameterRegistry> snapshot() const;

  // Called after each change, on the thread that made it, outside the registry's lock.
  int addListener(Listener listener);
  void removeListener(int handle);
  std::size_t listenerCount() const;

 private:
  struct Entry {
    ParameterSpec spec;
    ParameterValue value;
  };
  const Entry& entryLocked(std::string_view name) const;
  void notify(const std::vector<std::pair<std::string, ParameterValue>>& changes);

  mutable std::mutex mutex_;
  std::map<std::string, Entry, std::less<>> entries_;  // guarded by mutex_
  std::uint64_t revision_ = 0;                         // guarded by mutex_
  std::map<int, Listener> listeners_;                  // guarded by listeners_mutex_
  int next_listener_ = 1;                              // guarded by listeners_mutex_
  mutable std::mutex listeners_mutex_;
};

// Throws std::invalid_argument with validateParameterValue()'s reason (which names the
// parameter) when `specs` refuses `value` for `name`: how the options' check() refuse a value
// out of range through the very spec that the registry uses, so each range is written once.
void requireParameterValue(const ParameterRegistry& specs, std::string_view name, double value);
void requireParameterValue(const ParameterRegistry& specs, std::string_view name, std::int64_t value);
void requireParameterValue(const ParameterRegistry& specs, std::string_view name, const std::string& value);
inline void requireParameterValue(const ParameterRegistry& specs, std::string_view name, int value) {
  requireParameterValue(specs, name, static_cast<std::int64_t>(value));
}
inline void requireParameterValue(const ParameterRegistry& specs, std::string_view name, long long value) {
  requireParameterValue(specs, name, static_cast<std::int64_t>(value));
}

// A registry holding the parameters that `define` adds, built on the first call and kept:
// a module's catalogue, from which its options' check() read the ranges.
template <void (*define)(ParameterRegistry&)>
const ParameterRegistry& parameterCatalogue() {
  static const std::unique_ptr<ParameterRegistry> catalogue = [] {
    auto registry = std::make_unique<ParameterRegistry>();
    define(*registry);
    return registry;
  }();
  return *catalogue;
}

}  // namespace tankside::core
