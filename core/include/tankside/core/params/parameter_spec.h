#pragma once
// One tunable parameter described as data: dotted name, type, default, unit, range and a
// one-line description. The same description feeds preset files, `--set key=value`, the
// station's parameter panel and the parameter-change records of a mission log.

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace tankside::core {

enum class ParameterType { kFlag, kInteger, kReal, kText, kChoice };

// kFlag -> bool, kInteger -> int64_t, kReal -> double, kText and kChoice -> std::string.
using ParameterValue = std::variant<bool, std::int64_t, double, std::string>;

// A refused parameter name or value. The message names the parameter and says why.
class ParameterError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ParameterSpec {
  std::string name;  // "laser.threshold": lower-case words, digits and '_', joined by '.'
  ParameterType type = ParameterType::kReal;
  ParameterValue default_value = 0.0;
  std::string unit;                // "m", "px", "rad", "Hz"; empty when dimensionless
  std::optional<double> minimum;   // inclusive, numeric types only
  std::optional<double> maximum;   // inclusive, numeric types only
  // Numeric types only: one value accepted besides [minimum, maximum], meaning "off" or "the
  // other model" (fastslam.motion_noise_dof: 0 is Gaussian, 3..1000 Student-t).
  std::optional<double> sentinel;
  std::vector<std::string> choices;  // kChoice only
  std::string description;         // one line, shown as the panel's tooltip

  static ParameterSpec real(std::string name, double default_value, std::string unit,
                            std::optional<double> minimum, std::optional<double> maximum,
                            std::string description);
  static ParameterSpec integer(std::string name, std::int64_t default_value, std::string unit,
                               std::optional<double> minimum, std::optional<double> maximum,
                               std::string description);
  static ParameterSpec flag(std::string name, bool default_value, std::string description);
  static ParameterSpec text(std::string name, std::string default_value, std::string description);
  static ParameterSpec choice(std::string name, std::string default_value,
                              std::vector<std::string> choices, std::string description);

  // The spec with `value` as its sentinel (see above).
  ParameterSpec withSentinel(double value) &&;

  // "1 .. 100000", "0.01 .. ", "3 .. 1000, or 0"; empty without a bound.
  std::string rangeText() const;

  // The group a parameter belongs to: the part of its name before the last '.'.
  std::string group() const;
};

const char* parameterTypeName(ParameterType type);

// True when `name` is a well-formed dotted parameter name.
bool isValidParameterName(std::string_view name);

// Why `value` is not acceptable for `spec` (wrong type, out of range, not a choice,
// not finite), or nullopt when it is. An integer is accepted for a real parameter.
std::optional<std::string> validateParameterValue(const ParameterSpec& spec,
                                                  const ParameterValue& value);

// `value` converted to the spec's own representation (an integer for a real parameter
// becomes a double). Call after validateParameterValue accepted it.
ParameterValue normaliseParameterValue(const ParameterSpec& spec, const ParameterValue& value);

// Parses text as given on the command line or in a preset file. Flags take
// true/false/yes/no/on/off/1/0. Throws ParameterError naming the parameter.
ParameterValue parseParameterValue(const ParameterSpec& spec, std::string_view text);

// Shortest text that parses back to the same value ("0.1", "23", "true", "ekf").
std::string formatParameterValue(const ParameterValue& value);

}  // namespace tankside::core
