/* ev_sweep_analysis — reading an epivae-sweep file and what the paper
 * measures on it: compatibility of every step, q_min, q*, the compatible
 * window [xi-, xi+] of a xi sweep beside Eq. 7, the energy beside F(xi) and
 * W_floppy, and the cell-area distribution of one step (Fig. 2, S2, S3).
 *
 * Reader (schema "epivae-sweep", docs/FORMAT-sweep.md). Datasets under /sweep, n rows:
 *   required: control, xi, p0, energy (total W), mean_p [n]; converged [n]
 *             (integer 0/1); cell_p [n,nc]
 *   optional: cell_area [n,nc], box [n,2], height, max_force, w [n],
 *             refined [n] (0/1), iterations [n], status [n] (0..3, see
 *             below; files before 0.5.0: derived from converged and
 *             collapsed_sides)
 *   not read: cell_volume, position, position_basal (large, not needed)
 * Root attributes, all optional: model, control, compatibility (strings),
 * S0, gamma, kV, threshold, refine (numbers), free_box (0/1). /input (a tissue, ev_tissue_read) is optional;
 * when present its cell count must equal nc of cell_p.
 *
 * Classification of a converged step i (status 0 or 1; critical steps,
 * status 2, and capped ones, status 3, are never classified: they are
 * counted, and a critical step only lies inside the bracket of a crossing,
 * never at q_min, q* or a window edge; the one exception: an unconverged
 * step whose compatibility solve failed, decision 0, is incompatible by
 * that decision and may end the bracket of q* or of a window edge on its
 * incompatible side):
 *   dev_mean[i] = |<p> - p0|, dev_max[i] = max_k |p_k - p0|;
 *   compatible = all_match <=> dev_max <= threshold (every cell matches p0:
 *   the paper's criterion and the relaxer's, ev_relax_compatible).
 * A file written with another compatibility criterion (its attribute
 * compatibility) is refused, and so is a threshold other than the one its
 * --refine bisection used (ev_sweep_analysis_check).
 * Default threshold EV_SWEEP_ANALYSIS_THRESHOLD. All rows (refined rows too)
 * take part, ordered by p0 (q*) or by xi (window), whatever the file order. */
#ifndef EV_SWEEP_ANALYSIS_H
#define EV_SWEEP_ANALYSIS_H

#include "ev_tissue.h"

#include <gsl/gsl_histogram.h>
#include <hdf5.h>
#include <stdint.h>

#define EV_SWEEP_SCHEMA "epivae-sweep"
#define EV_SWEEP_ANALYSIS_THRESHOLD 1e-6

typedef struct ev_sweep_analysis_data {
    int n, nc;                /* rows, cells */
    double *control, *xi, *p0, *energy, *mean_p; /* [n] */
    int *converged;           /* [n] 0/1 */
    double *cell_p;           /* [n][nc] */
    double *cell_area;        /* [n][nc] or NULL */
    double *box;              /* [n][2] or NULL */
    double *height, *max_force, *w; /* [n] or NULL */
    int *refined;             /* [n] or NULL */
    int *status;              /* [n] 0 converged, 1 with collapsed sides, 2 critical, 3 capped */
    int *decision;            /* [n] or NULL (files before 0.6.0): the relaxer's compatibility solve, 1 reached,
                               * 0 not reached (an unconverged row decided incompatible), -1 not made */
    double threshold, refine; /* the relaxer's (attributes; NAN when absent) */
    char compatibility[64];   /* the relaxer's criterion (attribute) or "" */
    int *collapsed_sides;     /* [n] or NULL (files before 0.4.0) */
    int64_t *iterations;      /* [n] or NULL */
    char model[32];           /* "vae", "projected" or "" */
    char control_name[32];    /* "xi", "p0", "gamma", ... or "" */
    double S0, gamma, kV;     /* NAN when absent */
    int free_box;             /* 0/1, -1 when absent */
    ev_tissue *input;         /* /input tissue or NULL */
} ev_sweep_analysis_data;

/* Read the sweep datasets of an open file (schema already checked by the
 * caller). Messages name the dataset; the caller prefixes the file name. */
int ev_sweep_analysis_read(hid_t file, ev_sweep_analysis_data **out);
void ev_sweep_analysis_data_free(ev_sweep_analysis_data *d); /* NULL is a no-op */

typedef struct ev_sweep_analysis_result {
    double threshold;
    int n, n_unconverged, n_compatible, n_all_match, n_refined;
    int n_collapsed;          /* converged states with sides at zero length (resolved cusps) */
    int n_critical, n_capped; /* not converged: critical (at a crossing), capped (a defect) */
    int n_decided;            /* not converged, decided incompatible (decision 0) */
    double *dev_mean, *dev_max; /* [n] */
    int *cls;                   /* [n] 1 compatible, 0 incompatible, -1 unconverged */
    int *all_match;             /* [n] 1/0, -1 unconverged */

    /* q_min: smallest <p> over converged incompatible steps (NAN if none) */
    double q_min, q_min_control, q_min_p0;
    int q_min_row;

    /* q*: the lowest p0 of the run of all_match steps that reaches the top
     * of the p0 range. q_star = that p0, q_star_lower = p0 of the converged
     * or decided incompatible step just below (NAN if none: q* not
     * bracketed), q_star_err = q_star - q_star_lower; q_star_extrap = zero
     * of the straight line through dev_max of the two steps below (both
     * converged; NAN unless it lies between q_star_lower and one bracket
     * width above q_star). n_isolated: all_match steps below the run (noise
     * warning). q_star_bound = max over the cells of q_(n_k) (ev_theory_qn,
     * n_k the cell's sides in /input; NAN without it): no cell of a
     * compatible state beats its regular polygon, so q* >= q_star_bound. */
    double q_star, q_star_lower, q_star_err, q_star_extrap, q_star_bound;
    int q_star_row, n_isolated;
    double q_star_thr_lo, q_star_thr_hi; /* q* with threshold /10 and *10 */

    /* Compatible window of a xi sweep (control "xi"): the longest run of
     * compatible steps in xi order. xi_minus/xi_plus = first/last compatible
     * xi, *_out = the neighbouring incompatible xi (NAN at the sweep end:
     * window open), *_est = zero of the straight line through dev_mean of the
     * two incompatible steps outside (or the midpoint of the bracket), *_err =
     * half the bracket. n_windows: number of compatible runs. */
    int has_window, n_windows;
    double xi_minus, xi_minus_out, xi_minus_est, xi_minus_err;
    double xi_plus, xi_plus_out, xi_plus_est, xi_plus_err;

    /* Theory beside it (needs S0; gamma 0 when absent): Eq. 7's window from
     * q_ref (q* given by the caller, else this sweep's q_star) and from q6. */
    double q_ref;
    double th_xi_minus, th_xi_plus, th6_xi_minus, th6_xi_plus;
    /* closed forms of q_ref: xi* = q/4, S0* = 3 2^(-1/3) q^(2/3) (gamma = 0)
     * and S0*(gamma) = S0* - gamma/4 */
    double xi_star, S0_star, S0_star_gamma;

    /* Energy per cell W/nc beside F(xi) and W_floppy(xi) (NAN without S0):
     * the largest |W/nc - W_floppy| over compatible steps and
     * |W/nc - F| over incompatible steps. */
    double *energy_cell, *F, *W_floppy; /* [n] */
    double floppy_max_dev, rigid_max_dev;

    /* The chosen step (Fig. S3): cell areas and cell p. */
    int step;
    double step_area_mean, step_area_sd, step_area_min, step_area_max;
    double step_p_mean, step_p_sd, step_p_min, step_p_max;
    gsl_histogram *h_area, *h_p; /* h_area NULL without cell_area */
} ev_sweep_analysis_result;

/* EV_OK when d may be analysed at threshold: EV_EFORMAT when the file used
 * another compatibility criterion than max_k |p_k - p0| <= threshold, or
 * was refined (attribute refine > 0) with another threshold (files that
 * name their criterion, 0.5.0 on; older files are read as they are). */
int ev_sweep_analysis_check(const ev_sweep_analysis_data *d, double threshold);

/* Analyse d. threshold > 0; q_ref > 0 for the theory (NAN: use the measured
 * q*); step = row index (>= 0), or -1 with xi_pick finite for the row whose
 * xi is nearest xi_pick, or -1 with xi_pick NAN for the last row in file
 * order; bins >= 1. */
int ev_sweep_analysis_run(const ev_sweep_analysis_data *d, double threshold, double q_ref, int step,
                          double xi_pick, size_t bins, ev_sweep_analysis_result **out);
void ev_sweep_analysis_result_free(ev_sweep_analysis_result *r); /* NULL is a no-op */

/* q* alone at a threshold (helper of the above; NAN fields as above). */
void ev_sweep_analysis_q_star(const ev_sweep_analysis_data *d, double threshold, double *q_star,
                              double *q_star_lower, double *q_star_extrap, int *row, int *n_isolated);

#endif
