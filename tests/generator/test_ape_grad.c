/* ev_ape: finite-difference check of the full energy gradient (area +
 * perimeter + line tensions) on a disordered tissue whose cells straddle the
 * periodic boundary; translation invariance; hexagonal-lattice closed forms. */
#include "epivae.h"
#include "../ev_test.h"
#include "gen_test_util.h"

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <stdlib.h>
#include <string.h>

/* max_i |g_fd - g| / max_i |g| with central differences of step h. */
static double fd_error(const ev_tissue *t, const ev_ape_params *par, const double *ten, ev_ape_work *w, double h)
{
    int n = 2 * t->nv;
    double *g = malloc(n * sizeof *g), *p = malloc(n * sizeof *p);
    memcpy(p, t->pos, n * sizeof *p);
    ev_ape_energy(t, p, par, ten, w, g);
    double err = 0, gmax = 0;
    for (int i = 0; i < n; i++) {
        double x = p[i];
        p[i] = x + h;
        double ep = ev_ape_energy(t, p, par, ten, w, NULL);
        p[i] = x - h;
        double em = ev_ape_energy(t, p, par, ten, w, NULL);
        p[i] = x;
        double fd = (ep - em) / (2 * h);
        if (fabs(fd - g[i]) > err) err = fabs(fd - g[i]);
        if (fabs(g[i]) > gmax) gmax = fabs(g[i]);
    }
    free(g);
    free(p);
    return err / gmax;
}

int main(void)
{
    gsl_set_error_handler_off();
    const double q6 = ev_theory_q6();
    /* --- disordered tissue: a melt of an 8 x 8 lattice --- */
    ev_integrate *g = gen_test_melt(8, 8, 20000, 0.5, 7);
    CHECK(g != NULL, "melt: %s", ev_error_message());
    ev_tissue *t = g->t;
    CHECK(ev_tissue_validate(t) == EV_OK, "melted tissue invalid: %s", ev_error_message());
    CHECK(ev_tissue_disorder(t) > 0.1, "melt left the tissue ordered, d = %g", ev_tissue_disorder(t));
    /* count cells straddling the boundary: unwrapped polygon leaves the box */
    int straddle = 0;
    for (int c = 0; c < t->nc; c++) {
        double xy[2 * EV_MAX_SIDES];
        int n = ev_cell_unwrap(t, c, t->pos, xy);
        for (int j = 0; j < n; j++)
            if (xy[2 * j] < 0 || xy[2 * j] >= t->box[0] || xy[2 * j + 1] < 0 || xy[2 * j + 1] >= t->box[1]) {
                straddle++;
                break;
            }
    }
    CHECK(straddle >= 4, "only %d cells straddle the boundary", straddle);
    ev_ape_work *w = ev_ape_work_alloc(t->ne, t->nc);
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    double *ten = malloc(t->ne * sizeof *ten);
    for (int e = 0; e < t->ne; e++) ten[e] = gsl_ran_gaussian(r, 0.5);
    ev_ape_params par = {100.0, 3.72};
    /* geometry from edges agrees with ev_cell_area / ev_cell_perimeter */
    ev_ape_energy(t, t->pos, &par, ten, w, NULL);
    double maxd = 0;
    for (int c = 0; c < t->nc; c++) {
        maxd = fmax(maxd, fabs(w->area[c] - ev_cell_area(t, c, t->pos)));
        maxd = fmax(maxd, fabs(w->perim[c] - ev_cell_perimeter(t, c, t->pos)));
    }
    CHECK(maxd < 1e-12, "edge-based geometry differs from ev_cell_area/perimeter by %g", maxd);
    struct { const char *what; double kA, P0; int tension; } cases[] = {
        {"full energy (kA=100, P0=3.72, tensions)", 100, 3.72, 1},
        {"no tensions", 100, 3.72, 0},
        {"area and tensions only (kA=100, P0 = mean P)", 100, NAN, 1},
        {"perimeter and tensions (kA=0)", 0, 3.5, 1},
        {"P0 = 4.2", 10, 4.2, 1},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        par.kA = cases[k].kA;
        par.P0 = cases[k].P0;
        if (isnan(par.P0)) {
            double s = 0;
            for (int c = 0; c < t->nc; c++) s += ev_cell_perimeter(t, c, t->pos);
            par.P0 = s / t->nc;
        }
        double err = fd_error(t, &par, cases[k].tension ? ten : NULL, w, 1e-6);
        fprintf(stderr, "FD gradient, %s: relative error %.3g\n", cases[k].what, err);
        CHECK(err <= 1e-6, "%s: FD relative error %g", cases[k].what, err);
    }
    par.kA = 100;
    par.P0 = 3.72;
    /* --- translation invariance, across the boundary --- */
    double *g0 = malloc(2 * t->nv * sizeof *g0), *g1 = malloc(2 * t->nv * sizeof *g1);
    double E0 = ev_ape_energy(t, t->pos, &par, ten, w, g0);
    ev_tissue *u = ev_tissue_copy(t);
    double shifts[][2] = {{0.37, -0.81}, {0.5, 0.5}, {-2.25, 3.1}, {1e-3, 0}};
    for (size_t k = 0; k < 4; k++) {
        memcpy(u->pos, t->pos, 2 * t->nv * sizeof *u->pos);
        ev_tissue_translate(u, shifts[k][0] * t->box[0], shifts[k][1] * t->box[1]);
        double E1 = ev_ape_energy(u, u->pos, &par, ten, w, g1);
        CHECK(fabs(E1 - E0) <= 1e-10 * fabs(E0), "translation %zu changes E: %.15g vs %.15g", k, E1, E0);
        double dg = 0;
        for (int i = 0; i < 2 * t->nv; i++) dg = fmax(dg, fabs(g1[i] - g0[i]));
        CHECK(dg < 1e-9, "translation %zu changes the gradient by %g", k, dg);
        CHECK(ev_tissue_validate(u) == EV_OK, "translated tissue invalid: %s", ev_error_message());
    }
    /* --- positions far outside the box (unwrapped by whole boxes): the
     * minimum image's general branch (and the SIMD edge pass's redo) --- */
    memcpy(u->pos, t->pos, 2 * t->nv * sizeof *u->pos);
    for (int v = 0; v < t->nv; v += 7) {
        u->pos[2 * v] += (double)(v % 5 - 2) * 3.0 * t->box[0];
        u->pos[2 * v + 1] -= (double)(v % 3 + 1) * 2.0 * t->box[1];
    }
    double E2 = ev_ape_energy(u, u->pos, &par, ten, w, g1);
    CHECK(fabs(E2 - E0) <= 1e-10 * fabs(E0), "unwrapped positions change E: %.15g vs %.15g", E2, E0);
    double dg2 = 0;
    for (int i = 0; i < 2 * t->nv; i++) dg2 = fmax(dg2, fabs(g1[i] - g0[i]));
    CHECK(dg2 < 1e-9, "unwrapped positions change the gradient by %g", dg2);
    int nshort = ev_ape_edge_vectors(u, u->pos, w, 1.0, NULL);
    CHECK(nshort == 0, "no short list requested, %d returned", nshort);
    ev_tissue_free(u);
    free(g0);
    free(g1);
    ev_ape_work_free(w);
    free(ten);

    /* --- hexagonal lattice closed forms --- */
    ev_tissue *h = ev_tissue_hex_lattice(6, 4);
    w = ev_ape_work_alloc(h->ne, h->nc);
    double *gh = malloc(2 * h->nv * sizeof *gh);
    double P0s[] = {q6, 3.72, 3.0, 4.5};
    for (size_t k = 0; k < 4; k++) {
        ev_ape_params hp = {100.0, P0s[k]};
        double E = ev_ape_energy(h, h->pos, &hp, NULL, w, gh);
        double amax = 0, pmax = 0, gmax = 0;
        for (int c = 0; c < h->nc; c++) {
            amax = fmax(amax, fabs(w->area[c] - 1.0));
            pmax = fmax(pmax, fabs(w->perim[c] - q6));
        }
        for (int i = 0; i < 2 * h->nv; i++) gmax = fmax(gmax, fabs(gh[i]));
        CHECK(amax < 1e-13 && pmax < 1e-13, "hex areas/perimeters off by %g, %g", amax, pmax);
        CHECK_CLOSE(E, h->nc * (q6 - P0s[k]) * (q6 - P0s[k]), 1e-11, "hex energy N (q6 - P0)^2");
        /* zero force at P0 = q6; by symmetry zero otherwise too */
        CHECK(gmax < 1e-12, "hex lattice force %g at P0 = %g", gmax, P0s[k]);
        /* the analytic force is symmetric: uniform expansion by (1+eps) gives
         * dE/deps = sum_i r_i . grad_i (a virial check against the closed form) */
        double eps = 1e-6, Ep, Em;
        ev_tissue *hs = ev_tissue_copy(h);
        double *pp = malloc(2 * h->nv * sizeof *pp);
        for (int i = 0; i < 2 * h->nv; i++) pp[i] = h->pos[i] * (1 + eps);
        hs->box[0] *= 1 + eps;
        hs->box[1] *= 1 + eps;
        Ep = ev_ape_energy(hs, pp, &hp, NULL, w, NULL);
        for (int i = 0; i < 2 * h->nv; i++) pp[i] = h->pos[i] * (1 - eps);
        hs->box[0] = h->box[0] * (1 - eps);
        hs->box[1] = h->box[1] * (1 - eps);
        Em = ev_ape_energy(hs, pp, &hp, NULL, w, NULL);
        double dEde = (Ep - Em) / (2 * eps);
        /* closed form: d/deps [kA (A-1)^2 + (P-P0)^2] with A = (1+eps)^2, P = q6 (1+eps) */
        double exact = h->nc * 2 * (q6 - P0s[k]) * q6;
        CHECK(fabs(dEde - exact) < 1e-5 * (1 + fabs(exact)), "hex dE/d(strain) %.10g vs closed form %.10g", dEde, exact);
        free(pp);
        ev_tissue_free(hs);
    }
    CHECK(ev_tissue_disorder(h) == 0.0, "hex d = %g", ev_tissue_disorder(h));
    free(gh);
    ev_ape_work_free(w);
    ev_tissue_free(h);
    gsl_rng_free(r);
    ev_integrate_free(g);
    return ev_test_finish("test_ape_grad");
}
