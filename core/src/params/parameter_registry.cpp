#include "tankside/core/params/parameter_registry.h"

#include "tankside/core/model/input_file.h"

#include <algorithm>
#include <stdexcept>

namespace tankside::core {

namespace {

std::size_t editDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

}  // namespace

void ParameterRegistry::define(ParameterSpec spec) {
  if (!isValidParameterName(spec.name)) {
    throw std::logic_error("parameter name '" + spec.name + "' is not a dotted lower-case name");
  }
  if (spec.type == ParameterType::kChoice && spec.choices.empty()) {
    throw std::logic_error(spec.name + ": a choice parameter needs choices");
  }
  if (auto reason = validateParameterValue(spec, spec.default_value)) {
    throw std::logic_error("default refused: " + *reason);
  }
  spec.default_value = normaliseParameterValue(spec, spec.default_value);
  std::lock_guard lock(mutex_);
  if (entries_.count(spec.name) != 0) {
    throw std::logic_error("parameter '" + spec.name + "' is defined twice");
  }
  const std::string name = spec.name;
  ParameterValue initial = spec.default_value;
  entries_.emplace(name, Entry{std::move(spec), std::move(initial)});
}

const ParameterRegistry::Entry& ParameterRegistry::entryLocked(std::string_view name) const {
  const auto it = entries_.find(name);
  if (it != entries_.end()) return it->second;
  std::string message = "unknown parameter '" + excerpt(name) + "'";
  std::string best;
  std::size_t best_distance = 4;  // suggest only near misses
  // A name far longer than any known one is no near miss (and the distance costs its length).
  constexpr std::size_t kLongestSuggestible = 80;
  for (const auto& [known, entry] : entries_) {
    if (name.size() > kLongestSuggestible) break;
    const std::size_t d = editDistance(name, known);
    if (d < best_distance) {
      best_distance = d;
      best = known;
    }
  }
  if (!best.empty()) message += " (did you mean '" + best + "'?)";
  throw ParameterError(message);
}

bool ParameterRegistry::contains(std::string_view name) const {
  std::lock_guard lock(mutex_);
  return entries_.find(name) != entries_.end();
}

ParameterSpec ParameterRegistry::spec(std::string_view name) const {
  std::lock_guard lock(mutex_);
  return entryLocked(name).spec;
}

std::vector<std::string> ParameterRegistry::names() const {
  std::lock_guard lock(mutex_);
  std::vector<std::string> out;
  out.reserve(entries_.size());
  for (const auto& [name, entry] : entries_) out.push_back(name);
  return out;
}

std::vector<ParameterSpec> ParameterRegistry::specs() const {
  std::lock_guard lock(mutex_);
  std::vector<ParameterSpec> out;
  out.reserve(entries_.size());
  for (const auto& [name, entry] : entries_) out.push_back(entry.spec);
  return out;
}

ParameterValue ParameterRegistry::value(std::string_view name) const {
  std::lock_guard lock(mutex_);
  return entryLocked(name).value;
}

double ParameterRegistry::real(std::string_view name) const {
  const ParameterValue v = value(name);
  if (const auto* d = std::get_if<double>(&v)) return *d;
  if (const auto* i = std::get_if<std::int64_t>(&v)) return static_cast<double>(*i);
  throw ParameterError(std::string(name) + " is not numeric");
}

std::int64_t ParameterRegistry::integer(std::string_view name) const {
  const ParameterValue v = value(name);
  if (const auto* i = std::get_if<std::int64_t>(&v)) return *i;
  throw ParameterError(std::string(name) + " is not an integer parameter");
}

bool ParameterRegistry::flag(std::string_view name) const {
  const ParameterValue v = value(name);
  if (const auto* b = std::get_if<bool>(&v)) return *b;
  throw ParameterError(std::string(name) + " is not a flag parameter");
}

std::string ParameterRegistry::text(std::string_view name) const {
  const ParameterValue v = value(name);
  if (const auto* s = std::get_if<std::string>(&v)) return *s;
  throw ParameterError(std::string(name) + " is not a text parameter");
}

std::optional<std::string> ParameterRegistry::check(std::string_view name,
                                                    const ParameterValue& value) const {
  std::lock_guard lock(mutex_);
  try {
    return validateParameterValue(entryLocked(name).spec, value);
  } catch (const ParameterError& e) {
    return std::string(e.what());
  }
}

void ParameterRegistry::set(std::string_view name, const ParameterValue& value) {
  setAll({{std::string(name), value}});
}

void ParameterRegistry::setFromText(std::string_view name, std::string_view text) {
  const ParameterSpec s = spec(name);
  set(name, parseParameterValue(s, text));
}

void ParameterRegistry::applyAssignment(std::string_view assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0) {
    throw ParameterError("'" + excerpt(assignment) + "' is not of the form key=value");
  }
  std::string_view key = assignment.substr(0, eq);
  while (!key.empty() && (key.back() == ' ' || key.back() == '\t')) key.remove_suffix(1);
  setFromText(key, assignment.substr(eq + 1));
}

void ParameterRegistry::setAll(const std::vector<std::pair<std::string, ParameterValue>>& values) {
  std::vector<std::pair<std::string, ParameterValue>> changed;
  {
    std::lock_guard lock(mutex_);
    std::vector<std::pair<Entry*, ParameterValue>> staged;
    staged.reserve(values.size());
    for (const auto& [name, value] : values) {
      entryLocked(name);  // throws for an unknown name
      Entry& entry = entries_.find(name)->second;
      if (auto reason = validateParameterValue(entry.spec, value)) throw ParameterError(*reason);
      staged.emplace_back(&entry, normaliseParameterValue(entry.spec, value));
    }
    for (auto& [entry, value] : staged) {
      if (entry->value == value) continue;
      entry->value = value;
      changed.emplace_back(entry->spec.name, value);
    }
    if (!changed.empty()) ++revision_;
  }
  notify(changed);
}

void ParameterRegistry::resetToDefaults() {
  std::vector<std::pair<std::string, ParameterValue>> defaults;
  {
    std::lock_guard lock(mutex_);
    for (const auto& [name, entry] : entries_) defaults.emplace_back(name, entry.spec.default_value);
  }
  setAll(defaults);
}

std::map<std::string, ParameterValue> ParameterRegistry::values() const {
  std::lock_guard lock(mutex_);
  std::map<std::string, ParameterValue> out;
  for (const auto& [name, entry] : entries_) out.emplace(name, entry.value);
  return out;
}

std::uint64_t ParameterRegistry::revision() const {
  std::lock_guard lock(mutex_);
  return revision_;
}

std::unique_ptr<ParameterRegistry> ParameterRegistry::snapshot() const {
  auto copy = std::make_unique<ParameterRegistry>();
  std::lock_guard lock(mutex_);
  copy->entries_ = entries_;
  copy->revision_ = revision_;
  return copy;
}

int ParameterRegistry::addListener(Listener listener) {
  std::lock_guard lock(listeners_mutex_);
  const int handle = next_listener_++;
  listeners_.emplace(handle, std::move(listener));
  return handle;
}

void ParameterRegistry::removeListener(int handle) {
  std::lock_guard lock(listeners_mutex_);
  listeners_.erase(handle);
}

std::size_t ParameterRegistry::listenerCount() const {
  std::lock_guard lock(listeners_mutex_);
  return listeners_.size();
}

void ParameterRegistry::notify(const std::vector<std::pair<std::string, ParameterValue>>& changes) {
  if (changes.empty()) return;
  std::vector<Listener> listeners;
  {
    std::lock_guard lock(listeners_mutex_);
    for (const auto& [handle, listener] : listeners_) listeners.push_back(listener);
  }
  for (const auto& [name, value] : changes) {
    for (const auto& listener : listeners) listener(name, value);
  }
}

namespace {

void requireAccepted(const ParameterRegistry& specs, std::string_view name, const ParameterValue& value) {
  if (auto reason = specs.check(name, value)) throw std::invalid_argument(*reason);
}

}  // namespace

void requireParameterValue(const ParameterRegistry& specs, std::string_view name, double value) {
  requireAccepted(specs, name, value);
}

void requireParameterValue(const ParameterRegistry& specs, std::string_view name, std::int64_t value) {
  requireAccepted(specs, name, value);
}

void requireParameterValue(const ParameterRegistry& specs, std::string_view name, const std::string& value) {
  requireAccepted(specs, name, value);
}

}  // namespace tankside::core
