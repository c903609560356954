/*
 * A closed loop in C through the auvpath C API (crates/auv-ffi/include/auvpath.h):
 * the dynamic (backstepping) controller of LS07 Prop. 2 steering the Infante
 * plant onto the LS07 Table I path from (-20, 30) m, at 100 Hz for 60 s, as
 * the bundled scenario ls07_fig3_6 starts. Exits 0 when the cross-track
 * error has converged (|y1| < 0.1 m over the last 10 s), a rejected
 * configuration kept the previous one, and the fault policy held the last
 * command for a dropped (NULL) and a NaN measurement; prints the final errors.
 * Then the same in single precision with the line-of-sight controller (ILOS,
 * SPEC §12; with its defaults the cross-track loop is slow) for
 * 200 s: a bad beta_max and an unknown guidance law rejected by name, and
 * |y1| < 0.1 m over the last 10 s.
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

/* The f32 LOS (ILOS) closed loop; 0 on success. */
static int run_los(void) {
    static AuvLosF32 ctrl;
    static AuvInfanteF32 plant;
    if (sizeof ctrl != auv_los_f32_size() || sizeof plant != auv_infante_f32_size()) {
        fprintf(stderr, "header and library disagree on the LOS state sizes\n");
        return 1;
    }
    AuvLosConfigF32 cfg;
    AuvInfanteParamsF32 params;
    if (check(auv_los_f32_default_config(&cfg), "los default config") ||
        check(auv_los_f32_init(&ctrl), "los init") ||
        check(auv_los_f32_configure(&ctrl, &cfg), "los configure") ||
        check(auv_infante_f32_default_params(&params), "plant params") ||
        check(auv_infante_f32_init(&plant), "plant init") ||
        check(auv_infante_f32_configure(&plant, &params), "plant configure")) {
        return 1;
    }
    if (cfg.guidance != AUV_LOS_ALOS) {
        fprintf(stderr, "the default LOS guidance is not ALOS\n");
        return 1;
    }
    AuvLosConfigF32 bad = cfg;
    bad.beta_max = 2.0f; /* beyond pi/2 */
    uint32_t status = auv_los_f32_configure(&ctrl, &bad);
    if (status != AUV_E_CONFIG || strcmp(auv_los_f32_error_field(&ctrl), "beta_max") != 0) {
        fprintf(stderr, "beta_max = 2 not rejected as beta_max (status %u)\n", (unsigned)status);
        return 1;
    }
    bad = cfg;
    bad.guidance = 99;
    status = auv_los_f32_configure(&ctrl, &bad);
    if (status != AUV_E_CONFIG || strcmp(auv_los_f32_error_field(&ctrl), "guidance") != 0) {
        fprintf(stderr, "guidance = 99 not rejected as guidance (status %u)\n", (unsigned)status);
        return 1;
    }
    cfg.guidance = AUV_LOS_ILOS;
    if (check(auv_los_f32_configure(&ctrl, &cfg), "los configure (ILOS)")) {
        return 1;
    }

    const float dt = 0.01f;
    const int ticks = 20000;
    float x[6] = {-20.0f, 30.0f, 0.0f, 0.5f, 0.0f, 0.0f};
    float worst_late = 0.0f;
    AuvLosDiagnosticsF32 diag;
    for (int k = 0; k < ticks; ++k) {
        AuvForces2F32 cmd;
        if (check(auv_los_f32_step(&ctrl, x, dt, &cmd, &diag), "los step") ||
            check(auv_infante_f32_step(&plant, x, &cmd, dt, 1), "plant step")) {
            fprintf(stderr, "at tick %d\n", k);
            return 1;
        }
        if (k >= ticks - 1000 && fabsf(diag.base.y1) > worst_late) {
            worst_late = fabsf(diag.base.y1);
        }
    }
    printf("los ticks %u  final y1 %.3e m  psi_d %.4f rad  r_d %.3e rad/s  y_int %.3e m  "
           "max |y1| over the last 10 s %.3e m\n",
           (unsigned)diag.base.ticks, (double)diag.base.y1, (double)diag.psi_d,
           (double)diag.r_d, (double)diag.estimate, (double)worst_late);
    if (!(worst_late < 0.1f) || diag.base.ticks != (uint32_t)ticks) {
        fprintf(stderr, "LOS did not converge\n");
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
    /* So is a bad fault policy. */
    bad = cfg;
    bad.timeout = -1.0;
    status = auv_dynamic_f64_configure(&ctrl, &bad);
    if (status != AUV_E_CONFIG || strcmp(auv_dynamic_f64_error_field(&ctrl), "timeout") != 0) {
        fprintf(stderr, "timeout = -1 not rejected as timeout (status %u)\n", (unsigned)status);
        return 1;
    }

    const double dt = 0.01;
    const int ticks = 6000;
    double x[6] = {-20.0, 30.0, 0.0, 0.5, 0.0, 0.0}; /* x, y, psi, u, v, r */
    const int dropped = 1000; /* this tick's measurement never arrives */
    double worst_late = 0.0;
    AuvDiagnostics2F64 diag;
    AuvForces2F64 last = {0.0, 0.0};
    for (int k = 0; k < ticks; ++k) {
        AuvForces2F64 cmd;
        if (k == dropped) {
            /* A dropped measurement: the last command is held (AUV_HOLD). */
            status = auv_dynamic_f64_step(&ctrl, NULL, dt, &cmd, &diag);
            if (status != AUV_HOLD || cmd.f != last.f || cmd.gamma != last.gamma) {
                fprintf(stderr, "dropped measurement not held (status %u)\n", (unsigned)status);
                return 1;
            }
        } else if (check(auv_dynamic_f64_step(&ctrl, x, dt, &cmd, &diag), "step")) {
            fprintf(stderr, "at tick %d\n", k);
            return 1;
        }
        last = cmd;
        if (check(auv_infante_f64_step(&plant, x, &cmd, dt, 1), "plant step")) {
            fprintf(stderr, "at tick %d\n", k);
            return 1;
        }
        if (k >= ticks - 1000 && fabs(diag.y1) > worst_late) {
            worst_late = fabs(diag.y1);
        }
    }
    /* A non-finite measurement: the last command held too. */
    double nan_x[6] = {NAN, 0.0, 0.0, 1.0, 0.0, 0.0};
    AuvForces2F64 held = {123.0, 456.0};
    status = auv_dynamic_f64_step(&ctrl, nan_x, dt, &held, NULL);
    if (status != AUV_HOLD || held.f != last.f || held.gamma != last.gamma) {
        fprintf(stderr, "NaN measurement not held (status %u)\n", (unsigned)status);
        return 1;
    }
    /* A time step of 0 is an error and writes no command. */
    AuvForces2F64 untouched = {123.0, 456.0};
    status = auv_dynamic_f64_step(&ctrl, x, 0.0, &untouched, NULL);
    if (status != AUV_E_TIME_STEP || untouched.f != 123.0) {
        fprintf(stderr, "dt = 0 not refused (status %u)\n", (unsigned)status);
        return 1;
    }

    printf("ticks %u  final y1 %.3e m  s1 %.3e m  max |y1| over the last 10 s %.3e m\n",
           (unsigned)diag.ticks, diag.y1, diag.s1, worst_late);
    /* The law ran on every tick but the dropped one. */
    if (!(worst_late < 0.1) || diag.ticks != (uint32_t)(ticks - 1)) {
        fprintf(stderr, "did not converge\n");
        return 1;
    }
    return run_los();
}
