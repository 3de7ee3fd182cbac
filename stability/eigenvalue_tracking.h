#pragma once

#include <Eigen/Dense>
#include <vector>

namespace slung {

/// Orders the spectra of a matrix family at successive parameter values (e.g. A2's blocks over
/// payload mass) so that entry i of each continues entry i of the one before: the permutation
/// with the smallest summed distance Σ_i |λ_k(i) − λ̃_k(i)| to the linear prediction
/// λ̃_k = 2 λ_{k−1} − λ_{k−2} (λ_{k−1} for the second), so that two curves that cross go on
/// through the crossing instead of bouncing off each other. An eigenvalue solver returns
/// eigenvalues in no particular order, and sorting them (by real part) swaps two curves
/// wherever their real parts cross, which a plot shows as spikes. The first spectrum is
/// sorted by decreasing real part, then imaginary part. Exhaustive over permutations, so
/// meant for small blocks (at most 8 eigenvalues); throws std::invalid_argument for spectra
/// of different sizes or more than 8 eigenvalues.
std::vector<Eigen::VectorXcd> TrackEigenvalues(std::vector<Eigen::VectorXcd> spectra);

}  // namespace slung
