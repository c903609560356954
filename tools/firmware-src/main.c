/*
 * The firmware of tools/firmware: N closed-loop ticks of one controller of the
 * auvpath C API with its plant stepped on the target too, the commands printed
 * bit-exactly, the stack high-water mark of the controller's step measured.
 * The same file builds for the host (-DFW_HOST: stdio, argv) so that
 * tools/firmware compares the target's commands with a host run of the same
 * program.
 *
 *   fw <controller> <mode> <ticks>
 *     controller: dynamic | robust | fuzzy | los (ALOS, the C API's default)
 *     mode:       run   (print "T k c0 c1 [c2]" per tick, then "S stack_bytes")
 *                 trace (call fw_mark() just before and just after every
 *                        controller step: the QEMU instruction trace counts
 *                        what lies between)
 *
 * Build options: -DFW_F32 (the f32 API; default f64), -DFW_ONLY_<CTRL>
 * (reference one controller only, for its code size), -DFW_NO_CONTROLLER
 * (the plant loop alone with zero commands: the code-size baseline).
 * Output: "T" lines, "S" (stack bytes, target only), "X k status" on a
 * failed step, "E 0" at the end.
 */
#include <stdint.h>
#include <string.h>

#include "auvpath.h"

#ifdef FW_F32
typedef float real;
#define PREC f32
#define PRECU F32
#else
typedef double real;
#define PREC f64
#define PRECU F64
#endif
#define CAT3_(a, b, c) a##b##c
#define CAT3(a, b, c) CAT3_(a, b, c)
#define CAT5_(a, b, c, d, e) a##b##c##d##e
#define CAT5(a, b, c, d, e) CAT5_(a, b, c, d, e)
/* API(dynamic, step) -> auv_dynamic_f64_step; TYPE(Dynamic) -> AuvDynamicF64 */
#define API(obj, fn) CAT5(auv_##obj##_, PREC, _, fn, )
#define TYPE(name) CAT3(Auv, name, PRECU)

#if !defined(FW_ONLY_DYNAMIC) && !defined(FW_ONLY_ROBUST) && !defined(FW_ONLY_FUZZY) && \
    !defined(FW_ONLY_LOS)
#define FW_WITH_DYNAMIC 1
#define FW_WITH_ROBUST 1
#define FW_WITH_FUZZY 1
#define FW_WITH_LOS 1
#endif
#ifdef FW_ONLY_DYNAMIC
#define FW_WITH_DYNAMIC 1
#endif
#ifdef FW_ONLY_ROBUST
#define FW_WITH_ROBUST 1
#endif
#ifdef FW_ONLY_FUZZY
#define FW_WITH_FUZZY 1
#endif
#ifdef FW_ONLY_LOS
#define FW_WITH_LOS 1
#endif

/* ---- output ------------------------------------------------------------ */
#ifdef FW_HOST
#include <stdio.h>
#include <stdlib.h>
void fw_puts(const char *s) { fputs(s, stdout); }
void fw_exit(int code) {
    fflush(stdout);
    exit(code);
}
#else
/* ARM semihosting (bkpt 0xAB): r0 = operation, r1 = argument. */
static int semihost(int op, const void *arg) {
    register int r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}
void fw_puts(const char *s) { semihost(0x04, s); } /* SYS_WRITE0 */
void fw_exit(int code) {
    /* SYS_EXIT: ADP_Stopped_ApplicationExit (QEMU exits 0), or
     * ADP_Stopped_RunTimeErrorUnknown (QEMU exits 1). */
    semihost(0x18, (const void *)(uintptr_t)(code == 0 ? 0x20026 : 0x20023));
    for (;;) {
    }
}
#endif

static char out_buf[2048];
static unsigned out_len;
static void flush(void) {
    out_buf[out_len] = 0;
    fw_puts(out_buf);
    out_len = 0;
}
static void out(const char *s) {
    while (*s) {
        if (out_len + 1 >= sizeof out_buf) flush();
        out_buf[out_len++] = *s++;
    }
}
static void out_hex(uint64_t v, int digits) {
    char s[17];
    for (int i = digits - 1; i >= 0; --i, v >>= 4) s[i] = "0123456789abcdef"[v & 15];
    s[digits] = 0;
    out(s);
}
static void out_u32(uint32_t v) {
    char s[11];
    int i = 10;
    s[i] = 0;
    do {
        s[--i] = (char)('0' + v % 10);
        v /= 10;
    } while (v);
    out(s + i);
}
static void out_real(real r) {
    out(" ");
#ifdef FW_F32
    uint32_t b;
    memcpy(&b, &r, sizeof b);
    out_hex(b, 8);
#else
    uint64_t b;
    memcpy(&b, &r, sizeof b);
    out_hex(b, 16);
#endif
}

/* The panic handler of auv-ffi on bare metal calls this (it is never linked
 * in: no code path of the API panics). */
void auv_panic(void) {
    out("PANIC\n");
    flush();
    fw_exit(2);
}

/* The trace counts instructions between two calls of this function. */
__attribute__((noinline)) void fw_mark(void) { __asm__ volatile("" ::: "memory"); }

/* ---- stack high-water mark (target only) -------------------------------- */
#define PAINT_BYTES 16384u
#define PAINT 0xA5C3E1F7u
#ifndef FW_HOST
static uint32_t *paint_lo;
static uintptr_t paint_sp;
static uint32_t stack_max;
#endif
static inline __attribute__((always_inline)) void stack_paint(void) {
#ifndef FW_HOST
    uintptr_t sp;
    __asm__ volatile("mov %0, sp" : "=r"(sp));
    paint_sp = sp;
    paint_lo = (uint32_t *)((sp - PAINT_BYTES) & ~(uintptr_t)7);
    /* Leave 64 bytes under sp alone: this frame's own spills. */
    for (volatile uint32_t *p = paint_lo; (uintptr_t)p < sp - 64; ++p) *p = PAINT;
#endif
}
static inline __attribute__((always_inline)) void stack_measure(void) {
#ifndef FW_HOST
    uint32_t *p = paint_lo;
    while ((uintptr_t)p < paint_sp - 64 && *p == PAINT) ++p;
    uint32_t used = (uint32_t)(paint_sp - (uintptr_t)p);
    if ((uintptr_t)p >= paint_sp - 64) used = 0;
    if (used > stack_max) stack_max = used;
#endif
}

static int fail(int k, uint32_t status) {
    out("X ");
    out_u32((uint32_t)k);
    out(" ");
    out_u32(status);
    out("\n");
    flush();
    return 1;
}

/* A controller step, bracketed for the trace or for the stack measure. */
#define STEP(trace, call)           \
    do {                            \
        if (trace) {                \
            fw_mark();              \
            status = (call);        \
            fw_mark();              \
        } else {                    \
            stack_paint();          \
            status = (call);        \
            stack_measure();        \
        }                           \
    } while (0)

/* ---- the closed loops ----------------------------------------------------- */
#if defined(FW_WITH_DYNAMIC) || defined(FW_WITH_ROBUST) || defined(FW_WITH_LOS)
static TYPE(Infante) infante;
static int infante_setup(void) {
    TYPE(InfanteParams) p;
    return API(infante, default_params)(&p) || API(infante, init)(&infante) ||
           API(infante, configure)(&infante, &p);
}
/* LS07 start of the bundled 2-D scenarios: (-20, 30) m, psi = 0, u = 0.5 m/s. */
static const real X0_2[6] = {-20, 30, 0, 0.5, 0, 0};
static const real DT_2 = (real)0.01;
#endif

/* One closed loop of a 2-D controller (dynamic, robust, LOS) on the Infante
 * plant, written once: RUN_2D(los, Los) defines `los` and `run_los`, which
 * configures it with the C API's defaults and runs `ticks` ticks from X0_2,
 * printing each command unless `trace` (the instruction count's run). A
 * macro rather than a function taking the step, so the traced call is a
 * direct one, as the firmware would make it. */
#define RUN_2D(name, Name)                                                        \
    static TYPE(Name) name;                                                       \
    static int run_##name(int trace, int ticks) {                                 \
        TYPE(Name##Config) cfg;                                                   \
        if (API(name, default_config)(&cfg) || API(name, init)(&name) ||          \
            API(name, configure)(&name, &cfg) || infante_setup())                 \
            return fail(-1, 0);                                                   \
        real x[6];                                                                \
        memcpy(x, X0_2, sizeof x);                                                \
        for (int k = 0; k < ticks; ++k) {                                         \
            TYPE(Forces2) cmd = {0, 0};                                           \
            uint32_t status = 0;                                                  \
            CONTROLLER_STEP(API(name, step)(&name, x, DT_2, &cmd, 0))             \
            if (!trace) {                                                         \
                out("T ");                                                        \
                out_u32((uint32_t)k);                                             \
                out_real(cmd.f);                                                  \
                out_real(cmd.gamma);                                              \
                out("\n");                                                        \
            }                                                                     \
            status = API(infante, step)(&infante, x, &cmd, DT_2, 1);              \
            if (status) return fail(k, status);                                   \
        }                                                                         \
        return 0;                                                                 \
    }

/* The controller's step, traced; absent from the base image that the
 * instruction count subtracts. */
#ifndef FW_NO_CONTROLLER
#define CONTROLLER_STEP(call)                                                     \
    STEP(trace, call);                                                            \
    if (status) return fail(k, status);
#else
#define CONTROLLER_STEP(call)
#endif

#ifdef FW_WITH_DYNAMIC
RUN_2D(dynamic, Dynamic)
#endif

#ifdef FW_WITH_ROBUST
RUN_2D(robust, Robust)
#endif

#ifdef FW_WITH_LOS
/* The LOS controller with the C API's defaults: ALOS on the Table I path. */
RUN_2D(los, Los)
#endif

#ifdef FW_WITH_FUZZY
static TYPE(Fuzzy) fuzzy;
static TYPE(DoPan) do_pan;
/* Z21 Case 1, start a (bundled z21_case1_a_practical): dt = 0.05 s. */
static const real X0_3[10] = {10, 10, 55, 0, 0, 3, 0, 0, 0, 0};
static const real DT_3 = (real)0.05;
static int run_fuzzy(int trace, int ticks) {
    TYPE(FuzzyConfig) cfg;
    TYPE(DoPanConfig) pcfg;
    if (API(fuzzy, default_config)(&cfg)) return fail(-1, 0);
    cfg.varpi0 = 10;
    if (API(fuzzy, init)(&fuzzy) || API(fuzzy, configure)(&fuzzy, &cfg) ||
        API(do_pan, default_config)(&pcfg) || API(do_pan, init)(&do_pan) ||
        API(do_pan, configure)(&do_pan, &pcfg))
        return fail(-1, 0);
    real x[10];
    memcpy(x, X0_3, sizeof x);
    for (int k = 0; k < ticks; ++k) {
        TYPE(Forces3) cmd = {0, 0, 0};
        uint32_t status = 0;
#ifndef FW_NO_CONTROLLER
        STEP(trace, API(fuzzy, step)(&fuzzy, x, DT_3, &cmd, 0));
        if (status) return fail(k, status);
#endif
        if (!trace) {
            out("T ");
            out_u32((uint32_t)k);
            out_real(cmd.tau_u);
            out_real(cmd.tau_q);
            out_real(cmd.tau_r);
            out("\n");
        }
        status = API(do_pan, step)(&do_pan, (real)k * DT_3, x, &cmd, DT_3, 1, 0);
        if (status) return fail(k, status);
    }
    return 0;
}
#endif

static int parse_u32(const char *s) {
    int v = 0;
    while (*s >= '0' && *s <= '9') v = v * 10 + (*s++ - '0');
    return v;
}

static int run(const char *ctrl, const char *mode, int ticks) {
    int trace = strcmp(mode, "trace") == 0;
    int rc = 4;
    (void)trace;
    (void)ticks;
#ifdef FW_WITH_DYNAMIC
    if (strcmp(ctrl, "dynamic") == 0) rc = run_dynamic(trace, ticks);
#endif
#ifdef FW_WITH_ROBUST
    if (strcmp(ctrl, "robust") == 0) rc = run_robust(trace, ticks);
#endif
#ifdef FW_WITH_FUZZY
    if (strcmp(ctrl, "fuzzy") == 0) rc = run_fuzzy(trace, ticks);
#endif
#ifdef FW_WITH_LOS
    if (strcmp(ctrl, "los") == 0) rc = run_los(trace, ticks);
#endif
    if (rc == 4) out("unknown controller\n");
#ifndef FW_HOST
    if (rc == 0 && !trace) {
        out("S ");
        out_u32(stack_max);
        out("\n");
    }
#endif
    if (rc == 0) out("E 0\n");
    flush();
    return rc;
}

#ifdef FW_HOST
int main(int argc, char **argv) {
    if (argc != 4) {
        fputs("usage: fw <dynamic|robust|fuzzy|los> <run|trace> <ticks>\n", stderr);
        return 64;
    }
    return run(argv[1], argv[2], parse_u32(argv[3]));
}
#else
int main(void) {
    /* SYS_GET_CMDLINE: "<program> <controller> <mode> <ticks>". */
    static char cmdline[128];
    struct {
        char *buf;
        int len;
    } block = {cmdline, (int)sizeof cmdline - 1};
    if (semihost(0x15, &block) != 0) return 64;
    char *arg[4] = {0, 0, 0, 0};
    int n = 0;
    for (char *p = cmdline; *p && n < 4;) {
        while (*p == ' ') *p++ = 0;
        if (!*p) break;
        arg[n++] = p;
        while (*p && *p != ' ') ++p;
    }
    if (n != 4) {
        out("usage: fw <dynamic|robust|fuzzy|los> <run|trace> <ticks>\n");
        flush();
        return 64;
    }
    for (char *p = arg[3]; *p; ++p)
        if (*p == ' ') *p = 0;
    return run(arg[1], arg[2], parse_u32(arg[3]));
}
#endif
