/* The no_std static library through the header: builds each moving-frame law variant, flies
 * ten 2 ms periods near a climbing reference and checks the thrust, the held update and the
 * status codes. Linked without -lm or any Rust runtime by `cargo xtask nostd`. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "aerobat.h"

static int failures = 0;

/* Stack use by painting: `paint` fills a 32 KiB local array with a pattern and returns; the
 * function measured then runs in the same stack region (called from the same frame); `painted`
 * finds how far down from the top it overwrote the pattern. The two arrays sit at the same
 * address (same caller, same frame layout), so the result is the measured call's stack use,
 * within the few bytes of the helpers' frame headers. */
#define PAINT_BYTES 32768
#define PAINT_BYTE 0xA5

__attribute__((noinline)) static void paint(void) {
    unsigned char s[PAINT_BYTES];
    memset(s, PAINT_BYTE, sizeof s);
    __asm__ volatile("" : : "r"(s) : "memory"); /* the pattern must be stored */
}

__attribute__((noinline)) static size_t painted_used(void) {
    unsigned char s[PAINT_BYTES];
    __asm__ volatile("" : "=m"(s)); /* s holds what the stack holds: read it as it is */
    size_t intact = 0;
    while (intact < PAINT_BYTES && s[intact] == PAINT_BYTE) intact++;
    return PAINT_BYTES - intact;
}

static void expect(int ok, const char *what) {
    if (!ok) {
        fprintf(stderr, "nostd-check: FAILED: %s\n", what);
        failures++;
    }
}

static AerobatReference climbing_reference(double t) {
    AerobatReference r;
    memset(&r, 0, sizeof r);
    r.t = t;
    r.position_derivatives[0][0] = 1.0 + 0.2 * t;
    r.position_derivatives[0][2] = 2.0;
    r.position_derivatives[1][0] = 0.2;
    for (int i = 0; i < 3; i++) r.world_from_reference[4 * i] = 1.0;
    r.specific_thrust[0] = 9.81;
    r.gravity_world[2] = -9.81;
    r.order = AEROBAT_ORDER_FULL;
    return r;
}

static AerobatState near_state(void) {
    AerobatState x;
    memset(&x, 0, sizeof x);
    x.position_world[0] = 1.05;
    x.position_world[2] = 1.98;
    x.velocity_world[0] = 0.18;
    for (int i = 0; i < 3; i++) x.world_from_body[4 * i] = 1.0;
    return x;
}

static void fly(const char *name, uint32_t law, uint32_t position_count, uint32_t estimator) {
    AerobatConfig config;
    expect(aerobat_config_default(law, &config) == AEROBAT_STATUS_OK, "config_default");
    config.position_poles.count = position_count;
    config.estimator = estimator;
    static AerobatController controller; /* static memory, as firmware would hold it */
    AerobatStatus s = aerobat_controller_create(&controller, &config);
    expect(s == AEROBAT_STATUS_OK, aerobat_status_message(s));
    AerobatState x = near_state();
    AerobatReference r = climbing_reference(0.0);
    expect(aerobat_controller_reset(&controller, &x, &r) == AEROBAT_STATUS_OK, "reset");
    AerobatWrench w = {0};
    AerobatDiagnostics d;
    for (int k = 0; k < 10; k++) {
        r = climbing_reference(0.002 * k);
        s = aerobat_controller_evaluate(&controller, &x, &r, &w, &d);
        expect(s == AEROBAT_STATUS_OK, aerobat_status_message(s));
        expect(aerobat_controller_advance(&controller, 0.002) == AEROBAT_STATUS_OK, "advance");
    }
    paint();
    s = aerobat_controller_evaluate(&controller, &x, &r, &w, &d);
    size_t stack = painted_used();
    expect(s == AEROBAT_STATUS_OK, aerobat_status_message(s));
    AerobatRateCommand c;
    paint();
    s = aerobat_controller_evaluate_rates(&controller, &x, &r, &c, &d);
    size_t stack_rates = painted_used();
    expect(s == AEROBAT_STATUS_OK, aerobat_status_message(s));
    expect(aerobat_controller_advance(&controller, 0.002) == AEROBAT_STATUS_OK, "advance");
    printf("nostd-check: %-22s thrust %.12f N, |d| %.3e m; stack: evaluate %zu B, evaluate_rates %zu B\n",
           name, w.thrust,
           sqrt(d.position_error_reference[0] * d.position_error_reference[0] +
                d.position_error_reference[2] * d.position_error_reference[2]),
           stack, stack_rates);
    /* m·g = 7.848 N; a 5 cm error at slow poles moves it by a few percent. */
    expect(fabs(w.thrust - 7.848) < 0.1 * 7.848, "thrust near m g");
    expect(aerobat_controller_advance(&controller, 0.002) == AEROBAT_STATUS_NO_EVALUATION,
           "a second advance is refused");
}

/* The same flight with the single-precision controller (float in, float out). */
static void fly_f32(const char *name, uint32_t law, uint32_t position_count, uint32_t estimator) {
    AerobatConfig config;
    expect(aerobat_config_default(law, &config) == AEROBAT_STATUS_OK, "config_default");
    config.position_poles.count = position_count;
    config.estimator = estimator;
    static AerobatControllerF32 controller;
    AerobatStatus s = aerobat_controller_create_f32(&controller, &config);
    expect(s == AEROBAT_STATUS_OK, aerobat_status_message(s));
    AerobatState xd = near_state();
    AerobatStateF32 x;
    for (int i = 0; i < 3; i++) {
        x.position_world[i] = (float)xd.position_world[i];
        x.velocity_world[i] = (float)xd.velocity_world[i];
        x.omega_body[i] = (float)xd.omega_body[i];
    }
    for (int i = 0; i < 9; i++) x.world_from_body[i] = (float)xd.world_from_body[i];
    AerobatReferenceF32 r;
    AerobatWrenchF32 w = {0};
    AerobatDiagnosticsF32 d;
    for (int k = 0; k < 10; k++) {
        AerobatReference rd = climbing_reference(0.002 * k);
        r.t = (float)rd.t;
        for (int i = 0; i < 7; i++)
            for (int j = 0; j < 3; j++) r.position_derivatives[i][j] = (float)rd.position_derivatives[i][j];
        for (int i = 0; i < 9; i++) r.world_from_reference[i] = (float)rd.world_from_reference[i];
        for (int i = 0; i < 4; i++)
            for (int j = 0; j < 3; j++) r.omega_derivatives[i][j] = (float)rd.omega_derivatives[i][j];
        for (int i = 0; i < 3; i++) {
            r.specific_thrust[i] = (float)rd.specific_thrust[i];
            r.gravity_world[i] = (float)rd.gravity_world[i];
        }
        r.order = rd.order;
        if (k == 0) expect(aerobat_controller_reset_f32(&controller, &x, &r) == AEROBAT_STATUS_OK, "reset f32");
        s = aerobat_controller_evaluate_f32(&controller, &x, &r, &w, &d);
        expect(s == AEROBAT_STATUS_OK, aerobat_status_message(s));
        expect(aerobat_controller_advance_f32(&controller, 0.002f) == AEROBAT_STATUS_OK, "advance f32");
    }
    paint();
    s = aerobat_controller_evaluate_f32(&controller, &x, &r, &w, &d);
    size_t stack = painted_used();
    expect(s == AEROBAT_STATUS_OK, aerobat_status_message(s));
    printf("nostd-check: %-22s thrust %.6f N (float); stack: evaluate_f32 %zu B\n", name,
           (double)w.thrust, stack);
    expect(fabsf(w.thrust - 7.848f) < 0.1f * 7.848f, "f32 thrust near m g");
}

int main(void) {
    fly_f32("dynamic f32", AEROBAT_LAW_DYNAMIC, 4, AEROBAT_ESTIMATOR_NONE);
    fly_f32("quasi-static f32", AEROBAT_LAW_QUASI_STATIC, 4, AEROBAT_ESTIMATOR_NONE);
    fly_f32("dynamic+integral f32", AEROBAT_LAW_DYNAMIC, 5, AEROBAT_ESTIMATOR_THRUST_SCALE);
    fly_f32("quasi-static+int f32", AEROBAT_LAW_QUASI_STATIC, 5, AEROBAT_ESTIMATOR_BOTH);
    fly("dynamic", AEROBAT_LAW_DYNAMIC, 4, AEROBAT_ESTIMATOR_NONE);
    fly("quasi-static", AEROBAT_LAW_QUASI_STATIC, 4, AEROBAT_ESTIMATOR_NONE);
    fly("dynamic+integral", AEROBAT_LAW_DYNAMIC, 5, AEROBAT_ESTIMATOR_THRUST_SCALE);
    fly("quasi-static+integral", AEROBAT_LAW_QUASI_STATIC, 5, AEROBAT_ESTIMATOR_BOTH);

    AerobatController garbage;
    memset(&garbage, 0, sizeof garbage);
    AerobatState x = near_state();
    AerobatReference r = climbing_reference(0.0);
    AerobatWrench w;
    expect(aerobat_controller_evaluate(&garbage, &x, &r, &w, NULL) == AEROBAT_STATUS_NOT_CREATED,
           "uncreated memory is refused");
    expect(aerobat_controller_evaluate(NULL, &x, &r, &w, NULL) == AEROBAT_STATUS_NULL_POINTER,
           "NULL is refused");
    AerobatConfig config;
    aerobat_config_default(AEROBAT_LAW_DYNAMIC, &config);
    config.position_poles.poles[0].re = 0.5;
    expect(aerobat_controller_create(&garbage, &config) == AEROBAT_STATUS_INVALID_POLES,
           "an unstable pole is refused");
    expect(sizeof(AerobatController) == AEROBAT_CONTROLLER_SIZE, "size constant");
    expect(_Alignof(AerobatController) == AEROBAT_CONTROLLER_ALIGN, "alignment constant");
    expect(sizeof(AerobatControllerF32) == AEROBAT_CONTROLLER_F32_SIZE, "f32 size constant");
    expect(_Alignof(AerobatControllerF32) == AEROBAT_CONTROLLER_ALIGN, "f32 alignment constant");
    if (failures == 0) printf("nostd-check: ok\n");
    return failures == 0 ? 0 : 1;
}
