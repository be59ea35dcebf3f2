/* ev_integrate — see ev_integrate.h. */
#include "ev_integrate.h"

#include "ev_error.h"
#include "ev_t1.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char *const tension_names[] = {"zero", "keep", "redraw", "negate"};

int ev_integrate_t1_tension_parse(const char *s)
{
    for (int i = 0; i < 4; i++)
        if (strcmp(s, tension_names[i]) == 0) return i;
    return -1;
}

const char *ev_integrate_t1_tension_name(int rule)
{
    return (rule >= 0 && rule < 4) ? tension_names[rule] : "unknown";
}

void ev_integrate_params_default(ev_integrate_params *p)
{
    p->kA = 100.0;
    p->P0 = 3.72;
    p->tau = 1.0;
    p->sigma0 = 0.5;
    p->dt = 1e-3;
    p->melt_time = 1000.0;
    p->quench_rate = INFINITY;
    p->relax_time = 1000.0;
    p->t1_threshold = 0.01;
    p->t1_length = 1.5;
    p->t1_tension = EV_T1_TENSION_REDRAW;
    p->seed = 1;
    p->rng = EV_OU_RNG_XOSHIRO_X8;
    p->history_interval = 1.0;
}

int ev_integrate_params_check(const ev_integrate_params *p)
{
    if (!(p->kA >= 0 && isfinite(p->kA))) return ev_error_set(EV_EINVAL, "kA must be finite and >= 0 (got %g)", p->kA);
    if (!isfinite(p->P0)) return ev_error_set(EV_EINVAL, "P0 must be finite");
    if (!(p->tau > 0 && isfinite(p->tau))) return ev_error_set(EV_EINVAL, "tau must be positive (got %g)", p->tau);
    if (!(p->sigma0 >= 0 && isfinite(p->sigma0))) return ev_error_set(EV_EINVAL, "sigma must be >= 0 (got %g)", p->sigma0);
    if (!(p->dt > 0 && p->dt <= 1)) return ev_error_set(EV_EINVAL, "dt must lie in (0, 1] (got %g)", p->dt);
    if (!(p->melt_time >= 0 && p->melt_time / p->dt < 1e15)) return ev_error_set(EV_EINVAL, "melt time out of range (got %g)", p->melt_time);
    if (!(p->relax_time >= 0 && p->relax_time / p->dt < 1e15)) return ev_error_set(EV_EINVAL, "relax time out of range (got %g)", p->relax_time);
    if (!(p->quench_rate > 0) || (isfinite(p->quench_rate) && !(1.0 / (p->quench_rate * p->dt) < 1e15)))
        return ev_error_set(EV_EINVAL, "quench rate must be positive or inf (got %g)", p->quench_rate);
    if (!(p->t1_threshold > 0 && p->t1_threshold < 1)) return ev_error_set(EV_EINVAL, "T1 threshold must lie in (0, 1) (got %g)", p->t1_threshold);
    if (!(p->t1_length > 1 && p->t1_length * p->t1_threshold < 1))
        return ev_error_set(EV_EINVAL, "T1 length factor must exceed 1 (the new edge must not be short again) and keep the edge below 1 (got %g)", p->t1_length);
    if (p->t1_tension < 0 || p->t1_tension > 3) return ev_error_set(EV_EINVAL, "unknown T1 tension rule %d", p->t1_tension);
    if (p->rng < 0 || ev_ou_rng_parse(ev_ou_rng_kind_name(p->rng)) != p->rng) return ev_error_set(EV_EINVAL, "unknown generator kind %d", p->rng);
    if (!(p->history_interval > 0 && isfinite(p->history_interval))) return ev_error_set(EV_EINVAL, "history interval must be positive");
    return EV_OK;
}

static void set_phases(ev_integrate *g)
{
    const ev_integrate_params *p = &g->par;
    g->n_melt = llround(p->melt_time / p->dt);
    g->n_quench = isinf(p->quench_rate) ? 0 : llround(1.0 / (p->quench_rate * p->dt));
    g->n_relax = llround(p->relax_time / p->dt);
    g->quench_start = g->n_melt;
    g->history_every = llround(p->history_interval / p->dt);
    if (g->history_every < 1) g->history_every = 1;
}

static int alloc_scratch(ev_integrate *g)
{
    const ev_tissue *t = g->t;
    g->shortlist = malloc(((size_t)t->ne + 1) * sizeof *g->shortlist);
    if (!g->shortlist) return ev_error_set(EV_ENOMEM, "out of memory for the integrator (%d edges)", t->ne);
    if (!(g->w = ev_ape_work_alloc(t->ne, t->nc))) return EV_ENOMEM;
    return ev_ape_work_bind(g->w, t);
}

void ev_integrate_free(ev_integrate *g)
{
    if (!g) return;
    ev_tissue_free(g->t);
    ev_ou_free(g->ou);
    ev_ape_work_free(g->w);
    free(g->shortlist);
    free(g->h_time);
    free(g->h_sigma);
    free(g->h_energy);
    free(g->h_d);
    free(g->h_t1);
    free(g->t1log);
    free(g);
}

ev_integrate *ev_integrate_alloc(const ev_tissue *t0, const ev_integrate_params *p)
{
    if (ev_integrate_params_check(p)) return NULL;
    ev_integrate *g = calloc(1, sizeof *g);
    if (!g) {
        ev_error_set(EV_ENOMEM, "out of memory");
        return NULL;
    }
    g->par = *p;
    g->ape.kA = p->kA;
    g->ape.P0 = p->P0;
    set_phases(g);
    if (!(g->t = ev_tissue_copy(t0))) goto fail;
    if (!g->t->edge_v && ev_tissue_build_edges(g->t)) goto fail;
    if (ev_tissue_validate(g->t)) goto fail;
    ev_tissue_wrap(g->t);
    if (!(g->ou = ev_ou_alloc_kind(g->t->ne, p->tau, p->seed, p->rng))) goto fail;
    if (alloc_scratch(g)) goto fail;
    return g;
fail:
    ev_integrate_free(g);
    return NULL;
}

static double *dup_d(const double *s, size_t n)
{
    double *d = malloc((n + 1) * sizeof *d);
    if (d && n) memcpy(d, s, n * sizeof *d);
    return d;
}

ev_integrate *ev_integrate_copy(const ev_integrate *g)
{
    ev_integrate *c = calloc(1, sizeof *c);
    if (!c) goto fail;
    *c = *g;
    c->t = NULL;
    c->ou = NULL;
    c->w = NULL;
    c->shortlist = NULL;
    c->h_time = c->h_sigma = c->h_energy = c->h_d = NULL;
    c->h_t1 = NULL;
    c->t1log = NULL;
    if (!(c->t = ev_tissue_copy(g->t)) || !(c->ou = ev_ou_copy(g->ou)) || alloc_scratch(c)) goto fail;
    c->hist_cap = g->nhist;
    c->h_time = dup_d(g->h_time, g->nhist);
    c->h_sigma = dup_d(g->h_sigma, g->nhist);
    c->h_energy = dup_d(g->h_energy, g->nhist);
    c->h_d = dup_d(g->h_d, g->nhist);
    c->h_t1 = malloc((g->nhist + 1) * sizeof *c->h_t1);
    if (!c->h_time || !c->h_sigma || !c->h_energy || !c->h_d || !c->h_t1) goto fail;
    if (g->nhist) memcpy(c->h_t1, g->h_t1, g->nhist * sizeof *c->h_t1);
    c->t1log_cap = g->n_t1log;
    c->t1log = malloc((g->n_t1log + 1) * sizeof *c->t1log);
    if (!c->t1log) goto fail;
    if (g->n_t1log) memcpy(c->t1log, g->t1log, g->n_t1log * sizeof *c->t1log);
    return c;
fail:
    ev_integrate_free(c);
    ev_error_set(EV_ENOMEM, "out of memory copying the integrator");
    return NULL;
}

int64_t ev_integrate_total_steps(const ev_integrate *g) { return g->n_melt + g->n_quench + g->n_relax; }

double ev_integrate_time(const ev_integrate *g) { return (double)g->step * g->par.dt; }

double ev_integrate_sigma(const ev_integrate *g, int64_t s)
{
    if (s < g->quench_start) return g->par.sigma0;
    if (s < g->quench_start + g->n_quench) {
        double sig = g->par.sigma0 * (1.0 - g->par.quench_rate * (double)(s - g->quench_start) * g->par.dt);
        return sig > 0 ? sig : 0.0;
    }
    return 0.0;
}

int ev_integrate_set_quench(ev_integrate *g, double rate, int reseed, unsigned long quench_seed)
{
    if (g->step > g->quench_start) return ev_error_set(EV_EINVAL, "the quench has already started");
    if (!(rate > 0)) return ev_error_set(EV_EINVAL, "quench rate must be positive or inf (got %g)", rate);
    g->par.quench_rate = rate;
    g->n_quench = isinf(rate) ? 0 : llround(1.0 / (rate * g->par.dt));
    if (reseed) ev_ou_seed(g->ou, quench_seed);
    return EV_OK;
}

static int history_push(ev_integrate *g, double energy, double sigma)
{
    if (!isfinite(energy))
        return ev_error_set(EV_ENOCONV, "integration unstable: energy not finite at t = %g (reduce dt, now %g)",
                            ev_integrate_time(g), g->par.dt);
    if (g->nhist == g->hist_cap) {
        size_t cap = g->hist_cap ? 2 * g->hist_cap : 256;
        double *a = realloc(g->h_time, cap * sizeof *a);
        if (a) g->h_time = a;
        double *b = a ? realloc(g->h_sigma, cap * sizeof *b) : NULL;
        if (b) g->h_sigma = b;
        double *c = b ? realloc(g->h_energy, cap * sizeof *c) : NULL;
        if (c) g->h_energy = c;
        double *d = c ? realloc(g->h_d, cap * sizeof *d) : NULL;
        if (d) g->h_d = d;
        int64_t *e = d ? realloc(g->h_t1, cap * sizeof *e) : NULL;
        if (!e) return ev_error_set(EV_ENOMEM, "out of memory growing the history");
        g->h_t1 = e;
        g->hist_cap = cap;
    }
    size_t i = g->nhist++;
    g->h_time[i] = ev_integrate_time(g);
    g->h_sigma[i] = sigma;
    g->h_energy[i] = energy;
    g->h_d[i] = ev_tissue_disorder(g->t);
    g->h_t1[i] = g->t1_count;
    return EV_OK;
}

static int t1log_push(ev_integrate *g, const ev_t1_event *ev)
{
    if (g->n_t1log == g->t1log_cap) {
        size_t cap = g->t1log_cap ? 2 * g->t1log_cap : 256;
        ev_integrate_t1 *a = realloc(g->t1log, cap * sizeof *a);
        if (!a) return ev_error_set(EV_ENOMEM, "out of memory growing the T1 log");
        g->t1log = a;
        g->t1log_cap = cap;
    }
    g->t1log[g->n_t1log++] = (ev_integrate_t1){.time = ev_integrate_time(g), .ev = *ev};
    return EV_OK;
}

/* Refresh the vectors of the edges at vertex v. */
static void refresh_vertex_edges(ev_integrate *g, int v)
{
    const ev_tissue *t = g->t;
    const int *ve = t->vert_e + (size_t)v * EV_MAX_DEGREE;
    for (int k = 0; k < t->vert_deg[v]; k++) ev_ape_edge_vector1(t, t->pos, g->w, ve[k]);
}

/* Stage 2: T1s on the listed short edges. EV_ENOMEM if the side table
 * cannot grow. */
static int do_t1s(ev_integrate *g, int nshort, double sigma)
{
    ev_tissue *t = g->t;
    const double lth = g->par.t1_threshold, lnew = g->par.t1_length * lth;
    for (int i = 0; i < nshort; i++) {
        int e = g->shortlist[i];
        ev_ape_edge_vector1(t, t->pos, g->w, e);
        if (!(ev_ape_edge_len(g->w, e) < lth)) continue;
        /* the four cells around e and its end points (labels kept by the T1) */
        int cells[4] = {t->edge_c[2 * e], t->edge_c[2 * e + 1], -1, -1};
        int verts[2] = {t->edge_v[2 * e], t->edge_v[2 * e + 1]};
        ev_t1_event ev;
        if (ev_t1_apply_event(t, e, lnew, g->log_t1 ? &ev : NULL) != EV_OK) {
            g->t1_refused++;
            continue;
        }
        g->t1_count++;
        if (g->log_t1) {
            int st = t1log_push(g, &ev);
            if (st) return st;
        }
        switch (g->par.t1_tension) {
        case EV_T1_TENSION_ZERO: g->ou->x[e] = 0.0; break;
        case EV_T1_TENSION_KEEP: break;
        case EV_T1_TENSION_REDRAW: g->ou->x[e] = ev_ou_gaussian(g->ou, sigma); break;
        case EV_T1_TENSION_NEGATE: g->ou->x[e] = -g->ou->x[e]; break;
        }
        cells[2] = t->edge_c[2 * e];
        cells[3] = t->edge_c[2 * e + 1];
        int st = ev_ape_work_rebind_cells(g->w, t, cells, 4);
        if (st) return st;
        ev_ape_work_rebind_vertices(g->w, t, verts, 2);
        refresh_vertex_edges(g, verts[0]);
        refresh_vertex_edges(g, verts[1]);
    }
    return EV_OK;
}

int ev_integrate_iterate(ev_integrate *g)
{
    ev_tissue *t = g->t;
    const double sigma = ev_integrate_sigma(g, g->step);
    const double lth = g->par.t1_threshold;
    /* 1. edge vectors, short-edge list */
    int nshort = ev_ape_edge_vectors(t, t->pos, g->w, lth, g->shortlist);
    /* 2. T1s */
    if (nshort) {
        int st = do_t1s(g, nshort, sigma);
        if (st) return st;
    }
    /* 3. forces and Euler step */
    ev_ape_cell_geometry(t, g->w);
    if (g->step % g->history_every == 0 && !(g->nhist && g->h_time[g->nhist - 1] == ev_integrate_time(g))) {
        double E = ev_ape_energy_geom(t, &g->ape, g->ou->x, g->w);
        int st = history_push(g, E, sigma);
        if (st) return st;
        for (int c = 0; c < t->nc; c++)
            if (!(g->w->area[c] > 0))
                return ev_error_set(EV_ENOCONV, "integration unstable: cell %d has area %g at t = %g (reduce dt, now %g)",
                                    c, g->w->area[c], ev_integrate_time(g), g->par.dt);
    }
    ev_ape_descend(t, &g->ape, g->ou->x, g->w, t->pos, g->par.dt);
    /* 4. tensions */
    ev_ou_step(g->ou, g->par.dt, sigma);
    g->step++;
    return EV_OK;
}

int ev_integrate_test(const ev_integrate *g) { return g->step >= ev_integrate_total_steps(g); }

int ev_integrate_run(ev_integrate *g, int64_t n, int64_t until)
{
    int64_t end = ev_integrate_total_steps(g);
    if (until >= 0 && until < end) end = until;
    for (int64_t i = 0; i < n && g->step < end; i++) {
        int st = ev_integrate_iterate(g);
        if (st) return st;
    }
    return EV_OK;
}

double ev_integrate_energy(ev_integrate *g)
{
    ev_ape_edge_vectors(g->t, g->t->pos, g->w, 0.0, NULL);
    ev_ape_cell_geometry(g->t, g->w);
    return ev_ape_energy_geom(g->t, &g->ape, g->ou->x, g->w);
}

int ev_integrate_finish(ev_integrate *g)
{
    if (g->nhist && g->h_time[g->nhist - 1] == ev_integrate_time(g)) return EV_OK;
    double E = ev_integrate_energy(g);
    return history_push(g, E, ev_integrate_sigma(g, g->step));
}
