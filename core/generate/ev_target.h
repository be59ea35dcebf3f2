/* ev_target — the search for a sample of a given disorder d = 1 - f6
 * (epivae-generate --target-d, docs/generator.md): melt once, then quench and
 * relax copies of the melted state, moving the quench rate (secant in
 * log10 r_q between the closest attempts on either side of the target, else
 * half a decade towards it) and reseeding the quench, until an attempt is
 * within the tolerance and the limits. No HDF5 here: the record is written by
 * ev_target_write_log (ev_integrate_io.h). */
#ifndef EV_TARGET_H
#define EV_TARGET_H

#include "ev_integrate.h"

#include <stddef.h>
#include <stdint.h>

/* The most attempts a search may make (the record's capacity). */
#define EV_TARGET_MAX_ATTEMPTS 10000

typedef struct ev_target_params {
    double d;                 /* target d in [0, 1]; NAN: no search */
    double tolerance;         /* accept |d - target| <= tolerance (> 0) */
    long max_attempts;        /* in [1, EV_TARGET_MAX_ATTEMPTS] */
    long max_quads;           /* accept at most this many quadrilaterals (-1: any) */
    long quench_quads_limit;  /* do not relax an attempt with more after its quench (-1: relax all) */
    double min_side;          /* accept a shortest side >= this (0: any) */
    double first_rate;        /* quench rate of attempt 1 (inf allowed); NAN: from the paper's map */
    int has_quench_seed;      /* attempt 1 reseeds the quench with quench_seed (else keeps the stream) */
    unsigned long quench_seed;
} ev_target_params;

/* ev_target_params with the tool's defaults: no target, tolerance 0.005,
 * 30 attempts, no limits, the rate from the map. */
void ev_target_params_default(ev_target_params *tp);

/* The record of a search, one entry an attempt. A relaxed attempt has its d,
 * quadrilateral count and shortest side; one stopped after its quench by
 * quench_quads_limit has d = NaN, quads = -1, min_side = NaN. seed is the
 * quench seed (-1: the stream continued). */
typedef struct ev_target_log {
    size_t n;
    double rate[EV_TARGET_MAX_ATTEMPTS], d[EV_TARGET_MAX_ATTEMPTS];
    int64_t seed[EV_TARGET_MAX_ATTEMPTS];
    int64_t quads[EV_TARGET_MAX_ATTEMPTS];        /* quadrilaterals of the relaxed sample */
    int64_t quads_quench[EV_TARGET_MAX_ATTEMPTS]; /* ... at the end of its quench */
    double min_side[EV_TARGET_MAX_ATTEMPTS];
    int reached;  /* the best attempt meets the tolerance and the limits */
    size_t best;  /* index of the best attempt */
} ev_target_log;

/* Advance g to step `until` (< 0: the end of the protocol), as the caller
 * runs it (progress, checkpoints, signals); label names the attempt
 * ("try 3 "). Returns EV_OK, or a status the search passes on (EV_EINTR). */
typedef int (*ev_target_run_fn)(void *ctx, ev_integrate *g, int64_t until, const char *label);
/* Called after each attempt k (= log->n - 1) is recorded (may be NULL). */
typedef void (*ev_target_report_fn)(void *ctx, const ev_target_log *log, size_t k, double target);

/* The search from g (not yet melted: it is run to the start of the quench
 * and stays owned by the caller). Attempt k > 0 reseeds the quench with
 * (g->par.seed + 1000003 k) mod 2^32. On EV_OK, *best is the closest attempt
 * (limits first, then |d - target|; the caller frees it with
 * ev_integrate_free) and log->reached says whether it meets them; the caller
 * decides what a miss means. Errors: a status of run, EV_ENOMEM, EV_ENOCONV
 * when no attempt was relaxed (all stopped by quench_quads_limit). log is
 * filled in either case. */
int ev_target_search(ev_integrate *g, const ev_target_params *tp, ev_target_run_fn run, ev_target_report_fn report,
                     void *ctx, ev_target_log *log, ev_integrate **best);

/* Initial guess of log10(r_q) for a target d (the paper's map, SM II): linear
 * in log10 r_q through (1/500, 0.213) and (1/10, 0.437). */
double ev_target_guess_log_rate(double d);

#endif
