/* ev_ou — Ornstein-Uhlenbeck line tensions, one per edge (SM II Eq. S10):
 *
 *     d dgamma = -dgamma/tau dt + sqrt(2 sigma^2 / tau) dW,
 *
 * integrated exactly over a step dt:
 *     dgamma <- dgamma e^(-dt/tau) + sigma sqrt(1 - e^(-2 dt/tau)) xi,  xi ~ N(0,1),
 * so the stationary law is N(0, sigma^2) and <dgamma(t) dgamma(0)> = sigma^2 e^(-t/tau)
 * for any dt. With sigma = 0 the tensions only decay and no number is drawn.
 *
 * Random numbers: one Gaussian per edge per step, in edge order, from a GSL
 * generator (gsl_rng, seeded with gsl_rng_set) of one of three kinds:
 *   EV_OU_RNG_XOSHIRO_X8 (default since 0.2.0): ev_ou_rng_xoshiro256ss_x8,
 *     eight interleaved xoshiro256** streams (edge k draws from stream k mod
 *     8) with the same ziggurat on the low 52 bits of each word, eight draws
 *     side by side in one AVX-512 register or two AVX2 ones (~1.5 ns per
 *     Gaussian here; definition and seeding in ou_x8.c; the scalar code gives
 *     the same bits);
 *   EV_OU_RNG_XOSHIRO: ev_ou_rng_xoshiro256ss, xoshiro256** (Blackman
 *     & Vigna) registered as a gsl_rng_type, with this module's own 128-layer
 *     ziggurat (Marsaglia & Tsang's method, tables built at first use in double
 *     precision) drawing one 64-bit word per Gaussian inline (~2.7 ns; the
 *     default of 0.1.0, which made the samples in data/);
 *   EV_OU_RNG_GSL_TAUS2: gsl_rng_taus2 with gsl_ran_gaussian_ziggurat (~5.4 ns
 *     per Gaussian here, the reference).
 * Either way the state bytes (gsl_rng_state/gsl_rng_size) can be saved and
 * restored for bit-exact checkpoints.
 *
 * Ownership: an ev_ou owns its tension array x[n] and its generator. */
#ifndef EV_OU_H
#define EV_OU_H

#include <gsl/gsl_rng.h>
#include <stddef.h>
#include <stdint.h>

enum ev_ou_simd { EV_OU_SIMD_NONE = 0, EV_OU_SIMD_AVX2 = 1, EV_OU_SIMD_AVX512 = 2 };
enum ev_ou_rng_kind { EV_OU_RNG_XOSHIRO = 0, EV_OU_RNG_GSL_TAUS2 = 1, EV_OU_RNG_XOSHIRO_X8 = 2 };

/* xoshiro256** as a GSL generator type: 32-bit output of gsl_rng_get (the
 * upper half of each 64-bit word), state = 4 x uint64; seeded by splitmix64. */
extern const gsl_rng_type *ev_ou_rng_xoshiro256ss;
/* Eight xoshiro256** streams as one GSL generator type: state = 8 x 4 x
 * uint64 (component-major), seeded by one splitmix64 sequence; gsl_rng_get
 * and gsl_rng_uniform use stream 0. */
extern const gsl_rng_type *ev_ou_rng_xoshiro256ss_x8;

/* Name <-> kind ("xoshiro256ss-x8", "xoshiro256ss", "gsl-taus2"); -1 if unknown. */
int ev_ou_rng_parse(const char *s);
const char *ev_ou_rng_kind_name(int kind);

/* One standard normal deviate from an ev_ou_rng_xoshiro256ss generator (own
 * ziggurat, one 64-bit word per draw in ~99% of the calls). */
double ev_ou_gaussian_xoshiro(gsl_rng *r);

typedef struct ev_ou {
    int kind;       /* ev_ou_rng_kind */
    int n;          /* number of tensions (edges) */
    double *x;      /* [n] tensions dgamma_j [energy / length] */
    double tau;     /* correlation time [time] */
    gsl_rng *rng;   /* owned */
    int simd;       /* highest kernel used where the processor has it (same bits at every level):
                       EV_OU_SIMD_AVX512 (default), EV_OU_SIMD_AVX2, EV_OU_SIMD_NONE (scalar reference) */
    int *pend_k;    /* xoshiro256ss-x8 only, [n + 8] scratch: edges whose draw is completed in pass 2 */
    uint64_t *pend_w; /* ... and [n + 8] their first words (8 spare entries: whole-register stores) */
    double dt_cached, decay, amp; /* e^(-dt/tau), sqrt(1 - e^(-2dt/tau)) for dt_cached */
} ev_ou;

/* n tensions, all zero; generator of the given kind seeded with seed. NULL on failure. */
ev_ou *ev_ou_alloc_kind(int n, double tau, unsigned long seed, int kind);
/* The default kind (EV_OU_RNG_XOSHIRO_X8). */
ev_ou *ev_ou_alloc(int n, double tau, unsigned long seed);
void ev_ou_free(ev_ou *ou); /* NULL is a no-op */
ev_ou *ev_ou_copy(const ev_ou *ou); /* deep copy including generator state */

/* Reseed the generator (tensions unchanged). */
void ev_ou_seed(ev_ou *ou, unsigned long seed);

/* One exact step of length dt at noise amplitude sigma >= 0. */
void ev_ou_step(ev_ou *ou, double dt, double sigma);

/* Fill every tension from the stationary law N(0, sigma^2). */
void ev_ou_draw_stationary(ev_ou *ou, double sigma);

/* One draw from N(0, sigma^2) (e.g. a new edge's tension after a T1). */
double ev_ou_gaussian(ev_ou *ou, double sigma);

/* Generator state for checkpoints: name of the generator type, pointer to
 * its state bytes and their number. restore copies size bytes back and fails
 * (EV_EINVAL) if the type name or size differ. */
const char *ev_ou_rng_name(const ev_ou *ou);
const void *ev_ou_rng_state(const ev_ou *ou, size_t *size);
int ev_ou_rng_restore(ev_ou *ou, const char *name, const void *state, size_t size);

#endif
