/* ev_sweep_analysis — see ev_sweep_analysis.h. */
#include "ev_sweep_analysis.h"

#include "ev_error.h"
#include "ev_h5.h"
#include "ev_sweep_io.h"
#include "ev_theory.h"
#include "ev_tissue_io.h"
#include "ev_tissue_stats.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

void ev_sweep_analysis_data_free(ev_sweep_analysis_data *d)
{
    if (!d) return;
    free(d->control);
    free(d->xi);
    free(d->p0);
    free(d->energy);
    free(d->mean_p);
    free(d->converged);
    free(d->cell_p);
    free(d->cell_area);
    free(d->box);
    free(d->height);
    free(d->max_force);
    free(d->w);
    free(d->refined);
    free(d->collapsed_sides);
    free(d->status);
    free(d->decision);
    free(d->iterations);
    ev_tissue_free(d->input);
    free(d);
}

/* A [n] float dataset; required ones fail when missing, optional ones leave
 * *v NULL. */
static int read_vec(hid_t f, const char *name, int n, int required, double **v)
{
    *v = NULL;
    if (!ev_h5_exists(f, name)) return required ? ev_error_set(EV_EFORMAT, "missing dataset %s (required)", name) : EV_OK;
    hsize_t dims[1];
    int st = ev_h5_read_double(f, name, 1, dims, v);
    if (st) return st;
    if (n >= 0 && dims[0] != (hsize_t)n) {
        free(*v);
        *v = NULL;
        return ev_error_set(EV_EFORMAT, "dataset %s has %llu rows, /sweep/control has %d", name,
                            (unsigned long long)dims[0], n);
    }
    for (int i = 0; i < n; i++)
        if (isinf((*v)[i])) {
            free(*v);
            *v = NULL;
            return ev_error_set(EV_EFORMAT, "dataset %s row %d is infinite", name, i);
        }
    return EV_OK;
}

/* An integer dataset [n]: flags (each 0 or 1) when maxval is 1, counts (0 .. maxval) otherwise. */
static int read_flags(hid_t f, const char *name, int n, int required, int maxval, int **v)
{
    *v = NULL;
    if (!ev_h5_exists(f, name)) return required ? ev_error_set(EV_EFORMAT, "missing dataset %s (required)", name) : EV_OK;
    hsize_t dims[1];
    int64_t *raw;
    int st = ev_h5_read_int64(f, name, 1, dims, &raw);
    if (st) return st;
    if (dims[0] != (hsize_t)n) {
        free(raw);
        return ev_error_set(EV_EFORMAT, "dataset %s has %llu rows, /sweep/control has %d", name,
                            (unsigned long long)dims[0], n);
    }
    *v = malloc(((size_t)n + 1) * sizeof **v);
    if (!*v) {
        free(raw);
        return ev_error_set(EV_ENOMEM, "out of memory");
    }
    for (int i = 0; i < n; i++) {
        if (raw[i] < 0 || raw[i] > maxval) {
            long long bad = (long long)raw[i];
            free(raw);
            free(*v);
            *v = NULL;
            if (maxval == 1) return ev_error_set(EV_EFORMAT, "dataset %s row %d is %lld, expected 0 or 1", name, i, bad);
            return ev_error_set(EV_EFORMAT, "dataset %s row %d is %lld, expected a count from 0 to %d", name, i, bad, maxval);
        }
        (*v)[i] = (int)raw[i];
    }
    free(raw);
    return EV_OK;
}

static int read_matrix(hid_t f, const char *name, int n, int *nc, int required, double **v)
{
    *v = NULL;
    if (!ev_h5_exists(f, name)) return required ? ev_error_set(EV_EFORMAT, "missing dataset %s (required)", name) : EV_OK;
    hsize_t dims[2];
    int st = ev_h5_read_double(f, name, 2, dims, v);
    if (st) return st;
    if (dims[0] != (hsize_t)n || (*nc >= 0 && dims[1] != (hsize_t)*nc) || dims[1] < 1) {
        free(*v);
        *v = NULL;
        return ev_error_set(EV_EFORMAT, "dataset %s has shape [%llu,%llu], expected [%d,%s]", name,
                            (unsigned long long)dims[0], (unsigned long long)dims[1], n, *nc >= 0 ? "nc" : "nc>=1");
    }
    *nc = (int)dims[1];
    return EV_OK;
}

static void attr_string(hid_t f, const char *name, char *buf, size_t size)
{
    buf[0] = '\0';
    if (H5Aexists(f, name) > 0 && ev_h5_attr_read_string(f, name, buf, size)) buf[0] = '\0';
}

static double attr_double(hid_t f, const char *name)
{
    double v = NAN;
    if (H5Aexists(f, name) > 0 && ev_h5_attr_read_double(f, name, &v)) v = NAN;
    return v;
}

int ev_sweep_analysis_read(hid_t f, ev_sweep_analysis_data **out)
{
    *out = NULL;
    ev_sweep_analysis_data *d = calloc(1, sizeof *d);
    if (!d) return ev_error_set(EV_ENOMEM, "out of memory");
    int st;
    if (!ev_h5_exists(f, "sweep")) {
        st = ev_error_set(EV_EFORMAT, "missing group /sweep (required)");
        goto fail;
    }
    hsize_t dims[1];
    if (!ev_h5_exists(f, "sweep/control")) {
        st = ev_error_set(EV_EFORMAT, "missing dataset /sweep/control (required)");
        goto fail;
    }
    if ((st = ev_h5_read_double(f, "sweep/control", 1, dims, &d->control))) goto fail;
    if (dims[0] < 1 || dims[0] > (1u << 24)) {
        st = ev_error_set(EV_EFORMAT, "/sweep/control has %llu rows", (unsigned long long)dims[0]);
        goto fail;
    }
    d->n = (int)dims[0];
    int n = d->n;
    d->nc = -1;
    if ((st = read_vec(f, "/sweep/xi", n, 1, &d->xi)) || (st = read_vec(f, "/sweep/p0", n, 1, &d->p0)) ||
        (st = read_vec(f, "/sweep/energy", n, 1, &d->energy)) || (st = read_vec(f, "/sweep/mean_p", n, 1, &d->mean_p)) ||
        (st = read_flags(f, "/sweep/converged", n, 1, 1, &d->converged)) ||
        (st = read_matrix(f, "/sweep/cell_p", n, &d->nc, 1, &d->cell_p)) ||
        (st = read_matrix(f, "/sweep/cell_area", n, &d->nc, 0, &d->cell_area)) ||
        (st = read_vec(f, "/sweep/height", n, 0, &d->height)) ||
        (st = read_vec(f, "/sweep/max_force", n, 0, &d->max_force)) || (st = read_vec(f, "/sweep/w", n, 0, &d->w)) ||
        (st = read_flags(f, "/sweep/refined", n, 0, 1, &d->refined)) ||
        (st = read_flags(f, "/sweep/collapsed_sides", n, 0, INT32_MAX, &d->collapsed_sides)) ||
        (st = read_flags(f, "/sweep/status", n, 0, 3, &d->status)))
        goto fail;
    if (!d->status) { /* files before 0.5.0 */
        d->status = malloc(((size_t)n + 1) * sizeof *d->status);
        if (!d->status) {
            st = ev_error_set(EV_ENOMEM, "out of memory");
            goto fail;
        }
        for (int i = 0; i < n; i++)
            d->status[i] = ev_sweep_status_of(d->converged[i], d->collapsed_sides && d->collapsed_sides[i]);
    }
    for (int i = 0; i < n; i++)
        if ((d->status[i] <= 1) != (d->converged[i] == 1)) {
            st = ev_error_set(EV_EFORMAT, "/sweep/status row %d is %d but /sweep/converged is %d", i, d->status[i],
                              d->converged[i]);
            goto fail;
        }
    if (ev_h5_exists(f, "sweep/decision")) {
        int64_t *raw = NULL;
        if ((st = ev_h5_read_int64(f, "sweep/decision", 1, dims, &raw))) goto fail;
        d->decision = malloc(((size_t)n + 1) * sizeof *d->decision);
        for (int i = 0; i < n && d->decision && !st; i++) {
            if (dims[0] != (hsize_t)n || raw[i] < -1 || raw[i] > 1)
                st = ev_error_set(EV_EFORMAT, "dataset /sweep/decision row %d is %lld (expected -1, 0 or 1, one per "
                                  "row of /sweep/control)", i, dims[0] == (hsize_t)n ? (long long)raw[i] : -2LL);
            else d->decision[i] = (int)raw[i];
        }
        free(raw);
        if (!d->decision && !st) st = ev_error_set(EV_ENOMEM, "out of memory");
        if (st) goto fail;
    }
    for (int i = 0; i < n; i++) {
        if (!isfinite(d->control[i]) || !isfinite(d->p0[i])) {
            st = ev_error_set(EV_EFORMAT, "/sweep/control or /sweep/p0 row %d is not finite", i);
            goto fail;
        }
    }
    if (ev_h5_exists(f, "sweep/box")) {
        hsize_t b[2];
        if ((st = ev_h5_read_double(f, "sweep/box", 2, b, &d->box))) goto fail;
        if (b[0] != (hsize_t)n || b[1] != 2) {
            st = ev_error_set(EV_EFORMAT, "dataset /sweep/box has shape [%llu,%llu], expected [%d,2]",
                              (unsigned long long)b[0], (unsigned long long)b[1], n);
            goto fail;
        }
    }
    if (ev_h5_exists(f, "sweep/iterations")) {
        if ((st = ev_h5_read_int64(f, "sweep/iterations", 1, dims, &d->iterations))) goto fail;
        if (dims[0] != (hsize_t)n) {
            st = ev_error_set(EV_EFORMAT, "dataset /sweep/iterations has %llu rows, expected %d",
                              (unsigned long long)dims[0], n);
            goto fail;
        }
    }
    attr_string(f, "model", d->model, sizeof d->model);
    attr_string(f, "control", d->control_name, sizeof d->control_name);
    d->S0 = attr_double(f, "S0");
    d->gamma = attr_double(f, "gamma");
    d->kV = attr_double(f, "kV");
    d->threshold = attr_double(f, "threshold");
    d->refine = attr_double(f, "refine");
    attr_string(f, "compatibility", d->compatibility, sizeof d->compatibility);
    double fb = attr_double(f, "free_box");
    d->free_box = isnan(fb) ? -1 : fb != 0;
    if (ev_h5_exists(f, "input")) {
        hid_t g = H5Gopen2(f, "input", H5P_DEFAULT);
        if (g < 0) {
            st = ev_error_set(EV_EFORMAT, "/input is not a group");
            goto fail;
        }
        st = ev_tissue_read(g, &d->input);
        H5Gclose(g);
        if (st) {
            ev_error_prefix(st, "/input");
            goto fail;
        }
        if (d->input->nc != d->nc) {
            st = ev_error_set(EV_EFORMAT, "/input has %d cells but /sweep/cell_p has %d", d->input->nc, d->nc);
            goto fail;
        }
    }
    *out = d;
    return EV_OK;
fail:
    ev_sweep_analysis_data_free(d);
    return st;
}

void ev_sweep_analysis_result_free(ev_sweep_analysis_result *r)
{
    if (!r) return;
    free(r->dev_mean);
    free(r->dev_max);
    free(r->cls);
    free(r->all_match);
    free(r->energy_cell);
    free(r->F);
    free(r->W_floppy);
    if (r->h_area) gsl_histogram_free(r->h_area);
    if (r->h_p) gsl_histogram_free(r->h_p);
    free(r);
}

static double row_dev_max(const ev_sweep_analysis_data *d, int i)
{
    return ev_sweep_max_dev(d->cell_p + (size_t)i * d->nc, d->nc, d->p0[i]);
}

/* 1 when row i takes part in the brackets: converged, or decided incompatible. */
static int decided_incompatible(const ev_sweep_analysis_data *d, int i)
{
    return !d->converged[i] && d->decision && d->decision[i] == 0;
}

/* Row indices of converged rows (with brackets: also the decided incompatible ones) sorted by key (stable: ties
 * keep file order). */
static const double *sort_key;
static int cmp_key(const void *a, const void *b)
{
    int i = *(const int *)a, j = *(const int *)b;
    if (sort_key[i] < sort_key[j]) return -1;
    if (sort_key[i] > sort_key[j]) return 1;
    return i < j ? -1 : i > j;
}

static int sorted_rows(const ev_sweep_analysis_data *d, const double *key, int brackets, int *idx)
{
    int m = 0;
    for (int i = 0; i < d->n; i++)
        if ((d->converged[i] || (brackets && decided_incompatible(d, i))) && isfinite(key[i])) idx[m++] = i;
    sort_key = key;
    qsort(idx, (size_t)m, sizeof *idx, cmp_key);
    return m;
}

/* Zero of the line through (x1, y1), (x2, y2) (x1 nearer the crossing);
 * accepted from x_out to one bracket width beyond x_in (steps within the
 * threshold of p0 count as matching, so the true crossing may lie a little
 * past the first matching step), else NAN. */
static double extrap_zero(double x1, double y1, double x2, double y2, double x_out, double x_in)
{
    if (!(y1 != y2) || !isfinite(x1) || !isfinite(x2)) return NAN;
    double z = x1 - y1 * (x1 - x2) / (y1 - y2);
    double w = x_in - x_out; /* signed: the crossing lies from x_out towards x_in */
    double t = (z - x_out) / w;
    return (t >= -1e-9 && t <= 2.0 + 1e-9) ? z : NAN;
}

void ev_sweep_analysis_q_star(const ev_sweep_analysis_data *d, double thr, double *q_star, double *q_star_lower,
                              double *q_star_extrap, int *row, int *n_isolated)
{
    *q_star = *q_star_lower = *q_star_extrap = NAN;
    *row = -1;
    *n_isolated = 0;
    int *idx = malloc(((size_t)d->n + 1) * sizeof *idx);
    double *dev = malloc(((size_t)d->n + 1) * sizeof *dev);
    if (!idx || !dev) goto done;
    for (int i = 0; i < d->n; i++) dev[i] = decided_incompatible(d, i) ? INFINITY : row_dev_max(d, i);
    int m = sorted_rows(d, d->p0, 1, idx);
    int top = m - 1;
    while (top >= 0 && dev[idx[top]] <= thr) top--;
    /* rows top+1 .. m-1 all match */
    if (top == m - 1) goto done; /* the highest p0 does not match: no q* */
    *row = idx[top + 1];
    *q_star = d->p0[*row];
    if (top >= 0) {
        int b1 = idx[top];
        *q_star_lower = d->p0[b1];
        if (top >= 1 && d->converged[b1] && d->converged[idx[top - 1]]) {
            int b2 = idx[top - 1];
            *q_star_extrap = extrap_zero(d->p0[b1], dev[b1], d->p0[b2], dev[b2], *q_star_lower, *q_star);
        }
    }
    for (int k = 0; k < top; k++)
        if (dev[idx[k]] <= thr) (*n_isolated)++;
done:
    free(idx);
    free(dev);
}

int ev_sweep_analysis_check(const ev_sweep_analysis_data *d, double thr)
{
    if (d->compatibility[0] && strcmp(d->compatibility, EV_SWEEP_COMPATIBILITY) != 0)
        return ev_error_set(EV_EFORMAT, "the sweep was classified by '%s', not by " EV_SWEEP_COMPATIBILITY,
                            d->compatibility);
    if (d->compatibility[0] && d->refine > 0 && isfinite(d->threshold) && d->threshold != thr)
        return ev_error_set(EV_EFORMAT, "its --refine brackets were made with threshold %g; analyse it with --threshold %g "
                                        "(got %g)", d->threshold, d->threshold, thr);
    return EV_OK;
}

int ev_sweep_analysis_run(const ev_sweep_analysis_data *d, double thr, double q_ref, int step, double xi_pick,
                          size_t bins, ev_sweep_analysis_result **out)
{
    *out = NULL;
    if (!(thr > 0)) return ev_error_set(EV_EINVAL, "threshold must be positive");
    if (step >= d->n) return ev_error_set(EV_EINVAL, "step %d out of range (the sweep has %d rows)", step, d->n);
    int n = d->n, st = EV_OK;
    ev_sweep_analysis_result *r = calloc(1, sizeof *r);
    int *idx = malloc(((size_t)n + 1) * sizeof *idx);
    if (!r || !idx) goto nomem;
    r->threshold = thr;
    r->n = n;
    r->dev_mean = malloc((size_t)n * sizeof *r->dev_mean);
    r->dev_max = malloc((size_t)n * sizeof *r->dev_max);
    r->cls = malloc((size_t)n * sizeof *r->cls);
    r->all_match = malloc((size_t)n * sizeof *r->all_match);
    r->energy_cell = malloc((size_t)n * sizeof *r->energy_cell);
    r->F = malloc((size_t)n * sizeof *r->F);
    r->W_floppy = malloc((size_t)n * sizeof *r->W_floppy);
    if (!r->dev_mean || !r->dev_max || !r->cls || !r->all_match || !r->energy_cell || !r->F || !r->W_floppy)
        goto nomem;

    /* classification */
    r->q_min = r->q_min_control = r->q_min_p0 = NAN;
    r->q_min_row = -1;
    for (int i = 0; i < n; i++) {
        r->dev_mean[i] = fabs(d->mean_p[i] - d->p0[i]);
        r->dev_max[i] = row_dev_max(d, i);
        if (d->refined && d->refined[i]) r->n_refined++;
        if (!d->converged[i]) {
            r->cls[i] = r->all_match[i] = -1;
            r->n_unconverged++;
            r->n_critical += d->status[i] == EV_STATUS_CRITICAL;
            r->n_capped += d->status[i] == EV_STATUS_CAPPED;
            r->n_decided += decided_incompatible(d, i);
            continue;
        }
        if (d->collapsed_sides && d->collapsed_sides[i]) r->n_collapsed++;
        r->cls[i] = r->all_match[i] = r->dev_max[i] <= thr;
        r->n_compatible += r->cls[i];
        r->n_all_match += r->all_match[i];
        if (!r->cls[i] && (r->q_min_row < 0 || d->mean_p[i] < r->q_min)) {
            r->q_min = d->mean_p[i];
            r->q_min_row = i;
        }
    }
    if (r->q_min_row >= 0) {
        r->q_min_control = d->control[r->q_min_row];
        r->q_min_p0 = d->p0[r->q_min_row];
    }

    /* q* and its threshold sensitivity */
    ev_sweep_analysis_q_star(d, thr, &r->q_star, &r->q_star_lower, &r->q_star_extrap, &r->q_star_row, &r->n_isolated);
    r->q_star_err = r->q_star - r->q_star_lower;
    r->q_star_bound = NAN;
    if (d->input)
        for (int c = 0; c < d->input->nc; c++) {
            double q = ev_theory_qn(d->input->cell_n[c]);
            if (isnan(r->q_star_bound) || q > r->q_star_bound) r->q_star_bound = q;
        }
    double a, b;
    int ia, ib;
    ev_sweep_analysis_q_star(d, thr / 10, &r->q_star_thr_lo, &a, &b, &ia, &ib);
    ev_sweep_analysis_q_star(d, thr * 10, &r->q_star_thr_hi, &a, &b, &ia, &ib);

    /* theory from q_ref */
    r->q_ref = q_ref > 0 ? q_ref : r->q_star;
    double g = isnan(d->gamma) ? 0.0 : d->gamma;
    r->xi_star = ev_theory_xi_star(r->q_ref);
    r->S0_star = ev_theory_S0_star(r->q_ref, 0.0);
    r->S0_star_gamma = ev_theory_S0_star(r->q_ref, g);
    r->th_xi_minus = r->th_xi_plus = r->th6_xi_minus = r->th6_xi_plus = NAN;
    if (isfinite(d->S0)) {
        if (isfinite(r->q_ref)) ev_theory_window(d->S0, r->q_ref, g, &r->th_xi_minus, &r->th_xi_plus);
        ev_theory_window(d->S0, ev_theory_q6(), g, &r->th6_xi_minus, &r->th6_xi_plus);
    }

    /* compatible window in xi order */
    r->xi_minus = r->xi_minus_out = r->xi_minus_est = r->xi_minus_err = NAN;
    r->xi_plus = r->xi_plus_out = r->xi_plus_est = r->xi_plus_err = NAN;
    if (strcmp(d->control_name, "xi") == 0) {
        int m = sorted_rows(d, d->xi, 1, idx);
        /* rows in xi order: compatible (1) or not (0, decided incompatible rows included) */
#define BC(k) (r->cls[idx[k]] == 1)
        int best_lo = -1, best_len = 0;
        for (int k = 0; k < m;) {
            if (!BC(k)) {
                k++;
                continue;
            }
            int e = k;
            while (e < m && BC(e)) e++;
            r->n_windows++;
            if (e - k > best_len) {
                best_len = e - k;
                best_lo = k;
            }
            k = e;
        }
        if (best_len > 0) {
            int lo = best_lo, hi = best_lo + best_len - 1;
            r->has_window = 1;
            r->xi_minus = d->xi[idx[lo]];
            r->xi_plus = d->xi[idx[hi]];
            if (lo >= 1) {
                int o1 = idx[lo - 1];
                r->xi_minus_out = d->xi[o1];
                r->xi_minus_err = 0.5 * (r->xi_minus - r->xi_minus_out);
                if (lo >= 2 && d->converged[o1] && d->converged[idx[lo - 2]]) {
                    int o2 = idx[lo - 2];
                    r->xi_minus_est = extrap_zero(d->xi[o1], r->dev_mean[o1], d->xi[o2], r->dev_mean[o2],
                                                  r->xi_minus_out, r->xi_minus);
                }
                if (isnan(r->xi_minus_est)) r->xi_minus_est = 0.5 * (r->xi_minus + r->xi_minus_out);
            }
            if (hi + 1 < m) {
                int o1 = idx[hi + 1];
                r->xi_plus_out = d->xi[o1];
                r->xi_plus_err = 0.5 * (r->xi_plus_out - r->xi_plus);
                if (hi + 2 < m && d->converged[o1] && d->converged[idx[hi + 2]]) {
                    int o2 = idx[hi + 2];
                    r->xi_plus_est = extrap_zero(d->xi[o1], r->dev_mean[o1], d->xi[o2], r->dev_mean[o2],
                                                 r->xi_plus, r->xi_plus_out);
                }
                if (isnan(r->xi_plus_est)) r->xi_plus_est = 0.5 * (r->xi_plus + r->xi_plus_out);
            }
        }
    }

#undef BC
    /* energies */
    r->floppy_max_dev = r->rigid_max_dev = NAN;
    for (int i = 0; i < n; i++) {
        r->energy_cell[i] = d->energy[i] / d->nc;
        r->F[i] = r->W_floppy[i] = NAN;
        if (isfinite(d->S0) && d->xi[i] > 0) {
            r->F[i] = ev_theory_F(d->xi[i], d->S0, g);
            r->W_floppy[i] = ev_theory_W_floppy(d->xi[i], d->S0, g);
            if (r->cls[i] == 1) {
                double v = fabs(r->energy_cell[i] - r->W_floppy[i]);
                if (isnan(r->floppy_max_dev) || v > r->floppy_max_dev) r->floppy_max_dev = v;
            } else if (r->cls[i] == 0) {
                double v = fabs(r->energy_cell[i] - r->F[i]);
                if (isnan(r->rigid_max_dev) || v > r->rigid_max_dev) r->rigid_max_dev = v;
            }
        }
    }

    /* the chosen step */
    if (step < 0) {
        step = n - 1;
        if (isfinite(xi_pick)) {
            double best = INFINITY;
            for (int i = 0; i < n; i++)
                if (fabs(d->xi[i] - xi_pick) < best) {
                    best = fabs(d->xi[i] - xi_pick);
                    step = i;
                }
        }
    }
    r->step = step;
    const double *cp = d->cell_p + (size_t)step * d->nc;
    ev_tissue_stats_moments(cp, (size_t)d->nc, &r->step_p_mean, &r->step_p_sd, &r->step_p_min, &r->step_p_max);
    if ((st = ev_tissue_stats_histogram(cp, (size_t)d->nc, bins, &r->h_p))) goto fail;
    r->step_area_mean = r->step_area_sd = r->step_area_min = r->step_area_max = NAN;
    if (d->cell_area) {
        const double *ca = d->cell_area + (size_t)step * d->nc;
        ev_tissue_stats_moments(ca, (size_t)d->nc, &r->step_area_mean, &r->step_area_sd, &r->step_area_min,
                                &r->step_area_max);
        if ((st = ev_tissue_stats_histogram(ca, (size_t)d->nc, bins, &r->h_area))) goto fail;
    }
    free(idx);
    *out = r;
    return EV_OK;
nomem:
    st = ev_error_set(EV_ENOMEM, "out of memory analysing a sweep of %d rows", n);
fail:
    free(idx);
    ev_sweep_analysis_result_free(r);
    return st;
}
