/* Collapsed sides as vertices of degree 4: ev_relax_resolve_cusps (the
 * contract is in ev_relax.h, under ev_relax_minimize). */
#include "relax_impl.h"

#include "ev_error.h"
#include "ev_minimize.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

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

/* Relax the tissue with the sides list[n] contracted; on success (the
 * contracted run converged) r->t holds its state with those sides at zero
 * length, *fmax the run's max force, and 1 is returned, else 0 (r->t
 * untouched) or < 0 an error. */
static int relax_contracted(ev_relax *r, const int *list, int n, long *iterations, double *fmax_out)
{
    ev_tissue *t = r->t;
    int *vmap = malloc(((size_t)t->nv + 1) * sizeof *vmap);
    if (!vmap) return -ev_error_set(EV_ENOMEM, "out of memory");
    ev_tissue *ct = ev_tissue_contract(t, n, list, vmap);
    ev_relax *sub = NULL;
    int ok = 0;
    if (!ct) goto done; /* e.g. a triangle would lose a side */
    ev_relax_params sp = r->p;
    sp.perturb = 0.0;
    sp.max_steps = r->p.max_steps / EV_RELAX_CUSP_BUDGET > 0 ? r->p.max_steps / EV_RELAX_CUSP_BUDGET : 1;
    sub = ev_relax_alloc(ct, &sp);
    if (!sub) goto done;
    /* the state itself, not alloc's rescaling of it */
    sub->t->box[0] = t->box[0];
    sub->t->box[1] = t->box[1];
    memcpy(sub->t->pos, ct->pos, (size_t)ct->nv * 2 * sizeof *ct->pos);
    sub->t->height = t->height;
    sub->p0 = r->p0;
    sub->xi = r->xi;
    sub->depth = r->depth + 1;
    int conv = 0, why = 0;
    double fmax;
    long it = 0;
    int st = ev_relax_minimize(sub, &conv, &fmax, &it, &why);
    *iterations += it;
    if (st == EV_ENOMEM) {
        ok = -st;
        goto done;
    }
    if (st || !conv) goto done;
    for (int v = 0; v < t->nv; v++) {
        t->pos[2 * v] = sub->t->pos[2 * vmap[v]];
        t->pos[2 * v + 1] = sub->t->pos[2 * vmap[v] + 1];
    }
    t->height = sub->t->height;
    *fmax_out = fmax;
    ok = 1;
done:
    ev_relax_free(sub);
    ev_tissue_free(ct);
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
    int ok = relax_contracted(r, list, n, iterations, &fsub);
    if (ok < 0) {
        st = -ok;
        goto done;
    }
    if (ok == 0) goto done;
    n = collapsed_list(r, list, 1); /* the contracted sides, and those of nested contractions */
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
        if (st == EV_ENOMEM) goto done;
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
    /* not resolved: the state as the monitor stopped it */
    memcpy(t->pos, keep, nv2 * sizeof *keep);
    t->height = keep_h;
    r->ncollapsed = 0;
done:
    free(list);
    free(open);
    free(keep);
    return st;
}
