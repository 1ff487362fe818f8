#include "time_text.h"

#include <cstdint>
#include <cstdlib>

namespace tankside::gui {

QString timeText(core::Stamp t, core::Stamp origin) {
  // Rounded in integers, so that 2.0005 s and -0.0004 s read the same on every machine.
  const std::int64_t ms = (t - origin + (t >= origin ? 500'000 : -500'000)) / 1'000'000;
  const std::int64_t whole = std::llabs(ms) / 1000;
  const std::int64_t frac = std::llabs(ms) % 1000;
  return QStringLiteral("%1%2.%3 s")
      .arg(ms < 0 ? QStringLiteral("-") : QString())
      .arg(whole)
      .arg(frac, 3, 10, QLatin1Char('0'));
}

}  // namespace tankside::gui
