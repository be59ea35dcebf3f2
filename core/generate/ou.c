/* ev_ou — see ev_ou.h. */
#include "ev_ou.h"

#include "ev_error.h"
#include "zig_impl.h"

#include <gsl/gsl_randist.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* ---- xoshiro256** as a gsl_rng_type ---- */

static void xoshiro_set(void *vstate, unsigned long seed)
{
    xoshiro_state *st = vstate;
    uint64_t z = (uint64_t)seed;
    for (int i = 0; i < 4; i++) st->s[i] = splitmix64_next(&z);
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
    if (strcmp(s, "xoshiro256ss-x8") == 0) return EV_OU_RNG_XOSHIRO_X8;
    return -1;
}

const char *ev_ou_rng_kind_name(int kind)
{
    switch (kind) {
    case EV_OU_RNG_XOSHIRO: return "xoshiro256ss";
    case EV_OU_RNG_GSL_TAUS2: return "gsl-taus2";
    case EV_OU_RNG_XOSHIRO_X8: return "xoshiro256ss-x8";
    default: return "unknown";
    }
}

static const gsl_rng_type *kind_type(int kind)
{
    switch (kind) {
    case EV_OU_RNG_XOSHIRO: return ev_ou_rng_xoshiro256ss;
    case EV_OU_RNG_GSL_TAUS2: return gsl_rng_taus2;
    case EV_OU_RNG_XOSHIRO_X8: return ev_ou_rng_xoshiro256ss_x8;
    default: return NULL;
    }
}

/* One standard normal deviate (general entry; state in memory). */
static inline double zig_draw(xoshiro_state *st)
{
    for (;;) {
        uint64_t w = xoshiro_next(st);
        int i = (int)(w >> 57);                                            /* top 7 bits: layer */
        double u = (double)(int64_t)(w & 0x1fffffffffffffULL) * 0x1.0p-53; /* low 53 bits */
        double x = u * ev_zig_x[i], r;
        if (x < ev_zig_x[i + 1]) return zig_sign(x, w);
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
            double x = (double)(int64_t)(w & 0x1fffffffffffffULL) * 0x1.0p-53 * ev_zig_x[i];
            if (x < ev_zig_x[i + 1]) {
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
    ev_zig_init();
    return zig_draw(gsl_rng_state(r));
}

/* Scratch of the multi-stream kind; 1 if out of memory. */
static int alloc_pending(ev_ou *ou)
{
    if (ou->kind != EV_OU_RNG_XOSHIRO_X8) return 0;
    ou->pend_k = malloc(((size_t)ou->n + 8) * sizeof *ou->pend_k); /* + 8: whole-register stores */
    ou->pend_w = malloc(((size_t)ou->n + 8) * sizeof *ou->pend_w);
    return !ou->pend_k || !ou->pend_w;
}

ev_ou *ev_ou_alloc(int n, double tau, unsigned long seed)
{
    return ev_ou_alloc_kind(n, tau, seed, EV_OU_RNG_XOSHIRO_X8);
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
    if (!kind_type(kind)) {
        ev_ou_free(ou);
        ev_error_set(EV_EINVAL, "unknown random generator kind %d", kind);
        return NULL;
    }
    ou->kind = kind;
    ou->simd = EV_OU_SIMD_AVX512;
    ev_zig_init();
    ou->rng = gsl_rng_alloc(kind_type(kind));
    if (!ou->x || !ou->rng || alloc_pending(ou)) goto fail;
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
    free(ou->pend_k);
    free(ou->pend_w);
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
    c->pend_k = NULL;
    c->pend_w = NULL;
    c->x = malloc(((size_t)ou->n + 1) * sizeof *c->x);
    c->rng = gsl_rng_clone(ou->rng);
    if (!c->x || !c->rng || alloc_pending(c)) goto fail;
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
        if (ou->kind == EV_OU_RNG_XOSHIRO_X8) {
            ev_ou_x8_fill(gsl_rng_state(r), ou->n, x, f, s, ou->simd, ou->pend_k, ou->pend_w);
        } else if (ou->kind == EV_OU_RNG_XOSHIRO) {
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
    if (ou->kind == EV_OU_RNG_XOSHIRO_X8) return sigma * ev_ou_x8_draw(gsl_rng_state(ou->rng));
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
