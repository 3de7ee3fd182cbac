#pragma once

// The paper's Table 2 written out independently of PaperGainSchedule, for the tests that check
// schedules against it.

#include "systems/controllers/gain_schedule.h"

namespace slung::test {

/// Table 2's gains at payload mass m (kg), in PositionGains vector order.
inline PositionGainVector Table2(double m) {
  PositionGainVector v;
  v << 1, 1, 6, 0.6 * (5 - m), 0.6 * (5 - m), 7, 16 * m / 5, 16 * m / 5, 2 * m, 2 * m, 1.0 / 3;
  return v;
}

}  // namespace slung::test
