/* Synthetic inputs for the analysis tests, written with the ev_h5 helpers.
 *
 * A synthetic sweep gives every cell k a smallest attainable shape index
 * qk[k]: cell_p = max(p0, qk) (so all cells match p0 exactly from
 * p0 = max_k qk on: q* = max qk; below min qk, <p> = mean qk = q_min),
 * cell_area = 1, and the projected-model energy W = sum_k ((p_k-p0)^2+w0)/A
 * (w0 = 0, A = 1 without S0). For qk = q6 everywhere this is the regular
 * hexagonal lattice exactly: W/nc = F(xi) on the rigid branch, W_floppy on
 * the compatible one. */
#ifndef ANALYSIS_FIXTURES_H
#define ANALYSIS_FIXTURES_H

#include "epivae.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_min.h>
#include <stdlib.h>
#include <string.h>

enum { FX_NO_CELL_P = 1, FX_NO_CELL_AREA = 2, FX_NO_INPUT = 4 };

typedef struct {
    int n, nc;
    const double *control, *xi, *p0; /* [n]; p0 NULL: from xi, S0, gamma (Eq. 5) */
    const int *converged;            /* [n] or NULL (all 1) */
    const int *refined;              /* [n] or NULL */
    const double *qk;                /* [nc] */
    const char *control_name, *model;
    double S0, gamma;                /* NAN: not written */
    int free_box;                    /* -1: not written */
    int omit;                        /* FX_* */
    const ev_tissue *input;          /* or NULL */
} fx_sweep;

static inline int fx_write_sweep(const char *path, const fx_sweep *s)
{
    ev_h5out *o;
    char *argv[] = {"fixture"};
    int st = ev_h5out_open(path, &o);
    if (st) return st;
    hid_t f = o->file;
    size_t n = (size_t)s->n, nc = (size_t)s->nc;
    double *p0 = malloc(n * sizeof *p0), *mp = malloc(n * sizeof *mp), *en = malloc(n * sizeof *en);
    double *cp = malloc(n * nc * sizeof *cp), *ca = malloc(n * nc * sizeof *ca);
    int32_t *cv = malloc(n * sizeof *cv), *rf = malloc(n * sizeof *rf);
    for (size_t i = 0; i < n; i++) {
        double A = 1, w0 = 0;
        if (s->p0) p0[i] = s->p0[i];
        else p0[i] = ev_theory_p0(s->xi[i], s->S0, isnan(s->gamma) ? 0 : s->gamma);
        if (!isnan(s->S0)) {
            A = ev_theory_area(s->xi[i]);
            w0 = ev_theory_w0(s->xi[i], s->S0, isnan(s->gamma) ? 0 : s->gamma);
        }
        double sum = 0, w = 0;
        for (size_t k = 0; k < nc; k++) {
            double p = s->qk[k] > p0[i] ? s->qk[k] : p0[i];
            cp[i * nc + k] = p;
            ca[i * nc + k] = 1.0;
            sum += p;
            w += ((p - p0[i]) * (p - p0[i]) + w0) / A;
        }
        mp[i] = sum / (double)nc;
        en[i] = w;
        cv[i] = s->converged ? s->converged[i] : 1;
        rf[i] = s->refined ? s->refined[i] : 0;
    }
    hsize_t d1[1] = {n}, d2[2] = {n, nc};
    st = ev_h5_write_provenance(f, EV_SWEEP_SCHEMA, 1, "fixture", 1, argv);
    if (!st) st = ev_h5_write_double(f, "sweep/control", 1, d1, s->control);
    if (!st) st = ev_h5_write_double(f, "sweep/xi", 1, d1, s->xi);
    if (!st) st = ev_h5_write_double(f, "sweep/p0", 1, d1, p0);
    if (!st) st = ev_h5_write_double(f, "sweep/energy", 1, d1, en);
    if (!st) st = ev_h5_write_double(f, "sweep/mean_p", 1, d1, mp);
    if (!st) st = ev_h5_write_int32(f, "sweep/converged", 1, d1, cv);
    if (!st && s->refined) st = ev_h5_write_int32(f, "sweep/refined", 1, d1, rf);
    if (!st && !(s->omit & FX_NO_CELL_P)) st = ev_h5_write_double(f, "sweep/cell_p", 2, d2, cp);
    if (!st && !(s->omit & FX_NO_CELL_AREA)) st = ev_h5_write_double(f, "sweep/cell_area", 2, d2, ca);
    if (!st) st = ev_h5_attr_write_string(f, "control", s->control_name);
    if (!st && s->model) st = ev_h5_attr_write_string(f, "model", s->model);
    if (!st && !isnan(s->S0)) st = ev_h5_attr_write_double(f, "S0", s->S0);
    if (!st && !isnan(s->gamma)) st = ev_h5_attr_write_double(f, "gamma", s->gamma);
    if (!st && s->free_box >= 0) st = ev_h5_attr_write_int(f, "free_box", s->free_box);
    if (!st && s->input && !(s->omit & FX_NO_INPUT)) {
        hid_t gcpl = H5Pcreate(H5P_GROUP_CREATE);
        H5Pset_obj_track_times(gcpl, 0);
        hid_t g = H5Gcreate2(f, "input", H5P_DEFAULT, gcpl, H5P_DEFAULT);
        H5Pclose(gcpl);
        st = g < 0 ? EV_EIO : ev_tissue_write(g, s->input);
        if (g >= 0) H5Gclose(g);
    }
    free(p0);
    free(mp);
    free(en);
    free(cp);
    free(ca);
    free(cv);
    free(rf);
    if (st) {
        ev_h5out_abort(o);
        return st;
    }
    return ev_h5out_commit(o);
}

/* Energy per cell of the regular hexagonal tissue at aspect ratio xi with
 * free perimeters: compatible (p = p0) where p0 >= q6, rigid (p = q6)
 * elsewhere: W = ((max(q6, p0) - p0)^2 + w0) / A. */
static inline double fx_hex_energy(double xi, void *par)
{
    const double *sg = par;
    double p0 = ev_theory_p0(xi, sg[0], sg[1]), q = ev_theory_q6(), A = ev_theory_area(xi);
    double d = q > p0 ? q - p0 : 0.0;
    return (d * d + ev_theory_w0(xi, sg[0], sg[1])) / A;
}

/* Free-box equilibrium aspect ratio of the regular hexagonal tissue at
 * (S0, gamma): global minimum of fx_hex_energy on [lo, hi] (grid scan, then
 * Brent to 1e-12). */
static inline double fx_hex_equilibrium(double S0, double gamma, double lo, double hi)
{
    double sg[2] = {S0, gamma};
    const int ng = 4000;
    int best = 0;
    double eb = INFINITY;
    for (int i = 0; i <= ng; i++) {
        double e = fx_hex_energy(lo + (hi - lo) * i / ng, sg);
        if (e < eb) {
            eb = e;
            best = i;
        }
    }
    double h = (hi - lo) / ng, x = lo + h * best;
    if (best == 0 || best == ng) return x;
    gsl_function F = {fx_hex_energy, sg};
    gsl_min_fminimizer *m = gsl_min_fminimizer_alloc(gsl_min_fminimizer_brent);
    if (gsl_min_fminimizer_set(m, &F, x, x - h, x + h)) {
        gsl_min_fminimizer_free(m);
        return x;
    }
    for (int it = 0; it < 200; it++) {
        gsl_min_fminimizer_iterate(m);
        double a = gsl_min_fminimizer_x_lower(m), b = gsl_min_fminimizer_x_upper(m);
        if (gsl_min_test_interval(a, b, 1e-13, 0.0) == GSL_SUCCESS) break;
    }
    x = gsl_min_fminimizer_x_minimum(m);
    gsl_min_fminimizer_free(m);
    return x;
}

#endif
