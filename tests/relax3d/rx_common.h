/* Shared helpers of the relax3d tests. */
#ifndef RX_COMMON_H
#define RX_COMMON_H

#include "epivae.h"

#include <gsl/gsl_rng.h>
#include <math.h>
#include <stdlib.h>

/* Hex lattice nx x ny, every coordinate displaced uniformly in [-eps, eps],
 * translated by (fx, fy) box fractions (cells straddle the boundary), with
 * basal positions offset by uniform [-beps, beps] when beps > 0. */
static inline ev_tissue *rx_disordered(int nx, int ny, double eps, double beps, double fx, double fy,
                                       unsigned long seed)
{
    ev_tissue *t = ev_tissue_hex_lattice(nx, ny);
    if (!t) return NULL;
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(r, seed);
    for (int i = 0; i < 2 * t->nv; i++) t->pos[i] += eps * (2 * gsl_rng_uniform(r) - 1);
    if (beps > 0) {
        ev_tissue_make_asymmetric(t);
        for (int i = 0; i < 2 * t->nv; i++) t->pos_basal[i] = t->pos[i] + beps * (2 * gsl_rng_uniform(r) - 1);
    }
    gsl_rng_free(r);
    ev_tissue_translate(t, fx * t->box[0], fy * t->box[1]);
    return t;
}

/* Relaxer parameters with the tool's defaults. */
static inline ev_relax_params rx_params(int model, double S0, double gamma)
{
    ev_relax_params p = {0};
    p.model = model;
    p.vae.S0 = S0;
    p.vae.gamma = gamma;
    p.vae.kV = 100;
    p.vae.h0 = 1;
    p.kA = 100;
    p.xi = NAN;
    p.method = EV_MIN_FIRE;
    ev_minimize_defaults(EV_MIN_FIRE, &p.mopts);
    p.ftol = model == EV_MODEL_PROJECTED ? 1e-12 : 1e-10;
    p.max_steps = 1000000;
    p.threshold = 1e-8;
    p.seed = 1;
    return p;
}

#endif
