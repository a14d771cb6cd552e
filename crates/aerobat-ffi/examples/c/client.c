/* A firmware-style client of aerobat's C ABI: a fixed 500 Hz control task flying a quadrotor
 * plant of its own (the rigid body Σ, integrated by RKMK4 on SO(3) with one step per period),
 * calling the Rust controller only through aerobat.h. The reference comes from a table that
 * aerobat wrote (examples/reference_table.rs), together with the Rust simulator's final
 * position error for the same setup; the client checks that its own final error agrees to
 * 1e-9 m. It then flies the same table with the single-precision controller (the `_f32`
 * functions: the measured state and the reference rounded to float, the wrench widened for the
 * double plant) and reports how far its final error is from the double Rust simulator's,
 * checked against F32_AGREEMENT_M. `cargo xtask ffi` builds the library and this program and
 * runs it on every table.
 *
 * Usage: client <table.bin>... */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aerobat.h"

#define SAMPLE_VALUES 50
#define AGREEMENT_M 1e-9
/* The float controller's final error against the double simulator: its floor of single
 * precision (docs/embedded.md), with a margin. */
#define F32_AGREEMENT_M 1e-3

/* ---------- the plant: Σ on SO(3), RKMK4 (as aerobat-sim's integrator) ---------- */

typedef struct {
    double r[3], v[3], R[9], w[3]; /* world position, velocity, world_from_body, body rates */
} Body;

typedef struct {
    double dr[3], dv[3], dw_rot[3], dw[3]; /* ṙ, v̇, rotation rate (body), ω̇ */
} BodyRate;

typedef struct {
    double mass, inertia[3], gravity[3];
} Vehicle;

static void cross(const double a[3], const double b[3], double out[3]) {
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

static void matmul(const double a[9], const double b[9], double out[9]) {
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            out[3 * i + j] = a[3 * i] * b[j] + a[3 * i + 1] * b[3 + j] + a[3 * i + 2] * b[6 + j];
}

/* exp(hat φ) by Rodrigues: I + a·hat φ + b·hat² φ, a = sin θ/θ, b = (1 − cos θ)/θ². */
static void so3_exp(const double phi[3], double out[9]) {
    double t2 = phi[0] * phi[0] + phi[1] * phi[1] + phi[2] * phi[2];
    double a, b;
    if (t2 < 1e-8) {
        a = 1.0 - t2 / 6.0 + t2 * t2 / 120.0;
        b = 0.5 - t2 / 24.0 + t2 * t2 / 720.0;
    } else {
        double t = sqrt(t2);
        a = sin(t) / t;
        b = (1.0 - cos(t)) / t2;
    }
    double x = phi[0], y = phi[1], z = phi[2], d = 1.0 - b * t2;
    double m[9] = {d + b * x * x, b * x * y - a * z, b * x * z + a * y,
                   b * x * y + a * z, d + b * y * y, b * y * z - a * x,
                   b * x * z - a * y, b * y * z + a * x, d + b * z * z};
    memcpy(out, m, sizeof m);
}

/* Σ under the held wrench: v̇ = g + R e₃ f/m, Ṙ = R hat ω, Θω̇ = τ − ω × Θω. */
static BodyRate sigma(const Vehicle *p, const Body *x, const AerobatWrench *u) {
    BodyRate k;
    double Jw[3] = {p->inertia[0] * x->w[0], p->inertia[1] * x->w[1], p->inertia[2] * x->w[2]};
    double gyro[3];
    cross(x->w, Jw, gyro);
    for (int i = 0; i < 3; i++) {
        k.dr[i] = x->v[i];
        k.dv[i] = p->gravity[i] + x->R[3 * i + 2] * u->thrust / p->mass;
        k.dw_rot[i] = x->w[i];
        k.dw[i] = (u->torque_body[i] - gyro[i]) / p->inertia[i];
    }
    return k;
}

/* x ⊕ u: r + u.dr, v + u.dv, R exp(u.dw_rot), ω + u.dw (u already scaled). */
static Body retract(const Body *x, const BodyRate *u) {
    Body y;
    double e[9];
    so3_exp(u->dw_rot, e);
    matmul(x->R, e, y.R);
    for (int i = 0; i < 3; i++) {
        y.r[i] = x->r[i] + u->dr[i];
        y.v[i] = x->v[i] + u->dv[i];
        y.w[i] = x->w[i] + u->dw[i];
    }
    return y;
}

static BodyRate scaled(const BodyRate *k, double s) {
    BodyRate u;
    for (int i = 0; i < 3; i++) {
        u.dr[i] = s * k->dr[i];
        u.dv[i] = s * k->dv[i];
        u.dw_rot[i] = s * k->dw_rot[i];
        u.dw[i] = s * k->dw[i];
    }
    return u;
}

static void add_scaled(BodyRate *u, double s, const BodyRate *k) {
    for (int i = 0; i < 3; i++) {
        u->dr[i] += s * k->dr[i];
        u->dv[i] += s * k->dv[i];
        u->dw_rot[i] += s * k->dw_rot[i];
        u->dw[i] += s * k->dw[i];
    }
}

/* One RKMK4 step with the commutator corrections of the right-trivialized convention. */
static Body rkmk4(const Vehicle *p, const Body *x, double h, const AerobatWrench *u) {
    BodyRate k1 = sigma(p, x, u);
    BodyRate s = scaled(&k1, 0.5 * h);
    Body x2 = retract(x, &s);
    BodyRate k2 = sigma(p, &x2, u);
    BodyRate u3 = scaled(&k2, 0.5 * h);
    double c[3];
    cross(k1.dw_rot, k2.dw_rot, c);
    for (int i = 0; i < 3; i++) u3.dw_rot[i] += h * h / 8.0 * c[i];
    Body x3 = retract(x, &u3);
    BodyRate k3 = sigma(p, &x3, u);
    s = scaled(&k3, h);
    Body x4 = retract(x, &s);
    BodyRate k4 = sigma(p, &x4, u);
    double sixth = h / 6.0;
    BodyRate sum = scaled(&k1, sixth);
    add_scaled(&sum, 2.0 * sixth, &k2);
    add_scaled(&sum, 2.0 * sixth, &k3);
    add_scaled(&sum, sixth, &k4);
    cross(k1.dw_rot, k4.dw_rot, c);
    for (int i = 0; i < 3; i++) sum.dw_rot[i] += h * h / 12.0 * c[i];
    Body y = retract(x, &sum);
    /* One Newton step of the polar decomposition: R ← R (3I − RᵀR)/2. */
    double Rt[9], RtR[9], corr[9], R[9];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) Rt[3 * i + j] = y.R[3 * j + i];
    matmul(Rt, y.R, RtR);
    for (int i = 0; i < 9; i++) corr[i] = ((i % 4 == 0 ? 3.0 : 0.0) - RtR[i]) * 0.5;
    matmul(y.R, corr, R);
    memcpy(y.R, R, sizeof R);
    return y;
}

/* ---------- the table ---------- */

static double *read_table(const char *path, size_t *count) {
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    long bytes = ftell(f);
    fseek(f, 0, SEEK_SET);
    double *v = malloc((size_t)bytes); /* start-up only: the control loop allocates nothing */
    if (v && fread(v, 1, (size_t)bytes, f) != (size_t)bytes) {
        free(v);
        v = NULL;
    }
    fclose(f);
    *count = (size_t)bytes / sizeof(double);
    return v;
}

static AerobatReference sample(const double *s) {
    AerobatReference r;
    r.t = s[0];
    memcpy(r.position_derivatives, s + 1, sizeof r.position_derivatives);
    memcpy(r.world_from_reference, s + 22, sizeof r.world_from_reference);
    memcpy(r.omega_derivatives, s + 31, sizeof r.omega_derivatives);
    memcpy(r.specific_thrust, s + 43, sizeof r.specific_thrust);
    memcpy(r.gravity_world, s + 46, sizeof r.gravity_world);
    r.order = s[49] != 0.0 ? AEROBAT_ORDER_FULL : AEROBAT_ORDER_SNAP;
    return r;
}

static AerobatState measure(const Body *x) {
    AerobatState m;
    memcpy(m.position_world, x->r, sizeof x->r);
    memcpy(m.velocity_world, x->v, sizeof x->v);
    memcpy(m.world_from_body, x->R, sizeof x->R);
    memcpy(m.omega_body, x->w, sizeof x->w);
    return m;
}

static AerobatReferenceF32 sample_f32(const double *s) {
    AerobatReference r = sample(s);
    AerobatReferenceF32 f;
    f.t = (float)r.t;
    for (int i = 0; i < 7; i++)
        for (int j = 0; j < 3; j++) f.position_derivatives[i][j] = (float)r.position_derivatives[i][j];
    for (int i = 0; i < 9; i++) f.world_from_reference[i] = (float)r.world_from_reference[i];
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 3; j++) f.omega_derivatives[i][j] = (float)r.omega_derivatives[i][j];
    for (int i = 0; i < 3; i++) {
        f.specific_thrust[i] = (float)r.specific_thrust[i];
        f.gravity_world[i] = (float)r.gravity_world[i];
    }
    f.order = r.order;
    return f;
}

static AerobatStateF32 measure_f32(const Body *x) {
    AerobatStateF32 m;
    for (int i = 0; i < 3; i++) {
        m.position_world[i] = (float)x->r[i];
        m.velocity_world[i] = (float)x->v[i];
        m.omega_body[i] = (float)x->w[i];
    }
    for (int i = 0; i < 9; i++) m.world_from_body[i] = (float)x->R[i];
    return m;
}

/* ---------- the control task ---------- */

static AerobatController controller; /* static memory, as firmware holds it */
static AerobatControllerF32 controller_f32;

/* The same flight with the float controller: returns 0 when its final error is within
 * F32_AGREEMENT_M of the double Rust simulator's. */
static int fly_f32(const char *path, const AerobatConfig *config, Vehicle vehicle, Body x,
                   const double *rust_error, const double *samples, size_t n, float period) {
    AerobatStatus s = aerobat_controller_create_f32(&controller_f32, config);
    if (s != AEROBAT_STATUS_OK) {
        fprintf(stderr, "client: create_f32: %s\n", aerobat_status_message(s));
        return 1;
    }
    AerobatReferenceF32 r = sample_f32(samples);
    AerobatStateF32 m = measure_f32(&x);
    s = aerobat_controller_reset_f32(&controller_f32, &m, &r);
    AerobatWrenchF32 u = {0};
    AerobatDiagnosticsF32 d;
    for (size_t k = 0; k < n && s == AEROBAT_STATUS_OK; k++) {
        r = sample_f32(samples + SAMPLE_VALUES * k);
        m = measure_f32(&x);
        s = aerobat_controller_evaluate_f32(&controller_f32, &m, &r, &u, &d);
        if (s != AEROBAT_STATUS_OK || k + 1 == n) break;
        s = aerobat_controller_advance_f32(&controller_f32, period);
        AerobatWrench held = {u.thrust, {u.torque_body[0], u.torque_body[1], u.torque_body[2]}};
        double h = samples[SAMPLE_VALUES * (k + 1)] - samples[SAMPLE_VALUES * k];
        x = rkmk4(&vehicle, &x, h, &held);
    }
    if (s != AEROBAT_STATUS_OK) {
        fprintf(stderr, "client: %s (f32): %s at t = %g s\n", path, aerobat_status_message(s),
                (double)r.t);
        return 1;
    }
    const double *last = samples + SAMPLE_VALUES * (n - 1);
    double diff = 0.0, err = 0.0;
    for (int i = 0; i < 3; i++) {
        double e = x.r[i] - last[1 + i];
        err += e * e;
        diff = fmax(diff, fabs(e - rust_error[i]));
    }
    printf("client: %-40s float controller: final |d| %.6e m, |d_C,f32 - d_Rust,f64| %.3e m\n",
           path, sqrt(err), diff);
    if (!(diff <= F32_AGREEMENT_M)) {
        fprintf(stderr, "client: %s: the float controller is %.3e m > %g m from the simulator\n",
                path, diff, F32_AGREEMENT_M);
        return 1;
    }
    return 0;
}

static int fly(const char *path) {
    size_t count;
    double *table = read_table(path, &count);
    if (!table || count < 29 || table[0] != 1.0) {
        fprintf(stderr, "client: %s: not a reference table\n", path);
        free(table);
        return 1;
    }
    uint32_t law = (uint32_t)table[1];
    size_t n = (size_t)table[2];
    double period = table[3];
    if (count != 29 + SAMPLE_VALUES * n) {
        fprintf(stderr, "client: %s: truncated table\n", path);
        free(table);
        return 1;
    }
    Vehicle vehicle = {table[4], {table[5], table[6], table[7]}, {0.0, 0.0, 0.0}};
    Body x;
    memcpy(x.r, table + 8, sizeof x.r);
    memcpy(x.v, table + 11, sizeof x.v);
    memcpy(x.R, table + 14, sizeof x.R);
    memcpy(x.w, table + 23, sizeof x.w);
    const double *rust_error = table + 26;
    const double *samples = table + 29;

    AerobatConfig config;
    aerobat_config_default(law, &config);
    config.mass = vehicle.mass;
    memset(config.inertia_body, 0, sizeof config.inertia_body);
    for (int i = 0; i < 3; i++) config.inertia_body[4 * i] = vehicle.inertia[i];
    AerobatStatus s = aerobat_controller_create(&controller, &config);
    if (s != AEROBAT_STATUS_OK) {
        fprintf(stderr, "client: create: %s\n", aerobat_status_message(s));
        free(table);
        return 1;
    }
    AerobatReference r = sample(samples);
    memcpy(vehicle.gravity, r.gravity_world, sizeof vehicle.gravity);
    const Body start = x;
    AerobatState m = measure(&x);
    s = aerobat_controller_reset(&controller, &m, &r);

    AerobatWrench u = {0};
    AerobatDiagnostics d;
    for (size_t k = 0; k < n && s == AEROBAT_STATUS_OK; k++) { /* one 500 Hz tick */
        r = sample(samples + SAMPLE_VALUES * k);
        m = measure(&x);
        s = aerobat_controller_evaluate(&controller, &m, &r, &u, &d);
        if (s != AEROBAT_STATUS_OK) break;
        if (k + 1 == n) break;
        s = aerobat_controller_advance(&controller, period);
        /* The plant runs until the next tick with the command held. */
        double h = samples[SAMPLE_VALUES * (k + 1)] - r.t;
        x = rkmk4(&vehicle, &x, h, &u);
    }
    if (s != AEROBAT_STATUS_OK) {
        fprintf(stderr, "client: %s: %s at t = %g s (margin %g)\n", path, aerobat_status_message(s),
                r.t, d.error_margin);
        free(table);
        return 1;
    }
    double diff = 0.0, err = 0.0;
    for (int i = 0; i < 3; i++) {
        double e = x.r[i] - r.position_derivatives[0][i];
        err += e * e;
        diff = fmax(diff, fabs(e - rust_error[i]));
    }
    printf("client: %-40s %zu ticks, final |d| %.6e m, |d_C - d_Rust| %.3e m\n", path, n, sqrt(err),
           diff);
    if (!(diff <= AGREEMENT_M)) {
        fprintf(stderr, "client: %s: the C loop and the Rust simulator differ by %.3e m > %g m\n",
                path, diff, AGREEMENT_M);
        free(table);
        return 1;
    }
    int failed = fly_f32(path, &config, vehicle, start, rust_error, samples, n, (float)period);
    free(table);
    return failed;
}

int main(int argc, char **argv) {
    if (argc < 2) {
        fprintf(stderr, "usage: client <table.bin>...\n");
        return 2;
    }
    int failed = 0;
    for (int i = 1; i < argc; i++) failed |= fly(argv[i]);
    return failed;
}
