#pragma once

#include <nvector/nvector_serial.h>

namespace slung {

/// Replaces the operations of serial N_Vector `v` that CVODE's Adams method, its fixed-point
/// solver and its root finding call at every step (linear sums and combinations, scalings,
/// weighted RMS norms, element-wise absolute value, inverse, constant, product, comparison)
/// by this library's own optimised builds of the same kernels. Vectors cloned from `v` (all of
/// CVODE's work vectors) inherit them.
///
/// Each kernel performs the floating-point operations of SUNDIALS 6.4.1's nvector_serial.c in
/// the same order, with the same special cases (a linear sum with a coefficient of ±1, an
/// in-place update, ...), so every result is bit-for-bit the same: only the machine code
/// differs (Debian's libsundials_nvecserial is built without optimisation, so these kernels were
/// a fifth of a flight's CPU time). Call after N_VEnableFusedOps_Serial.
void UseOptimizedSerialKernels(N_Vector v);

}  // namespace slung
