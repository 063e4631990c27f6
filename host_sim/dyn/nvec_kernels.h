/*
 * host_sim/dyn/nvec_kernels.h - fast serial N_Vector operations for CVODE.
 *
 * Debian's libsundials 6.4.1 is built without optimisation, and with the
 * fleet's 102-element vectors its serial N_Vector loops were ~75 % of the
 * fleet's instructions (callgrind). hs_nvec_install_kernels points the ops
 * table of a serial N_Vector (content, memory, N_VGetArrayPointer unchanged)
 * at equivalent loops compiled with our flags; CVODE's clones copy the table.
 * Semantics are those of the SUNDIALS serial vector.
 */
#ifndef HS_NVEC_KERNELS_H
#define HS_NVEC_KERNELS_H

#include <nvector/nvector_serial.h>

/* v: a serial N_Vector (N_VNew_Serial), before it is given to CVodeInit. */
void hs_nvec_install_kernels(N_Vector v);

#endif /* HS_NVEC_KERNELS_H */
