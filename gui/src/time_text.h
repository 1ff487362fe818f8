#pragma once
// How the station writes a time for a person: seconds since the session's origin, to the
// millisecond ("12.345 s"). The origin is the start of what is shown (a log's first stamp,
// the simulated trial's zero, or the first state of a live link, whose vehicle stamps with
// its wall clock), so the timeline and every caption count from the same instant. Only what
// is shown changes: logs, CSV and JSON keep the vehicle's own stamps.

#include <QString>

#include "tankside/core/model/stamp.h"

namespace tankside::gui {

QString timeText(core::Stamp t, core::Stamp origin = {});

}  // namespace tankside::gui
