#include "systems/controllers/paper_gain_schedule.h"

namespace slung {

PositionGains PaperGainSchedule::Evaluate(double m) const {
  PositionGains g;
  g.kpq << 1.0, 1.0, 6.0;
  g.kdq << 0.6 * (5.0 - m), 0.6 * (5.0 - m), 7.0;
  g.kpl << 16.0 * m / 5.0, 16.0 * m / 5.0;
  g.kdl << 2.0 * m, 2.0 * m;
  g.km = 1.0 / 3.0;
  return g;
}

std::unique_ptr<GainSchedule> PaperGainSchedule::Clone() const {
  return std::make_unique<PaperGainSchedule>(*this);
}

}  // namespace slung
