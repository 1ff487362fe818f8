#pragma once
// Whether a graphical session is reachable, asked before QApplication exists: Qt aborts the
// process when its platform plugin cannot connect, and the station must instead say what is
// wrong and how to run it.

#include <string>

namespace tankside::gui {

struct DisplayStatus {
  bool available = false;
  std::string reason;  // why not, when !available
};

DisplayStatus checkDisplay();

// What to tell a user who has no display.
std::string noDisplayAdvice();

}  // namespace tankside::gui
