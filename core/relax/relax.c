/* ev_relax — see ev_relax.h. */
#include "ev_relax.h"

#include "ev_error.h"
#include "ev_newton.h"
#include "relax_impl.h"
#include "ev_prism.h"
#include "ev_projected.h"
#include "ev_theory.h"

#include <gsl/gsl_rng.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

const char *ev_relax_newton_unsupported(const ev_relax_params *p)
{
    if (p->model == EV_MODEL_PROJECTED) return NULL;
    if (p->vae.general) return "the newton minimizer does not support --general-geometry";
    if (p->free_box && p->vae.asymmetric) return "the newton minimizer does not support --free-box with --asymmetric";
    return NULL;
}

/* The apical positions [nv][2] that the unknowns x hold (disp: r->ref + x in
 * r->work, rounded to double: good enough for a Hessian). */
static const double *positions_of(ev_relax *r, const double *x)
{
    if (!r->disp) return x;
    for (int i = 0; i < 2 * r->t->nv; i++) r->work[i] = r->ref[i] + x[i];
    return r->work;
}

/* Newton Hessians in the unknowns of pack(): positions, then x_h = h sqrt(nv). */
static int hess_projected(const double *x, ev_sparse *K, double *B, double *D, void *params)
{
    ev_relax *r = params;
    (void)B;
    (void)D;
    ev_projected_params pp = {r->p.kA, r->p0};
    if (r->gauss_newton) ev_hessian_eval_gauss_newton(r->t, &pp, positions_of(r, x), K, r->hmap);
    else ev_hessian_eval(r->t, NULL, &pp, positions_of(r, x), 0.0, K, r->hmap, NULL, NULL);
    return EV_OK;
}

/* Prisms; asymmetric ones have the basal positions at x + ib (absolute
 * coordinates) and the two-layer pattern. The free box (symmetric prisms):
 * positions lambda x in the box lambda ref_box, B [2][m] (rows x_h, x_s),
 * D [2][2]; the collective unknowns carry 1/sqrt(nv) as in fdf_vae. */
static int hess_vae(const double *x, ev_sparse *K, double *B, double *D, void *params)
{
    ev_relax *r = params;
    double h = x[r->ih] / r->sq, hh;
    int st = EV_OK;
    if (r->p.free_box) {
        const size_t m = r->ih;
        const double lambda = exp(x[r->is] / r->sq), q2 = r->sq * r->sq;
        double corner[3];
        const double *pos = positions_of(r, x); /* may be r->work: scaled in place */
        for (size_t i = 0; i < m; i++) r->work[i] = lambda * pos[i];
        r->t->box[0] = lambda * r->ref_box[0];
        r->t->box[1] = lambda * r->ref_box[1];
        ev_hessian_eval_box(r->t, &r->p.vae, r->work, lambda, h, K, r->hmap, B, B + m, corner);
        for (size_t i = 0; i < 2 * m; i++) B[i] /= r->sq;
        D[0] = corner[0] / q2;
        D[1] = D[2] = corner[1] / q2;
        D[3] = corner[2] / q2;
        return EV_OK;
    }
    if (r->p.vae.asymmetric) st = ev_hessian_eval_asym(r->t, &r->p.vae, x, x + r->ib, h, K, r->hmap, B, &hh);
    else ev_hessian_eval(r->t, &r->p.vae, NULL, positions_of(r, x), h, K, r->hmap, B, &hh);
    for (size_t i = 0; i < r->ih; i++) B[i] /= r->sq;
    D[0] = hh / (r->sq * r->sq);
    return st;
}

/* Newton's step check: no side may shrink below EV_RELAX_SIDE_SHRINK of its
 * length, or turn by more than 90 degrees, in one step. A fixed-topology
 * network has a cusp where a side reaches zero length (the perimeter term
 * is not differentiable there, and no force vanishes): without the check a
 * long damped Newton step near a crossing could jump into it, and the state
 * then stayed at max force ~0.06 (measured on the d0.437 sample, 3D xi
 * sweep, xi = 1.27, shortest side 1e-10 sqrt(A)). A side already collapsed
 * (shorter than EV_RELAX_COLLAPSED sqrt(A)) has no direction left to
 * compare with: it may stay collapsed, or open along its direction in the
 * input tissue (the orientation that keeps the cells' order around the
 * vertex; the opposite would fold the two cells over each other). Without
 * this a state that ended collapsed froze every later state of its sweep
 * (each stalled after one iteration: no step passed the check). Asymmetric
 * prisms: the basal sides are checked the same way. */
#define EV_RELAX_SIDE_SHRINK 0.25

/* The box in whose frame the position unknowns live (the free box: the
 * reference box; positions are lambda x). */
static const double *unknowns_box(const ev_relax *r) { return r->p.free_box ? r->ref_box : r->t->box; }

/* Side e (tail -> head) of the layer of unknowns x (apical: x; basal: x + ib)
 * into d[2]: eref + du with displacements (apical only), else the minimum
 * image in box. */
static void side_vector(const ev_relax *r, const double *x, const double *box, int e, double d[2])
{
    const int a = r->t->edge_v[2 * e], b = r->t->edge_v[2 * e + 1];
    d[0] = x[2 * b] - x[2 * a];
    d[1] = x[2 * b + 1] - x[2 * a + 1];
    if (r->disp) {
        d[0] += r->eref[2 * e];
        d[1] += r->eref[2 * e + 1];
    } else {
        d[0] -= box[0] * round(d[0] / box[0]);
        d[1] -= box[1] * round(d[1] / box[1]);
    }
}

/* Vertex layers among the unknowns: 2 for asymmetric prisms (apical, basal), else 1. */
static int layers(const ev_relax *r) { return r->p.model == EV_MODEL_VAE && r->p.vae.asymmetric ? 2 : 1; }

static int side_check(const double *x, const double *xt, void *params)
{
    const ev_relax *r = params;
    const double *box = unknowns_box(r);
    const double tiny2 = EV_RELAX_COLLAPSED * EV_RELAX_COLLAPSED * box[0] * box[1] / r->t->nc;
    const int ne = r->t->ne;
    for (int l = 0; l < layers(r); l++)
        for (int e = 0; e < ne; e++) {
            double d[2], dt[2];
            const double *u0 = r->dir0 + 2 * ((size_t)l * ne + e);
            side_vector(r, x + l * r->ib, box, e, d);
            side_vector(r, xt + l * r->ib, box, e, dt);
            double l2 = d[0] * d[0] + d[1] * d[1], t2 = dt[0] * dt[0] + dt[1] * dt[1];
            if (l2 < tiny2) { /* collapsed: it may stay so, or open along its direction in the input tissue */
                if (t2 >= tiny2 && !(dt[0] * u0[0] + dt[1] * u0[1] > 0.0)) return 0;
                continue;
            }
            if (!(d[0] * dt[0] + d[1] * dt[1] > 0.0) || t2 < EV_RELAX_SIDE_SHRINK * EV_RELAX_SIDE_SHRINK * l2)
                return 0;
        }
    return 1;
}

/* The shortest side (apical, and basal for asymmetric prisms) of the
 * unknowns x, in units of sqrt(box area / N). */
static double shortest_side(const ev_relax *r, const double *x)
{
    const double *box = unknowns_box(r);
    double l2 = INFINITY;
    for (int l = 0; l < layers(r); l++)
        for (int e = 0; e < r->t->ne; e++) {
            double d[2];
            side_vector(r, x + l * r->ib, box, e, d);
            l2 = fmin(l2, d[0] * d[0] + d[1] * d[1]);
        }
    return sqrt(l2 / (box[0] * box[1] / r->t->nc));
}

/* The run monitor (every EV_RELAX_COLLAPSE_EVERY iterations, ev_relax.h):
 * stop when a side has stayed shorter than EV_RELAX_COLLAPSED sqrt(A) at two
 * checks in a row. With the topology fixed, a side that the energy drives to
 * zero length ends at a cusp of the perimeter term where no force balance
 * exists, so the state can never meet ftol (measured: projected xi sweeps of
 * the d0.493 sample at xi = 2.14-2.24 sat at max force 0.1-0.7 with a side of
 * length 0 until Newton's 2000-iteration cap). The state is reported not
 * converged. */
static int collapse_monitor(const double *x, void *params)
{
    ev_relax *r = params;
    if (r->stop && *r->stop) return 1; /* asked to stop (ev_relax_minimize: EV_EINTR) */
    if (!(shortest_side(r, x) < EV_RELAX_COLLAPSED)) {
        r->collapse_strikes = 0;
        return 0;
    }
    return ++r->collapse_strikes >= 2;
}

static void scale_inplane(ev_tissue *t, double lambda)
{
    for (int i = 0; i < 2 * t->nv; i++) {
        t->pos[i] *= lambda;
        if (t->pos_basal) t->pos_basal[i] *= lambda;
    }
    t->box[0] *= lambda;
    t->box[1] *= lambda;
}

ev_relax *ev_relax_alloc(const ev_tissue *input, const ev_relax_params *p)
{
    ev_relax *r = calloc(1, sizeof *r);
    if (!r) {
        ev_error_set(EV_ENOMEM, "out of memory");
        return NULL;
    }
    r->p = *p;
    r->cur_control = NAN;
    r->t = ev_tissue_copy(input);
    if (!r->t) goto fail;
    if (!r->t->edge_v && ev_tissue_build_edges(r->t)) goto fail;
    const int nv = r->t->nv, nc = r->t->nc;
    const int asym = p->model == EV_MODEL_VAE && p->vae.asymmetric;
    if (asym) {
        if (ev_tissue_make_asymmetric(r->t)) goto fail;
    } else {
        free(r->t->pos_basal);
        r->t->pos_basal = NULL;
    }
    r->sq = sqrt((double)nv);
    r->p0 = NAN;
    r->xi = p->xi;
    if (p->model == EV_MODEL_PROJECTED) {
        scale_inplane(r->t, sqrt(nc / ev_relax_box_area(r->t)));
        r->t->height = NAN;
        r->ndof = (size_t)2 * nv;
        r->npair = (size_t)nv;
    } else {
        double xi = isfinite(p->xi) ? p->xi : 1.0;
        double A = ev_theory_area(xi);
        scale_inplane(r->t, sqrt(nc * A / ev_relax_box_area(r->t)));
        r->t->height = 1.0 / A;
        r->npair = (size_t)(asym ? 2 : 1) * nv;
        r->ib = (size_t)2 * nv;
        r->ih = 2 * r->npair;
        r->is = r->ih + 1;
        r->ndof = r->ih + 1 + (p->free_box ? 1 : 0);
    }
    size_t nv2 = (size_t)2 * nv + 1;
    r->x = calloc(r->ndof + 1, sizeof *r->x);
    r->work = calloc(nv2, sizeof(double));
    r->work_b = calloc(nv2, sizeof(double));
    r->g_pos = calloc(nv2, sizeof(double));
    r->g_basal = calloc(nv2, sizeof(double));
    r->cA = calloc((size_t)nc + 1, sizeof(double));
    r->cP = calloc((size_t)nc + 1, sizeof(double));
    r->cAb = calloc((size_t)nc + 1, sizeof(double));
    r->cPb = calloc((size_t)nc + 1, sizeof(double));
    r->cV = calloc((size_t)nc + 1, sizeof(double));
    /* the closed-form energies (projected; symmetric prisms) run on
     * displacements: their edge vectors then carry no round-off of the
     * absolute coordinates */
    r->disp = p->model == EV_MODEL_PROJECTED || (!asym && !p->vae.general);
    r->ref = calloc(nv2, sizeof(double));
    r->eref = calloc((size_t)2 * r->t->ne + 1, sizeof(double));
    r->eref_s = calloc((size_t)2 * r->t->ne + 1, sizeof(double));
    if (!r->x || !r->work || !r->work_b || !r->g_pos || !r->g_basal || !r->cA || !r->cP || !r->cAb || !r->cPb ||
        !r->cV || !r->ref || !r->eref || !r->eref_s) {
        ev_error_set(EV_ENOMEM, "out of memory");
        goto fail;
    }
    r->min = ev_minimize_alloc(p->method, r->ndof, r->npair);
    if (!r->min) goto fail;
    ev_minimize_set_monitor(r->min, collapse_monitor, EV_RELAX_COLLAPSE_EVERY);
    r->ws = ev_prism_ws_alloc(r->t);
    if (!r->ws) goto fail;
    const int nl = layers(r), ne = r->t->ne;
    r->dir0 = malloc(((size_t)nl * ne + 1) * 2 * sizeof *r->dir0);
    if (!r->dir0) {
        ev_error_set(EV_ENOMEM, "out of memory");
        goto fail;
    }
    for (int l = 0; l < nl; l++)
        for (int e = 0; e < ne; e++) {
            double *u0 = r->dir0 + 2 * ((size_t)l * ne + e);
            double len = ev_edge_vector(r->t, e, l ? r->t->pos_basal : r->t->pos, u0);
            u0[0] /= len > 0 ? len : 1.0;
            u0[1] /= len > 0 ? len : 1.0;
        }
    if (p->method == EV_MIN_NEWTON) {
        const char *why = ev_relax_newton_unsupported(p);
        if (why) {
            ev_error_set(EV_EINVAL, "%s", why);
            goto fail;
        }
        r->K = ev_hessian_pattern_layers(r->t, nl);
        r->Kp = ev_hessian_pattern_layers(r->t, nl);
        if (r->K) r->hmap = ev_hessian_map_alloc_layers(r->t, r->K, nl);
        if (r->K && r->Kp && ev_sparse_nnz(r->K) == ev_sparse_nnz(r->Kp))
            r->probe = ev_newton_alloc(r->ndof, r->npair, r->Kp);
        if (!r->K || !r->hmap || !r->probe ||
            ev_minimize_set_hessian(r->min, p->model == EV_MODEL_PROJECTED ? hess_projected : hess_vae, r->K) ||
            ev_minimize_set_admissible(r->min, side_check))
            goto fail;
    }
    r->rng = gsl_rng_alloc(gsl_rng_mt19937);
    if (!r->rng) {
        ev_error_set(EV_ENOMEM, "out of memory");
        goto fail;
    }
    gsl_rng_set(r->rng, p->seed);
    return r;
fail:
    ev_relax_free(r);
    return NULL;
}

void ev_relax_free(ev_relax *r)
{
    if (!r) return;
    ev_tissue_free(r->t);
    ev_minimize_free(r->min);
    free(r->x);
    free(r->work);
    free(r->work_b);
    free(r->g_pos);
    free(r->g_basal);
    free(r->cA);
    free(r->cP);
    free(r->cAb);
    free(r->cPb);
    free(r->cV);
    free(r->ref);
    free(r->eref);
    free(r->eref_s);
    if (r->rng) gsl_rng_free(r->rng);
    ev_prism_ws_free(r->ws);
    ev_sparse_free(r->K);
    ev_sparse_free(r->Kp);
    ev_newton_free(r->probe);
    ev_hessian_map_free(r->hmap);
    free(r->dir0);
    free(r);
}

const ev_tissue *ev_relax_tissue(const ev_relax *r) { return r->t; }

int ev_relax_perturb(ev_relax *r)
{
    gsl_rng *rng = r->rng;
    double a = r->p.perturb * sqrt(ev_relax_box_area(r->t) / r->t->nc);
    if (!(a > 0)) return EV_OK;
    for (int i = 0; i < 2 * r->t->nv; i++) r->t->pos[i] += a * (2.0 * gsl_rng_uniform(rng) - 1.0);
    if (r->t->pos_basal)
        for (int i = 0; i < 2 * r->t->nv; i++) r->t->pos_basal[i] += a * (2.0 * gsl_rng_uniform(rng) - 1.0);
    ev_tissue_wrap(r->t);
    return EV_OK;
}

int ev_relax_set_control(ev_relax *r, int control, double value)
{
    if (!isfinite(value)) return ev_error_set(EV_EINVAL, "control value %g is not finite", value);
    const int proj = r->p.model == EV_MODEL_PROJECTED;
    switch (control) {
    case EV_CONTROL_XI:
        if (!(value > 0)) return ev_error_set(EV_EINVAL, "xi must be positive (got %g)", value);
        if (proj) {
            r->xi = value;
            r->p0 = ev_theory_p0(value, r->p.vae.S0, r->p.vae.gamma);
        } else {
            double Anew = ev_theory_area(value), Aold = ev_relax_box_area(r->t) / r->t->nc;
            scale_inplane(r->t, sqrt(Anew / Aold));
            r->t->height *= Aold / Anew;
        }
        return EV_OK;
    case EV_CONTROL_P0:
        if (!proj) return ev_error_set(EV_EINVAL, "a p0 sweep needs the projected model");
        r->p0 = value;
        r->xi = NAN;
        return EV_OK;
    case EV_CONTROL_GAMMA:
        r->p.vae.gamma = value;
        if (proj) {
            double xi = isfinite(r->p.xi) ? r->p.xi : 1.0;
            r->xi = xi;
            r->p0 = ev_theory_p0(xi, r->p.vae.S0, value);
        }
        return EV_OK;
    default:
        return ev_error_set(EV_EINVAL, "unknown control %d", control);
    }
}

/* Unknowns <-> state. With r->disp the position unknowns are displacements
 * u [nv][2] from the positions at pack time (r->ref), and the energy's edge
 * vectors are eref + (u_head - u_tail) (free box: lambda times that): a
 * relaxed state is then resolved to the round-off of u, not to that of the
 * absolute coordinates (at 32 x 32 cells and kA = 100 the spacing of doubles
 * near |r| ~ 30 alone gives max forces ~1e-12, the projected model's default
 * ftol; at kV = 1e4 in the free box 1.2e-10 - 2.1e-10, above the 3D ftol).
 * unpack() writes (lambda) (r->ref + u) rounded to double into the tissue. */
static void pack(ev_relax *r)
{
    const ev_tissue *t = r->t;
    if (r->disp) {
        memcpy(r->ref, t->pos, (size_t)t->nv * 2 * sizeof *r->ref);
        r->ws->eref = NULL;
        ev_prism_edges(t, r->ref, r->ws);
        for (int e = 0; e < t->ne; e++) {
            r->eref[2 * e] = r->ws->edge[4 * (size_t)e];
            r->eref[2 * e + 1] = r->ws->edge[4 * (size_t)e + 1];
        }
        r->ws->eref = r->p.model == EV_MODEL_VAE && r->p.free_box ? r->eref_s : r->eref;
        memset(r->x, 0, (size_t)t->nv * 2 * sizeof *r->x);
    } else {
        memcpy(r->x, t->pos, (size_t)t->nv * 2 * sizeof *r->x);
    }
    if (r->p.model == EV_MODEL_PROJECTED) return;
    if (t->pos_basal) memcpy(r->x + r->ib, t->pos_basal, (size_t)t->nv * 2 * sizeof *r->x);
    r->x[r->ih] = t->height * r->sq;
    if (r->p.free_box) {
        r->x[r->is] = 0.0;
        r->ref_box[0] = t->box[0];
        r->ref_box[1] = t->box[1];
    }
}

static void unpack(ev_relax *r, const double *x)
{
    ev_tissue *t = r->t;
    size_t m = (size_t)t->nv * 2;
    const double lambda = r->p.model == EV_MODEL_VAE && r->p.free_box ? exp(x[r->is] / r->sq) : 1.0;
    if (r->disp) {
        for (size_t i = 0; i < m; i++) t->pos[i] = lambda * (r->ref[i] + x[i]);
        r->ws->eref = NULL;
    } else { /* 3D: asymmetric or SM I geometry (the projected model is always disp) */
        for (size_t i = 0; i < m; i++) {
            t->pos[i] = lambda * x[i];
            if (t->pos_basal) t->pos_basal[i] = lambda * x[r->ib + i];
        }
    }
    if (r->p.model == EV_MODEL_PROJECTED) return;
    if (r->p.free_box) {
        t->box[0] = lambda * r->ref_box[0];
        t->box[1] = lambda * r->ref_box[1];
    }
    t->height = x[r->ih] / r->sq;
}

static int fdf_projected(const double *x, double *f, double *g, void *params)
{
    ev_relax *r = params;
    ev_projected_params pp = {r->p.kA, r->p0};
    *f = ev_projected_energy_ws(&pp, r->t, x, g, r->ws);
    return EV_OK;
}

static int fdf_vae(const double *x, double *f, double *g, void *params)
{
    ev_relax *r = params;
    ev_tissue *t = r->t;
    const size_t m = (size_t)t->nv * 2;
    const int asym = r->p.vae.asymmetric, fb = r->p.free_box;
    double lambda = 1.0;
    const double *pos = x, *basal = asym ? x + r->ib : NULL;
    if (fb) {
        /* scaled positions lambda x; with displacements, edges lambda (eref + du) */
        lambda = exp(x[r->is] / r->sq);
        for (size_t i = 0; i < m; i++) {
            r->work[i] = lambda * x[i];
            if (asym) r->work_b[i] = lambda * x[r->ib + i];
        }
        if (r->disp)
            for (size_t i = 0; i < (size_t)2 * t->ne; i++) r->eref_s[i] = lambda * r->eref[i];
        pos = r->work;
        basal = asym ? r->work_b : NULL;
        t->box[0] = lambda * r->ref_box[0];
        t->box[1] = lambda * r->ref_box[1];
    }
    double h = x[r->ih] / r->sq;
    if (!(h > 0)) return ev_error_set(EV_ENOCONV, "the height became non-positive (%g) during minimization", h);
    double gh = 0.0, vir = 0.0;
    *f = ev_vae_energy_ws(&r->p.vae, t, pos, basal, h, g, asym ? g + r->ib : NULL, &gh, fb ? &vir : NULL, r->ws);
    if (fb)
        for (size_t i = 0; i < r->ih; i++) g[i] *= lambda;
    g[r->ih] = gh / r->sq;
    if (fb) g[r->is] = vir / r->sq;
    return EV_OK;
}

int ev_relax_minimize(ev_relax *r, int *converged, double *max_force, long *iterations, int *stalled)
{
    pack(r);
    ev_minimize_fdf fdf = r->p.model == EV_MODEL_PROJECTED ? fdf_projected : fdf_vae;
    r->collapse_strikes = 0;
    r->cusp_curv = NAN;
    int st = ev_minimize_init(r->min, fdf, r, r->x, &r->p.mopts);
    if (!st) st = ev_minimize_run(r->min, r->p.ftol, r->run_cap > 0 ? r->run_cap : r->p.max_steps, converged);
    unpack(r, ev_minimize_x(r->min));
    *max_force = ev_minimize_max_force(r->min);
    *iterations = ev_minimize_iterations(r->min);
    int why = ev_minimize_stalled(r->min);
    r->ncollapsed = 0;
    if (st) {
        if (stalled) *stalled = why;
        *converged = 0;
        return st;
    }
    ev_tissue_wrap(r->t);
    if (why == EV_MIN_MONITORED && r->stop && *r->stop) {
        *converged = 0;
        return ev_error_set(EV_EINTR, "interrupted");
    }
    if (why == EV_MIN_MONITORED && r->p.cusps && (st = ev_relax_resolve_cusps(r, converged, max_force, iterations, &why)))
        return st;
    if (stalled) *stalled = why;
    return EV_OK;
}

int ev_relax_eval(ev_relax *r, const double *x, double *f, double *g, double *B, double *D)
{
    const int proj = r->p.model == EV_MODEL_PROJECTED;
    const double *eref = r->ws->eref; /* unpack() drops the displacements' edge reference */
    if (r->disp) r->ws->eref = !proj && r->p.free_box ? r->eref_s : r->eref;
    int st = (proj ? fdf_projected : fdf_vae)(x, f, g, r);
    if (!st && B) {
        if (r->K) st = (proj ? hess_projected : hess_vae)(x, r->K, B, D, r);
        else st = ev_error_set(EV_EINVAL, "the relaxer has no Hessian (not the newton minimizer)");
    }
    r->ws->eref = eref;
    return st;
}

int ev_relax_gradient(ev_relax *r, double *f, double *g)
{
    pack(r);
    int st = ev_relax_eval(r, r->x, f, g, NULL, NULL);
    unpack(r, r->x);
    return st;
}

double ev_relax_energy(ev_relax *r)
{
    const ev_tissue *t = r->t;
    if (r->p.model == EV_MODEL_PROJECTED) {
        ev_projected_params pp = {r->p.kA, r->p0};
        return ev_projected_energy(&pp, t, t->pos, NULL);
    }
    return ev_vae_energy(&r->p.vae, t, t->pos, t->pos_basal, t->height, NULL, NULL, NULL, NULL);
}

int ev_relax_observe(ev_relax *r, int control, double value, ev_sweep_row *row)
{
    const ev_tissue *t = r->t;
    const int nc = t->nc, proj = r->p.model == EV_MODEL_PROJECTED;
    const double Abar = ev_relax_box_area(t) / nc, sA = sqrt(Abar);
    const double S0 = r->p.vae.S0, gamma = r->p.vae.gamma;
    row->control = value;
    (void)control;
    row->box[0] = t->box[0];
    row->box[1] = t->box[1];
    double E = ev_relax_energy(r);
    ev_vae_cells(&r->p.vae, t, t->pos, t->pos_basal, proj ? 1.0 : t->height, r->cA, r->cP, r->cAb, r->cPb, r->cV,
                 NULL, NULL);
    double sum = 0.0;
    for (int c = 0; c < nc; c++) {
        row->cell_p[c] = r->cP[c] / sA;
        row->cell_area[c] = r->cA[c];
        row->cell_volume[c] = proj ? NAN : r->cV[c];
        sum += row->cell_p[c];
        if (row->cell_p_basal) {
            row->cell_p_basal[c] = r->cPb[c] / sA;
            row->cell_q_apical[c] = r->cP[c] / sqrt(r->cA[c]);
            row->cell_q_basal[c] = r->cPb[c] / sqrt(r->cAb[c]);
        }
    }
    row->mean_p = sum / nc;
    memcpy(row->position, t->pos, (size_t)t->nv * 2 * sizeof(double));
    if (row->position_basal) memcpy(row->position_basal, t->pos_basal, (size_t)t->nv * 2 * sizeof(double));
    if (proj) {
        row->w = E;
        row->p0 = r->p0;
        row->xi = r->xi;
        if (isfinite(r->xi)) {
            row->energy = ev_projected_W(E, nc, r->xi, S0, gamma);
            row->height = 1.0 / ev_theory_area(r->xi);
            row->xi_measured = r->xi;
        } else {
            row->energy = row->height = row->xi_measured = NAN;
        }
    } else {
        double xi = pow(Abar, 1.5);
        row->energy = E;
        row->xi = xi;
        row->p0 = ev_theory_p0(xi, S0, gamma);
        row->w = Abar * E - nc * ev_theory_w0(xi, S0, gamma);
        row->height = t->height;
        row->xi_measured = sA / t->height;
    }
    row->n_compatible = 0;
    for (int c = 0; c < nc; c++) row->n_compatible += fabs(row->cell_p[c] - row->p0) <= r->p.threshold;
    return EV_OK;
}

int ev_relax_restore(ev_relax *r, const ev_sweep_row *row)
{
    ev_tissue *t = r->t;
    t->box[0] = row->box[0];
    t->box[1] = row->box[1];
    memcpy(t->pos, row->position, (size_t)t->nv * 2 * sizeof(double));
    if (t->pos_basal && row->position_basal)
        memcpy(t->pos_basal, row->position_basal, (size_t)t->nv * 2 * sizeof(double));
    if (r->p.model == EV_MODEL_VAE) t->height = row->height;
    r->cur_control = row->control;
    return EV_OK;
}

int ev_relax_compatible(const ev_relax_params *p, const ev_sweep_row *row, int nc)
{
    return ev_sweep_max_dev(row->cell_p, nc, row->p0) <= p->threshold;
}

int ev_relax_lowest_mode(ev_relax *r, int iters, double *up, double *lo, double *sc)
{
    ev_newton_hess hess = r->p.model == EV_MODEL_PROJECTED ? hess_projected : hess_vae;
    return ev_newton_lowest_mode(r->probe, hess, r, ev_minimize_x(r->min), iters, up, lo, sc);
}

int ev_relax_saddle_check(ev_relax *r)
{
    if (r->p.method != EV_MIN_NEWTON || r->ncollapsed || !r->probe) return -1;
    double up, lo, sc;
    int st = ev_relax_lowest_mode(r, 0, &up, &lo, &sc);
    if (st == EV_ENOCONV) return 1;
    if (st) {
        ev_error_clear();
        return -1;
    }
    return lo < -EV_NEWTON_MU_FLOOR * sc * 1.5; /* the floor itself did not make it positive definite */
}

/* Collapsed sides as vertices of degree 4: ev_relax_resolve_cusps (the
 * contract is in ev_relax.h, under ev_relax_minimize). */

int ev_relax_collapsed_sides(const ev_relax *r) { return r->ncollapsed; }

/* The edges of r->t shorter than EV_RELAX_CUSP_CONTRACT sqrt(A) (exact: of
 * length exactly 0, i.e. contracted) into list [ne]; returns their number. */
static int collapsed_list(const ev_relax *r, int *list, int exact)
{
    const ev_tissue *t = r->t;
    const double tiny = exact ? 0.0 : EV_RELAX_CUSP_CONTRACT * sqrt(ev_relax_box_area(t) / t->nc);
    int n = 0;
    for (int e = 0; e < t->ne; e++) {
        double d[2];
        const double len = ev_edge_vector(t, e, t->pos, d);
        if (exact ? len == 0.0 : len < tiny) list[n++] = e;
    }
    return n;
}

/* The tension T = dW/dP summed over the two cells of edge e (symmetric
 * prisms or the projected model: a cell's energy depends on its sides only
 * through its perimeter P). */
static double side_tension(const ev_relax *r, int e)
{
    const ev_tissue *t = r->t;
    double T = 0.0;
    for (int k = 0; k < 2; k++) {
        const int c = t->edge_c[2 * e + k];
        const double A = ev_cell_area(t, c, t->pos), P = ev_cell_perimeter(t, c, t->pos);
        ev_cell_d2 d;
        if (r->p.model == EV_MODEL_PROJECTED) {
            ev_projected_params pp = {r->p.kA, r->p0};
            ev_hessian_projected_cell(&pp, A, P, &d);
        } else {
            ev_hessian_vae_cell(&r->p.vae, A, P, r->t->height, &d);
        }
        T += d.P;
    }
    return T;
}

/* The subgradient test of the state in r->t, whose sides list[n] are at zero
 * length: *excess receives the largest excess of a side's pull over its
 * tension, max(0, F_adm - T) (0 when every collapsed side is held shut by its
 * tension); open [2n] the unit opening direction of each side with a positive
 * excess (else 0, 0). The net force on each merged pair is the contracted
 * run's business (its max force, measured in its own displacement unknowns:
 * a gradient evaluated here from the absolute positions has a round-off
 * floor of ~1e-12 at 32 x 32 cells, ev_relax.h). EV_OK, EV_ENOCONV for a
 * vertex on two listed sides, or the energy's error. */
static int subgradient(ev_relax *r, const int *list, int n, double *excess, double *open)
{
    const ev_tissue *t = r->t;
    double f, *g = malloc((r->ndof + 1) * sizeof *g);
    int *mark = calloc((size_t)t->nv + 1, sizeof *mark);
    int st = (!g || !mark) ? ev_error_set(EV_ENOMEM, "out of memory") : ev_relax_gradient(r, &f, g);
    *excess = 0.0;
    for (int k = 0; k < n && !st; k++) {
        const int e = list[k], a = t->edge_v[2 * e], b = t->edge_v[2 * e + 1];
        if (mark[a]++ || mark[b]++) {
            st = EV_ENOCONV; /* a group of more than two vertices: not handled */
            break;
        }
        double F[2] = {0.5 * (g[2 * a] - g[2 * b]), 0.5 * (g[2 * a + 1] - g[2 * b + 1])};
        /* the largest pull along an admissible opening q (q . u0 > 0) and its direction */
        const double *u0 = r->dir0 + 2 * (size_t)e;
        double Fu = F[0] * u0[0] + F[1] * u0[1], q[2] = {F[0], F[1]};
        if (Fu < 0.0) {
            q[0] -= Fu * u0[0];
            q[1] -= Fu * u0[1];
        }
        double Fadm = hypot(q[0], q[1]), ex = fmax(0.0, Fadm - side_tension(r, e));
        open[2 * k] = open[2 * k + 1] = 0.0;
        if (ex > 0.0) {
            /* strictly admissible: tilt a perpendicular pull a little towards u0 */
            double ox = q[0] / Fadm + 1e-3 * u0[0], oy = q[1] / Fadm + 1e-3 * u0[1], on = hypot(ox, oy);
            open[2 * k] = ox / on;
            open[2 * k + 1] = oy / on;
        }
        *excess = fmax(*excess, ex);
    }
    free(g);
    free(mark);
    return st;
}

/* Relax the tissue with the sides list[*n] contracted. The contracted run
 * does not resolve collapses of its own: when it stops without converging
 * (more sides collapsed, or its budget spent with sides held short), the
 * sides then shorter than EV_RELAX_CUSP_CONTRACT sqrt(A) join the list and
 * the contraction is made again from that run's state, with a fresh budget,
 * up to EV_RELAX_CUSP_DEPTH rounds (a cascade of collapses, one set). On
 * success (a contracted run converged) r->t holds its state with the listed
 * sides at zero length, list[*n] the sides contracted, *fmax the run's max
 * force, and 1 is returned, else 0 (r->t left where the last round ended:
 * the caller restores it) or < 0 an error. */
static int relax_contracted(ev_relax *r, int *list, int *n_io, long *iterations, double *fmax_out)
{
    ev_tissue *t = r->t;
    int *vmap = malloc(((size_t)t->nv + 1) * sizeof *vmap);
    if (!vmap) return -ev_error_set(EV_ENOMEM, "out of memory");
    int ok = 0, n = *n_io;
    for (int round = 0; round < EV_RELAX_CUSP_DEPTH && ok == 0; round++) {
        ev_tissue *ct = ev_tissue_contract(t, n, list, vmap);
        if (!ct) break; /* e.g. a triangle would lose a side */
        ev_relax_params sp = r->p;
        sp.perturb = 0.0;
        sp.max_steps = r->p.max_steps / EV_RELAX_CUSP_BUDGET > 0 ? r->p.max_steps / EV_RELAX_CUSP_BUDGET : 1;
        ev_relax *sub = ev_relax_alloc(ct, &sp);
        if (!sub) {
            ev_tissue_free(ct);
            break;
        }
        /* the state itself, not alloc's rescaling of it */
        sub->t->box[0] = t->box[0];
        sub->t->box[1] = t->box[1];
        memcpy(sub->t->pos, ct->pos, (size_t)ct->nv * 2 * sizeof *ct->pos);
        sub->t->height = t->height;
        sub->p0 = r->p0;
        sub->xi = r->xi;
        sub->depth = EV_RELAX_CUSP_DEPTH; /* no nested resolution: the list grows here instead */
        sub->stop = r->stop;
        int conv = 0, why = 0, grew = 0;
        double fmax;
        long it = 0;
        int st = ev_relax_minimize(sub, &conv, &fmax, &it, &why);
        *iterations += it;
        if (st == EV_ENOMEM || st == EV_EINTR) {
            ok = -st;
        } else if (!st) {
            for (int v = 0; v < t->nv; v++) {
                t->pos[2 * v] = sub->t->pos[2 * vmap[v]];
                t->pos[2 * v + 1] = sub->t->pos[2 * vmap[v] + 1];
            }
            t->height = sub->t->height;
            if (conv) {
                *fmax_out = fmax;
                ok = 1;
                r->cusp_curv = NAN;
            } else {
                /* the contracted run ended slow: its lowest curvature (a critical state with collapsed sides) */
                double up, lo, sc;
                if (!why && sub->probe && ev_relax_lowest_mode(sub, EV_RELAX_SOFT_ITERS, &up, &lo, &sc) == EV_OK)
                    r->cusp_curv = up / sc;
                ev_error_clear();
                const int m = collapsed_list(r, list, 0); /* the contracted sides and the new ones */
                grew = m > n;
                n = m;
            }
        }
        ev_relax_free(sub);
        ev_tissue_free(ct);
        if (ok == 0 && !grew) break;
    }
    if (ok == 1) *n_io = n;
    free(vmap);
    if (ok == 0) ev_error_clear();
    return ok;
}

int ev_relax_resolve_cusps(ev_relax *r, int *converged, double *max_force, long *iterations, int *stalled)
{
    const int eligible = r->p.model == EV_MODEL_PROJECTED ||
                         (!r->p.vae.asymmetric && !r->p.vae.general && !r->p.free_box);
    if (!eligible || r->depth >= EV_RELAX_CUSP_DEPTH) return EV_OK;
    ev_tissue *t = r->t;
    const size_t nv2 = (size_t)t->nv * 2;
    int *list = malloc(((size_t)t->ne + 1) * sizeof *list);
    double *open = malloc(((size_t)2 * t->ne + 1) * sizeof *open);
    double *keep = malloc((nv2 + 1) * sizeof *keep);
    int st = EV_OK;
    if (!list || !open || !keep) {
        st = ev_error_set(EV_ENOMEM, "out of memory");
        goto done;
    }
    memcpy(keep, t->pos, nv2 * sizeof *keep);
    const double keep_h = t->height;
    int n = collapsed_list(r, list, 0);
    if (n == 0) goto done;
    double fsub = INFINITY;
    int ok = relax_contracted(r, list, &n, iterations, &fsub);
    if (ok < 0) {
        st = -ok;
        goto done;
    }
    if (ok == 0) goto unresolved;
    n = collapsed_list(r, list, 1); /* the contracted sides */
    double excess = INFINITY;
    int sg = subgradient(r, list, n, &excess, open);
    if (sg && sg != EV_ENOCONV) {
        st = sg;
        goto done;
    }
    /* the least subgradient: net force <= fsub / 2 on a merged pair, plus the excess pull */
    const double res = fmax(fsub, 0.5 * fsub + excess);
    if (sg == 0 && res <= r->p.ftol) {
        *converged = 1;
        *max_force = res;
        *stalled = 0;
        r->ncollapsed = n;
        goto done;
    }
    if (sg == 0 && excess > r->p.ftol) {
        /* a pull exceeds its side's tension: reopen those sides and relax the whole tissue again */
        const double len = EV_RELAX_CUSP_REOPEN * sqrt(ev_relax_box_area(t) / t->nc);
        for (int k = 0; k < n; k++) {
            const int a = t->edge_v[2 * list[k]], b = t->edge_v[2 * list[k] + 1];
            for (int i = 0; i < 2; i++) {
                t->pos[2 * a + i] -= 0.5 * len * open[2 * k + i];
                t->pos[2 * b + i] += 0.5 * len * open[2 * k + i];
            }
        }
        int conv = 0, why = 0;
        double fmax;
        long it = 0;
        r->depth++;
        st = ev_relax_minimize(r, &conv, &fmax, &it, &why);
        r->depth--;
        *iterations += it;
        if (st == EV_ENOMEM || st == EV_EINTR) goto done;
        if (st) { /* e.g. the height became non-positive: not resolved */
            ev_error_clear();
            st = EV_OK;
        } else if (conv) {
            *converged = 1;
            *max_force = fmax;
            *stalled = why;
            goto done; /* r->ncollapsed as that run left it */
        }
    }
unresolved: /* the state as the monitor stopped it */
    memcpy(t->pos, keep, nv2 * sizeof *keep);
    t->height = keep_h;
    r->ncollapsed = 0;
done:
    free(list);
    free(open);
    free(keep);
    return st;
}
