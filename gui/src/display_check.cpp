#include "display_check.h"

#include <cstdlib>
#include <string_view>

#include <xcb/xcb.h>

namespace tankside::gui {

namespace {

std::string_view environment(const char* name) {
  const char* value = std::getenv(name);
  return value == nullptr ? std::string_view() : std::string_view(value);
}

}  // namespace

DisplayStatus checkDisplay() {
  const std::string_view platform = environment("QT_QPA_PLATFORM");
  if (!platform.empty() && platform != "xcb") return {true, {}};  // the user chose a platform
  if (platform.empty() && !environment("WAYLAND_DISPLAY").empty()) return {true, {}};
  const std::string_view display = environment("DISPLAY");
  if (display.empty()) return {false, "no display: DISPLAY is not set"};
  int screen = 0;
  xcb_connection_t* connection = xcb_connect(nullptr, &screen);
  const bool ok = connection != nullptr && xcb_connection_has_error(connection) == 0;
  if (connection != nullptr) xcb_disconnect(connection);
  if (!ok) return {false, "cannot connect to the X display '" + std::string(display) + "'"};
  return {true, {}};
}

std::string noDisplayAdvice() {
  return "The station is a desktop program and needs a graphical session.\n"
         "  - on a desktop, run it from a terminal inside that session;\n"
         "  - over ssh, connect with 'ssh -X' so DISPLAY is forwarded;\n"
         "  - on a machine without a screen, give it a virtual one:\n"
         "      xvfb-run -a -s '-screen 0 1600x1000x24' tankside --screenshot station.png\n"
         "The headless tools need no display at all: see 'tankside-cli --help'.";
}

}  // namespace tankside::gui
