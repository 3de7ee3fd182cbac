#pragma once

#include <string>
#include <utility>
#include <vector>

#include "systems/framework/time_series.h"

namespace slung {

/// The true payload mass over a flight: (time from which it holds, kg), the first at the start.
using MassSteps = std::vector<std::pair<double, double>>;

/// The figures an engineer looks at first for one flight, from a log with the columns of
/// trajectory.csv (docs/outputs.md), rendered with gnuplot into `directory` (which must exist):
///   position.png   x, y, z against the reference, m
///   swing.png      α and β, degrees
///   forces.png     commanded and produced thrust, cable tension, N
///   mass.png       the estimate m̂ against the true mass `true_mass`, kg
///   path.png       3-D path of the vehicle, the payload and the reference
///   animation.gif  vehicle, cable and payload over the flight (5× real time)
/// `name` titles them. Returns the files written, in that order. Throws GnuplotError if
/// gnuplot fails and FileError if a file cannot be written (check IsGnuplotAvailable first).
std::vector<std::string> WriteFlightFigures(const TimeSeries& log, const MassSteps& true_mass,
                                            const std::string& name, const std::string& directory);

/// Only the animation of WriteFlightFigures, into `path`.
void WriteFlightAnimation(const TimeSeries& log, const std::string& name, const std::string& path);

}  // namespace slung
