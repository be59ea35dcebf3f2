/* Shared helpers of the generator tests: a disordered, boundary-straddling
 * tissue made by a short melt of a small lattice. */
#ifndef GEN_TEST_UTIL_H
#define GEN_TEST_UTIL_H

#include "epivae.h"

/* An nx x ny lattice melted for `steps` steps at sigma (T1s on), seed given;
 * returns the integrator (caller frees). */
static inline ev_integrate *gen_test_melt(int nx, int ny, long steps, double sigma, unsigned long seed)
{
    ev_tissue *t = ev_tissue_hex_lattice(nx, ny);
    if (!t) return NULL;
    ev_integrate_params p;
    ev_integrate_params_default(&p);
    p.sigma0 = sigma;
    p.seed = seed;
    p.melt_time = 1e6;
    ev_integrate *g = ev_integrate_alloc(t, &p);
    ev_tissue_free(t);
    if (g) ev_integrate_run(g, steps, -1);
    return g;
}

#endif
