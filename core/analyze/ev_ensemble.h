/* ev_ensemble — aggregation over independent samples of one disorder level
 * and size (docs/analysis.md "Ensemble"): the p0 sweeps of M samples, each
 * holding its input tissue under /input, or the /ensemble groups written
 * from them before (so that a kept summary per sample can be aggregated
 * later without its sweep).
 *
 * Per sample (ev_ensemble_sample): d = 1 - f6, P(4) (the fraction of
 * quadrilaterals), their count and P(n) as text, from the input tissue
 * (ev_tissue_stats); q_min and q* as the single-file analysis gives them
 * (ev_sweep_analysis_result: q_min, q_star from the refined bracket; NAN when
 * the sweep has no such state), xi* = q* / 4 and S0* = S0*(q*, gamma = 0) of
 * the sample's own q*; n_critical, n_capped.
 *
 * Aggregates (ev_ensemble_write, section scalars in this order): level (the
 * label), N (cells), n_samples, d_mean d_sd d_se, q_min_mean q_min_sd q_min_se,
 * q_star_mean q_star_sd q_star_se, frac_quads (fraction of samples with >= 1
 * quadrilateral), n_quadfree, q_star_quadfree_mean q_star_quadfree_sd (over
 * the quadrilateral-free samples), n_critical, n_capped (sums over the
 * samples), n_q_min, n_q_star, n_q_star_quadfree (samples whose value is
 * defined: a NAN q_min or q* is left out of its mean and counted here).
 * sd with n - 1 (NAN below 2 values), se = sd / sqrt(n). Table samples, in
 * the order of adding: file (string), d, p4, n_quads, q_min, q_star,
 * n_critical, n_capped, xi_star, S0_star, level (string, the label), N,
 * P_n (string). */
#ifndef EV_ENSEMBLE_H
#define EV_ENSEMBLE_H

#include "ev_atable.h"
#include "ev_sweep_analysis.h"

#include <stddef.h>

typedef struct ev_ensemble_sample {
    const char *file; /* copied by ev_ensemble_add_sample */
    int nc;           /* cells */
    double d, p4;
    int n_quads;
    double q_min, q_star;     /* NAN: undefined */
    double xi_star, S0_star;  /* of q_star (NAN with it) */
    int n_critical, n_capped;
    const char *P_n;          /* "4:0.0156 5:0.2 ..." (copied; NULL: "") */
} ev_ensemble_sample;

typedef struct ev_ensemble ev_ensemble;

ev_ensemble *ev_ensemble_alloc(void); /* NULL on failure (error set) */
void ev_ensemble_free(ev_ensemble *e); /* NULL is a no-op */

/* The sample of p0 sweep d analysed as r. EV_EINVAL (message without the
 * file name) when d is not a p0 sweep (control "p0"), has no /input, or its
 * cell count differs from the first sample's. */
int ev_ensemble_add(ev_ensemble *e, const char *file, const ev_sweep_analysis_data *d,
                    const ev_sweep_analysis_result *r);
/* The same from the values; EV_EINVAL when nc differs from the first's. */
int ev_ensemble_add_sample(ev_ensemble *e, const ev_ensemble_sample *s);

/* Every sample of the /ensemble group of an open epivae-analysis file
 * (schema checked by the caller), as ev_ensemble_write wrote them.
 * EV_EFORMAT (message naming the dataset) when the group or one of the
 * samples columns is missing or they differ in length; EV_EINVAL as
 * ev_ensemble_add_sample. */
int ev_ensemble_read(hid_t file, ev_ensemble *e);

size_t ev_ensemble_n_samples(const ev_ensemble *e);

/* The aggregates and the samples table into s (label: the level, may be
 * ""). EV_EINVAL without samples. */
int ev_ensemble_write(const ev_ensemble *e, const char *label, ev_atable_section *s);

#endif
