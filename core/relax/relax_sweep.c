/* ev_relax sweeps: ev_relax_sweep, its bisection refinement and critical
 * candidates (ev_relax.h), and their checkpoints (ev_relax_sweep_ckpt; the
 * file is relax_ckpt_io.c). */
#include "ev_relax.h"

#include "ev_cli.h"
#include "ev_error.h"
#include "relax_ckpt.h"
#include "relax_impl.h"

#include <gsl/gsl_rng.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Secant predictor: the state after ev_relax_set_control (the newer row b
 * rescaled to the new box) is replaced by u = u_b + theta (u_b - u_a) in
 * box-reduced coordinates u = position / box (differences by minimum image),
 * and, in 3D, the height by eta = eta_b + theta (eta_b - eta_a) with
 * eta = h * (box area / N), the height relative to a volume-1 prism. */
static void predict(ev_relax *r, const ev_sweep_row *a, const ev_sweep_row *b, double theta)
{
    ev_tissue *t = r->t;
    const int nv = t->nv;
    for (int layer = 0; layer < 2; layer++) {
        double *pos = layer ? t->pos_basal : t->pos;
        const double *pa = layer ? a->position_basal : a->position, *pb = layer ? b->position_basal : b->position;
        if (!pos || !pa || !pb) continue;
        for (int v = 0; v < nv; v++)
            for (int k = 0; k < 2; k++) {
                double ub = pb[2 * v + k] / b->box[k], ua = pa[2 * v + k] / a->box[k];
                double du = ub - ua;
                du -= nearbyint(du);
                pos[2 * v + k] = (ub + theta * du) * t->box[k];
            }
    }
    if (r->p.model == EV_MODEL_VAE) {
        const int nc = t->nc;
        double eb = b->height * b->box[0] * b->box[1] / nc, ea = a->height * a->box[0] * a->box[1] / nc;
        double eta = eb + theta * (eb - ea);
        if (eta > 0) t->height = eta * nc / ev_relax_box_area(t);
    }
    ev_tissue_wrap(t);
}

/* ev_relax_minimize with the iteration cap `cap` instead of params max_steps. */
static int minimize_capped(ev_relax *r, long cap, int *conv, double *fmax, long *it, int *stalled)
{
    r->run_cap = cap;
    int st = ev_relax_minimize(r, conv, fmax, it, stalled);
    r->run_cap = 0;
    return st;
}

/* Relax the current state with the critical budget (ev_relax.h "States at
 * the transition"): *status gets EV_STATUS_CRITICAL for a candidate (its
 * curvature in *curv), else the outcome of the whole relaxation. */
static int relax_state(ev_relax *r, int *conv, double *fmax, long *it, int *stalled, int *status, double *curv,
                       int *decision)
{
    const long budget = r->p.critical_budget;
    const int probe = r->p.method == EV_MIN_NEWTON && budget > 0 && budget < r->p.max_steps;
    *curv = NAN;
    *decision = -1;
    int st = minimize_capped(r, probe ? budget : 0, conv, fmax, it, stalled);
    if (st) return st;
    if (probe && !*conv && *stalled == EV_MIN_MONITORED && r->cusp_curv <= EV_RELAX_SOFT) {
        /* a side collapsed and its contracted tissue relaxes as slowly as a state at the transition */
        *curv = r->cusp_curv;
        *status = EV_STATUS_CRITICAL;
        return EV_OK;
    }
    if (probe && !*conv && !*stalled && *it >= budget) {
        double up, lo, sc;
        int s2 = ev_relax_lowest_mode(r, EV_RELAX_SOFT_ITERS, &up, &lo, &sc);
        if (s2 && s2 != EV_ENOCONV) return s2;
        *curv = s2 ? -INFINITY : up / sc; /* no shift up to 1e3 max|diag| factors: strongly indefinite */
        if (*curv <= EV_RELAX_SOFT) {
            *status = EV_STATUS_CRITICAL;
            if (r->p.model != EV_MODEL_PROJECTED) return EV_OK;
            int dconv;
            double dfmax;
            long itd;
            if ((st = ev_relax_decide(r, decision, &dconv, &dfmax, &itd))) return st;
            *it += itd;
            if (*decision == 1) { /* the decision's converged state; else the budget run's outcome stands */
                *status = EV_STATUS_CONVERGED;
                *conv = dconv;
                *fmax = dfmax;
            }
            return EV_OK;
        }
        long it2;
        st = minimize_capped(r, r->p.max_steps - *it, conv, fmax, &it2, stalled);
        *it += it2;
        if (st) return st;
    }
    *status = ev_sweep_status_of(*conv, r->ncollapsed);
    return EV_OK;
}

/* Store the outcome of the relaxation just made in row and observe the state. */
static int record(ev_relax *r, int control, double value, ev_sweep_row *row, int conv, double fmax, long it,
                  int status, double curv, int decision)
{
    row->decision = decision;
    row->converged = conv;
    row->max_force = fmax;
    row->iterations = it;
    row->collapsed_sides = r->ncollapsed;
    row->status = status;
    row->lowest_curvature = curv;
    row->saddle = conv ? ev_relax_saddle_check(r) : -1;
    r->cur_control = value;
    return ev_relax_observe(r, control, value, row);
}

/* Relax at value and append the row; prev_a, prev_b (older, newer; may be
 * NULL) are the two previous relaxed states for the predictor. */
static int step(ev_relax *r, int control, double value, int refined, ev_sweep *out, int *stalled,
                const ev_sweep_row *prev_a, const ev_sweep_row *prev_b)
{
    const double from = r->cur_control;
    int st = ev_relax_set_control(r, control, value);
    if (st) return st;
    if (prev_a && prev_b && r->p.predictor == EV_PREDICT_SECANT && !r->p.free_box &&
        prev_b->control != prev_a->control)
        predict(r, prev_a, prev_b, (value - prev_b->control) / (prev_b->control - prev_a->control));
    if (r->p.perturb > 0 && (!r->p.perturb_once || r->nrelax == 0) && (st = ev_relax_perturb(r))) return st;
    r->nrelax++;
    int conv, status, decision;
    double fmax, curv;
    long it;
    if ((st = relax_state(r, &conv, &fmax, &it, stalled, &status, &curv, &decision))) return st;
    ev_sweep_row *row = ev_sweep_append(out);
    if (!row) return EV_ENOMEM;
    row->refined = refined;
    row->start_control = from;
    return record(r, control, value, row, conv, fmax, it, status, curv, decision);
}

/* 1 when row i of rows [lo, hi) (sweep order) sits at a crossing: the
 * nearest rows on either side that are not critical candidates differ in
 * compatibility, or row i is partially compatible and they differ in the
 * number of compatible cells (a candidate's own compatibility is not used:
 * a state not converged inside a compatible window would otherwise make a
 * crossing of its own). */
static int at_crossing(const ev_relax *r, const ev_sweep *out, int lo, int hi, int i)
{
    const int nc = r->t->nc;
    int a = i - 1, b = i + 1;
    while (a >= lo && out->rows[a].status == EV_STATUS_CRITICAL) a--;
    while (b < hi && out->rows[b].status == EV_STATUS_CRITICAL) b++;
    if (a < lo || b >= hi) return 0;
    if (ev_relax_compatible(&r->p, &out->rows[a], nc) != ev_relax_compatible(&r->p, &out->rows[b], nc)) return 1;
    const int k = out->rows[i].n_compatible;
    return k > 0 && k < nc && out->rows[a].n_compatible != out->rows[b].n_compatible;
}

/* A sweep under way. */
typedef struct sweeper {
    ev_relax *r;
    int control, n;
    const double *values;
    double tol;
    ev_sweep *out;
    ev_relax_report report;
    void *ctx;
    const ev_relax_ckpt *ck; /* NULL: no checkpoints */
    ev_sweep_pos pos;        /* where it is */
    ev_relax_snap snap;      /* with ck: the last finished state */
    double last_write;       /* wall time of the last checkpoint written (or of the start) */
} sweeper;

/* ---- the run's fingerprint: FNV-1a over everything a resumed sweep must share ---- */

static void fnv(uint64_t *h, const void *data, size_t n)
{
    const unsigned char *p = data;
    for (size_t i = 0; i < n; i++) {
        *h ^= p[i];
        *h *= 0x100000001b3ull;
    }
}

static void fnv_d(uint64_t *h, double v) { fnv(h, &v, sizeof v); }
static void fnv_l(uint64_t *h, long long v) { fnv(h, &v, sizeof v); }

/* The parameters (field by field: no padding), the relaxer's state at the
 * start (tissue, perturbation stream, carry), the control and its values. */
static uint64_t fingerprint(const sweeper *s)
{
    const ev_relax *r = s->r;
    const ev_relax_params *p = &r->p;
    const ev_tissue *t = r->t;
    uint64_t h = 0xcbf29ce484222325ull;
    fnv_l(&h, p->model);
    const double vd[] = {p->vae.S0, p->vae.gamma, p->vae.kV, p->vae.kh, p->vae.h0, p->vae.kP, p->vae.L0, p->kA,
                         p->xi, p->ftol, p->threshold, p->perturb, p->mopts.dt, p->mopts.dt_max, p->mopts.max_move,
                         p->mopts.dt_stiffness, p->mopts.f_inc, p->mopts.f_dec, p->mopts.alpha_start,
                         p->mopts.f_alpha, p->mopts.gsl_step, p->mopts.gsl_tol, s->tol};
    const long long vl[] = {p->vae.asymmetric, p->vae.general, p->free_box, p->method, p->mopts.memory,
                            p->mopts.n_min, p->max_steps, (long long)p->seed, p->perturb_once, p->predictor,
                            p->cusps, p->critical_budget, s->control, s->n};
    for (size_t i = 0; i < sizeof vd / sizeof vd[0]; i++) fnv_d(&h, vd[i]);
    for (size_t i = 0; i < sizeof vl / sizeof vl[0]; i++) fnv_l(&h, vl[i]);
    for (int i = 0; i < s->n; i++) fnv_d(&h, s->values[i]);
    fnv_l(&h, t->nv);
    fnv_l(&h, t->nc);
    fnv_d(&h, t->box[0]);
    fnv_d(&h, t->box[1]);
    fnv_d(&h, t->height);
    fnv(&h, t->pos, (size_t)t->nv * 2 * sizeof *t->pos);
    if (t->pos_basal) fnv(&h, t->pos_basal, (size_t)t->nv * 2 * sizeof *t->pos_basal);
    for (int c = 0; c < t->nc; c++) fnv(&h, t->cell_v + (size_t)c * EV_MAX_SIDES, (size_t)t->cell_n[c] * sizeof(int));
    const double st[] = {r->cur_control, r->p0, r->xi};
    for (size_t i = 0; i < 3; i++) fnv_d(&h, st[i]);
    fnv_l(&h, r->nrelax);
    fnv(&h, gsl_rng_state(r->rng), gsl_rng_size(r->rng));
    return h;
}

/* ---- the snapshot of the last finished state ---- */

static int snap_alloc(ev_relax_snap *sn, const ev_relax *r)
{
    memset(sn, 0, sizeof *sn);
    const size_t nv2 = (size_t)r->t->nv * 2;
    sn->nv = r->t->nv;
    sn->position = malloc((nv2 + 1) * sizeof *sn->position);
    sn->position_basal = r->t->pos_basal ? malloc((nv2 + 1) * sizeof *sn->position_basal) : NULL;
    sn->rng_size = gsl_rng_size(r->rng);
    sn->rng = malloc(sn->rng_size + 1);
    sn->carry_size = ev_minimize_carry_size(r->min);
    sn->carry = malloc((sn->carry_size + 1) * sizeof *sn->carry);
    if (!sn->position || (r->t->pos_basal && !sn->position_basal) || !sn->rng || !sn->carry)
        return ev_error_set(EV_ENOMEM, "out of memory for the checkpoint of a sweep");
    return EV_OK;
}

static void snap_free(ev_relax_snap *sn)
{
    free(sn->position);
    free(sn->position_basal);
    free(sn->rng);
    free(sn->carry);
}

static void snap_take(sweeper *s)
{
    ev_relax_snap *sn = &s->snap;
    const ev_relax *r = s->r;
    const ev_tissue *t = r->t;
    const size_t nv2 = (size_t)t->nv * 2;
    sn->pos = s->pos;
    sn->box[0] = t->box[0];
    sn->box[1] = t->box[1];
    sn->height = t->height;
    memcpy(sn->position, t->pos, nv2 * sizeof *sn->position);
    if (sn->position_basal) memcpy(sn->position_basal, t->pos_basal, nv2 * sizeof *sn->position_basal);
    sn->cur_control = r->cur_control;
    sn->gamma = r->p.vae.gamma;
    sn->p0 = r->p0;
    sn->xi = r->xi;
    sn->nrelax = r->nrelax;
    memcpy(sn->rng, gsl_rng_state(r->rng), sn->rng_size);
    ev_minimize_carry_save(r->min, sn->carry);
    sn->taken = 1;
}

/* Put the relaxer and the position of the sweep back to the snapshot. */
static int snap_apply(sweeper *s)
{
    const ev_relax_snap *sn = &s->snap;
    ev_relax *r = s->r;
    ev_tissue *t = r->t;
    const size_t nv2 = (size_t)t->nv * 2;
    s->pos = sn->pos;
    t->box[0] = sn->box[0];
    t->box[1] = sn->box[1];
    t->height = sn->height;
    memcpy(t->pos, sn->position, nv2 * sizeof *t->pos);
    if (sn->position_basal) memcpy(t->pos_basal, sn->position_basal, nv2 * sizeof *t->pos_basal);
    r->cur_control = sn->cur_control;
    r->p.vae.gamma = sn->gamma;
    r->p0 = sn->p0;
    r->xi = sn->xi;
    r->nrelax = sn->nrelax;
    memcpy(gsl_rng_state(r->rng), sn->rng, sn->rng_size);
    return ev_minimize_carry_load(r->min, sn->carry, sn->carry_size);
}

/* After every finished state: with checkpoints, take the snapshot; stop when
 * asked (EV_EINTR: the caller writes it), else write it when the interval is
 * over. */
static int finished(sweeper *s)
{
    const ev_relax_ckpt *ck = s->ck;
    if (!ck) return EV_OK;
    snap_take(s);
    if (ck->stop && *ck->stop) return ev_error_set(EV_EINTR, "interrupted");
    if (!ck->path) return EV_OK;
    const double now = ev_wall_time();
    if (now - s->last_write < ck->interval) return EV_OK;
    s->last_write = now;
    return ev_relax_ckpt_write(ck->path, &s->snap, s->out, ck->argc, ck->argv);
}

/* A position read from a checkpoint of this run (n values) with `rows` rows. */
static int pos_check(const ev_sweep_pos *q, int n, int rows)
{
    int ok = q->base >= 0 && q->base <= rows && q->done >= 0 && (q->restarted == 0 || q->restarted == 1) &&
             q->good >= -1 && q->good < rows && (q->in_pair == 0 || q->in_pair == 1);
    switch (q->phase) {
    case EV_CKPT_MAIN: ok = ok && q->next >= 0 && q->next <= n && rows == q->base + q->next; break;
    case EV_CKPT_REFINE:
        ok = ok && q->next >= q->base && q->next < q->base + n && rows >= q->base + n &&
             (!q->in_pair || (q->lo_row >= 0 && q->lo_row < rows && (q->c_lo == 0 || q->c_lo == 1)));
        break;
    case EV_CKPT_SETTLE:
    case EV_CKPT_DONE: ok = ok && q->next >= q->base && q->next <= rows; break;
    default: ok = 0;
    }
    return ok ? EV_OK : ev_error_set(EV_EFORMAT, "the checkpoint's position in the sweep (phase %d, next %d, %d rows) "
                                                 "is inconsistent", q->phase, q->next, rows);
}

/* ---- the sweep: values, bisection, candidates; resumable at every finished state ---- */

static int run_values(sweeper *s)
{
    ev_relax *r = s->r;
    ev_sweep *out = s->out;
    ev_sweep_pos *q = &s->pos;
    int st, stalled = 0;
    while (q->next < s->n) {
        const int i = q->next;
        const ev_sweep_row *pa = i >= 2 && !q->restarted ? &out->rows[out->n - 2] : NULL;
        const ev_sweep_row *pb = i >= 2 && !q->restarted ? &out->rows[out->n - 1] : NULL;
        if ((st = step(r, s->control, s->values[i], 0, out, &stalled, pa, pb))) return st;
        if (s->report) s->report(s->ctx, &out->rows[out->n - 1], stalled, ++q->done, s->n);
        /* a collapsed state has no force balance: the next one starts from the last state that had */
        q->restarted = 0;
        if (stalled != EV_MIN_MONITORED) q->good = out->n - 1;
        else if (q->good >= 0 && i + 1 < s->n) {
            if ((st = ev_relax_restore(r, &out->rows[q->good]))) return st;
            q->restarted = 1;
        }
        q->next++;
        if ((st = finished(s))) return st;
    }
    return EV_OK;
}

static int run_refine(sweeper *s)
{
    ev_relax *r = s->r;
    ev_sweep *out = s->out;
    ev_sweep_pos *q = &s->pos;
    const int nc = r->t->nc;
    int st, stalled = 0;
    for (; q->next + 1 < q->base + s->n; q->next++) {
        const int i = q->next;
        if (!q->in_pair) {
            q->c_lo = ev_relax_compatible(&r->p, &out->rows[i], nc);
            if (q->c_lo == ev_relax_compatible(&r->p, &out->rows[i + 1], nc)) continue;
            q->lo = out->rows[i].control;
            q->hi = out->rows[i + 1].control;
            q->lo_row = i;
            q->in_pair = 1;
        }
        while (fabs(q->hi - q->lo) > s->tol) {
            const double mid = 0.5 * (q->lo + q->hi);
            if ((st = ev_relax_restore(r, &out->rows[q->lo_row]))) return st;
            if ((st = step(r, s->control, mid, 1, out, &stalled, NULL, NULL))) return st;
            const int k = out->n - 1;
            if (s->report) s->report(s->ctx, &out->rows[k], stalled, ++q->done, s->n);
            if (ev_relax_compatible(&r->p, &out->rows[k], nc) == q->c_lo) {
                q->lo = mid;
                q->lo_row = k;
            } else {
                q->hi = mid;
            }
            if ((st = finished(s))) return st;
        }
        q->in_pair = 0;
    }
    return EV_OK;
}

/* A capped row i: relaxed again from the nearest converged row before it in
 * sweep order, the control changed in 2, then 4 (2^EV_RELAX_RETRY_DEPTH) equal
 * steps, each relaxed to max_steps with a fresh Hessian (ev_relax.h
 * "Capped states"). The row takes the first such run whose last state
 * converges; else it stays as it was. */
static int retry_capped(sweeper *s, int i, int *replaced)
{
    *replaced = 0;
    ev_relax *r = s->r;
    ev_sweep_row *row = &s->out->rows[i];
    int a = i - 1;
    while (a >= s->pos.base && s->out->rows[a].status > EV_STATUS_COLLAPSED) a--;
    if (a < s->pos.base) return EV_OK;
    const double ca = s->out->rows[a].control, cv = row->control;
    for (int depth = 1; depth <= EV_RELAX_RETRY_DEPTH; depth++) {
        const int m = 1 << depth;
        int st, conv = 0, stalled = 0;
        double fmax = NAN;
        long total = 0, it;
        if ((st = ev_relax_restore(r, &s->out->rows[a]))) return st;
        ev_minimize_forget(r->min);
        for (int k = 1; k <= m; k++) {
            const double c = k == m ? cv : ca + (cv - ca) * k / m;
            if ((st = ev_relax_set_control(r, s->control, c))) return st;
            if ((st = minimize_capped(r, r->p.max_steps, &conv, &fmax, &it, &stalled))) return st;
            total += it;
            if (!conv) break;
        }
        if (conv) {
            row->start_control = ca;
            *replaced = 1;
            return record(r, s->control, cv, row, conv, fmax, row->iterations + total,
                          ev_sweep_status_of(conv, r->ncollapsed), row->lowest_curvature, row->decision);
        }
        row->iterations += total;
    }
    return EV_OK;
}

/* After the sweep: critical candidates away from a crossing are relaxed on
 * from where they stopped, to max_steps; a state capped then (or before) is
 * tried again in smaller control steps (retry_capped). */
static int run_settle(sweeper *s)
{
    ev_relax *r = s->r;
    ev_sweep *out = s->out;
    ev_sweep_pos *q = &s->pos;
    while (q->next < out->n) {
        ev_sweep_row *row = &out->rows[q->next];
        const int settle = row->status == EV_STATUS_CRITICAL && !at_crossing(r, out, q->base, out->n, q->next);
        if (!settle && row->status != EV_STATUS_CAPPED) {
            q->next++;
            continue;
        }
        int st, stalled = 0;
        if (settle) {
            int conv;
            double fmax;
            long it;
            if ((st = ev_relax_restore(r, row)) || (st = ev_relax_set_control(r, s->control, row->control))) return st;
            if ((st = minimize_capped(r, r->p.max_steps - row->iterations, &conv, &fmax, &it, &stalled))) return st;
            if ((st = record(r, s->control, row->control, row, conv, fmax, row->iterations + it,
                             ev_sweep_status_of(conv, r->ncollapsed), row->lowest_curvature, row->decision)))
                return st;
        }
        int replaced = 0;
        const int retry = row->status == EV_STATUS_CAPPED && r->p.method == EV_MIN_NEWTON;
        if (retry && (st = retry_capped(s, q->next, &replaced))) return st;
        if (!settle && !retry) {
            q->next++;
            continue;
        }
        /* a failed retry changed the row's iterations only: no new report, but a finished state (checkpoint) */
        if (s->report && (settle || replaced)) s->report(s->ctx, row, replaced ? 0 : stalled, ++q->done, s->n);
        q->next++;
        if ((st = finished(s))) return st;
    }
    return EV_OK;
}

static int run(sweeper *s)
{
    ev_sweep_pos *q = &s->pos;
    int st;
    if (q->phase == EV_CKPT_MAIN) {
        if ((st = run_values(s))) return st;
        q->phase = EV_CKPT_REFINE;
        q->next = q->base;
        q->in_pair = 0;
    }
    if (q->phase == EV_CKPT_REFINE) {
        if (s->tol > 0) {
            if ((st = run_refine(s))) return st;
            const int dir = (s->n > 1 && s->values[s->n - 1] < s->values[0]) ? -1 : 1;
            ev_sweep_sort(s->out, dir);
        }
        q->phase = EV_CKPT_SETTLE;
        q->next = q->base;
    }
    if (q->phase == EV_CKPT_SETTLE) {
        if ((st = run_settle(s))) return st;
        q->phase = EV_CKPT_DONE;
    }
    /* the state is left at the last value relaxed */
    return EV_OK;
}

int ev_relax_sweep_ckpt(ev_relax *r, int control, const double *values, int n, double refine_tol, ev_sweep *out,
                        ev_relax_report report, void *ctx, const ev_relax_ckpt *ck)
{
    sweeper s = {.r = r, .control = control, .n = n, .values = values, .tol = refine_tol, .out = out,
                 .report = report, .ctx = ctx, .ck = ck};
    s.pos = (ev_sweep_pos){.phase = EV_CKPT_MAIN, .base = out->n, .good = -1, .lo = NAN, .hi = NAN};
    if (!ck) return run(&s);
    int st = snap_alloc(&s.snap, r);
    const uint64_t fp = fingerprint(&s);
    if (!st && ck->resume) {
        if (out->n) st = ev_error_set(EV_EINVAL, "a resumed sweep needs an empty table (it has %d rows)", out->n);
        if (!st) st = ev_relax_ckpt_read(ck->resume, &s.snap, out);
        if (!st && s.snap.fingerprint != fp)
            st = ev_error_set(EV_EINVAL, "%s: the checkpoint is of another run (other options, control values or "
                              "input tissue)", ck->resume);
        if (!st) st = pos_check(&s.snap.pos, n, out->n);
        if (!st) st = snap_apply(&s);
    }
    s.snap.fingerprint = fp;
    s.last_write = ev_wall_time();
    r->stop = ck->stop;
    if (!st) st = run(&s);
    r->stop = NULL;
    if (st == EV_EINTR && ck->path && s.snap.taken) {
        int w = ev_relax_ckpt_write(ck->path, &s.snap, out, ck->argc, ck->argv);
        if (w) st = w;
        else ev_error_set(EV_EINTR, "checkpoint %s holds the sweep after %d finished state%s", ck->path, s.snap.pos.done,
                          s.snap.pos.done == 1 ? "" : "s");
    }
    snap_free(&s.snap);
    return st;
}

int ev_relax_sweep(ev_relax *r, int control, const double *values, int n, double refine_tol, ev_sweep *out,
                   ev_relax_report report, void *ctx)
{
    return ev_relax_sweep_ckpt(r, control, values, n, refine_tol, out, report, ctx, NULL);
}
