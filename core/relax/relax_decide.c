/* ev_relax_decide: compatibility decided by solving the compatibility
 * conditions themselves (ev_relax.h "Compatibility decided"). */
#include "ev_relax.h"

#include "ev_error.h"
#include "relax_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* 1 when every cell of the current state matches p0 within the threshold: the
 * sweep's criterion (ev_sweep_max_dev, as ev_relax_compatible) on the cells'
 * P_k / sqrt(box area/N), made in r->cP. */
static int state_compatible(ev_relax *r)
{
    const ev_tissue *t = r->t;
    const double sA = sqrt(ev_relax_box_area(t) / t->nc);
    ev_vae_cells(&r->p.vae, t, t->pos, t->pos_basal, 1.0, r->cA, r->cP, r->cAb, r->cPb, r->cV, NULL, NULL);
    for (int c = 0; c < t->nc; c++) r->cP[c] /= sA;
    return ev_sweep_max_dev(r->cP, t->nc, r->p0) <= r->p.threshold;
}

int ev_relax_decide(ev_relax *r, int *decided, int *converged, double *max_force, long *iterations)
{
    *decided = 0;
    *converged = 0;
    *max_force = NAN;
    *iterations = 0;
    if (r->p.model != EV_MODEL_PROJECTED || r->p.method != EV_MIN_NEWTON || !r->K)
        return ev_error_set(EV_EINVAL, "the compatibility solve needs the projected model and the newton minimizer");
    ev_tissue *t = r->t;
    const size_t nv2 = (size_t)t->nv * 2, ncarry = ev_minimize_carry_size(r->min);
    double *pos = malloc((nv2 + 1) * sizeof *pos), *carry = malloc((ncarry + 1) * sizeof *carry);
    if (!pos || !carry) {
        free(pos);
        free(carry);
        return ev_error_set(EV_ENOMEM, "out of memory for the compatibility solve");
    }
    memcpy(pos, t->pos, nv2 * sizeof *pos);
    ev_minimize_carry_save(r->min, carry);
    ev_minimize_forget(r->min);
    const int cusps = r->p.cusps;
    r->p.cusps = 0; /* a side that collapses on the way: no zero of the residuals reached */
    r->gauss_newton = 1;
    r->run_cap = EV_RELAX_DECIDE_ITERS;
    int conv = 0, stalled = 0;
    double fmax;
    long it;
    int st = ev_relax_minimize(r, &conv, &fmax, &it, &stalled);
    r->run_cap = 0;
    r->gauss_newton = 0;
    r->p.cusps = cusps;
    r->ncollapsed = 0;
    *iterations = it;
    if (!st && conv && state_compatible(r)) {
        *decided = 1;
        *converged = 1;
        *max_force = fmax;
    } else {
        memcpy(t->pos, pos, nv2 * sizeof *pos); /* the state as it was */
    }
    int st2 = ev_minimize_carry_load(r->min, carry, ncarry);
    free(pos);
    free(carry);
    return st ? st : st2;
}
