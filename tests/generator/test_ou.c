/* ev_ou: the exact OU update has stationary variance sigma^2 and
 * autocorrelation sigma^2 e^(-t/tau), for any step, here checked with
 * n = 40000 independent tensions. Bounds are 5 standard errors of the
 * estimators: var(x^2) = 2 sigma^4, var(x(0) x(t)) = sigma^4 (1 + rho^2). */
#include "epivae.h"
#include "zig_impl.h" /* internal: the wedge squeeze */
#include "../ev_test.h"

#include <gsl/gsl_errno.h>
#include <stdlib.h>
#include <string.h>

static int cmp_d(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Kolmogorov-Smirnov distance of m draws from N(0,1), and the fraction
 * beyond |x| > 3.442619855899 (the ziggurat's tail start), 2 (1 - Phi(R)).
 * bulk = 0: single draws (ev_ou_gaussian); 1: the tensions of one OU step of
 * length 1000 tau from zero (decay e^-1000 = 0, amplitude 1: x = the draws,
 * over every stream of a multi-stream kind; m is not a multiple of 8). */
static void check_normal(int kind, int bulk)
{
    const int m = 1000003;
    ev_ou *ou = ev_ou_alloc_kind(bulk ? m : 1, 1.0, 99, kind);
    double *x = malloc(m * sizeof *x);
    if (bulk) {
        ev_ou_step(ou, 1000.0, 1.0);
        memcpy(x, ou->x, m * sizeof *x);
    }
    double s1 = 0, s2 = 0, s4 = 0;
    int tail = 0;
    for (int i = 0; i < m; i++) {
        if (!bulk) x[i] = ev_ou_gaussian(ou, 1.0);
        s1 += x[i];
        s2 += x[i] * x[i];
        s4 += x[i] * x[i] * x[i] * x[i];
        tail += fabs(x[i]) > 3.442619855899;
    }
    /* neighbouring edges (different streams of the x8 kind) and edges 8 apart
     * (consecutive words of one stream) uncorrelated: s.e. 1/sqrt(m) */
    double c1 = 0, c8 = 0;
    for (int i = 0; i + 8 < m; i++) {
        c1 += x[i] * x[i + 1];
        c8 += x[i] * x[i + 8];
    }
    c1 /= m - 8;
    c8 /= m - 8;
    CHECK(fabs(c1) < 5 / sqrt(m) && fabs(c8) < 5 / sqrt(m), "%s: lag-1 / lag-8 correlation %g / %g", ev_ou_rng_kind_name(kind), c1, c8);
    qsort(x, m, sizeof *x, cmp_d);
    double D = 0;
    for (int i = 0; i < m; i++) {
        double F = 0.5 * erfc(-x[i] / sqrt(2.0));
        D = fmax(D, fmax(fabs(F - (double)i / m), fabs(F - (double)(i + 1) / m)));
    }
    double ptail = erfc(3.442619855899 / sqrt(2.0)), etail = tail / (double)m;
    const char *name = ev_ou_rng_kind_name(kind);
    fprintf(stderr, "%s (%s): mean %.2e, var %.5f, kurtosis %.4f, KS D = %.2e (1%% critical %.2e), tail %.3e vs %.3e\n",
            name, bulk ? "one step" : "single draws", s1 / m, s2 / m, s4 / m, D, 1.63 / sqrt(m), etail, ptail);
    CHECK(fabs(s1 / m) < 5 / sqrt(m), "%s mean %g", name, s1 / m);
    CHECK(fabs(s2 / m - 1) < 5 * sqrt(2.0 / m), "%s variance %g", name, s2 / m);
    CHECK(fabs(s4 / m - 3) < 5 * sqrt(96.0 / m), "%s fourth moment %g", name, s4 / m);
    CHECK(D < 1.63 / sqrt(m), "%s KS distance %g", name, D);
    CHECK(fabs(etail - ptail) < 5 * sqrt(ptail / m), "%s tail fraction %g vs %g", name, etail, ptail);
    free(x);
    ev_ou_free(ou);
}

/* Each SIMD fill of the multi-stream kind (AVX-512, AVX2: where the
 * processor has them, else they fall back) gives the bits of its scalar
 * reference, step after step (n = 3077: a tail beyond the last 8 lanes),
 * and its streams differ from one another. */
static void check_simd_equals_scalar(int level)
{
    const int n = 3077;
    ev_ou *a = ev_ou_alloc_kind(n, 1.0, 7, EV_OU_RNG_XOSHIRO_X8), *b = ev_ou_alloc_kind(n, 1.0, 7, EV_OU_RNG_XOSHIRO_X8);
    a->simd = level;
    b->simd = EV_OU_SIMD_NONE;
    int same = 1;
    for (int s = 0; s < 2000 && same; s++) {
        ev_ou_step(a, 1e-3, 0.5);
        ev_ou_step(b, 1e-3, 0.5);
        same = memcmp(a->x, b->x, n * sizeof *a->x) == 0;
        if (s % 500 == 0) { /* a T1's single draw in between */
            double ga = ev_ou_gaussian(a, 0.5), gb = ev_ou_gaussian(b, 0.5);
            same = same && ga == gb;
        }
    }
    CHECK(same, "xoshiro256ss-x8: SIMD level %d and scalar fills differ", level);
    size_t size;
    ev_ou_rng_state(a, &size);
    CHECK(size == 8 * 4 * sizeof(uint64_t), "x8 state has %zu bytes", size);
    int distinct = 1;
    for (int l = 1; l < 8; l++) distinct = distinct && a->x[l] != a->x[0];
    CHECK(distinct, "x8 lanes repeat one another");
    ev_ou_free(a);
    ev_ou_free(b);
}

/* The exp-free bounds of the ziggurat's wedge test decide as exp does:
 * 4e6 random points in the wedges of layers 1..127 plus the corners. */
static void check_wedge_squeeze(void)
{
    ev_zig_init();
    xoshiro_state st = {{1, 2, 3, 4}};
    long differ = 0, decided = 0, n = 0;
    for (long k = 0; k < 4000000; k++) {
        int i = 1 + (int)(xoshiro_next(&st) % 127);
        double ux = (double)(xoshiro_next(&st) >> 11) * 0x1.0p-53, uy = (double)(xoshiro_next(&st) >> 11) * 0x1.0p-53;
        if (k < 127 * 4) { /* corners */
            i = 1 + (int)(k / 4);
            ux = (k & 1) ? 1.0 : 0.0;
            uy = (k & 2) ? 1.0 : 0.0;
        }
        double x = ev_zig_x[i + 1] + ux * (ev_zig_x[i] - ev_zig_x[i + 1]);
        double y = ev_zig_f[i] + uy * (ev_zig_f[i + 1] - ev_zig_f[i]);
        double t = 0.5 * x * x, dt = t - ev_zig_t[i + 1];
        decided += y < ev_zig_f[i + 1] * (1.0 - dt) - ZIG_SQUEEZE || y > ev_zig_f[i + 1] + ev_zig_s[i] * dt + ZIG_SQUEEZE;
        differ += zig_below(i, x, y) != (y < exp(-0.5 * x * x));
        n++;
    }
    fprintf(stderr, "wedge squeeze: %ld points, %.1f %% decided without exp, %ld differ\n", n, 100.0 * decided / n, differ);
    CHECK(differ == 0, "wedge squeeze disagrees with exp at %ld of %ld points", differ, n);
    CHECK(decided > n / 2, "wedge squeeze decides only %ld of %ld points", decided, n);
}

int main(void)
{
    gsl_set_error_handler_off();
    int kinds[] = {EV_OU_RNG_XOSHIRO_X8, EV_OU_RNG_XOSHIRO, EV_OU_RNG_GSL_TAUS2};
    for (int k = 0; k < 3; k++) {
        check_normal(kinds[k], 0);
        check_normal(kinds[k], 1);
    }
    fprintf(stderr, "processor: AVX2 %d, AVX-512 %d\n", ev_cpu_avx2(), ev_cpu_avx512());
    check_wedge_squeeze();
    check_simd_equals_scalar(EV_OU_SIMD_AVX512);
    check_simd_equals_scalar(EV_OU_SIMD_AVX2);
    const int n = 40000;
    const double sigma = 0.5, tau = 1.0, s2 = sigma * sigma;
    double dts[] = {1e-3, 0.05, 0.5};
    for (int k = 0; k < 3; k++) {
        double dt = dts[k];
        ev_ou *ou = ev_ou_alloc(n, tau, 42 + k);
        /* from zero: variance sigma^2 (1 - e^(-2t/tau)) at t = 0.5 */
        int steps_half = (int)llround(0.5 / dt);
        for (int s = 0; s < steps_half; s++) ev_ou_step(ou, dt, sigma);
        double v = 0;
        for (int i = 0; i < n; i++) v += ou->x[i] * ou->x[i];
        v /= n;
        double ve = s2 * (1 - exp(-1.0));
        CHECK(fabs(v - ve) <= 5 * sqrt(2.0 / n) * ve, "dt %g: variance at t=0.5 %g, exact %g", dt, v, ve);
        /* stationary: run 10 tau more (for the smallest step, whose relaxation
         * was checked above, start from a stationary draw to keep the test fast) */
        if (dt < 0.01) ev_ou_draw_stationary(ou, sigma);
        else
            for (int s = 0; s < (int)llround(10.0 / dt); s++) ev_ou_step(ou, dt, sigma);
        double *x0 = malloc(n * sizeof *x0);
        memcpy(x0, ou->x, n * sizeof *x0);
        double m = 0;
        v = 0;
        for (int i = 0; i < n; i++) {
            m += x0[i];
            v += x0[i] * x0[i];
        }
        m /= n;
        v /= n;
        fprintf(stderr, "dt %g: stationary mean %.4g, variance %.5g (sigma^2 = %g, 5 s.e. = %.2g)\n", dt, m, v, s2,
                5 * sqrt(2.0 / n) * s2);
        CHECK(fabs(m) <= 5 * sigma / sqrt(n), "dt %g: mean %g", dt, m);
        CHECK(fabs(v - s2) <= 5 * sqrt(2.0 / n) * s2, "dt %g: variance %g vs %g", dt, v, s2);
        /* autocorrelation at lags 0.5, 1, 2 tau */
        double lags[] = {0.5, 1.0, 2.0}, t = 0;
        for (int j = 0; j < 3; j++) {
            while (t < lags[j] - 1e-9) {
                ev_ou_step(ou, dt, sigma);
                t += dt;
            }
            double c = 0;
            for (int i = 0; i < n; i++) c += x0[i] * ou->x[i];
            c /= n;
            double rho = exp(-lags[j] / tau), ce = s2 * rho;
            double se = s2 * sqrt((1 + rho * rho) / n);
            fprintf(stderr, "dt %g: C(%g) = %.5f, exact %.5f (5 s.e. = %.2g)\n", dt, lags[j], c, ce, 5 * se);
            CHECK(fabs(c - ce) <= 5 * se, "dt %g: C(%g) = %g, exact %g", dt, lags[j], c, ce);
        }
        free(x0);
        ev_ou_free(ou);
    }
    /* sigma = 0: pure exponential decay, no randomness */
    ev_ou *ou = ev_ou_alloc(3, 2.0, 1);
    ou->x[0] = 1.0;
    ou->x[1] = -2.0;
    for (int s = 0; s < 1000; s++) ev_ou_step(ou, 1e-3, 0.0);
    CHECK_CLOSE(ou->x[0], exp(-0.5), 1e-12, "decay");
    CHECK_CLOSE(ou->x[1], -2 * exp(-0.5), 1e-12, "decay");
    /* state save/restore reproduces the stream */
    size_t size;
    const void *st = ev_ou_rng_state(ou, &size);
    unsigned char *copy = malloc(size);
    memcpy(copy, st, size);
    double a = ev_ou_gaussian(ou, 1.0);
    CHECK(ev_ou_rng_restore(ou, ev_ou_rng_name(ou), copy, size) == EV_OK, "restore");
    CHECK(ev_ou_gaussian(ou, 1.0) == a, "restored generator differs");
    CHECK(ev_ou_rng_restore(ou, "mt19937", copy, size) != EV_OK, "restore accepted a wrong generator name");
    free(copy);
    ev_ou_free(ou);
    ev_ou_free(NULL);
    return ev_test_finish("test_ou");
}
