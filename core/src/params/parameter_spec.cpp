#include "tankside/core/params/parameter_spec.h"

#include "tankside/core/model/input_file.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>

namespace tankside::core {

namespace {

std::string describeNumber(double v) {
  std::ostringstream out;
  out.precision(15);
  out << v;
  return out.str();
}

std::string joinChoices(const std::vector<std::string>& choices) {
  std::string out;
  for (std::size_t i = 0; i < choices.size(); ++i) {
    if (i > 0) out += ", ";
    out += choices[i];
  }
  return out;
}

std::string trimmed(std::string_view text) {
  const auto begin = text.find_first_not_of(" \t\r\n");
  if (begin == std::string_view::npos) return {};
  const auto end = text.find_last_not_of(" \t\r\n");
  return std::string(text.substr(begin, end - begin + 1));
}

}  // namespace

ParameterSpec ParameterSpec::real(std::string name, double default_value, std::string unit,
                                  std::optional<double> minimum, std::optional<double> maximum,
                                  std::string description) {
  ParameterSpec s;
  s.name = std::move(name);
  s.type = ParameterType::kReal;
  s.default_value = default_value;
  s.unit = std::move(unit);
  s.minimum = minimum;
  s.maximum = maximum;
  s.description = std::move(description);
  return s;
}

ParameterSpec ParameterSpec::integer(std::string name, std::int64_t default_value,
                                     std::string unit, std::optional<double> minimum,
                                     std::optional<double> maximum, std::string description) {
  ParameterSpec s;
  s.name = std::move(name);
  s.type = ParameterType::kInteger;
  s.default_value = default_value;
  s.unit = std::move(unit);
  s.minimum = minimum;
  s.maximum = maximum;
  s.description = std::move(description);
  return s;
}

ParameterSpec ParameterSpec::flag(std::string name, bool default_value, std::string description) {
  ParameterSpec s;
  s.name = std::move(name);
  s.type = ParameterType::kFlag;
  s.default_value = default_value;
  s.description = std::move(description);
  return s;
}

ParameterSpec ParameterSpec::text(std::string name, std::string default_value,
                                  std::string description) {
  ParameterSpec s;
  s.name = std::move(name);
  s.type = ParameterType::kText;
  s.default_value = std::move(default_value);
  s.description = std::move(description);
  return s;
}

ParameterSpec ParameterSpec::choice(std::string name, std::string default_value,
                                    std::vector<std::string> choices, std::string description) {
  ParameterSpec s;
  s.name = std::move(name);
  s.type = ParameterType::kChoice;
  s.default_value = std::move(default_value);
  s.choices = std::move(choices);
  s.description = std::move(description);
  return s;
}

ParameterSpec ParameterSpec::withSentinel(double value) && {
  sentinel = value;
  return std::move(*this);
}

std::string ParameterSpec::rangeText() const {
  if (!minimum && !maximum) return {};
  std::string out = (minimum ? describeNumber(*minimum) : std::string()) + " .. " +
                    (maximum ? describeNumber(*maximum) : std::string());
  if (sentinel) out += ", or " + describeNumber(*sentinel);
  return out;
}

std::string ParameterSpec::group() const {
  const auto dot = name.rfind('.');
  return dot == std::string::npos ? std::string() : name.substr(0, dot);
}

const char* parameterTypeName(ParameterType type) {
  switch (type) {
    case ParameterType::kFlag: return "flag";
    case ParameterType::kInteger: return "integer";
    case ParameterType::kReal: return "real";
    case ParameterType::kText: return "text";
    case ParameterType::kChoice: return "choice";
  }
  return "unknown";
}

bool isValidParameterName(std::string_view name) {
  if (name.empty()) return false;
  bool word_start = true;
  for (const char c : name) {
    if (c == '.') {
      if (word_start) return false;  // empty word
      word_start = true;
      continue;
    }
    const bool lower = c >= 'a' && c <= 'z';
    const bool digit = c >= '0' && c <= '9';
    if (word_start && !lower) return false;  // a word starts with a letter
    if (!lower && !digit && c != '_') return false;
    word_start = false;
  }
  return !word_start;
}

std::optional<std::string> validateParameterValue(const ParameterSpec& spec,
                                                  const ParameterValue& value) {
  const std::string& n = spec.name;
  switch (spec.type) {
    case ParameterType::kFlag:
      if (!std::holds_alternative<bool>(value)) return n + ": expected true or false";
      return std::nullopt;
    case ParameterType::kText:
      if (!std::holds_alternative<std::string>(value)) return n + ": expected text";
      return std::nullopt;
    case ParameterType::kChoice: {
      const auto* text = std::get_if<std::string>(&value);
      if (text == nullptr) return n + ": expected one of " + joinChoices(spec.choices);
      if (std::find(spec.choices.begin(), spec.choices.end(), *text) == spec.choices.end()) {
        return n + ": '" + excerpt(*text) + "' is not one of " + joinChoices(spec.choices);
      }
      return std::nullopt;
    }
    case ParameterType::kInteger:
    case ParameterType::kReal: {
      double v = 0.0;
      // Whole numbers compared exactly (a double has 53 bits: 2^53 + 1 would pass 2^53).
      long double exact = 0.0L;
      if (const auto* i = std::get_if<std::int64_t>(&value)) {
        v = static_cast<double>(*i);
        exact = static_cast<long double>(*i);
      } else if (const auto* d = std::get_if<double>(&value);
                 d != nullptr && spec.type == ParameterType::kReal) {
        v = *d;
        exact = static_cast<long double>(v);
        if (!std::isfinite(v)) return n + ": " + describeNumber(v) + " is not a finite number";
      } else {
        return n + (spec.type == ParameterType::kInteger ? ": expected a whole number"
                                                          : ": expected a number");
      }
      if (spec.sentinel && exact == static_cast<long double>(*spec.sentinel)) return std::nullopt;
      const std::string unit = spec.unit.empty() ? "" : " " + spec.unit;
      const std::string besides = spec.sentinel ? " (or exactly " + describeNumber(*spec.sentinel) + ")" : "";
      if (spec.minimum && exact < static_cast<long double>(*spec.minimum)) {
        return n + ": " + describeNumber(v) + unit + " is below the minimum " +
               describeNumber(*spec.minimum) + unit + besides;
      }
      if (spec.maximum && exact > static_cast<long double>(*spec.maximum)) {
        return n + ": " + describeNumber(v) + unit + " is above the maximum " +
               describeNumber(*spec.maximum) + unit + besides;
      }
      return std::nullopt;
    }
  }
  return n + ": unknown parameter type";
}

ParameterValue normaliseParameterValue(const ParameterSpec& spec, const ParameterValue& value) {
  if (spec.type == ParameterType::kReal) {
    if (const auto* i = std::get_if<std::int64_t>(&value)) return static_cast<double>(*i);
  }
  return value;
}

ParameterValue parseParameterValue(const ParameterSpec& spec, std::string_view raw) {
  const std::string text = trimmed(raw);
  const auto fail = [&](const std::string& expected) {
    return ParameterError(spec.name + ": '" + excerpt(text) + "' is not " + expected);
  };
  switch (spec.type) {
    case ParameterType::kFlag: {
      std::string lower = text;
      std::transform(lower.begin(), lower.end(), lower.begin(),
                     [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
      if (lower == "true" || lower == "yes" || lower == "on" || lower == "1") return true;
      if (lower == "false" || lower == "no" || lower == "off" || lower == "0") return false;
      throw fail("true or false");
    }
    case ParameterType::kInteger: {
      std::int64_t v = 0;
      const char* end = text.data() + text.size();
      const auto [ptr, ec] = std::from_chars(text.data(), end, v);
      if (text.empty() || ec != std::errc() || ptr != end) throw fail("a whole number");
      return v;
    }
    case ParameterType::kReal: {
      // from_chars for double rejects a leading '+'; accept it as people write it.
      std::string_view digits = text;
      if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
      double v = 0.0;
      const char* end = digits.data() + digits.size();
      const auto [ptr, ec] = std::from_chars(digits.data(), end, v);
      if (digits.empty() || ec != std::errc() || ptr != end) throw fail("a number");
      return v;
    }
    case ParameterType::kText:
    case ParameterType::kChoice:
      return text;
  }
  throw fail("a value of a known type");
}

std::string formatParameterValue(const ParameterValue& value) {
  return std::visit(
      [](const auto& v) -> std::string {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, bool>) {
          return v ? "true" : "false";
        } else if constexpr (std::is_same_v<T, std::int64_t>) {
          return std::to_string(v);
        } else if constexpr (std::is_same_v<T, double>) {
          char buf[64];
          const auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
          std::string out(buf, ec == std::errc() ? ptr : buf);
          // Keep reals recognisable as reals in preset files ("1.0", not "1").
          if (std::isfinite(v) && out.find_first_of(".eE") == std::string::npos) out += ".0";
          return out;
        } else {
          return v;
        }
      },
      value);
}

}  // namespace tankside::core
