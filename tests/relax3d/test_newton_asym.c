/* Asymmetric prisms: damped Newton with the exact Hessian (ev_hessian_eval_asym)
 * reaches the same state as with the reference below, whose outer products are
 * the same and whose curvature part is a central difference (step 2^-17) of
 * the weighted analytic gradient cV grad V + cS grad S + cL grad A_lat +
 * cP grad P (the Fig. S5 relaxations were first made with it). The state: a
 * disordered 8 x 8 tissue, Fig. S5 parameters (S0 = 6, gamma = 0, kP = 1,
 * L0 = 3.5, xi = 0.93, kV = 100), perturbation 1e-3, seed 1, ftol 1e-11.
 * Three runs from the same start: the relaxer as it is (exact Hessian, step
 * check on), and with its Hessian callback replaced by the exact one and by
 * the reference (ev_minimize_set_hessian, which drops the step check: both
 * alike). Every run converges; the energies agree to 1e-10, the apical and
 * basal positions and the height to 1e-9 (after removing the common
 * translation, a zero mode; measured: 0 for the exact callback, 1.8e-11 for
 * the reference). */
#include "rx_common.h"
#include "../ev_test.h"

#include "hessian_impl.h"
#include "relax_impl.h"

#include <string.h>

#define FD_STEP 7.62939453125e-06 /* 2^-17: exact in binary */

/* The weighted gradient C(u) [4n+1] of the cell at (a, b, h) with the
 * coefficients c = {cV, cS, cL, cP}; pc, gP [2n] are scratch. */
static void weighted_grad(int n, const double *a, const double *b, double h, const double c[4], double *out,
                          ev_prism_cell *pc, double *gP)
{
    ev_polygon_perimeter_grad(n, a, gP);
    ev_prism_cell_eval(n, a, b, h, 1, pc);
    double gh = 0.0;
    for (int i = 0; i < 2 * n; i++) {
        for (int k = 0; k < 2; k++)
            out[2 * i + k] = c[0] * pc->gV[3 * i + k] + c[1] * pc->gS[3 * i + k] + c[2] * pc->gL[3 * i + k];
        if (i < n) gh += c[0] * pc->gV[3 * i + 2] + c[1] * pc->gS[3 * i + 2] + c[2] * pc->gL[3 * i + 2];
    }
    for (int i = 0; i < 2 * n; i++) out[i] += c[3] * gP[i];
    out[4 * n] = gh;
}

/* The reference: ev_hessian_eval_asym's contract, curvature by differences. */
static int hessian_asym_fd(const ev_tissue *t, const ev_vae_params *p, const double *pos, const double *basal,
                           double h, ev_sparse *K, const ev_hessian_map *map, double *hcol, double *hh)
{
    enum { MM = 4 * EV_MAX_SIDES + 1 };
    static double H[MM * MM];
    double LV[MM], LS[MM], LP[MM], Cp[MM], Cm[MM];
    double a[2 * EV_MAX_SIDES], b[2 * EV_MAX_SIDES], gP[2 * EV_MAX_SIDES];
    ev_prism_cell pc;
    ev_sparse_zero(K);
    if (hcol) memset(hcol, 0, (size_t)t->nv * 4 * sizeof *hcol);
    double dhh = 2.0 * p->kh * t->nc;
    for (int c = 0; c < t->nc; c++) {
        const int *cv = t->cell_v + (size_t)c * EV_MAX_SIDES;
        const int n = ev_prism_unwrap(t, c, pos, basal, a, b, NULL), m = 4 * n + 1;
        ev_prism_cell_eval(n, a, b, h, 1, &pc);
        double P = ev_polygon_perimeter_grad(n, a, gP);
        const double coef[4] = {2.0 * p->kV * (pc.V - 1.0), 2.0 * (pc.S - p->S0), -0.5 * p->gamma,
                                2.0 * p->kP * (P - p->L0)};
        ev_hessian_local_grad(n, pc.gV, LV);
        ev_hessian_local_grad(n, pc.gS, LS);
        memset(LP, 0, (size_t)m * sizeof *LP);
        memcpy(LP, gP, (size_t)2 * n * sizeof *LP);
        for (int i = 0; i < m; i++) {
            double *ui = i < 2 * n ? a + i : i < 4 * n ? b + (i - 2 * n) : NULL;
            double u0 = ui ? *ui : h;
            if (ui) *ui = u0 + FD_STEP;
            weighted_grad(n, a, b, ui ? h : h + FD_STEP, coef, Cp, &pc, gP);
            if (ui) *ui = u0 - FD_STEP;
            weighted_grad(n, a, b, ui ? h : h - FD_STEP, coef, Cm, &pc, gP);
            if (ui) *ui = u0;
            for (int k = 0; k < m; k++) H[(size_t)i * m + k] = (Cp[k] - Cm[k]) / (2.0 * FD_STEP);
        }
        const double kVV = 2.0 * p->kV, kSS = 2.0, kPP = 2.0 * p->kP;
        for (int i = 0; i < m; i++)
            for (int k = i; k < m; k++)
                H[(size_t)i * m + k] = 0.5 * (H[(size_t)i * m + k] + H[(size_t)k * m + i]) + kVV * LV[i] * LV[k] +
                                       kSS * LS[i] * LS[k] + kPP * LP[i] * LP[k];
        dhh += ev_hessian_add_cell_asym(t, cv, n, H, K, map ? ev_hessian_map_cell(map, c) : NULL, hcol);
    }
    if (hh) *hh = dhh;
    return EV_OK;
}

typedef int (*asym_hessian)(const ev_tissue *, const ev_vae_params *, const double *, const double *, double,
                            ev_sparse *, const ev_hessian_map *, double *, double *);
static asym_hessian use; /* the Hessian of the replaced callback */

/* relax.c's hess_vae (asymmetric branch) with the Hessian `use` */
static int hess_with(const double *x, ev_sparse *K, double *B, double *D, void *params)
{
    ev_relax *r = params;
    double h = x[r->ih] / r->sq, hh;
    int st = use(r->t, &r->p.vae, x, x + r->ib, h, K, r->hmap, B, &hh);
    for (size_t i = 0; i < r->ih; i++) B[i] /= r->sq;
    D[0] = hh / (r->sq * r->sq);
    return st;
}

typedef struct outcome {
    double E, fmax, h, box[2];
    long iters;
    int conv;
    double *pos, *basal; /* [nv][2] */
} outcome;

static void relax(const ev_tissue *start, const ev_relax_params *p, asym_hessian hess, outcome *o)
{
    ev_relax *r = ev_relax_alloc(start, p);
    CHECK(r != NULL, "alloc: %s", ev_error_message());
    if (!r) return;
    if (hess) {
        use = hess;
        CHECK(ev_minimize_set_hessian(r->min, hess_with, r->K) == EV_OK, "set Hessian: %s", ev_error_message());
    }
    ev_relax_perturb(r);
    int stalled = 0;
    CHECK(ev_relax_minimize(r, &o->conv, &o->fmax, &o->iters, &stalled) == EV_OK, "minimize: %s",
          ev_error_message());
    o->E = ev_relax_energy(r);
    const ev_tissue *t = ev_relax_tissue(r);
    o->h = t->height;
    o->box[0] = t->box[0];
    o->box[1] = t->box[1];
    o->pos = malloc(2 * t->nv * sizeof *o->pos);
    o->basal = malloc(2 * t->nv * sizeof *o->basal);
    memcpy(o->pos, t->pos, 2 * t->nv * sizeof *o->pos);
    memcpy(o->basal, t->pos_basal, 2 * t->nv * sizeof *o->basal);
    ev_relax_free(r);
}

/* Largest coordinate difference of the states a and b (nv vertices, both
 * layers) after removing the mean minimum-image displacement (a translation). */
static double max_diff(int nv, const outcome *a, const outcome *b)
{
    double mean[2] = {0, 0}, md = 0;
    for (int l = 0; l < 2; l++)
        for (int v = 0; v < nv; v++) {
            const double *x = l ? a->basal : a->pos, *y = l ? b->basal : b->pos;
            double d[2] = {y[2 * v] - x[2 * v], y[2 * v + 1] - x[2 * v + 1]};
            ev_min_image(a->box, d);
            mean[0] += d[0] / (2 * nv);
            mean[1] += d[1] / (2 * nv);
        }
    for (int l = 0; l < 2; l++)
        for (int v = 0; v < nv; v++) {
            const double *x = l ? a->basal : a->pos, *y = l ? b->basal : b->pos;
            double d[2] = {y[2 * v] - x[2 * v], y[2 * v + 1] - x[2 * v + 1]};
            ev_min_image(a->box, d);
            md = fmax(md, fmax(fabs(d[0] - mean[0]), fabs(d[1] - mean[1])));
        }
    return md;
}

int main(void)
{
    ev_tissue *start = rx_disordered(8, 8, 0.08, 0.0, 0.31, 0.57, 3);
    CHECK(start && ev_tissue_validate(start) == EV_OK, "tissue invalid: %s", ev_error_message());
    if (!start) return ev_test_finish("test_newton_asym");
    ev_relax_params p = rx_params(EV_MODEL_VAE, 6.0, 0.0);
    p.vae.asymmetric = 1;
    p.vae.kP = 1.0;
    p.vae.L0 = 3.5;
    p.xi = 0.93;
    p.perturb = 1e-3;
    p.method = EV_MIN_NEWTON;
    ev_minimize_defaults(EV_MIN_NEWTON, &p.mopts);
    p.ftol = 1e-11;
    p.max_steps = 10000;
    const char *name[3] = {"relaxer (exact)", "exact", "finite-difference reference"};
    const asym_hessian hs[3] = {NULL, ev_hessian_eval_asym, hessian_asym_fd};
    outcome o[3] = {{0}};
    for (int k = 0; k < 3; k++) {
        relax(start, &p, hs[k], &o[k]);
        fprintf(stderr, "%-28s E = %.15g, h = %.15g, %ld iterations, max force %.2g\n", name[k], o[k].E, o[k].h,
                o[k].iters, o[k].fmax);
        CHECK(o[k].conv, "%s: not converged (max force %.3g after %ld iterations)", name[k], o[k].fmax, o[k].iters);
    }
    for (int k = 1; k < 3; k++) {
        if (!o[0].pos || !o[k].pos) continue;
        const double dE = fabs(o[k].E - o[0].E), dx = max_diff(start->nv, &o[0], &o[k]), dh = fabs(o[k].h - o[0].h);
        fprintf(stderr, "%s vs relaxer: |dE| %.2g, max |dx| %.2g, |dh| %.2g\n", name[k], dE, dx, dh);
        CHECK(dE <= 1e-10, "%s: energy %.15g, relaxer %.15g", name[k], o[k].E, o[0].E);
        CHECK(dx <= 1e-9 && dh <= 1e-9, "%s: positions differ by %.3g, height by %.3g", name[k], dx, dh);
    }
    for (int k = 0; k < 3; k++) {
        free(o[k].pos);
        free(o[k].basal);
    }
    ev_tissue_free(start);
    return ev_test_finish("test_newton_asym");
}
