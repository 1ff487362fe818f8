// GoogleTest entry for the GUI tests: one QApplication for all of them, with VTK's OpenGL
// surface format. Listing tests needs no display; running them fails (never skips) without one.

#include <iostream>
#include <string>

#include <QApplication>
#include <QSurfaceFormat>
#include <QVTKOpenGLNativeWidget.h>
#include <gtest/gtest.h>

#include "display_check.h"

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  if (::testing::GTEST_FLAG(list_tests)) return RUN_ALL_TESTS();
  const auto display = tankside::gui::checkDisplay();
  if (!display.available) {
    std::cerr << "gui_test: " << display.reason
              << ". The GUI tests need a display: run them through the README's test command, "
                 "which starts Xvfb, or under xvfb-run.\n";
    return 1;
  }
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  return RUN_ALL_TESTS();
}
