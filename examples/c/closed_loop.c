/*
 * A closed loop in C through the auvpath C API (crates/auv-ffi/include/auvpath.h):
 * the dynamic (backstepping) controller of LS07 Prop. 2 steering the Infante
 * plant onto the LS07 Table I path from (-20, 30) m, at 100 Hz for 60 s, as
 * the bundled scenario ls07_fig3_6 starts. Exits 0 when the cross-track
 * error has converged (|y1| < 0.1 m over the last 10 s) and a rejected
 * configuration kept the previous one; prints the final errors.
 *
 * Build (what crates/auv-ffi/tests/c_example.rs does):
 *   cargo build -p auv-ffi
 *   cc -std=c11 -Wall -Wextra -Werror -Icrates/auv-ffi/include examples/c/closed_loop.c \
 *      target/debug/libauv_ffi.a -lm -lpthread -ldl -o closed_loop
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "auvpath.h"

static int check(uint32_t status, const char *what) {
    if (status != AUV_OK) {
        fprintf(stderr, "%s: %s\n", what, auv_status_name(status));
        return 1;
    }
    return 0;
}

int main(void) {
    /* Caller-owned storage: static, no allocation anywhere. */
    static AuvDynamicF64 ctrl;
    static AuvInfanteF64 plant;
    if (sizeof ctrl != auv_dynamic_f64_size() || sizeof plant != auv_infante_f64_size()) {
        fprintf(stderr, "header and library disagree on the state sizes\n");
        return 1;
    }

    AuvDynamicConfigF64 cfg;
    AuvInfanteParamsF64 params;
    if (check(auv_dynamic_f64_default_config(&cfg), "default config") ||
        check(auv_dynamic_f64_init(&ctrl), "init") ||
        check(auv_dynamic_f64_configure(&ctrl, &cfg), "configure") ||
        check(auv_infante_f64_default_params(&params), "plant params") ||
        check(auv_infante_f64_init(&plant), "plant init") ||
        check(auv_infante_f64_configure(&plant, &params), "plant configure")) {
        return 1;
    }

    /* A bad gain is rejected, named, and the previous configuration stays. */
    AuvDynamicConfigF64 bad = cfg;
    bad.gains.k1 = -1.0;
    uint32_t status = auv_dynamic_f64_configure(&ctrl, &bad);
    if (status != AUV_E_CONFIG || strcmp(auv_dynamic_f64_error_field(&ctrl), "k1") != 0) {
        fprintf(stderr, "k1 = -1 not rejected as k1 (status %u)\n", (unsigned)status);
        return 1;
    }

    const double dt = 0.01;
    const int ticks = 6000;
    double x[6] = {-20.0, 30.0, 0.0, 0.5, 0.0, 0.0}; /* x, y, psi, u, v, r */
    double worst_late = 0.0;
    AuvDiagnostics2F64 diag;
    for (int k = 0; k < ticks; ++k) {
        AuvForces2F64 cmd;
        if (check(auv_dynamic_f64_step(&ctrl, x, dt, &cmd, &diag), "step") ||
            check(auv_infante_f64_step(&plant, x, &cmd, dt, 1), "plant step")) {
            fprintf(stderr, "at tick %d\n", k);
            return 1;
        }
        if (k >= ticks - 1000 && fabs(diag.y1) > worst_late) {
            worst_late = fabs(diag.y1);
        }
    }
    /* A non-finite measurement is refused and writes no command. */
    double nan_x[6] = {NAN, 0.0, 0.0, 1.0, 0.0, 0.0};
    AuvForces2F64 untouched = {123.0, 456.0};
    status = auv_dynamic_f64_step(&ctrl, nan_x, dt, &untouched, NULL);
    if (status != AUV_E_NON_FINITE_STATE || untouched.f != 123.0) {
        fprintf(stderr, "NaN measurement not refused (status %u)\n", (unsigned)status);
        return 1;
    }

    printf("ticks %u  final y1 %.3e m  s1 %.3e m  max |y1| over the last 10 s %.3e m\n",
           (unsigned)diag.ticks, diag.y1, diag.s1, worst_late);
    if (!(worst_late < 0.1) || diag.ticks != (uint32_t)ticks) {
        fprintf(stderr, "did not converge\n");
        return 1;
    }
    return 0;
}
