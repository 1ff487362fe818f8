#pragma once
// A plot's series by its label, as the station's plot views hold them (null when absent).

#include <string>

#include "plot_view.h"
#include "tankside/core/review/review_series.h"

namespace tankside::gui::testing {

inline const core::TimeSeries* plotSeries(const PlotView* view, const std::string& label) {
  if (view == nullptr) return nullptr;
  for (const core::TimeSeries& s : view->plot().series) {
    if (s.label == label) return &s;
  }
  return nullptr;
}

}  // namespace tankside::gui::testing
