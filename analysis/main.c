/* epivae-analyze — statistics of tissues and sweeps (docs/analysis.md).
 *
 * Every input file becomes one result section (scalars + tables, see
 * ev_atable); several files add a cross-file table and the mean-field checks.
 * Output: "key: value" summary on stdout (stderr when -o -), --json, -o HDF5
 * (schema epivae-analysis, docs/FORMAT-analysis.md), --tsv DIR. */
#include "epivae.h"

#include <errno.h>
#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define PROG "epivae-analyze"
#define ANALYSIS_SCHEMA "epivae-analysis"
#define ANALYSIS_SCHEMA_VERSION 1
#define MAX_FILES 4096

typedef struct {
    const char *out, *tsv;
    int json, table, quiet;
    int ensemble;       /* --ensemble: aggregate the files as samples */
    const char *label;  /* --label: the ensemble's level */
    double threshold;
    long bins;
    long step;        /* -1: not given */
    double xi_pick;   /* NAN: not given */
    double q_star;    /* NAN: not given */
    double sk_spacing;
} options;

static void usage(FILE *out)
{
    fprintf(out, "Usage: " PROG " [options] FILE...\n"
           "Analyse epivae tissue files (schema epivae-tissue) and sweep files (epivae-sweep).\n"
           "FILE '-' reads one file from standard input.\n\n"
           "Tissue: cell count, d = 1 - f6, P(n), <n>, area/perimeter/shape-index p = P/sqrt(A)\n"
           "  histograms, Lewis's law, Aboav-Weaire m(n), hexatic |psi6|, structure factor S(k).\n"
           "Sweep: per-step compatibility (max_k |p_k-p0| <= threshold), q_min, q*\n"
           "  (bracket, extrapolation, threshold sensitivity), xi-sweep window [xi-, xi+] beside\n"
           "  Eq. 7 from q* and q6, xi* = q*/4, S0* = 3 2^(-1/3) q*^(2/3), boundary S0(xi),\n"
           "  energy per cell beside F(xi) and W_floppy, cell-area and p distributions at a step.\n"
           "Several files: a table (one row a file) and the mean-field checks: |Xi+-| = a T^beta\n"
           "  from xi sweeps at several S0, chi+- from free-box states against gamma, and the\n"
           "  critical isotherm at T = 0 (see docs/analysis.md).\n\n"
           "Options:\n"
           "  -o, --output FILE|-  write every table to an HDF5 file (schema epivae-analysis);\n"
           "                    with '-' the file goes to stdout (refused when it is a terminal)\n"
           "                    and the summary to stderr\n"
           "  --tsv DIR         write every table as tab-separated text into DIR (created)\n"
           "  --json            summary as JSON instead of key: value lines\n"
           "  --table           print only the cross-file table (TSV, one row a file)\n"
           "  --ensemble        the files are p0 sweeps of independent samples of one level and\n"
           "                    size: per-sample d, P(4), q_min, q* and their mean, sd, se (the\n"
           "                    outputs hold only the ensemble; --tsv: ensemble.tsv, ensemble_samples.tsv)\n"
           "  --label L         the ensemble's level (column 'level')\n"
           "  --threshold X     compatibility threshold on max_k |p_k-p0| (default %g)\n"
           "  --bins N          histogram bins (default 50)\n"
           "  --step I          sweep row for the cell-area/p distributions (default: last row)\n"
           "  --xi X            ... or the row whose xi is nearest X\n"
           "  --q-star Q        q* for the theory (Eq. 7 window, xi*, S0*, mean-field T);\n"
           "                    default: each sweep's measured q*, and q6 for the mean-field checks\n"
           "  --sk-spacing H    S(k) grid spacing in units of the cell spacing sqrt(area/nc) (default 0.1)\n"
           "  --quiet           no warnings on stderr\n"
           "  --progress        one line per input file on stderr, and the time taken\n"
           "  -h, --help, --version\n"
           "Long options take --opt=value or --opt value and any unique prefix; -- ends the options.\n",
           EV_SWEEP_ANALYSIS_THRESHOLD);
}

/* ---- helpers ---- */

/* every status is checked: a failed call ends the function through its done: */
#define TRY(call)                     \
    do {                              \
        if ((st = (call))) goto done; \
    } while (0)

static int add_hist(ev_atable_section *s, const char *name, const gsl_histogram *h)
{
    size_t nb = gsl_histogram_bins(h);
    double *buf = malloc(4 * (nb + 1) * sizeof *buf);
    if (!buf) return ev_error_set(EV_ENOMEM, "out of memory");
    double *lo = buf, *hi = buf + nb + 1, *cnt = buf + 2 * (nb + 1), *den = buf + 3 * (nb + 1);
    double total = gsl_histogram_sum(h);
    for (size_t i = 0; i < nb; i++) {
        gsl_histogram_get_range(h, i, &lo[i], &hi[i]);
        cnt[i] = gsl_histogram_get(h, i);
        den[i] = total > 0 ? cnt[i] / (total * (hi[i] - lo[i])) : NAN;
    }
    const char *names[] = {"lower", "upper", "count", "density"};
    const double *cols[] = {lo, hi, cnt, den};
    int st = ev_atable_table(s, name, 4, names, nb, cols);
    free(buf);
    return st;
}

static int add_sidedness(ev_atable_section *s, const char *name, const ev_tissue_stats *ts)
{
    int m = ts->n_hi - ts->n_lo + 1;
    double *buf = malloc(6 * (size_t)m * sizeof *buf);
    if (!buf) return ev_error_set(EV_ENOMEM, "out of memory");
    double *c[6];
    for (int j = 0; j < 6; j++) c[j] = buf + (size_t)j * m;
    for (int i = 0; i < m; i++) {
        int n = ts->n_lo + i;
        c[0][i] = n;
        c[1][i] = (double)ts->count[n];
        c[2][i] = ts->P[n];
        c[3][i] = ts->lewis_area[n];
        c[4][i] = ts->lewis_sd[n];
        c[5][i] = ts->aboav_m[n];
    }
    const char *names[] = {"n", "count", "P", "lewis_area", "lewis_area_sd", "aboav_m"};
    int st = ev_atable_table(s, name, 6, names, (size_t)m, (const double *const *)c);
    free(buf);
    return st;
}

/* Tissue statistics and S(k) into s. full = 1 for a tissue file (everything),
 * 0 for the /input of a sweep (scalars and sidedness only). */
static int add_tissue(ev_atable_section *s, const ev_tissue *t, const options *o, int full)
{
    ev_tissue_stats *ts = NULL;
    ev_structure *sk = NULL;
    int st = ev_tissue_stats_compute(t, (size_t)o->bins, &ts);
    if (st) return st;
    char buf[1024];
    TRY(ev_atable_int(s, "nc", t->nc));
    TRY(ev_atable_num(s, "d", ts->d));
    TRY(ev_atable_num(s, "mean_n", ts->mean_n));
    TRY(ev_atable_num(s, "mu2", ts->mu2));
    TRY(ev_atable_nmap(s, "P_n", ts->n_lo, ts->n_hi, ts->P));
    TRY(ev_atable_num(s, "psi6_local", ts->psi6_local));
    TRY(ev_atable_num(s, "psi6_global", ts->psi6_global));
    if (full) {
        TRY(ev_atable_int(s, "nv", t->nv));
        TRY(ev_atable_num(s, "box_x", t->box[0]));
        TRY(ev_atable_num(s, "box_y", t->box[1]));
        TRY(ev_atable_int(s, "n_min", ts->n_lo));
        TRY(ev_atable_int(s, "n_max", ts->n_hi));
        double wsum = 0;
        for (int n = ts->n_lo; n <= ts->n_hi; n++)
            if (ts->count[n]) wsum += ts->P[n] * n * ts->aboav_m[n];
        TRY(ev_atable_num(s, "aboav_weaire_sum", wsum)); /* = <n^2> (Weaire) */
        TRY(ev_atable_num(s, "mean_n2", ts->mu2 + ts->mean_n * ts->mean_n));
        ev_tissue_stats_nlist(buf, sizeof buf, ts->n_lo, ts->n_hi, ts->lewis_area);
        TRY(ev_atable_str(s, "lewis_area_n", buf));
        ev_tissue_stats_nlist(buf, sizeof buf, ts->n_lo, ts->n_hi, ts->aboav_m);
        TRY(ev_atable_str(s, "aboav_m_n", buf));
        TRY(ev_atable_num(s, "area_mean", ts->area_mean));
        TRY(ev_atable_num(s, "area_sd", ts->area_sd));
        TRY(ev_atable_num(s, "perimeter_mean", ts->perim_mean));
        TRY(ev_atable_num(s, "perimeter_sd", ts->perim_sd));
        TRY(ev_atable_num(s, "shape_mean", ts->shape_mean));
        TRY(ev_atable_num(s, "shape_sd", ts->shape_sd));
        TRY(ev_atable_num(s, "shape_min", ts->shape_min));
        TRY(ev_atable_num(s, "shape_max", ts->shape_max));
        TRY(ev_atable_num(s, "q6", ev_theory_q6()));
        double a_c = sqrt(t->box[0] * t->box[1] / t->nc);
        sk = ev_structure_alloc(t->box, 0, 0, o->sk_spacing * a_c);
        if (!sk) {
            st = EV_ENOMEM;
            goto done;
        }
        if ((st = ev_structure_compute(sk, t->nc, ts->centroid))) goto done;
        TRY(ev_atable_num(s, "sk_peak_k", sk->peak_k));
        TRY(ev_atable_num(s, "sk_peak_S", sk->peak_S));
        TRY(ev_atable_num(s, "sk_kmax", sk->kmax));
        TRY(ev_atable_num(s, "sk_dk", sk->dk));
        TRY(ev_atable_strf(s, "sk_grid", "%dx%d", sk->mx, sk->my));
        if ((st = add_sidedness(s, "sidedness", ts))) goto done;
        if ((st = add_hist(s, "hist_area", ts->h_area))) goto done;
        if ((st = add_hist(s, "hist_perimeter", ts->h_perim))) goto done;
        if ((st = add_hist(s, "hist_shape", ts->h_shape))) goto done;
        /* S(k), non-empty bins */
        size_t m = 0;
        double *kb = malloc(3 * ((size_t)sk->nbins + 1) * sizeof *kb);
        if (!kb) {
            st = ev_error_set(EV_ENOMEM, "out of memory");
            goto done;
        }
        double *Sb = kb + sk->nbins + 1, *cb = kb + 2 * (sk->nbins + 1);
        for (int b = 0; b < sk->nbins; b++)
            if (sk->count[b]) {
                kb[m] = sk->k[b];
                Sb[m] = sk->S[b];
                cb[m++] = (double)sk->count[b];
            }
        const char *skn[] = {"k", "S", "count"};
        const double *skc[] = {kb, Sb, cb};
        st = ev_atable_table(s, "structure_factor", 3, skn, m, skc);
        free(kb);
        if (st) goto done;
        /* per cell */
        size_t nc = (size_t)t->nc;
        double *cb2 = malloc(3 * nc * sizeof *cb2);
        if (!cb2) {
            st = ev_error_set(EV_ENOMEM, "out of memory");
            goto done;
        }
        double *nn = cb2, *cx = cb2 + nc, *cy = cb2 + 2 * nc;
        for (size_t c = 0; c < nc; c++) {
            nn[c] = t->cell_n[c];
            cx[c] = ts->centroid[2 * c];
            cy[c] = ts->centroid[2 * c + 1];
        }
        const char *cn[] = {"n", "area", "perimeter", "shape", "psi6", "cx", "cy"};
        const double *cc[] = {nn, ts->area, ts->perimeter, ts->shape, ts->psi6, cx, cy};
        st = ev_atable_table(s, "cells", 7, cn, nc, cc);
        free(cb2);
    } else {
        st = add_sidedness(s, "input_sidedness", ts);
    }
done:
    ev_structure_free(sk);
    ev_tissue_stats_free(ts);
    return st;
}

static void warn(const options *o, const char *file, const char *msg)
{
    if (!o->quiet) fprintf(stderr, PROG ": warning: %s: %s\n", file, msg);
}

/* where each analysed sweep goes besides its own section */
typedef struct {
    ev_meanfield *mf;
    ev_ensemble *ens; /* NULL without --ensemble */
} sinks;

static int add_sweep(ev_atable_section *s, const ev_sweep_analysis_data *d, const options *o, const char *name,
                     const sinks *to)
{
    ev_sweep_analysis_result *r = NULL;
    int st = ev_sweep_analysis_check(d, o->threshold);
    if (st) return st;
    st = ev_sweep_analysis_run(d, o->threshold, isnan(o->q_star) ? NAN : o->q_star, (int)o->step, o->xi_pick,
                                   (size_t)o->bins, &r);
    if (st) return st;
    TRY(ev_meanfield_add(to->mf, d, r));
    if (to->ens) TRY(ev_ensemble_add(to->ens, name, d, r));
    TRY(ev_atable_str(s, "model", d->model));
    TRY(ev_atable_str(s, "control", d->control_name));
    TRY(ev_atable_int(s, "n_rows", d->n));
    TRY(ev_atable_int(s, "nc", d->nc));
    TRY(ev_atable_num(s, "S0", d->S0));
    TRY(ev_atable_num(s, "gamma", d->gamma));
    TRY(ev_atable_num(s, "kV", d->kV));
    TRY(ev_atable_int(s, "free_box", d->free_box));
    if (d->input && (st = add_tissue(s, d->input, o, 0))) goto done;
    TRY(ev_atable_num(s, "threshold", r->threshold));
    TRY(ev_atable_int(s, "n_unconverged", r->n_unconverged));
    TRY(ev_atable_int(s, "n_compatible", r->n_compatible));
    TRY(ev_atable_int(s, "n_all_match", r->n_all_match));
    TRY(ev_atable_int(s, "n_refined", r->n_refined));
    TRY(ev_atable_int(s, "n_collapsed", r->n_collapsed));
    TRY(ev_atable_int(s, "n_critical", r->n_critical));
    TRY(ev_atable_int(s, "n_capped", r->n_capped));
    TRY(ev_atable_int(s, "n_decided_incompatible", r->n_decided));
    TRY(ev_atable_num(s, "q_min", r->q_min));
    TRY(ev_atable_num(s, "q_min_control", r->q_min_control));
    TRY(ev_atable_num(s, "q_min_p0", r->q_min_p0));
    TRY(ev_atable_int(s, "q_min_row", r->q_min_row));
    TRY(ev_atable_num(s, "q_star", r->q_star));
    TRY(ev_atable_num(s, "q_star_lower", r->q_star_lower));
    TRY(ev_atable_num(s, "q_star_err", r->q_star_err));
    TRY(ev_atable_num(s, "q_star_extrap", r->q_star_extrap));
    TRY(ev_atable_num(s, "q_star_bound", r->q_star_bound));
    TRY(ev_atable_int(s, "q_star_row", r->q_star_row));
    TRY(ev_atable_int(s, "q_star_isolated", r->n_isolated));
    TRY(ev_atable_num(s, "q_star_threshold_div10", r->q_star_thr_lo));
    TRY(ev_atable_num(s, "q_star_threshold_mul10", r->q_star_thr_hi));
    TRY(ev_atable_num(s, "q_ref", r->q_ref));
    TRY(ev_atable_num(s, "xi_star", r->xi_star));
    TRY(ev_atable_num(s, "S0_star", r->S0_star));
    TRY(ev_atable_num(s, "S0_star_gamma", r->S0_star_gamma));
    if (strcmp(d->control_name, "xi") == 0) {
        TRY(ev_atable_int(s, "n_windows", r->n_windows));
        TRY(ev_atable_num(s, "xi_minus", r->xi_minus));
        TRY(ev_atable_num(s, "xi_minus_out", r->xi_minus_out));
        TRY(ev_atable_num(s, "xi_minus_est", r->xi_minus_est));
        TRY(ev_atable_num(s, "xi_minus_err", r->xi_minus_err));
        TRY(ev_atable_num(s, "xi_plus", r->xi_plus));
        TRY(ev_atable_num(s, "xi_plus_out", r->xi_plus_out));
        TRY(ev_atable_num(s, "xi_plus_est", r->xi_plus_est));
        TRY(ev_atable_num(s, "xi_plus_err", r->xi_plus_err));
        TRY(ev_atable_num(s, "theory_xi_minus_qref", r->th_xi_minus));
        TRY(ev_atable_num(s, "theory_xi_plus_qref", r->th_xi_plus));
        TRY(ev_atable_num(s, "theory_xi_minus_q6", r->th6_xi_minus));
        TRY(ev_atable_num(s, "theory_xi_plus_q6", r->th6_xi_plus));
    }
    TRY(ev_atable_num(s, "energy_floppy_max_dev", r->floppy_max_dev));
    TRY(ev_atable_num(s, "energy_rigid_max_dev", r->rigid_max_dev));
    TRY(ev_atable_int(s, "step", r->step));
    TRY(ev_atable_num(s, "step_control", d->control[r->step]));
    TRY(ev_atable_num(s, "step_xi", d->xi[r->step]));
    TRY(ev_atable_num(s, "step_area_mean", r->step_area_mean));
    TRY(ev_atable_num(s, "step_area_sd", r->step_area_sd));
    TRY(ev_atable_num(s, "step_area_min", r->step_area_min));
    TRY(ev_atable_num(s, "step_area_max", r->step_area_max));
    TRY(ev_atable_num(s, "step_p_mean", r->step_p_mean));
    TRY(ev_atable_num(s, "step_p_sd", r->step_p_sd));
    TRY(ev_atable_num(s, "step_p_min", r->step_p_min));
    TRY(ev_atable_num(s, "step_p_max", r->step_p_max));
    if (r->n_unconverged) {
        char m[256];
        snprintf(m, sizeof m, "%d step(s) did not converge and were not classified (%d critical, %d capped)",
                 r->n_unconverged, r->n_critical, r->n_capped);
        warn(o, name, m);
    }
    if (isnan(r->q_star)) warn(o, name, "no q*: the highest p0 of the sweep has cells off p0");
    else if (isnan(r->q_star_lower)) warn(o, name, "q* is not bracketed: the lowest p0 already matches");
    if (r->n_isolated) warn(o, name, "matching steps below q* (noise?): see q_star_isolated");

    /* steps table */
    int n = d->n;
    enum { NCOL = 18 };
    double *buf = malloc(NCOL * ((size_t)n + 1) * sizeof *buf);
    if (!buf) {
        st = ev_error_set(EV_ENOMEM, "out of memory");
        goto done;
    }
    double *c[NCOL];
    for (int j = 0; j < NCOL; j++) c[j] = buf + (size_t)j * (n + 1);
    for (int i = 0; i < n; i++) {
        c[0][i] = i;
        c[1][i] = d->control[i];
        c[2][i] = d->xi[i];
        c[3][i] = d->p0[i];
        c[4][i] = d->mean_p[i];
        c[5][i] = r->dev_mean[i];
        c[6][i] = r->dev_max[i];
        c[7][i] = d->converged[i];
        c[8][i] = r->cls[i];
        c[9][i] = r->all_match[i];
        c[10][i] = d->refined ? d->refined[i] : 0;
        c[11][i] = d->energy[i];
        c[12][i] = r->energy_cell[i];
        c[13][i] = r->F[i];
        c[14][i] = r->W_floppy[i];
        c[15][i] = d->max_force ? d->max_force[i] : NAN;
        c[16][i] = d->collapsed_sides ? d->collapsed_sides[i] : 0;
        c[17][i] = d->status[i];
    }
    const char *names[] = {"row", "control", "xi", "p0", "mean_p", "dev_mean", "dev_max", "converged",
                           "compatible", "all_match", "refined", "energy", "energy_cell", "F", "W_floppy",
                           "max_force", "collapsed_sides", "status"};
    st = ev_atable_table(s, "steps", NCOL, names, (size_t)n, (const double *const *)c);
    free(buf);
    if (st) goto done;
    /* boundary S0(xi) from q_ref (Eq. 7) */
    if (isfinite(r->q_ref)) {
        enum { NB = 281 };
        double xb[NB], s0[NB], sg[NB];
        double g = isnan(d->gamma) ? 0.0 : d->gamma;
        for (int i = 0; i < NB; i++) {
            xb[i] = 0.2 + 0.01 * i;
            s0[i] = ev_theory_boundary_S0(xb[i], r->q_ref, 0.0);
            sg[i] = ev_theory_boundary_S0(xb[i], r->q_ref, g);
        }
        const char *bn[] = {"xi", "S0_gamma0", "S0_gamma"};
        const double *bc[] = {xb, s0, sg};
        if ((st = ev_atable_table(s, "boundary", 3, bn, NB, bc))) goto done;
    }
    if ((st = add_hist(s, "step_hist_p", r->h_p))) goto done;
    if (r->h_area && (st = add_hist(s, "step_hist_area", r->h_area))) goto done;
done:
    ev_sweep_analysis_result_free(r);
    return st;
}

/* Analyse one file into a new section; a sweep also goes to the mean-field
 * checks and the ensemble. */
static int analyze_file(const char *path, const options *o, const sinks *to, ev_atable_section **out)
{
    *out = NULL;
    const char *name = strcmp(path, "-") == 0 ? "<stdin>" : path;
    hid_t f;
    int st = ev_h5_open_read(path, &f);
    if (st) return ev_error_prefix(st, "%s", name);
    char schema[256] = "";
    ev_tissue *t = NULL;
    ev_sweep_analysis_data *d = NULL;
    ev_atable_section *s = NULL;
    if (H5Aexists(f, "schema") <= 0) {
        st = ev_error_set(EV_ESCHEMA, "no 'schema' attribute: not an epivae file (expected epivae-tissue or epivae-sweep)");
        goto done;
    }
    if (ev_h5_attr_read_string(f, "schema", schema, sizeof schema)) {
        st = ev_error_set(EV_ESCHEMA, "unreadable 'schema' attribute");
        goto done;
    }
    int is_tissue = strcmp(schema, EV_TISSUE_SCHEMA) == 0, is_sweep = strcmp(schema, EV_SWEEP_SCHEMA) == 0;
    int is_kept = o->ensemble && strcmp(schema, ANALYSIS_SCHEMA) == 0; /* an earlier --ensemble -o */
    if (!is_tissue && !is_sweep && !is_kept) {
        st = ev_error_set(EV_ESCHEMA, "schema is '%s'; " PROG " reads epivae-tissue and epivae-sweep files", schema);
        goto done;
    }
    int version = 0;
    if ((st = ev_h5_check_schema(f, schema, &version))) goto done;
    s = ev_atable_alloc("file");
    if (!s) {
        st = EV_ENOMEM;
        goto done;
    }
    TRY(ev_atable_str(s, "file", name));
    TRY(ev_atable_str(s, "schema", schema));
    TRY(ev_atable_int(s, "schema_version", version));
    if (is_tissue && o->ensemble) {
        st = ev_error_set(EV_EINVAL, "--ensemble takes p0 sweeps (epivae-sweep) or earlier --ensemble outputs; this is a tissue");
        goto done;
    }
    if (is_kept) {
        st = ev_ensemble_read(f, to->ens);
    } else if (is_tissue) {
        if ((st = ev_tissue_read(f, &t))) goto done;
        st = add_tissue(s, t, o, 1);
    } else {
        if ((st = ev_sweep_analysis_read(f, &d))) goto done;
        st = add_sweep(s, d, o, name, to);
    }
done:
    H5Fclose(f);
    ev_tissue_free(t);
    ev_sweep_analysis_data_free(d);
    if (st) {
        ev_atable_free(s);
        return ev_error_prefix(st, "%s", name);
    }
    *out = s;
    return EV_OK;
}

/* ---- cross-file table ---- */

static const char *const table_num_cols[] = {
    "nc", "d", "mean_n", "psi6_global", "n_rows", "S0", "gamma", "free_box", "q_min", "q_min_control",
    "q_star", "q_star_lower", "q_star_err", "q_star_extrap", "q_star_bound", "xi_star", "S0_star", "xi_minus", "xi_minus_est",
    "xi_minus_err", "xi_plus", "xi_plus_est", "xi_plus_err", "theory_xi_minus_qref", "theory_xi_plus_qref",
    "theory_xi_minus_q6", "theory_xi_plus_q6", "n_unconverged", "sk_peak_k", "shape_mean"};
static const char *const table_str_cols[] = {"file", "schema", "model", "control"};

static int build_table(ev_atable_section **secs, int nf, ev_atable_section *tab)
{
    enum { NNUM = sizeof table_num_cols / sizeof *table_num_cols, NSTR = 4 };
    double *buf = malloc((size_t)(NNUM + 1) * (nf + 1) * sizeof *buf);
    const char **sv = malloc((size_t)(nf + 1) * sizeof *sv);
    if (!buf || !sv) {
        free(buf);
        free(sv);
        return ev_error_set(EV_ENOMEM, "out of memory");
    }
    double *cols[NNUM + 1];
    const char *names[NNUM + 1];
    names[0] = "index";
    cols[0] = buf;
    for (int i = 0; i < nf; i++) cols[0][i] = i;
    for (int j = 0; j < NNUM; j++) {
        names[j + 1] = table_num_cols[j];
        cols[j + 1] = buf + (size_t)(j + 1) * (nf + 1);
        for (int i = 0; i < nf; i++)
            if (!ev_atable_get_num(secs[i], table_num_cols[j], &cols[j + 1][i])) cols[j + 1][i] = NAN;
    }
    int st = ev_atable_table(tab, "files", NNUM + 1, names, (size_t)nf, (const double *const *)cols);
    for (int j = 0; j < NSTR && !st; j++) {
        for (int i = 0; i < nf; i++) {
            sv[i] = ev_atable_get_str(secs[i], table_str_cols[j]);
            if (!sv[i]) sv[i] = "";
        }
        st = ev_atable_table_strcol(tab, "files", table_str_cols[j], sv);
    }
    free(buf);
    free(sv);
    return st;
}

/* The table as TSV on f: string columns first, then numbers. */
static void print_table_tsv(FILE *f, ev_atable_section **secs, int nf)
{
    enum { NNUM = sizeof table_num_cols / sizeof *table_num_cols };
    for (int j = 0; j < 4; j++) fprintf(f, "%s\t", table_str_cols[j]);
    for (int j = 0; j < NNUM; j++) fprintf(f, "%s%s", table_num_cols[j], j + 1 < NNUM ? "\t" : "\n");
    for (int i = 0; i < nf; i++) {
        for (int j = 0; j < 4; j++) {
            const char *v = ev_atable_get_str(secs[i], table_str_cols[j]);
            fprintf(f, "%s\t", v ? v : "");
        }
        for (int j = 0; j < NNUM; j++) {
            double v;
            if (!ev_atable_get_num(secs[i], table_num_cols[j], &v)) v = NAN;
            if (isnan(v)) fputs("nan", f);
            else fprintf(f, "%.10g", v);
            fputs(j + 1 < NNUM ? "\t" : "\n", f);
        }
    }
}

/* ---- output ---- */

static int make_dir(const char *dir)
{
    if (mkdir(dir, 0777) != 0 && errno != EEXIST)
        return ev_error_set(EV_EIO, "cannot create folder %s: %s", dir, strerror(errno));
    struct stat sb;
    if (stat(dir, &sb) != 0 || !S_ISDIR(sb.st_mode)) return ev_error_set(EV_EIO, "%s is not a folder", dir);
    return EV_OK;
}

/* -o: the files, table and mean field, or (--ensemble) only the ensemble ens */
static int write_h5(const options *o, ev_atable_section **secs, int nf, ev_atable_section *tab,
                    ev_atable_section *mf, const ev_atable_section *ens, const ev_cmd *command,
                    const ev_cli *cli)
{
    char producer[256];
    ev_cli_producer(PROG, producer, sizeof producer);
    ev_h5out *out;
    int st = ev_h5out_open(o->out, &out);
    if (st) return st;
    hid_t f = out->file;
    st = ev_h5_write_provenance(f, ANALYSIS_SCHEMA, ANALYSIS_SCHEMA_VERSION, producer, command->argc, command->argv);
    if (!st) st = ev_h5_write_command(f, "command_line", cli->argc, cli->argv);
    if (!st) st = ev_h5_attr_write_double(f, "threshold", o->threshold);
    if (!st) st = ev_h5_attr_write_int(f, "bins", o->bins);
    if (!st) st = ev_h5_attr_write_int(f, "step", o->step);
    if (!st) st = ev_h5_attr_write_double(f, "xi", o->xi_pick);
    if (!st) st = ev_h5_attr_write_double(f, "q_star", o->q_star);
    if (!st) st = ev_h5_attr_write_double(f, "sk_spacing", o->sk_spacing);
    if (!st) st = ev_h5_attr_write_int(f, "n_files", nf);
    if (!st && ens) {
        st = ev_atable_write_h5(f, "ensemble", ens);
    } else if (!st) {
        hid_t gcpl = H5Pcreate(H5P_GROUP_CREATE);
        H5Pset_obj_track_times(gcpl, 0);
        hid_t g = H5Gcreate2(f, "files", H5P_DEFAULT, gcpl, H5P_DEFAULT);
        H5Pclose(gcpl);
        if (g < 0) st = ev_error_set(EV_EIO, "cannot create group /files");
        for (int i = 0; i < nf && !st; i++) {
            char name[32];
            snprintf(name, sizeof name, "%03d", i);
            st = ev_atable_write_h5(g, name, secs[i]);
        }
        if (g >= 0) H5Gclose(g);
    }
    if (!st && !ens) st = ev_atable_write_h5(f, "table", tab);
    if (!st && !ens && mf) st = ev_atable_write_h5(f, "mean_field", mf);
    if (st) {
        ev_h5out_abort(out);
        return st;
    }
    return ev_h5out_commit(out);
}

/* --tsv DIR: ensemble.tsv (one row) and ensemble_samples.tsv */
static int write_ensemble_tsv(const char *dir, const ev_atable_section *ens)
{
    char path[4096];
    int st = make_dir(dir);
    if (st) return st;
    snprintf(path, sizeof path, "%s/ensemble.tsv", dir);
    if ((st = ev_atable_write_tsv_row(path, ens))) return st;
    snprintf(path, sizeof path, "%s/ensemble_samples.tsv", dir);
    return ev_atable_write_tsv_table(path, ens, "samples");
}

static int write_tsv(const char *dir, ev_atable_section **secs, int nf, const ev_atable_section *mf)
{
    int st = make_dir(dir);
    for (int i = 0; i < nf && !st; i++) {
        char prefix[32];
        snprintf(prefix, sizeof prefix, "file%03d_", i);
        st = ev_atable_write_tsv(dir, prefix, secs[i]);
    }
    if (st) return st;
    char path[4096];
    snprintf(path, sizeof path, "%s/table.tsv", dir);
    FILE *f = fopen(path, "w");
    if (!f) return ev_error_set(EV_EIO, "cannot write %s: %s", path, strerror(errno));
    print_table_tsv(f, secs, nf);
    if ((ferror(f) | fclose(f)) != 0) return ev_error_set(EV_EIO, "cannot write %s", path);
    return mf ? ev_atable_write_tsv(dir, "mean_field_", mf) : EV_OK;
}

/* The summary on txt: the table (--table), JSON (--json) or key: value text;
 * with --ensemble (ens) only the ensemble. */
static int write_summary(FILE *txt, const options *o, ev_atable_section **secs, int nf, const ev_atable_section *mf,
                         const ev_atable_section *ens)
{
    int st = EV_OK;
    if (ens && o->json) {
        fputs("{\n  \"ensemble\": ", txt);
        st = ev_atable_write_json(txt, ens, "  ");
        fputs("\n}\n", txt);
    } else if (ens) {
        st = ev_atable_write_text(txt, ens);
    } else if (o->table) {
        print_table_tsv(txt, secs, nf);
    } else if (o->json) {
        fputs("{\n  \"files\": [\n    ", txt);
        for (int i = 0; i < nf && !st; i++) {
            if (i) fputs(",\n    ", txt);
            st = ev_atable_write_json(txt, secs[i], "    ");
        }
        fputs("\n  ]", txt);
        if (mf && !st) {
            fputs(",\n  \"mean_field\": ", txt);
            st = ev_atable_write_json(txt, mf, "  ");
        }
        fputs("\n}\n", txt);
    } else {
        for (int i = 0; i < nf && !st; i++) {
            if (i) fputc('\n', txt);
            st = ev_atable_write_text(txt, secs[i]);
        }
        if (mf && !st) {
            fputs("\n[mean_field]\n", txt);
            st = ev_atable_write_text(txt, mf);
        }
    }
    if ((fflush(txt) != 0 || ferror(txt)) && !st) st = ev_error_set(EV_EIO, "cannot write the summary");
    return st;
}

enum { O_TSV = 256, O_JSON, O_TABLE, O_THRESHOLD, O_BINS, O_STEP, O_XI, O_QSTAR, O_SKSP, O_ENSEMBLE, O_LABEL };

static const ev_cli_opt opts[] = {
    {"tsv", 1, O_TSV},   {"json", 0, O_JSON}, {"table", 0, O_TABLE}, {"threshold", 1, O_THRESHOLD},
    {"bins", 1, O_BINS}, {"step", 1, O_STEP}, {"xi", 1, O_XI},       {"q-star", 1, O_QSTAR},
    {"sk-spacing", 1, O_SKSP}, {"ensemble", 0, O_ENSEMBLE}, {"label", 1, O_LABEL}, {NULL, 0, 0}};

/* One option into the options (ev_cli_handler). */
static void on_option(void *ctx, int id, const char *a, const char *v)
{
    options *o = ctx;
    switch (id) {
    case O_TSV: o->tsv = v; break;
    case O_JSON: o->json = 1; break;
    case O_TABLE: o->table = 1; break;
    case O_ENSEMBLE: o->ensemble = 1; break;
    case O_LABEL: o->label = v; break;
    case O_THRESHOLD: o->threshold = ev_opt_positive(PROG, a, v); break;
    case O_BINS: o->bins = ev_opt_long(PROG, a, v, 1, 1000000); break;
    case O_STEP: o->step = ev_opt_long(PROG, a, v, 0, 1L << 30); break;
    case O_XI: o->xi_pick = ev_opt_positive(PROG, a, v); break;
    case O_QSTAR: o->q_star = ev_opt_positive(PROG, a, v); break;
    case O_SKSP:
        o->sk_spacing = ev_opt_positive(PROG, a, v);
        if (o->sk_spacing > 0.5) ev_usage_error(PROG, "--sk-spacing must be at most 0.5, got '%s'", v);
        break;
    }
}

/* The effective command of the HDF5 output: the options that decide it,
 * defaults included, and the files. */
static void effective_command(const options *o, const char *const *files, int nf, ev_cmd *e)
{
    ev_cmd_word(e, PROG);
    if (o->ensemble) ev_cmd_word(e, "--ensemble");
    if (*o->label) ev_cmd_str(e, "--label", o->label);
    ev_cmd_double(e, "--threshold", o->threshold);
    ev_cmd_long(e, "--bins", o->bins);
    if (o->step >= 0) ev_cmd_long(e, "--step", o->step);
    if (!isnan(o->xi_pick)) ev_cmd_double(e, "--xi", o->xi_pick);
    if (!isnan(o->q_star)) ev_cmd_double(e, "--q-star", o->q_star);
    ev_cmd_double(e, "--sk-spacing", o->sk_spacing);
    if (o->out) ev_cmd_str(e, "-o", o->out);
    ev_cmd_word(e, "--");
    for (int i = 0; i < nf; i++) ev_cmd_word(e, files[i]);
}

int main(int argc, char **argv)
{
    gsl_set_error_handler_off();
    ev_h5_init();
    options o = {NULL, NULL, 0, 0, 0, 0, "", EV_SWEEP_ANALYSIS_THRESHOLD, 50, -1, NAN, NAN, 0.1};
    /* static: reachable (not a leak) when an option error exits early */
    static ev_cli cli = {.prog = PROG, .usage = usage};
    int first = ev_cli_parse(&cli, argc, argv, opts, on_option, &o);
    o.out = cli.output;
    o.quiet = cli.quiet;
    ev_cli_check_output(&cli);
    const char **files = (const char **)argv + first;
    int nf = argc - first, nstdin = 0;
    for (int i = 0; i < nf; i++)
        if (strcmp(files[i], "-") == 0 && nstdin++) ev_usage_error(PROG, "standard input ('-') can be read only once");
    if (nf == 0) ev_usage_error(PROG, "no input file");
    if (nf > MAX_FILES) ev_usage_error(PROG, "at most %d files", MAX_FILES);
    if (o.step >= 0 && !isnan(o.xi_pick)) ev_usage_error(PROG, "--step and --xi exclude each other");
    if (o.ensemble && o.table) ev_usage_error(PROG, "--ensemble and --table exclude each other");
    if (*o.label && !o.ensemble) ev_usage_error(PROG, "--label needs --ensemble");
    ev_cmd eff;
    ev_cmd_init(&eff);
    effective_command(&o, files, nf, &eff);
    const int show = cli.progress && !cli.quiet; /* --progress: one line per file on stderr */

    ev_atable_section **secs = calloc((size_t)nf, sizeof *secs);
    ev_atable_section *tab = ev_atable_alloc("table"), *mf = ev_atable_alloc("mean_field");
    sinks to = {ev_meanfield_alloc(isnan(o.q_star) ? ev_theory_q6() : o.q_star),
                o.ensemble ? ev_ensemble_alloc() : NULL};
    ev_atable_section *ens = o.ensemble ? ev_atable_alloc("ensemble") : NULL;
    int st = (!secs || !tab || !mf || !to.mf || (o.ensemble && (!to.ens || !ens)))
                 ? ev_error_set(EV_ENOMEM, "out of memory")
                 : ev_cmd_check(&eff);
    double t0 = ev_wall_time();
    for (int i = 0; i < nf && !st; i++) {
        if (show) fprintf(stderr, "%s: file %d/%d: %s\n", PROG, i + 1, nf, files[i]);
        st = analyze_file(files[i], &o, &to, &secs[i]);
    }
    if (show && !st) fprintf(stderr, "%s: %d file%s analysed, %.2f s\n", PROG, nf, nf == 1 ? "" : "s", ev_wall_time() - t0);
    int have_mf = 0;
    if (!st && ens) st = ev_ensemble_write(to.ens, o.label, ens);
    if (!st && !ens) st = build_table(secs, nf, tab);
    if (!st && !ens) st = ev_meanfield_write(to.mf, mf, &have_mf);
    if (st) {
        ev_report_error(PROG);
        goto fail;
    }

    FILE *txt = (o.out && strcmp(o.out, "-") == 0) ? stderr : stdout;
    if ((o.out && (st = write_h5(&o, secs, nf, tab, have_mf ? mf : NULL, ens, &eff, &cli))) ||
        (o.tsv && (st = ens ? write_ensemble_tsv(o.tsv, ens) : write_tsv(o.tsv, secs, nf, have_mf ? mf : NULL))) ||
        (st = write_summary(txt, &o, secs, nf, have_mf ? mf : NULL, ens)))
        ev_report_error(PROG);
fail:
    for (int i = 0; secs && i < nf; i++) ev_atable_free(secs[i]);
    free(secs);
    ev_meanfield_free(to.mf);
    ev_ensemble_free(to.ens);
    ev_atable_free(ens);
    ev_cmd_free(&eff);
    ev_cli_free(&cli);
    ev_atable_free(tab);
    ev_atable_free(mf);
    return st ? EV_EXIT_INPUT : EV_EXIT_OK;
}
