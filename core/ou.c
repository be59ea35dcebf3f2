/* ev_ou — see ev_ou.h. */
#include "ev_ou.h"

#include "ev_error.h"

#include <gsl/gsl_randist.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* ---- xoshiro256** as a gsl_rng_type ---- */

typedef struct xoshiro_state {
    uint64_t s[4];
} xoshiro_state;

static inline uint64_t rotl64(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

static inline uint64_t xoshiro_next(xoshiro_state *st)
{
    uint64_t *s = st->s;
    const uint64_t result = rotl64(s[1] * 5, 7) * 9;
    const uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl64(s[3], 45);
    return result;
}

static void xoshiro_set(void *vstate, unsigned long seed)
{
    xoshiro_state *st = vstate;
    uint64_t z = (uint64_t)seed;
    for (int i = 0; i < 4; i++) { /* splitmix64 */
        z += 0x9e3779b97f4a7c15ULL;
        uint64_t x = z;
        x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
        x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
        st->s[i] = x ^ (x >> 31);
    }
}

static unsigned long xoshiro_get(void *vstate) { return (unsigned long)(xoshiro_next(vstate) >> 32); }

static double xoshiro_get_double(void *vstate) { return (double)(xoshiro_next(vstate) >> 11) * 0x1.0p-53; }

static const gsl_rng_type xoshiro_type = {"xoshiro256ss", 0xffffffffUL, 0, sizeof(xoshiro_state), xoshiro_set,
                                          xoshiro_get, xoshiro_get_double};
const gsl_rng_type *ev_ou_rng_xoshiro256ss = &xoshiro_type;

int ev_ou_rng_parse(const char *s)
{
    if (strcmp(s, "xoshiro256ss") == 0) return EV_OU_RNG_XOSHIRO;
    if (strcmp(s, "gsl-taus2") == 0) return EV_OU_RNG_GSL_TAUS2;
    return -1;
}

const char *ev_ou_rng_kind_name(int kind) { return kind == EV_OU_RNG_GSL_TAUS2 ? "gsl-taus2" : "xoshiro256ss"; }

/* ---- ziggurat for the standard normal ----
 * 128 layers of equal area V under f(x) = exp(-x^2/2) on x >= 0: layer 0 is
 * the base strip [0, R] x [0, f(R)] plus the tail x > R, of effective width
 * zx[0] = V / f(R); layer i >= 1 is [0, zx[i]] x [f(zx[i]), f(zx[i+1])] with
 * zx[1] = R, zx[i+1] = f^-1(f(zx[i]) + V / zx[i]) and zx[128] = 0. A draw picks
 * a layer and x = u zx[i]; x < zx[i+1] lies under f (accepted), otherwise the
 * wedge (or, in layer 0, the tail by Marsaglia's exponential method) is
 * tested. R and V are Marsaglia & Tsang's constants for 128 layers. */
#define ZIG_N 128
static double zx[ZIG_N + 1], zf[ZIG_N + 1];
static int zig_ready;
static const double ZIG_R = 3.442619855899, ZIG_V = 9.91256303526217e-3;

static void zig_init(void)
{
    zx[0] = ZIG_V / exp(-0.5 * ZIG_R * ZIG_R);
    zx[1] = ZIG_R;
    for (int i = 1; i < ZIG_N - 1; i++) {
        double y = exp(-0.5 * zx[i] * zx[i]) + ZIG_V / zx[i];
        zx[i + 1] = sqrt(-2.0 * log(y));
    }
    zx[ZIG_N] = 0.0;
    for (int i = 0; i <= ZIG_N; i++) zf[i] = exp(-0.5 * zx[i] * zx[i]);
    zig_ready = 1;
}

/* The rare part of a draw: wedge test or tail for layer i at abscissa x
 * (from word w); returns 1 and *out on acceptance, 0 to start again. */
static inline int zig_slow(xoshiro_state *st, int i, double x, double *out)
{
    if (i == 0) { /* tail beyond R (Marsaglia's exponential method) */
        double a, b;
        do {
            a = -log1p(-(double)(xoshiro_next(st) >> 11) * 0x1.0p-53) / ZIG_R;
            b = -log1p(-(double)(xoshiro_next(st) >> 11) * 0x1.0p-53);
        } while (2.0 * b < a * a);
        *out = ZIG_R + a;
        return 1;
    }
    double y = zf[i] + (double)(xoshiro_next(st) >> 11) * 0x1.0p-53 * (zf[i + 1] - zf[i]);
    if (y < exp(-0.5 * x * x)) {
        *out = x;
        return 1;
    }
    return 0;
}

/* Flip the sign of r by bit 56 of w without a branch (a coin flip the
 * predictor cannot learn). */
static inline double zig_sign(double r, uint64_t w)
{
    union { double d; uint64_t u; } c = {r};
    c.u ^= (w << 7) & 0x8000000000000000ULL;
    return c.d;
}

/* One standard normal deviate (general entry; state in memory). */
static inline double zig_draw(xoshiro_state *st)
{
    for (;;) {
        uint64_t w = xoshiro_next(st);
        int i = (int)(w >> 57);                                            /* top 7 bits: layer */
        double u = (double)(int64_t)(w & 0x1fffffffffffffULL) * 0x1.0p-53; /* low 53 bits */
        double x = u * zx[i], r;
        if (x < zx[i + 1]) return zig_sign(x, w);
        if (zig_slow(st, i, x, &r)) return zig_sign(r, w);
    }
}

static __attribute__((noinline)) int zig_slow_call(xoshiro_state *st, int i, double x, double *r)
{
    return zig_slow(st, i, x, r);
}

/* x[k] <- f x[k] + s N(0,1) for k < n: the same draws as zig_draw, with the
 * generator state in local variables (registers) on the fast path and
 * written back only around the rare wedge/tail test. */
static void zig_ou_fill(xoshiro_state *st, int n, double *restrict x, double f, double s)
{
    uint64_t s0 = st->s[0], s1 = st->s[1], s2 = st->s[2], s3 = st->s[3];
    for (int k = 0; k < n; k++) {
        double r;
        uint64_t w;
        for (;;) {
            w = rotl64(s1 * 5, 7) * 9;
            uint64_t t = s1 << 17;
            s2 ^= s0;
            s3 ^= s1;
            s1 ^= s2;
            s0 ^= s3;
            s2 ^= t;
            s3 = rotl64(s3, 45);
            int i = (int)(w >> 57);
            double x = (double)(int64_t)(w & 0x1fffffffffffffULL) * 0x1.0p-53 * zx[i];
            if (x < zx[i + 1]) {
                r = x;
                break;
            }
            st->s[0] = s0, st->s[1] = s1, st->s[2] = s2, st->s[3] = s3;
            int ok = zig_slow_call(st, i, x, &r);
            s0 = st->s[0], s1 = st->s[1], s2 = st->s[2], s3 = st->s[3];
            if (ok) break;
        }
        x[k] = f * x[k] + s * zig_sign(r, w);
    }
    st->s[0] = s0, st->s[1] = s1, st->s[2] = s2, st->s[3] = s3;
}

double ev_ou_gaussian_xoshiro(gsl_rng *r)
{
    if (!zig_ready) zig_init();
    return zig_draw(gsl_rng_state(r));
}

ev_ou *ev_ou_alloc(int n, double tau, unsigned long seed)
{
    return ev_ou_alloc_kind(n, tau, seed, EV_OU_RNG_XOSHIRO);
}

ev_ou *ev_ou_alloc_kind(int n, double tau, unsigned long seed, int kind)
{
    if (n < 0 || !(tau > 0)) {
        ev_error_set(EV_EINVAL, "OU tensions need n >= 0 and tau > 0 (got %d, %g)", n, tau);
        return NULL;
    }
    ev_ou *ou = calloc(1, sizeof *ou);
    if (!ou) goto fail;
    ou->n = n;
    ou->tau = tau;
    ou->dt_cached = -1.0;
    ou->x = calloc((size_t)n + 1, sizeof *ou->x);
    if (kind != EV_OU_RNG_XOSHIRO && kind != EV_OU_RNG_GSL_TAUS2) {
        ev_ou_free(ou);
        ev_error_set(EV_EINVAL, "unknown random generator kind %d", kind);
        return NULL;
    }
    ou->kind = kind;
    if (!zig_ready) zig_init();
    ou->rng = gsl_rng_alloc(kind == EV_OU_RNG_XOSHIRO ? ev_ou_rng_xoshiro256ss : gsl_rng_taus2);
    if (!ou->x || !ou->rng) goto fail;
    gsl_rng_set(ou->rng, seed);
    return ou;
fail:
    ev_ou_free(ou);
    ev_error_set(EV_ENOMEM, "out of memory for %d OU tensions", n);
    return NULL;
}

void ev_ou_free(ev_ou *ou)
{
    if (!ou) return;
    free(ou->x);
    if (ou->rng) gsl_rng_free(ou->rng);
    free(ou);
}

ev_ou *ev_ou_copy(const ev_ou *ou)
{
    ev_ou *c = calloc(1, sizeof *c);
    if (!c) goto fail;
    *c = *ou;
    c->x = NULL;
    c->rng = NULL;
    c->x = malloc(((size_t)ou->n + 1) * sizeof *c->x);
    c->rng = gsl_rng_clone(ou->rng);
    if (!c->x || !c->rng) goto fail;
    memcpy(c->x, ou->x, (size_t)ou->n * sizeof *c->x);
    return c;
fail:
    ev_ou_free(c);
    ev_error_set(EV_ENOMEM, "out of memory copying OU tensions");
    return NULL;
}

void ev_ou_seed(ev_ou *ou, unsigned long seed) { gsl_rng_set(ou->rng, seed); }

void ev_ou_step(ev_ou *ou, double dt, double sigma)
{
    if (dt != ou->dt_cached) {
        ou->dt_cached = dt;
        ou->decay = exp(-dt / ou->tau);
        ou->amp = sqrt(-expm1(-2.0 * dt / ou->tau));
    }
    const double f = ou->decay;
    double *x = ou->x;
    if (sigma > 0.0) {
        const double s = sigma * ou->amp;
        gsl_rng *r = ou->rng;
        if (ou->kind == EV_OU_RNG_XOSHIRO) {
            zig_ou_fill(gsl_rng_state(r), ou->n, x, f, s);
        } else {
            for (int i = 0; i < ou->n; i++) x[i] = f * x[i] + gsl_ran_gaussian_ziggurat(r, s);
        }
    } else {
        for (int i = 0; i < ou->n; i++) x[i] *= f;
    }
}

double ev_ou_gaussian(ev_ou *ou, double sigma)
{
    if (!(sigma > 0)) return 0.0;
    if (ou->kind == EV_OU_RNG_XOSHIRO) return sigma * zig_draw(gsl_rng_state(ou->rng));
    return gsl_ran_gaussian_ziggurat(ou->rng, sigma);
}

void ev_ou_draw_stationary(ev_ou *ou, double sigma)
{
    for (int i = 0; i < ou->n; i++) ou->x[i] = ev_ou_gaussian(ou, sigma);
}

const char *ev_ou_rng_name(const ev_ou *ou) { return gsl_rng_name(ou->rng); }

const void *ev_ou_rng_state(const ev_ou *ou, size_t *size)
{
    *size = gsl_rng_size(ou->rng);
    return gsl_rng_state(ou->rng);
}

int ev_ou_rng_restore(ev_ou *ou, const char *name, const void *state, size_t size)
{
    if (strcmp(name, gsl_rng_name(ou->rng)) != 0)
        return ev_error_set(EV_EINVAL, "random generator '%s' in the checkpoint, this build uses '%s'", name,
                            gsl_rng_name(ou->rng));
    if (size != gsl_rng_size(ou->rng))
        return ev_error_set(EV_EINVAL, "random generator state has %zu bytes, expected %zu", size,
                            gsl_rng_size(ou->rng));
    memcpy(gsl_rng_state(ou->rng), state, size);
    return EV_OK;
}
