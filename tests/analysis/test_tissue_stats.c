/* Tissue statistics and S(k): closed forms on the hexagonal lattice, torus
 * invariants after a hand-made T1 (<n> = 6, Weaire's sum rule), histogram
 * bookkeeping, and the first Bragg peak of S(k). */
#include "epivae.h"
#include "../ev_test.h"

#include <stdlib.h>

static int find(const int *v, int n, int x)
{
    for (int j = 0; j < n; j++)
        if (v[j] == x) return j;
    return -1;
}

static void remove_at(int *v, int *n, int j)
{
    for (int k = j; k < *n - 1; k++) v[k] = v[k + 1];
    (*n)--;
}

static void insert_at(int *v, int *n, int j, int x)
{
    for (int k = *n; k > j; k--) v[k] = v[k - 1];
    v[j] = x;
    (*n)++;
}

/* T1 on edge e: its two cells lose a side, the cells at its ends gain one;
 * the edge is turned by 90 degrees about its midpoint. Edges rebuilt. */
static int t1(ev_tissue *t, int e)
{
    int v1 = t->edge_v[2 * e], v2 = t->edge_v[2 * e + 1];
    int L = t->edge_c[2 * e], R = t->edge_c[2 * e + 1];
    /* C: the third cell at v1, D: the third cell at v2 */
    int C = -1, D = -1;
    for (int c = 0; c < t->nc; c++) {
        if (c == L || c == R) continue;
        int *cv = t->cell_v + (size_t)c * EV_MAX_SIDES;
        if (find(cv, t->cell_n[c], v1) >= 0) C = c;
        if (find(cv, t->cell_n[c], v2) >= 0) D = c;
    }
    if (C < 0 || D < 0) return -1;
    int *lv = t->cell_v + (size_t)L * EV_MAX_SIDES, *rv = t->cell_v + (size_t)R * EV_MAX_SIDES;
    int *cv = t->cell_v + (size_t)C * EV_MAX_SIDES, *dv = t->cell_v + (size_t)D * EV_MAX_SIDES;
    /* In C, v1 sits between a vertex shared with L and one shared with R;
     * v2 goes in on R's side. Likewise v1 goes into D on L's side. */
    int j = find(cv, t->cell_n[C], v1), n = t->cell_n[C];
    int prev = cv[(j + n - 1) % n];
    if (find(rv, t->cell_n[R], prev) >= 0) insert_at(cv, &t->cell_n[C], j, v2); /* prev, v2, v1 */
    else insert_at(cv, &t->cell_n[C], j + 1, v2);                                /* v1, v2, next */
    j = find(dv, t->cell_n[D], v2);
    n = t->cell_n[D];
    prev = dv[(j + n - 1) % n];
    if (find(lv, t->cell_n[L], prev) >= 0) insert_at(dv, &t->cell_n[D], j, v1);
    else insert_at(dv, &t->cell_n[D], j + 1, v1);
    remove_at(lv, &t->cell_n[L], find(lv, t->cell_n[L], v2));
    remove_at(rv, &t->cell_n[R], find(rv, t->cell_n[R], v1));
    double d[2];
    double len = ev_edge_vector(t, e, t->pos, d);
    double mx = t->pos[2 * v1] + 0.5 * d[0], my = t->pos[2 * v1 + 1] + 0.5 * d[1];
    /* rotate by +90 degrees: v1 moves towards C's side */
    double px = -d[1] / len, py = d[0] / len, h = 0.5 * len;
    double s = 1.0;
    t->pos[2 * v1] = mx + s * h * px;
    t->pos[2 * v1 + 1] = my + s * h * py;
    t->pos[2 * v2] = mx - s * h * px;
    t->pos[2 * v2 + 1] = my - s * h * py;
    ev_tissue_wrap(t);
    if (ev_tissue_build_edges(t)) return -1;
    if (ev_tissue_validate(t)) {
        /* the other rotation sense */
        t->pos[2 * v1] = mx - h * px;
        t->pos[2 * v1 + 1] = my - h * py;
        t->pos[2 * v2] = mx + h * px;
        t->pos[2 * v2 + 1] = my + h * py;
        ev_tissue_wrap(t);
        if (ev_tissue_build_edges(t)) return -1;
        return ev_tissue_validate(t) ? -1 : 0;
    }
    return 0;
}

int main(void)
{
    const double q6 = ev_theory_q6();
    ev_tissue *t = ev_tissue_hex_lattice(12, 10);
    ev_tissue_stats *s = NULL;
    CHECK(ev_tissue_stats_compute(t, 20, &s) == EV_OK, "stats: %s", ev_error_message());
    if (s) {
        CHECK_CLOSE(s->d, 0.0, 0, "lattice d");
        CHECK_CLOSE(s->P[6], 1.0, 0, "lattice P(6)");
        CHECK_CLOSE(s->mean_n, 6.0, 1e-15, "lattice <n>");
        double worst = 0;
        for (int c = 0; c < s->nc; c++) worst = fmax(worst, fabs(s->shape[c] - q6));
        CHECK(worst <= 1e-12, "lattice shape indices off q6 by %g", worst);
        CHECK_CLOSE(s->psi6_local, 1.0, 1e-12, "lattice psi6 local");
        CHECK_CLOSE(s->psi6_global, 1.0, 1e-12, "lattice psi6 global");
        CHECK_CLOSE(s->lewis_area[6], 1.0, 1e-12, "lattice Lewis area of hexagons");
        CHECK_CLOSE(s->aboav_m[6], 6.0, 0, "lattice Aboav m(6)");
        CHECK_CLOSE(gsl_histogram_sum(s->h_shape), (double)s->nc, 0, "histogram holds every cell");
        CHECK(gsl_histogram_max_val(s->h_shape) == (double)s->nc, "identical shape indices share one bin");
    }
    ev_tissue_stats_free(s);
    s = NULL;

    /* S(k): first peak at 4 pi / (sqrt 3 a_c), a_c the cell-centre spacing */
    ev_tissue *big = ev_tissue_hex_lattice(24, 24);
    const double a = sqrt(2.0 / (3.0 * sqrt(3.0))), ac = sqrt(3.0) * a;
    const double k1 = 4 * 3.14159265358979323846 / (sqrt(3.0) * ac);
    CHECK(ev_tissue_stats_compute(big, 10, &s) == EV_OK, "stats: %s", ev_error_message());
    ev_structure *sk = ev_structure_alloc(big->box, 0, 0, 0.1 * ac);
    CHECK(sk != NULL, "structure alloc: %s", ev_error_message());
    if (s && sk) {
        CHECK(ev_structure_compute(sk, big->nc, s->centroid) == EV_OK, "S(k): %s", ev_error_message());
        CHECK_CLOSE(sk->peak_k, k1, 1e-9 * k1, "S(k) first peak position");
        /* Bragg vectors carry S = N: the peak bin's mean times its count is
         * 6 N (six first-shell vectors), the rest of the bin ~ 0 */
        int b = (int)floor(k1 / sk->dk + 0.5);
        CHECK_CLOSE(sk->S[b] * sk->count[b] / big->nc, 6.0, 1e-3, "six Bragg vectors of weight N in the peak bin");
        /* below the first shell a perfect lattice scatters nothing */
        double low = 0;
        for (int j = 0; j < b; j++)
            if (sk->count[j]) low = fmax(low, sk->S[j]);
        CHECK(low < 1e-6, "S(k) below the first peak is %g", low);
        /* translation moves no peak */
        ev_tissue_translate(big, 0.3137, -0.2719);
        ev_tissue_stats_free(s);
        s = NULL;
        ev_tissue_stats_compute(big, 10, &s);
        double p0 = sk->peak_k;
        ev_structure_compute(sk, big->nc, s->centroid);
        CHECK_CLOSE(sk->peak_k, p0, 1e-9 * p0, "S(k) peak after a translation");
    }
    ev_structure_free(sk);
    ev_tissue_stats_free(s);
    s = NULL;
    ev_tissue_free(big);

    /* Random points: the gridded S(k) equals the direct sum
     * |sum_j exp(-i k.r_j)|^2 / N over the same wave vectors, bin by bin. */
    {
        const double box[2] = {9.3, 7.1};
        const int np = 150;
        double *r = malloc(2 * np * sizeof *r);
        unsigned long x = 12345;
        for (int j = 0; j < 2 * np; j++) {
            x = x * 6364136223846793005ul + 1442695040888963407ul;
            r[j] = (double)(x >> 11) / 9007199254740992.0 * box[j % 2];
        }
        ev_structure *g = ev_structure_alloc(box, 0, 0, 0.1);
        CHECK(g && ev_structure_compute(g, np, r) == EV_OK, "S(k) of random points: %s", ev_error_message());
        double worst = 0;
        for (int b = 0; g && b < g->nbins; b++) {
            double sum = 0;
            long cnt = 0;
            int mmax = (int)(g->kmax * box[0] / (2 * 3.14159265358979323846)) + 1;
            int nmax = (int)(g->kmax * box[1] / (2 * 3.14159265358979323846)) + 1;
            for (int m = -mmax; m <= mmax; m++)
                for (int n = -nmax; n <= nmax; n++) {
                    if (!m && !n) continue;
                    double kx = 2 * 3.14159265358979323846 * m / box[0], ky = 2 * 3.14159265358979323846 * n / box[1];
                    double kk = hypot(kx, ky);
                    if (kk > g->kmax || (int)floor(kk / g->dk + 0.5) != b) continue;
                    double re = 0, im = 0;
                    for (int j = 0; j < np; j++) {
                        re += cos(kx * r[2 * j] + ky * r[2 * j + 1]);
                        im -= sin(kx * r[2 * j] + ky * r[2 * j + 1]);
                    }
                    sum += (re * re + im * im) / np;
                    cnt++;
                }
            CHECK(cnt == g->count[b], "bin %d holds %ld wave vectors, direct count %ld", b, g->count[b], cnt);
            if (cnt) worst = fmax(worst, fabs(sum / cnt - g->S[b]));
        }
        CHECK(worst < 1e-8, "gridded S(k) differs from the direct sum by %g", worst);
        fprintf(stderr, "S(k) gridded vs direct sum: max bin difference %.3g\n", worst);
        ev_structure_free(g);
        free(r);
    }

    /* Topology change: two T1s far apart; <n> stays 6 exactly, Weaire's sum
     * rule sum P(n) n m(n) = <n^2> holds, d = 8/nc, psi6 drops below 1. */
    CHECK(t1(t, 7) == 0, "first T1: %s", ev_error_message());
    CHECK(t1(t, t->ne / 2 + 3) == 0, "second T1: %s", ev_error_message());
    CHECK(ev_tissue_stats_compute(t, 20, &s) == EV_OK, "stats after T1: %s", ev_error_message());
    if (s) {
        CHECK(s->mean_n == 6.0, "<n> after T1s = %.17g", s->mean_n);
        CHECK(s->count[5] == 4 && s->count[7] == 4, "5/7 counts %ld/%ld", s->count[5], s->count[7]);
        CHECK_CLOSE(s->d, 8.0 / t->nc, 1e-15, "d after T1s");
        double w = 0, n2 = 0;
        for (int n = 3; n <= EV_MAX_SIDES; n++) {
            if (s->count[n]) w += s->P[n] * n * s->aboav_m[n];
            n2 += s->P[n] * n * n;
        }
        CHECK_CLOSE(w, n2, 1e-12, "Weaire sum rule");
        CHECK(s->psi6_local < 1.0 - 1e-6, "psi6 after T1s %g", s->psi6_local);
        CHECK_CLOSE(s->area_mean, t->box[0] * t->box[1] / t->nc, 1e-12, "mean area = box area / nc");
    }
    ev_tissue_stats_free(s);
    ev_tissue_stats_free(NULL);
    ev_structure_free(NULL);
    ev_tissue_free(t);
    return ev_test_finish("test_tissue_stats");
}
