/* ev_relax internals of relax.c (driver, energies, sweeps, collapsed sides
 * as vertices of degree 4), seen by the tests. Not a public header. */
#ifndef EV_RELAX_IMPL_H
#define EV_RELAX_IMPL_H

#include "ev_hessian.h"
#include "ev_newton.h"
#include "ev_prism.h"
#include "ev_relax.h"

#include <gsl/gsl_rng.h>
#include <signal.h>

struct ev_relax {
    ev_relax_params p;
    ev_tissue *t;        /* the state: box, pos, pos_basal (asymmetric), height (3D) */
    double p0, xi;       /* projected: current p0 and the xi behind it (NAN for p0 control) */
    ev_minimize *min;
    size_t ndof, npair;
    size_t ib, ih, is;   /* offsets of basal block, x_h, x_s in the unknowns */
    double sq;           /* sqrt(nv): scale of the collective unknowns */
    double *x;           /* [ndof] unknowns */
    double *work, *work_b, *g_pos, *g_basal; /* [nv][2] scratch */
    double ref_box[2];   /* free box: box at lambda = 1 */
    double *cA, *cP, *cAb, *cPb, *cV;        /* [nc] scratch for observables */
    gsl_rng *rng;        /* perturbation stream */
    ev_prism_ws *ws;     /* edge workspace of the closed-form energies */
    int nrelax;          /* relaxations done (perturb_once) */
    ev_sparse *K;        /* newton: the vertex Hessian */
    ev_hessian_map *hmap;/* newton: where each cell's block goes in K (and in Kp: the same pattern) */
    ev_sparse *Kp;       /* newton: a second matrix of K's pattern for the curvature probes, so that they
                          * leave the minimizer's kept factor (and so its trajectory) alone */
    ev_newton *probe;    /* newton: the probes' solver on Kp (ev_newton_lowest_mode) */
    double *dir0;        /* [layers][ne][2] unit side directions of the input tissue (apical, then basal
                            when asymmetric): Newton's step check and the cusps' opening directions */
    int disp;            /* positions are unknowns as displacements from ref (see pack) */
    double *ref;         /* [nv][2] disp: positions at the start of the relaxation */
    double *eref;        /* [ne][2] disp: their minimum-image edge vectors */
    double *eref_s;      /* [ne][2] disp and free box: lambda eref, the reference of the scaled edges */
    int collapse_strikes;/* consecutive monitor checks with a collapsed side */
    double cur_control;  /* control value of the relaxed state held (NAN: the input tissue) */
    int depth;           /* cusps: 0 for the caller's relaxer, k for one made on k nested contractions */
    int ncollapsed;      /* sides of zero length in the last relaxed state (ev_relax_minimize) */
    long run_cap;        /* > 0: the iteration cap of the next ev_relax_minimize instead of p.max_steps */
    volatile sig_atomic_t *stop; /* NULL, or a flag: nonzero stops a run at its next monitor check and
                          * ev_relax_minimize returns EV_EINTR (ev_relax_ckpt stop) */
    double cusp_curv;    /* the last ev_relax_minimize stopped at a collapse that was not resolved because the
                          * contracted run ended unconverged: that run's lowest curvature / max|diag H|
                          * (ev_relax_lowest_mode; a soft one makes the state a critical candidate); else NAN */
    int gauss_newton;    /* projected newton: the Hessian callback gives the Gauss-Newton matrix
                          * (ev_hessian_eval_gauss_newton; ev_relax_decide) */
};

/* Box area of t. */
static inline double ev_relax_box_area(const ev_tissue *t) { return t->box[0] * t->box[1]; }

/* The gradient g [r->ndof] of the energy at the current state of r->t, in the
 * minimizer's unknowns (ev_relax.h); returns the energy in *f. EV_OK or the
 * energy's error. */
int ev_relax_gradient(ev_relax *r, double *f, double *g);

/* The minimizer's functions at unknowns x [r->ndof] (in the frame of the last
 * pack: ev_relax_gradient, ev_relax_minimize): the energy *f, the gradient g
 * [r->ndof] and, when B is not NULL (newton relaxers only), the Hessian:
 * r->K, B [k][2 npair] and D [k][k] (k = ndof - 2 npair collective
 * unknowns, ev_newton.h). With free_box it leaves t's box at the one of x.
 * EV_OK or the energy's error. */
int ev_relax_eval(ev_relax *r, const double *x, double *f, double *g, double *B, double *D);

/* The lowest curvature at the minimizer's current point: ev_newton_lowest_mode
 * on Kp with r->probe (newton relaxers only), arguments as there. */
int ev_relax_lowest_mode(ev_relax *r, int iters, double *up, double *lo, double *sc);

/* After a run stopped because a side collapsed (stalled == EV_MIN_MONITORED),
 * with r->p.cusps: contract the collapsed sides, relax the contracted tissue,
 * put it back with those sides at zero length and test the subgradient
 * condition. Updates the outcome arguments as ev_relax_minimize; leaves the
 * state and outcome alone when it cannot resolve the collapse. */
int ev_relax_resolve_cusps(ev_relax *r, int *converged, double *max_force, long *iterations, int *stalled);

#endif
