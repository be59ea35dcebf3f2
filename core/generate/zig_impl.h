/* Internal to ev_ou (ou.c, ou_x8.c; the layer tables are in zig.c): the
 * xoshiro256** generator step and the 128-layer ziggurat for the standard
 * normal. Not a public header. */
#ifndef EV_ZIG_IMPL_H
#define EV_ZIG_IMPL_H

#include <math.h>
#include <stdint.h>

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

/* splitmix64: the next seeding word from counter *z. */
static inline uint64_t splitmix64_next(uint64_t *z)
{
    *z += 0x9e3779b97f4a7c15ULL;
    uint64_t x = *z;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
}

/* ---- ziggurat for the standard normal ----
 * 128 layers of equal area V under f(x) = exp(-x^2/2) on x >= 0: layer 0 is
 * the base strip [0, R] x [0, f(R)] plus the tail x > R, of effective width
 * ev_zig_x[0] = V / f(R); layer i >= 1 is [0, ev_zig_x[i]] x [f(ev_zig_x[i]), f(ev_zig_x[i+1])] with
 * ev_zig_x[1] = R, ev_zig_x[i+1] = f^-1(f(ev_zig_x[i]) + V / ev_zig_x[i]) and ev_zig_x[128] = 0. A draw picks
 * a layer and x = u ev_zig_x[i]; x < ev_zig_x[i+1] lies under f (accepted), otherwise the
 * wedge (or, in layer 0, the tail by Marsaglia's exponential method) is
 * tested. R and V are Marsaglia & Tsang's constants for 128 layers. */
#define ZIG_N 128
static const double ZIG_R = 3.442619855899, ZIG_V = 9.91256303526217e-3;

/* Layer tables, built by ev_zig_init (idempotent; call before drawing, e.g.
 * in ev_ou_alloc_kind): ev_zig_x[i] and ev_zig_f[i] = f(ev_zig_x[i]), and
 * ev_zig_x1[i] = ev_zig_x[i + 1] for i < ZIG_N (64-byte aligned, for the
 * SIMD table lookups). */
extern _Alignas(64) double ev_zig_x[ZIG_N + 1];
extern _Alignas(64) double ev_zig_x1[ZIG_N];
extern double ev_zig_f[ZIG_N + 1];
/* ev_zig_t[i] = ev_zig_x[i]^2 / 2; ev_zig_s[i] (i >= 1) the slope of the
 * chord of exp(-t) from t[i+1] to t[i]: (f[i] - f[i+1]) / (t[i] - t[i+1]). */
extern double ev_zig_t[ZIG_N + 1], ev_zig_s[ZIG_N];
void ev_zig_init(void);

/* The wedge test y < exp(-x^2/2) for layer i >= 1 (x in [zx[i+1], zx[i]]),
 * decided without exp where the curve's bounds in t = x^2/2 suffice: above
 * its tangent at t[i+1] (exp is convex in t) and below its chord over
 * [t[i+1], t[i]]; a point within ZIG_SQUEEZE of either bound goes to exp,
 * so the decision is the exp test's (the bounds' rounding errors are
 * ~1e-15). Same draws, no exp in ~90 % of the wedge tests. */
#define ZIG_SQUEEZE 1e-12
static inline int zig_below(int i, double x, double y)
{
    double t = 0.5 * x * x, dt = t - ev_zig_t[i + 1];
    if (y < ev_zig_f[i + 1] * (1.0 - dt) - ZIG_SQUEEZE) return 1;     /* below the tangent */
    if (y > ev_zig_f[i + 1] + ev_zig_s[i] * dt + ZIG_SQUEEZE) return 0; /* above the chord */
    return y < exp(-0.5 * x * x);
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
    double y = ev_zig_f[i] + (double)(xoshiro_next(st) >> 11) * 0x1.0p-53 * (ev_zig_f[i + 1] - ev_zig_f[i]);
    if (zig_below(i, x, y)) {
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


/* The xoshiro256ss-x8 kind (ou_x8.c; definition there): one OU update
 * x[k] <- f x[k] + s g_k for k < n from the state bytes of an
 * ev_ou_rng_xoshiro256ss_x8 generator (simd = 0: the scalar reference only;
 * pk[n], pw[n]: scratch for the deferred draws), and one draw from lane 0. */
void ev_ou_x8_fill(void *state, int n, double *x, double f, double s, int simd, int *pk, uint64_t *pw);
double ev_ou_x8_draw(void *state);

#endif
