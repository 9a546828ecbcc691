// Compiled replacements for the serial N_Vector operations that CVODE and ARKODE call.
//
// Debian 12's SUNDIALS 6.4.1 libraries are built without optimisation (the object code keeps
// every value on the stack), so on a 4-state plant the vector kernels cost more than the
// physics. SUNDIALS lets a vector carry its own operations table and clones copy it: installing
// these on the template vector before CVodeInit / ERKStepCreate covers every vector the solvers
// make. Each kernel does the serial implementation's arithmetic in the same order, special
// cases included (the linear sum by a formula with the same bits, see there), so results are
// bit for bit those of N_V*_Serial (serial_vector_ops_test.cpp). A template vector of the
// plant's length 4 gets kernels with that length fixed at compile time.
// The .cpp also defines SUNDIALS' generic vector entry points (N_VLinearSum and the like), which
// the libraries then call instead of their own unoptimised ones (see there).
// Private to core: only the integrator, the dense solver ops and their tests include it.
#pragma once

#include <nvector/nvector_serial.h>

namespace passivearm {

// Replaces the operations of a serial vector `v` (before it is cloned).
void InstallCompiledSerialOps(N_Vector v);

// The data of a serial vector, read from its content: N_VGetArrayPointer is two calls through
// the library (and its table) for the same pointer, on every right-hand-side evaluation.
inline sunrealtype* SerialData(N_Vector v) { return NV_DATA_S(v); }

}  // namespace passivearm
