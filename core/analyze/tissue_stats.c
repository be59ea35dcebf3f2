/* ev_tissue_stats — see ev_tissue_stats.h. */
#include "ev_tissue_stats.h"

#include "ev_error.h"
#include "ev_geom.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void ev_tissue_stats_moments(const double *x, size_t n, double *mean, double *sd, double *min, double *max)
{
    double s = 0, lo = INFINITY, hi = -INFINITY;
    for (size_t i = 0; i < n; i++) {
        s += x[i];
        if (x[i] < lo) lo = x[i];
        if (x[i] > hi) hi = x[i];
    }
    double m = n ? s / (double)n : NAN, v = 0;
    for (size_t i = 0; i < n; i++) v += (x[i] - m) * (x[i] - m);
    if (mean) *mean = m;
    if (sd) *sd = n ? sqrt(v / (double)n) : NAN;
    if (min) *min = n ? lo : NAN;
    if (max) *max = n ? hi : NAN;
}

void ev_tissue_stats_nlist(char *buf, size_t size, int lo, int hi, const double *v)
{
    size_t k = 0;
    buf[0] = '\0';
    for (int n = lo; n <= hi && k < size; n++) {
        if (isnan(v[n])) continue;
        k += (size_t)snprintf(buf + k, size - k, "%s%d:%.6g", k ? " " : "", n, v[n]);
    }
}

int ev_tissue_stats_histogram(const double *x, size_t n, size_t bins, gsl_histogram **h)
{
    *h = NULL;
    if (n == 0 || bins == 0) return ev_error_set(EV_EINVAL, "histogram of %zu values in %zu bins", n, bins);
    double lo, hi;
    ev_tissue_stats_moments(x, n, NULL, NULL, &lo, &hi);
    if (!isfinite(lo) || !isfinite(hi)) return ev_error_set(EV_EINVAL, "histogram of non-finite values");
    double scale = fmax(fabs(lo), fabs(hi));
    if (scale == 0) scale = 1;
    double span = hi - lo;
    if (span < 1e-12 * scale) span = 1e-6 * scale;
    double a = lo - 0.005 * span, b = hi + 0.005 * span;
    if (hi - lo < 1e-12 * scale) {
        /* identical values: put them in the middle of one bin */
        double bw = span / (double)bins;
        a = 0.5 * (lo + hi) - ((double)(bins / 2) + 0.5) * bw;
        b = a + (double)bins * bw;
    }
    gsl_histogram *g = gsl_histogram_alloc(bins);
    if (!g) return ev_error_set(EV_ENOMEM, "out of memory for a histogram");
    if (gsl_histogram_set_ranges_uniform(g, a, b)) {
        gsl_histogram_free(g);
        return ev_error_set(EV_EINVAL, "bad histogram range [%g, %g)", a, b);
    }
    for (size_t i = 0; i < n; i++) gsl_histogram_increment(g, x[i]);
    *h = g;
    return EV_OK;
}

void ev_tissue_stats_free(ev_tissue_stats *s)
{
    if (!s) return;
    free(s->area);
    free(s->perimeter);
    free(s->shape);
    free(s->centroid);
    free(s->psi6);
    if (s->h_area) gsl_histogram_free(s->h_area);
    if (s->h_perim) gsl_histogram_free(s->h_perim);
    if (s->h_shape) gsl_histogram_free(s->h_shape);
    free(s);
}

/* The cell across side j of cell c. */
static int neighbour(const ev_tissue *t, int c, int j)
{
    int e = t->cell_e[(size_t)c * EV_MAX_SIDES + j];
    return t->edge_c[2 * e] == c ? t->edge_c[2 * e + 1] : t->edge_c[2 * e];
}

int ev_tissue_stats_compute(const ev_tissue *t, size_t bins, ev_tissue_stats **out)
{
    *out = NULL;
    if (!t->cell_e || !t->edge_c) return ev_error_set(EV_EINVAL, "tissue statistics need built edges");
    if (t->nc < 1) return ev_error_set(EV_EINVAL, "tissue has no cells");
    int st = EV_OK;
    size_t nc = (size_t)t->nc;
    ev_tissue_stats *s = calloc(1, sizeof *s);
    double *xy = malloc(2 * EV_MAX_SIDES * sizeof *xy);
    if (!s || !xy) goto nomem;
    s->nc = t->nc;
    s->box[0] = t->box[0];
    s->box[1] = t->box[1];
    s->area = malloc(nc * sizeof *s->area);
    s->perimeter = malloc(nc * sizeof *s->perimeter);
    s->shape = malloc(nc * sizeof *s->shape);
    s->centroid = malloc(2 * nc * sizeof *s->centroid);
    s->psi6 = malloc(nc * sizeof *s->psi6);
    if (!s->area || !s->perimeter || !s->shape || !s->centroid || !s->psi6) goto nomem;

    double sum_n = 0, sum_n2 = 0;
    double lewis_s[EV_MAX_SIDES + 1] = {0}, lewis_s2[EV_MAX_SIDES + 1] = {0};
    double ab_sum[EV_MAX_SIDES + 1] = {0}, ab_cnt[EV_MAX_SIDES + 1] = {0};
    for (int c = 0; c < t->nc; c++) {
        int n = ev_cell_unwrap(t, c, t->pos, xy);
        double A = ev_polygon_area(n, xy), P = ev_polygon_perimeter(n, xy);
        s->area[c] = A;
        s->perimeter[c] = P;
        s->shape[c] = P / sqrt(A);
        double cen[2];
        ev_polygon_centroid(n, xy, cen);
        for (int k = 0; k < 2; k++) {
            cen[k] = fmod(cen[k], t->box[k]);
            if (cen[k] < 0) cen[k] += t->box[k];
        }
        s->centroid[2 * c] = cen[0];
        s->centroid[2 * c + 1] = cen[1];
        s->count[n]++;
        sum_n += n;
        sum_n2 += (double)n * n;
        lewis_s[n] += A;
        lewis_s2[n] += A * A;
    }
    /* Neighbour-dependent quantities, after all centroids are known. */
    double re_sum = 0, im_sum = 0, abs_sum = 0;
    for (int c = 0; c < t->nc; c++) {
        int n = t->cell_n[c];
        double re = 0, im = 0;
        for (int j = 0; j < n; j++) {
            int o = neighbour(t, c, j);
            ab_sum[n] += t->cell_n[o];
            ab_cnt[n] += 1;
            double d[2] = {s->centroid[2 * o] - s->centroid[2 * c], s->centroid[2 * o + 1] - s->centroid[2 * c + 1]};
            ev_min_image(t->box, d);
            double th = atan2(d[1], d[0]);
            re += cos(6 * th);
            im += sin(6 * th);
        }
        re /= n;
        im /= n;
        s->psi6[c] = hypot(re, im);
        re_sum += re;
        im_sum += im;
        abs_sum += s->psi6[c];
    }
    s->psi6_local = abs_sum / (double)nc;
    s->psi6_global = hypot(re_sum, im_sum) / (double)nc;

    s->mean_n = sum_n / (double)nc;
    s->mu2 = sum_n2 / (double)nc - s->mean_n * s->mean_n;
    s->n_lo = EV_MAX_SIDES;
    s->n_hi = 0;
    for (int n = 0; n <= EV_MAX_SIDES; n++) {
        s->P[n] = (double)s->count[n] / (double)nc;
        if (s->count[n]) {
            double m = lewis_s[n] / (double)s->count[n];
            s->lewis_area[n] = m;
            s->lewis_sd[n] = sqrt(fmax(0.0, lewis_s2[n] / (double)s->count[n] - m * m));
            s->aboav_m[n] = ab_sum[n] / ab_cnt[n];
            if (n < s->n_lo) s->n_lo = n;
            if (n > s->n_hi) s->n_hi = n;
        } else {
            s->lewis_area[n] = s->lewis_sd[n] = s->aboav_m[n] = NAN;
        }
    }
    s->d = 1.0 - s->P[6];
    ev_tissue_stats_moments(s->area, nc, &s->area_mean, &s->area_sd, NULL, NULL);
    ev_tissue_stats_moments(s->perimeter, nc, &s->perim_mean, &s->perim_sd, NULL, NULL);
    ev_tissue_stats_moments(s->shape, nc, &s->shape_mean, &s->shape_sd, &s->shape_min, &s->shape_max);
    if ((st = ev_tissue_stats_histogram(s->area, nc, bins, &s->h_area))) goto fail;
    if ((st = ev_tissue_stats_histogram(s->perimeter, nc, bins, &s->h_perim))) goto fail;
    if ((st = ev_tissue_stats_histogram(s->shape, nc, bins, &s->h_shape))) goto fail;
    free(xy);
    *out = s;
    return EV_OK;
nomem:
    st = ev_error_set(EV_ENOMEM, "out of memory for tissue statistics of %d cells", t->nc);
fail:
    free(xy);
    ev_tissue_stats_free(s);
    return st;
}
