/* ev_meanfield — the mean-field checks over several sweeps (main text Fig. 3,
 * SM III, docs/analysis.md "Mean-field checks"), for regular hexagonal
 * tissues: the window exponent from xi sweeps at several S0, the
 * susceptibilities chi+- from equilibrium states against gamma, and the
 * critical isotherm at T = 0.
 *
 * An accumulator: ev_meanfield_add takes from each analysed sweep what the
 * checks use (copies, so the sweep may be freed after), ev_meanfield_write
 * runs the fits and writes their results as scalars and tables into a
 * section. The reference q gives xi* = q/4 and S0* = S0*(q, gamma = 0)
 * (ev_theory.h); T = S0 - S0*.
 *
 * What qualifies (ev_meanfield_add):
 *   window point: control "xi", not free-box, S0 finite and > S0*, gamma
 *     absent or |gamma| <= 1e-12, both window estimates (r->xi_minus_est,
 *     xi_plus_est) finite; errors r->xi_minus_err, xi_plus_err;
 *   equilibrium points (S0, gamma, xi): S0 finite and control "gamma"
 *     (every converged row, last row first: gamma = control, xi = xi), or a
 *     free-box sweep (free_box == 1) with a finite gamma attribute (its last
 *     converged row).
 *
 * Results written (keys of docs/FORMAT-analysis.md, /mean_field): always q,
 * xi_star, S0_star; with >= 2 window points window_n, window_weighted,
 * window_theory_a, window_theory_beta, the fits Xi_minus_*, Xi_plus_*,
 * Xi_half_* (a, a_err, beta, beta_err; absent when a fit fails) and table
 * window; with equilibrium points grouped by S0 (within 1e-9), table
 * susceptibility and chi_* (T != 0 groups of >= 2 points) and isotherm_*
 * (a group with |T| < 1e-6).
 * Errors: EV_ENOMEM, EV_EINVAL (q not > 0); a fit that cannot be made is not
 * an error (its keys are left out). */
#ifndef EV_MEANFIELD_H
#define EV_MEANFIELD_H

#include "ev_atable.h"
#include "ev_sweep_analysis.h"

#include <stddef.h>

typedef struct ev_meanfield ev_meanfield;

/* q > 0 the reference perimeter (q6 for hexagons). NULL on failure (error set). */
ev_meanfield *ev_meanfield_alloc(double q);
void ev_meanfield_free(ev_meanfield *m); /* NULL is a no-op */

/* Take what qualifies (above) from sweep d analysed as r; anything else is
 * ignored (EV_OK). */
int ev_meanfield_add(ev_meanfield *m, const ev_sweep_analysis_data *d, const ev_sweep_analysis_result *r);

/* The same from raw values (what ev_meanfield_add records). A window point
 * needs S0 > S0* and finite xi_minus, xi_plus; its errors are half brackets
 * (the fits are weighted only when every error is > 0). An equilibrium point
 * needs finite values. EV_EINVAL for a point that does not qualify. */
int ev_meanfield_add_window(ev_meanfield *m, double S0, double xi_minus, double xi_minus_err, double xi_plus,
                            double xi_plus_err);
int ev_meanfield_add_equilibrium(ev_meanfield *m, double S0, double gamma, double xi);

/* Number of window points and of equilibrium points recorded. */
size_t ev_meanfield_n_windows(const ev_meanfield *m);
size_t ev_meanfield_n_equilibria(const ev_meanfield *m);

/* Run the fits and write into s; *any = 1 when some check could be made
 * (else only q, xi_star, S0_star were written). */
int ev_meanfield_write(const ev_meanfield *m, ev_atable_section *s, int *any);

#endif
