/* ev_ou — Ornstein-Uhlenbeck line tensions, one per edge (SM II Eq. S10):
 *
 *     d dgamma = -dgamma/tau dt + sqrt(2 sigma^2 / tau) dW,
 *
 * integrated exactly over a step dt:
 *     dgamma <- dgamma e^(-dt/tau) + sigma sqrt(1 - e^(-2 dt/tau)) xi,  xi ~ N(0,1),
 * so the stationary law is N(0, sigma^2) and <dgamma(t) dgamma(0)> = sigma^2 e^(-t/tau)
 * for any dt. With sigma = 0 the tensions only decay and no number is drawn.
 *
 * Random numbers: a GSL generator (gsl_rng_taus2, seeded with gsl_rng_set)
 * and gsl_ran_gaussian_ziggurat, one Gaussian per edge per step, in edge
 * order. The generator's state bytes (gsl_rng_state/gsl_rng_size) can be
 * saved and restored for bit-exact checkpoints.
 *
 * Ownership: an ev_ou owns its tension array x[n] and its generator. */
#ifndef EV_OU_H
#define EV_OU_H

#include <gsl/gsl_rng.h>
#include <stddef.h>

typedef struct ev_ou {
    int n;          /* number of tensions (edges) */
    double *x;      /* [n] tensions dgamma_j [energy / length] */
    double tau;     /* correlation time [time] */
    gsl_rng *rng;   /* owned */
    double dt_cached, decay, amp; /* e^(-dt/tau), sqrt(1 - e^(-2dt/tau)) for dt_cached */
} ev_ou;

/* n tensions, all zero; generator taus2 seeded with seed. NULL on failure. */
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
