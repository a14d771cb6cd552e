/* Calls every per-period function of the ABI (reset, evaluate, evaluate_rotors,
 * evaluate_rates, advance, status_message), in double and in float, and nothing else. Linked against the library built
 * with `panic-unreachable`, whose panic handler calls an undefined symbol, this program links
 * only if no panic is reachable from these functions (`cargo xtask nostd`). */
#include <stdio.h>
#include <string.h>

#include "aerobat.h"

int main(void) {
    AerobatController controller;
    memset(&controller, 0, sizeof controller);
    AerobatState x;
    memset(&x, 0, sizeof x);
    AerobatReference r;
    memset(&r, 0, sizeof r);
    AerobatAllocation allocation;
    memset(&allocation, 0, sizeof allocation);
    AerobatWrench w;
    AerobatRateCommand c;
    AerobatDiagnostics d;
    double forces[4];
    /* Memory that create never saw: every call must refuse it. */
    int ok = aerobat_controller_reset(&controller, &x, &r) == AEROBAT_STATUS_NOT_CREATED &&
             aerobat_controller_evaluate(&controller, &x, &r, &w, &d) == AEROBAT_STATUS_NOT_CREATED &&
             aerobat_controller_evaluate_rotors(&controller, &x, &r, &allocation, forces, &d) ==
                 AEROBAT_STATUS_NOT_CREATED &&
             aerobat_controller_evaluate_rates(&controller, &x, &r, &c, &d) ==
                 AEROBAT_STATUS_NOT_CREATED &&
             aerobat_controller_advance(&controller, 0.002) == AEROBAT_STATUS_NOT_CREATED;
    AerobatControllerF32 single;
    memset(&single, 0, sizeof single);
    AerobatStateF32 xs;
    memset(&xs, 0, sizeof xs);
    AerobatReferenceF32 rs;
    memset(&rs, 0, sizeof rs);
    AerobatAllocationF32 allocation_single;
    memset(&allocation_single, 0, sizeof allocation_single);
    AerobatWrenchF32 ws;
    AerobatRateCommandF32 cs;
    AerobatDiagnosticsF32 ds;
    float forces_single[4];
    ok = ok && aerobat_controller_reset_f32(&single, &xs, &rs) == AEROBAT_STATUS_NOT_CREATED &&
         aerobat_controller_evaluate_f32(&single, &xs, &rs, &ws, &ds) == AEROBAT_STATUS_NOT_CREATED &&
         aerobat_controller_evaluate_rotors_f32(&single, &xs, &rs, &allocation_single,
                                                forces_single, &ds) == AEROBAT_STATUS_NOT_CREATED &&
         aerobat_controller_evaluate_rates_f32(&single, &xs, &rs, &cs, &ds) ==
             AEROBAT_STATUS_NOT_CREATED &&
         aerobat_controller_advance_f32(&single, 0.002f) == AEROBAT_STATUS_NOT_CREATED;
    printf("nostd-check: per-period calls link without a reachable panic (%s)\n",
           aerobat_status_message(AEROBAT_STATUS_NOT_CREATED));
    return ok ? 0 : 1;
}
