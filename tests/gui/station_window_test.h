#pragma once
// The set-up of the tests that open the station's real window: the core and station
// parameters, a logger, and a layout file of the test's own, so that no test starts from the
// docks another one saved.

#include <QString>
#include <QTemporaryDir>
#include <gtest/gtest.h>

#include "station_parameters.h"
#include "tankside/core/logging/logger.h"
#include "tankside/core/params/parameter_registry.h"
#include "tankside/core/pipeline/core_parameters.h"

namespace tankside::gui::testing {

class StationWindowTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(dir_.isValid());
    core::defineCoreParameters(registry_);
    defineStationParameters(registry_);
  }
  QString settingsPath() const { return dir_.filePath("layout.ini"); }

  QTemporaryDir dir_;
  core::ParameterRegistry registry_;
  core::Logger logger_;
};

}  // namespace tankside::gui::testing
