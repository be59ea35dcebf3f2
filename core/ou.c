/* ev_ou — see ev_ou.h. */
#include "ev_ou.h"

#include "ev_error.h"

#include <gsl/gsl_randist.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

ev_ou *ev_ou_alloc(int n, double tau, unsigned long seed)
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
    ou->rng = gsl_rng_alloc(gsl_rng_taus2);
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
        for (int i = 0; i < ou->n; i++) x[i] = f * x[i] + gsl_ran_gaussian_ziggurat(r, s);
    } else {
        for (int i = 0; i < ou->n; i++) x[i] *= f;
    }
}

void ev_ou_draw_stationary(ev_ou *ou, double sigma)
{
    for (int i = 0; i < ou->n; i++) ou->x[i] = sigma > 0 ? gsl_ran_gaussian_ziggurat(ou->rng, sigma) : 0.0;
}

double ev_ou_gaussian(ev_ou *ou, double sigma)
{
    return sigma > 0 ? gsl_ran_gaussian_ziggurat(ou->rng, sigma) : 0.0;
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
