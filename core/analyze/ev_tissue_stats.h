/* ev_tissue_stats — statistics of one planar tissue (Fig. S1, SM II).
 *
 * From a tissue with built edges: sidedness distribution P(n), <n>, the
 * disorder d = 1 - f6, per-cell area A_k, perimeter P_k and shape index
 * p_k = P_k / sqrt(A_k) (dimensionless), their histograms (GSL), Lewis's law
 * (mean area of n-sided cells), the Aboav–Weaire relation (mean sidedness
 * m(n) of the neighbours of n-sided cells) and the hexatic order from
 * centroid bond angles.
 *
 * Hexatic order: psi6_k = (1/n_k) sum_j exp(6 i theta_kj), theta_kj the angle
 * of the minimum-image vector from the centroid of cell k to the centroid of
 * the neighbour across side j (one term per side). psi6_local = <|psi6_k|>,
 * psi6_global = |<psi6_k>|. Both are 1 on a perfect hexagonal lattice.
 *
 * Aboav–Weaire: m(n) = (sum over sides of n-sided cells of the neighbour's
 * sidedness) / (number of such sides). Weaire's sum rule
 * sum_n P(n) n m(n) = <n^2> holds exactly for every tissue. */
#ifndef EV_TISSUE_STATS_H
#define EV_TISSUE_STATS_H

#include "ev_tissue.h"

#include <gsl/gsl_histogram.h>
#include <stddef.h>

typedef struct ev_tissue_stats {
    int nc;                               /* number of cells */
    double box[2];                        /* box of the tissue */
    double d;                             /* 1 - f6 */
    double mean_n;                        /* <n> (6 exactly for threefold vertices on a torus) */
    double mu2;                           /* <(n - <n>)^2> */
    long count[EV_MAX_SIDES + 1];         /* count[n]: number of n-sided cells */
    double P[EV_MAX_SIDES + 1];           /* P(n) = count[n] / nc */
    double lewis_area[EV_MAX_SIDES + 1];  /* mean area of n-sided cells, NAN if none */
    double lewis_sd[EV_MAX_SIDES + 1];    /* standard deviation of those areas */
    double aboav_m[EV_MAX_SIDES + 1];     /* m(n), NAN if no n-sided cell */
    int n_lo, n_hi;                       /* smallest and largest sidedness present */

    double *area;      /* [nc] A_k [length^2] */
    double *perimeter; /* [nc] P_k [length] */
    double *shape;     /* [nc] p_k = P_k / sqrt(A_k) */
    double *centroid;  /* [nc][2] area centroids wrapped into [0, L) */
    double *psi6;      /* [nc] |psi6_k| */
    double psi6_local, psi6_global;

    /* moments of the per-cell quantities */
    double area_mean, area_sd, perim_mean, perim_sd, shape_mean, shape_sd, shape_min, shape_max;

    gsl_histogram *h_area, *h_perim, *h_shape; /* bins each, ranges from the data */
} ev_tissue_stats;

/* Compute everything for tissue t (edges must be built, as ev_tissue_read
 * does) with `bins` histogram bins (>= 1). *out is NULL on failure. */
int ev_tissue_stats_compute(const ev_tissue *t, size_t bins, ev_tissue_stats **out);
void ev_tissue_stats_free(ev_tissue_stats *s); /* NULL is a no-op */

/* Histogram of x[0..n) with `bins` uniform bins spanning the data: [min, max]
 * padded by 0.5% of the span on each side (a span below 1e-12 of the scale is
 * widened to 1e-6 of it with the values centred in one bin). *h is
 * malloc'ed (gsl_histogram_free). n >= 1. */
int ev_tissue_stats_histogram(const double *x, size_t n, size_t bins, gsl_histogram **h);

/* Mean and (population) standard deviation, minimum and maximum of x[0..n). */
void ev_tissue_stats_moments(const double *x, size_t n, double *mean, double *sd, double *min, double *max);

/* v[n] for n in [lo, hi] as text, "5:0.12 6:0.75 ..." (%.6g; NAN entries left
 * out), into buf[size] (truncated to fit). */
void ev_tissue_stats_nlist(char *buf, size_t size, int lo, int hi, const double *v);

#endif
