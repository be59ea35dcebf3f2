/* Compatibility decided (ev_relax_decide, ev_hessian_eval_gauss_newton):
 *  1. the Gauss-Newton matrix equals the full projected Hessian where every
 *     residual vanishes (the regular hexagonal lattice at p0 = q6, unit
 *     areas) and differs from it where they do not (p0 = 3.6);
 *  2. the decision alone locates the hexagonal q6 by bisection to 1e-8
 *     (from the perturbed lattice; threshold 1e-10, since every p0 within
 *     the threshold below q6 matches);
 *  3. on a disordered 8 x 8 tissue it agrees with full relaxation on states
 *     far from the transition on both sides (rigid p0 3.5, 3.6; compatible
 *     4.0, 4.2), and a compatible decision leaves a converged state with
 *     every cell at p0;
 *  4. an incompatible decision puts the state back, bit for bit. */
#include "rx_common.h"
#include "../ev_test.h"
#include "ev_hessian.h"
#include "ev_sparse.h"

#include <string.h>

static ev_relax_params newton_params(void)
{
    ev_relax_params p = rx_params(EV_MODEL_PROJECTED, 0, 0);
    p.method = EV_MIN_NEWTON;
    ev_minimize_defaults(EV_MIN_NEWTON, &p.mopts);
    p.max_steps = 2000;
    p.threshold = 1e-6;
    p.cusps = 1;
    return p;
}

/* max |K1 - K2| over the entries of two matrices of one pattern, and max |K1|. */
static double max_diff(ev_sparse *a, ev_sparse *b, double *amax)
{
    const double *x = ev_sparse_values(a), *y = ev_sparse_values(b);
    double d = 0.0;
    *amax = 0.0;
    for (size_t i = 0; i < ev_sparse_nnz(a); i++) {
        double e = fabs(x[i] - y[i]);
        if (!(e <= d)) d = e; /* NaN propagates */
        if (!(fabs(x[i]) <= *amax)) *amax = fabs(x[i]);
    }
    return d;
}

static void test_gauss_newton_matrix(void)
{
    ev_tissue *t = ev_tissue_hex_lattice(4, 4);
    /* unit mean area: the lattice's cells all have area box / nc */
    double s = 1.0 / sqrt(t->box[0] * t->box[1] / t->nc);
    for (int i = 0; i < 2 * t->nv; i++) t->pos[i] *= s;
    t->box[0] *= s;
    t->box[1] *= s;
    ev_sparse *K = ev_hessian_pattern(t), *G = ev_hessian_pattern(t);
    double amax;
    for (int k = 0; k < 2; k++) {
        ev_projected_params pp = {100.0, k == 0 ? ev_theory_q6() : 3.6};
        ev_hessian_eval(t, NULL, &pp, t->pos, 0.0, K, NULL, NULL, NULL);
        ev_hessian_eval_gauss_newton(t, &pp, t->pos, G, NULL);
        double d = max_diff(K, G, &amax);
        if (k == 0) CHECK(d <= 1e-12 * amax, "Gauss-Newton = Hessian at zero residuals: max diff %.3g of %.3g", d, amax);
        else CHECK(d >= 1e-3 * amax, "Gauss-Newton differs from the Hessian at p0 3.6: max diff %.3g of %.3g", d, amax);
    }
    /* positive semidefinite: factors with a tiny shift (translations are its zero modes) */
    CHECK(ev_sparse_factor(G, 1e-9 * amax) == EV_OK, "Gauss-Newton matrix + 1e-9 max|G| is positive definite");
    ev_sparse_free(K);
    ev_sparse_free(G);
    ev_tissue_free(t);
}

/* Decide at p0 from the start tissue t (a fresh relaxer each time). */
static int decide_at(const ev_tissue *t, double p0, double thr, int *conv, double *fmax, long *it, double *maxdev)
{
    ev_relax_params p = newton_params();
    p.threshold = thr;
    ev_relax *r = ev_relax_alloc(t, &p);
    int decided = -1;
    int st = ev_relax_set_control(r, EV_CONTROL_P0, p0);
    if (!st) st = ev_relax_decide(r, &decided, conv, fmax, it);
    CHECK(st == EV_OK, "decide at p0 %.10f: %s", p0, ev_error_message());
    ev_sweep *s = ev_sweep_alloc(t->nc, t->nv, 0);
    ev_sweep_row *row = ev_sweep_append(s);
    ev_relax_observe(r, EV_CONTROL_P0, p0, row);
    *maxdev = ev_sweep_max_dev(row->cell_p, t->nc, p0);
    ev_sweep_free(s);
    ev_relax_free(r);
    return decided;
}

static void test_hex_bisection(void)
{
    ev_tissue *t = rx_disordered(6, 6, 1e-3, 0, 0.1, 0.2, 3);
    const double q6 = ev_theory_q6();
    double lo = 3.70, hi = 3.75, fmax, dev;
    int conv;
    long it, itmax = 0;
    CHECK(decide_at(t, lo, 1e-10, &conv, &fmax, &it, &dev) == 0, "hex: p0 3.70 decided incompatible");
    CHECK(decide_at(t, hi, 1e-10, &conv, &fmax, &it, &dev) == 1, "hex: p0 3.75 decided compatible");
    while (hi - lo > 1e-8) {
        double mid = 0.5 * (lo + hi);
        int d = decide_at(t, mid, 1e-10, &conv, &fmax, &it, &dev);
        if (d == 1) {
            hi = mid;
            CHECK(conv && dev <= 1e-10, "hex p0 %.10f compatible: converged, max dev %.3g", mid, dev);
            if (it > itmax) itmax = it;
        } else {
            lo = mid;
        }
    }
    /* just above q6 the compatible hexagons differ from the regular one by O(sqrt(p0 - q6)), a degenerate
     * zero where Gauss-Newton slows: the decision may miss it within 1e-8 */
    CHECK(lo - 1e-8 <= q6 && q6 <= hi, "hex: the decision brackets q6 = %.10f to 1e-8: [%.10f, %.10f]", q6, lo, hi);
    printf("hex: q6 bracketed in [%.10f, %.10f], at most %ld iterations a compatible decision\n", lo, hi, itmax);
    ev_tissue_free(t);
}

static void test_agreement(void)
{
    ev_tissue *t = rx_disordered(8, 8, 0.15, 0, 0.3, 0.1, 5);
    const double p0s[] = {3.5, 3.6, 4.0, 4.2};
    for (int k = 0; k < 4; k++) {
        /* full relaxation from t */
        ev_relax_params p = newton_params();
        ev_relax *r = ev_relax_alloc(t, &p);
        ev_sweep *s = ev_sweep_alloc(t->nc, t->nv, 0);
        int st = ev_relax_sweep(r, EV_CONTROL_P0, &p0s[k], 1, 0.0, s, NULL, NULL);
        CHECK(st == EV_OK && s->rows[0].converged, "full relaxation at p0 %.2f converged", p0s[k]);
        int full = ev_relax_compatible(&p, &s->rows[0], t->nc);
        ev_sweep_free(s);
        ev_relax_free(r);
        int conv;
        double fmax, dev;
        long it;
        int d = decide_at(t, p0s[k], 1e-6, &conv, &fmax, &it, &dev);
        CHECK(d == full, "p0 %.2f: decision %d, full relaxation %d", p0s[k], d, full);
        CHECK(full == (p0s[k] > 3.9), "p0 %.2f: full relaxation compatible = %d", p0s[k], full);
        if (d == 1) CHECK(conv && fmax <= 1e-12 && dev <= 1e-6, "p0 %.2f: decided state converged (force %.3g, dev %.3g)",
                          p0s[k], fmax, dev);
    }
    /* an incompatible decision leaves the state as it was */
    ev_relax_params p = newton_params();
    ev_relax *r = ev_relax_alloc(t, &p);
    ev_relax_set_control(r, EV_CONTROL_P0, 3.5);
    const ev_tissue *cur = ev_relax_tissue(r);
    double *before = malloc(2 * t->nv * sizeof *before);
    memcpy(before, cur->pos, 2 * t->nv * sizeof *before);
    int d, conv;
    double fmax;
    long it;
    CHECK(ev_relax_decide(r, &d, &conv, &fmax, &it) == EV_OK && d == 0, "p0 3.5: decided incompatible");
    CHECK(memcmp(before, cur->pos, 2 * t->nv * sizeof *before) == 0, "p0 3.5: state put back bit for bit");
    CHECK(it > 0 && it <= EV_RELAX_DECIDE_ITERS, "p0 3.5: %ld iterations within the cap", it);
    free(before);
    ev_relax_free(r);
    ev_tissue_free(t);
}

int main(void)
{
    test_gauss_newton_matrix();
    test_hex_bisection();
    test_agreement();
    return ev_test_finish("test_decide");
}
