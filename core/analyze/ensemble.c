/* ev_ensemble — see ev_ensemble.h. */
#include "ev_ensemble.h"

#include "ev_error.h"
#include "ev_theory.h"
#include "ev_tissue_stats.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

struct ev_ensemble {
    ev_ensemble_sample *s; /* file strings owned */
    size_t n, cap;
};

ev_ensemble *ev_ensemble_alloc(void)
{
    ev_ensemble *e = calloc(1, sizeof *e);
    if (!e) ev_error_set(EV_ENOMEM, "out of memory");
    return e;
}

void ev_ensemble_free(ev_ensemble *e)
{
    if (!e) return;
    for (size_t i = 0; i < e->n; i++) {
        free((char *)e->s[i].file);
        free((char *)e->s[i].P_n);
    }
    free(e->s);
    free(e);
}

size_t ev_ensemble_n_samples(const ev_ensemble *e) { return e->n; }

int ev_ensemble_add_sample(ev_ensemble *e, const ev_ensemble_sample *s)
{
    if (e->n && s->nc != e->s[0].nc)
        return ev_error_set(EV_EINVAL, "%d cells, but the ensemble's first sample (%s) has %d: one size per ensemble",
                            s->nc, e->s[0].file, e->s[0].nc);
    if (e->n == e->cap) {
        size_t cap = e->cap ? 2 * e->cap : 16;
        ev_ensemble_sample *ns = realloc(e->s, cap * sizeof *ns);
        if (!ns) return ev_error_set(EV_ENOMEM, "out of memory");
        e->s = ns;
        e->cap = cap;
    }
    char *f = strdup(s->file ? s->file : ""), *pn = strdup(s->P_n ? s->P_n : "");
    if (!f || !pn) {
        free(f);
        free(pn);
        return ev_error_set(EV_ENOMEM, "out of memory");
    }
    e->s[e->n] = *s;
    e->s[e->n].file = f;
    e->s[e->n++].P_n = pn;
    return EV_OK;
}

int ev_ensemble_add(ev_ensemble *e, const char *file, const ev_sweep_analysis_data *d,
                    const ev_sweep_analysis_result *r)
{
    if (strcmp(d->control_name, "p0") != 0)
        return ev_error_set(EV_EINVAL, "the ensemble takes p0 sweeps; this sweep's control is '%s'", d->control_name);
    if (!d->input) return ev_error_set(EV_EINVAL, "the ensemble needs the sweep's input tissue (/input)");
    ev_tissue_stats *ts = NULL;
    int st = ev_tissue_stats_compute(d->input, 1, &ts);
    if (st) return st;
    char pn[1024];
    ev_tissue_stats_nlist(pn, sizeof pn, ts->n_lo, ts->n_hi, ts->P);
    int ok = isfinite(r->q_star);
    ev_ensemble_sample s = {.file = file,
                            .nc = d->input->nc,
                            .d = ts->d,
                            .p4 = ts->P[4],
                            .n_quads = (int)ts->count[4],
                            .q_min = r->q_min,
                            .q_star = r->q_star,
                            .xi_star = ok ? ev_theory_xi_star(r->q_star) : NAN,
                            .S0_star = ok ? ev_theory_S0_star(r->q_star, 0.0) : NAN,
                            .n_critical = r->n_critical,
                            .n_capped = r->n_capped,
                            .P_n = pn};
    ev_tissue_stats_free(ts);
    return ev_ensemble_add_sample(e, &s);
}

/* mean, sd (n - 1) and se of the finite v[i]; *n their count */
static void moments(size_t m, const double *v, double *mean, double *sd, double *se, int64_t *n)
{
    double sum = 0, ss = 0;
    size_t k = 0;
    for (size_t i = 0; i < m; i++)
        if (isfinite(v[i])) {
            sum += v[i];
            k++;
        }
    *n = (int64_t)k;
    *mean = k ? sum / (double)k : NAN;
    for (size_t i = 0; i < m; i++)
        if (isfinite(v[i])) ss += (v[i] - *mean) * (v[i] - *mean);
    *sd = k >= 2 ? sqrt(ss / (double)(k - 1)) : NAN;
    *se = k >= 2 ? *sd / sqrt((double)k) : NAN;
}

enum { NCOL = 13 }; /* columns of the samples table */

int ev_ensemble_write(const ev_ensemble *e, const char *label, ev_atable_section *s)
{
    size_t m = e->n;
    if (!m) return ev_error_set(EV_EINVAL, "an ensemble needs at least one sample");
    double *buf = malloc((NCOL + 1) * m * sizeof *buf);
    const char **files = malloc(3 * m * sizeof *files), **levels = files + m, **pns = files + 2 * m;
    int st = EV_OK;
    if (!buf || !files) {
        st = ev_error_set(EV_ENOMEM, "out of memory");
        goto done;
    }
    double *c[NCOL], *qf = buf + NCOL * m; /* qf: q* of quadrilateral-free samples, else NAN */
    for (int j = 0; j < NCOL; j++) c[j] = buf + (size_t)j * m;
    int64_t n_crit = 0, n_cap = 0, n_quads = 0;
    for (size_t i = 0; i < m; i++) {
        const ev_ensemble_sample *x = &e->s[i];
        files[i] = x->file;
        levels[i] = label ? label : "";
        pns[i] = x->P_n;
        c[0][i] = c[10][i] = c[12][i] = NAN; /* file, level, P_n: strings below */
        c[1][i] = x->d;
        c[2][i] = x->p4;
        c[3][i] = x->n_quads;
        c[4][i] = x->q_min;
        c[5][i] = x->q_star;
        c[6][i] = x->n_critical;
        c[7][i] = x->n_capped;
        c[8][i] = x->xi_star;
        c[9][i] = x->S0_star;
        c[11][i] = x->nc;
        qf[i] = x->n_quads ? NAN : x->q_star;
        n_crit += x->n_critical;
        n_cap += x->n_capped;
        n_quads += x->n_quads > 0;
    }
    double dm, dsd, dse, qm, qsd, qse, sm, ssd, sse, fm, fsd, fse;
    int64_t nd, nq, ns, nf;
    moments(m, c[1], &dm, &dsd, &dse, &nd);
    moments(m, c[4], &qm, &qsd, &qse, &nq);
    moments(m, c[5], &sm, &ssd, &sse, &ns);
    moments(m, qf, &fm, &fsd, &fse, &nf);
    (void)fse;
    if ((st = ev_atable_str(s, "level", label ? label : "")) || (st = ev_atable_int(s, "N", e->s[0].nc)) ||
        (st = ev_atable_int(s, "n_samples", (int64_t)m)) || (st = ev_atable_num(s, "d_mean", dm)) ||
        (st = ev_atable_num(s, "d_sd", dsd)) || (st = ev_atable_num(s, "d_se", dse)) ||
        (st = ev_atable_num(s, "q_min_mean", qm)) || (st = ev_atable_num(s, "q_min_sd", qsd)) ||
        (st = ev_atable_num(s, "q_min_se", qse)) || (st = ev_atable_num(s, "q_star_mean", sm)) ||
        (st = ev_atable_num(s, "q_star_sd", ssd)) || (st = ev_atable_num(s, "q_star_se", sse)) ||
        (st = ev_atable_num(s, "frac_quads", (double)n_quads / (double)m)) ||
        (st = ev_atable_int(s, "n_quadfree", (int64_t)m - n_quads)) ||
        (st = ev_atable_num(s, "q_star_quadfree_mean", fm)) || (st = ev_atable_num(s, "q_star_quadfree_sd", fsd)) ||
        (st = ev_atable_int(s, "n_critical", n_crit)) || (st = ev_atable_int(s, "n_capped", n_cap)) ||
        (st = ev_atable_int(s, "n_q_min", nq)) || (st = ev_atable_int(s, "n_q_star", ns)) ||
        (st = ev_atable_int(s, "n_q_star_quadfree", nf)))
        goto done;
    const char *names[NCOL] = {"file",       "d",       "p4",      "n_quads", "q_min", "q_star", "n_critical",
                               "n_capped",   "xi_star", "S0_star", "level",   "N",     "P_n"};
    if ((st = ev_atable_table(s, "samples", NCOL, names, m, (const double *const *)c)) ||
        (st = ev_atable_table_set_strings(s, "samples", "file", files)) ||
        (st = ev_atable_table_set_strings(s, "samples", "level", levels)) ||
        (st = ev_atable_table_set_strings(s, "samples", "P_n", pns)))
        goto done;
done:
    free(buf);
    free(files);
    return st;
}
