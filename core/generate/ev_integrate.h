/* ev_integrate — the sample-preparation protocol of SM II as an
 * init / iterate / test object:
 *
 *   overdamped explicit Euler  r <- r - dt dE/dr   (ev_ape energy with the
 *   ev_ou tensions), then the exact OU step of the tensions at sigma(t);
 *   melt at sigma0 for melt_time, quench sigma(t) = sigma0 (1 - r_q t') for
 *   t' in [0, 1/r_q) (r_q = INFINITY: instantaneous), relax at sigma = 0 for
 *   relax_time. Times are integer step counts (t = step * dt), so phases have
 *   exactly round(T/dt) steps.
 *
 * One step (ev_integrate_iterate):
 *   1. edge vectors and lengths of all edges (needed for the forces anyway);
 *      edges shorter than t1_threshold are put on a list in the same pass;
 *   2. for each listed edge, in index order: its length is recomputed (an
 *      earlier T1 in this step may have moved it); if still short, the T1 of
 *      ev_t1 is tried with new length t1_length * t1_threshold; on success the
 *      new edge's tension is set per t1_tension, the ev_ape tables of the
 *      four cells and two vertices involved are rebuilt and the five edges at
 *      its two vertices get their vectors recomputed. Each event costs O(1);
 *   3. areas, perimeters, gradient at the tensions of time t; positions
 *      updated and wrapped into the box;
 *   4. OU step of every tension with sigma(t) (left point of the step).
 * History (time, sigma, energy, d, cumulative T1 count) is recorded at every
 * multiple of history_every steps (before the step's update) and at the end.
 *
 * Ownership: an ev_integrate owns its tissue copy, tensions, scratch arrays
 * and history. Its history and checkpoints in HDF5: ev_integrate_io.h. */
#ifndef EV_INTEGRATE_H
#define EV_INTEGRATE_H

#include "ev_ape.h"
#include "ev_ou.h"
#include "ev_t1.h"
#include "ev_tissue.h"

#include <stdint.h>

/* What a new edge's tension is after a T1. */
enum ev_integrate_t1_tension {
    EV_T1_TENSION_ZERO = 0,   /* set to 0 */
    EV_T1_TENSION_KEEP = 1,   /* keep the old edge's value */
    EV_T1_TENSION_REDRAW = 2, /* fresh draw from the stationary law N(0, sigma(t)^2) */
    EV_T1_TENSION_NEGATE = 3  /* minus the old value (the new edge is stretched) */
};

/* Parse / name the T1 tension rule ("zero", "keep", "redraw", "negate"); -1 if unknown. */
int ev_integrate_t1_tension_parse(const char *s);
const char *ev_integrate_t1_tension_name(int rule);

typedef struct ev_integrate_params {
    double kA, P0;          /* APE moduli (100, 3.72) */
    double tau, sigma0;     /* OU correlation time (1) and melt amplitude (0.5) */
    double dt;              /* time step (1e-3) */
    double melt_time;       /* 1000 */
    double quench_rate;     /* r_q (INFINITY = instantaneous; must be > 0) */
    double relax_time;      /* 1000 */
    double t1_threshold;    /* l_th (0.01) */
    double t1_length;       /* new edge length / l_th (> 1 so it is not short again) */
    int t1_tension;         /* ev_integrate_t1_tension */
    unsigned long seed;     /* seeds the OU generator */
    int rng;                /* ev_ou_rng_kind (EV_OU_RNG_XOSHIRO_X8) */
    double history_interval;/* history sampling [time] (1) */
} ev_integrate_params;

/* The defaults listed above (the paper's values). */
void ev_integrate_params_default(ev_integrate_params *p);
/* EV_EINVAL + message when a parameter is out of range. */
int ev_integrate_params_check(const ev_integrate_params *p);

/* One entry of the T1 log: when (the time of the step, before its update) and what. */
typedef struct ev_integrate_t1 {
    double time;
    ev_t1_event ev;
} ev_integrate_t1;

typedef struct ev_integrate {
    ev_integrate_params par;
    ev_tissue *t;          /* owned copy, edges built */
    ev_ou *ou;             /* owned, ou->x[e] is edge e's tension */
    ev_ape_params ape;
    ev_ape_work *w;        /* owned: geometry scratch and tables, bound to t */
    int *shortlist;        /* [ne] */
    int64_t step;          /* steps done */
    int64_t n_melt, n_quench, n_relax; /* phase lengths [steps] */
    int64_t quench_start;  /* step at which the quench starts (= n_melt) */
    int64_t t1_count;      /* T1s performed */
    int64_t t1_refused;    /* short edges whose T1 was refused (counted per step) */
    int64_t history_every; /* [steps] */
    /* history rows */
    size_t nhist, hist_cap;
    double *h_time, *h_sigma, *h_energy, *h_d;
    int64_t *h_t1;
    /* the T1 log: with log_t1 = 1 (set before the first step) every T1 performed, in order */
    int log_t1;
    size_t n_t1log, t1log_cap;
    ev_integrate_t1 *t1log;
} ev_integrate;

/* Start the protocol from tissue t0 (copied; edges built and validated here),
 * all tensions zero. NULL on failure (message set). */
ev_integrate *ev_integrate_alloc(const ev_tissue *t0, const ev_integrate_params *p);
void ev_integrate_free(ev_integrate *g); /* NULL is a no-op */
ev_integrate *ev_integrate_copy(const ev_integrate *g); /* deep copy (generator state too) */

/* Total number of steps of the protocol. */
int64_t ev_integrate_total_steps(const ev_integrate *g);
/* sigma at step s of the protocol. */
double ev_integrate_sigma(const ev_integrate *g, int64_t s);
/* Time of the current state. */
double ev_integrate_time(const ev_integrate *g);

/* Change the quench rate (and, if reseed, reseed the generator with
 * quench_seed) before the quench has started (EV_EINVAL otherwise). */
int ev_integrate_set_quench(ev_integrate *g, double rate, int reseed, unsigned long quench_seed);

/* One time step (the four stages above). EV_ENOMEM if the history or the T1 log cannot grow,
 * EV_ENOCONV if at a history sample the energy is not finite or a cell area
 * is not positive (dt beyond the stable range). */
int ev_integrate_iterate(ev_integrate *g);
/* Up to n steps, stopping at the end of the protocol or at step `until`
 * (whichever comes first; until < 0: no limit). */
int ev_integrate_run(ev_integrate *g, int64_t n, int64_t until);
/* 1 when the protocol is complete, 0 otherwise. */
int ev_integrate_test(const ev_integrate *g);
/* Append the final history row (idempotent: nothing if the last row is the
 * current step). */
int ev_integrate_finish(ev_integrate *g);

/* Energy of the current state at the current tensions. */
double ev_integrate_energy(ev_integrate *g);

#endif
