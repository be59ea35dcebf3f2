/* Speed of the sparse LDL^T solver (ev_sparse) on a tissue's Hessians.
 *   bench_sparse [TISSUE.h5 [REPS [LAYERS]]]   (default data/tissue_d0.437.h5, 21, both)
 * Two patterns of the tissue (LAYERS 1 or 2: only that one): the vertex
 * Hessian (ev_hessian_pattern, block 2, filled with the projected-model
 * Hessian, kA = 100, p0 = 3.9, at the file's positions) and the asymmetric
 * two-layer one (ev_hessian_pattern_layers(t, 2), filled with the asymmetric
 * VAE Hessian, S0 = 5.9, kV = 100, h = 1, basal = apical positions). For
 * each it reports, on one line: order m, nnz(A), nnz(L), factorization
 * flops, the analysis time (ev_hessian_pattern*: graph, fill-reducing order
 * and symbolic analysis), the median time of the
 * fill-reducing order alone (ev_sparse_fill_order on the node graph read
 * back from the pattern; over REPS runs, fewer when they take more than 2 s);
 * then for each shift the median over REPS of the factorization CPU time,
 * the solve time and the relative residual of (A + shift I) x = b.
 *   big:   shift = 10 max|diag A| (positive definite)
 *   small: shift = 1e-9 max|diag A| (the Newton floor; the matrix may be
 *          indefinite: the plain factor may stop early, status printed), and
 *          the modified factor (delta = 1e-9 max|diag A|) at that shift.
 *   newton-mu: the first shift 1e-9 max|diag A| 10^k that factors (the
 *          damping ev_newton ends up with at such a state).
 * Times are this thread's CPU time (robust against other processes). The
 * checksum (sum of x) shows that repeated runs give the same bits. */
#include "epivae.h"
#include "sparse_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double cpu_time(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp_dbl(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, cmp_dbl);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* relative residual |(A + shift I) x - b| / |b| */
static double residual(const ev_sparse *K, double shift, const double *b, const double *x, double *y)
{
    const int m = ev_sparse_order(K);
    ev_sparse_mul(K, x, y);
    double r = 0, nb = 0;
    for (int i = 0; i < m; i++) {
        double d = y[i] + shift * x[i] - b[i];
        r += d * d;
        nb += b[i] * b[i];
    }
    return sqrt(r / nb);
}

/* one case: factor (modified when delta > 0) REPS times, solve REPS times */
static void run_case(const char *label, ev_sparse *K, double shift, double delta, int reps, const double *b,
                     double *x, double *y, double *tf, double *ts)
{
    const int m = ev_sparse_order(K);
    int st = 0, nmod = 0;
    for (int r = 0; r < reps; r++) {
        double c0 = cpu_time();
        st = delta > 0 ? ev_sparse_factor_modified(K, shift, delta, &nmod) : ev_sparse_factor(K, shift);
        tf[r] = cpu_time() - c0;
    }
    double mf = median(tf, reps);
    if (st != EV_OK) {
        printf("%-9s shift %.3g: factor status %d (%s) after %.3f ms\n", label, shift, st, ev_error_message(),
               1e3 * mf);
        return;
    }
    for (int r = 0; r < reps; r++) {
        double c0 = cpu_time();
        ev_sparse_solve(K, b, x);
        ts[r] = cpu_time() - c0;
    }
    double sum = 0;
    for (int i = 0; i < m; i++) sum += x[i];
    double res = delta > 0 ? NAN : residual(K, shift, b, x, y);
    printf("%-9s shift %.3g: factor %.3f ms (%.2f GFlop/s), solve %.3f ms, residual %.2g, modified pivots %d, "
           "checksum %.17g\n",
           label, shift, 1e3 * mf, 1e-9 * ev_sparse_factor_flops(K) / mf, 1e3 * median(ts, reps), res, nmod, sum);
}

/* median CPU time of ev_sparse_fill_order on K's node graph (block unknowns
 * per node, read back from the upper triangle of the permuted pattern) */
static double order_time(const ev_sparse *K, int block, int reps)
{
    const int nn = K->m / block;
    int *cnt = calloc((size_t)nn + 1, sizeof *cnt), *ptr = malloc(((size_t)nn + 1) * sizeof *ptr);
    int *adj = malloc((size_t)2 * ev_sparse_nnz(K) * sizeof *adj), *order = malloc((size_t)nn * sizeof *order);
    double *t = malloc((size_t)reps * sizeof *t), total = 0;
    /* node column q (permuted) holds its neighbours p <= q; original node perm[q block] / block */
    for (int pass = 0; pass < 2; pass++) {
        if (pass) {
            ptr[0] = 0;
            for (int v = 0; v < nn; v++) ptr[v + 1] = ptr[v] + cnt[v];
            memset(cnt, 0, (size_t)nn * sizeof *cnt);
        }
        for (int q = 0; q < nn; q++) {
            int col = q * block, u = K->perm[col] / block;
            for (int p = K->Ap[col]; p < K->Ap[col + 1]; p += block) {
                int v = K->perm[K->Ai[p]] / block;
                if (v == u) continue;
                if (pass) {
                    adj[ptr[u] + cnt[u]] = v;
                    adj[ptr[v] + cnt[v]] = u;
                }
                cnt[u]++;
                cnt[v]++;
            }
        }
    }
    int n = 0;
    while (n < reps && total < 2.0) {
        double c0 = cpu_time();
        if (ev_sparse_fill_order(nn, ptr, adj, order)) fprintf(stderr, "bench_sparse: %s\n", ev_error_message());
        t[n] = cpu_time() - c0;
        total += t[n++];
    }
    double med = median(t, n);
    free(cnt);
    free(ptr);
    free(adj);
    free(order);
    free(t);
    return med;
}

/* one pattern: analysis, order, then the four shifts */
static void bench_pattern(const char *path, ev_tissue *t, int layers, int reps)
{
    double c0 = cpu_time();
    ev_sparse *K = ev_hessian_pattern_layers(t, layers);
    double ta = cpu_time() - c0;
    if (!K) {
        fprintf(stderr, "bench_sparse: %s\n", ev_error_message());
        exit(1);
    }
    const int m = ev_sparse_order(K);
    if (layers == 1) {
        ev_projected_params pp = {.kA = 100, .p0 = 3.9};
        ev_hessian_eval(t, NULL, &pp, t->pos, 0.0, K, NULL, NULL, NULL);
    } else {
        ev_vae_params vp = {.S0 = 5.9, .kV = 100, .h0 = 1, .asymmetric = 1};
        if (ev_hessian_eval_asym(t, &vp, t->pos, t->pos, 1.0, K, NULL, NULL, NULL)) {
            fprintf(stderr, "bench_sparse: %s\n", ev_error_message());
            exit(1);
        }
    }
    double dmax = 0;
    for (int i = 0; i < m; i++) dmax = fmax(dmax, fabs(ev_sparse_get(K, i, i)));
    double to = order_time(K, 2, reps);
    printf("sample %s, %s: %d cells, order %d, nnz(A) %zu, nnz(L) %zu, flops %.4g, analysis %.2f ms, "
           "fill order %.2f ms, max|diag| %.4g\n",
           path, layers == 1 ? "vertex pattern (projected)" : "two-layer pattern (asymmetric vae)", t->nc, m,
           ev_sparse_nnz(K), ev_sparse_nnz_L(K), ev_sparse_factor_flops(K), 1e3 * ta, 1e3 * to, dmax);
    double *b = malloc((size_t)m * sizeof *b), *x = malloc((size_t)m * sizeof *x), *y = malloc((size_t)m * sizeof *y);
    double *tf = malloc((size_t)reps * sizeof *tf), *ts = malloc((size_t)reps * sizeof *ts);
    for (int i = 0; i < m; i++) b[i] = sin(1.0 + 0.37 * i); /* a fixed, dense right-hand side */
    run_case("big", K, 10.0 * dmax, 0.0, reps, b, x, y, tf, ts);
    run_case("small", K, 1e-9 * dmax, 0.0, reps, b, x, y, tf, ts);
    run_case("modified", K, 1e-9 * dmax, 1e-9 * dmax, reps, b, x, y, tf, ts);
    /* Newton's damping: the first shift 1e-9 max|diag| 10^k that factors */
    double mu = 1e-9 * dmax;
    while (ev_sparse_factor(K, mu) != EV_OK && mu < 10.0 * dmax) mu *= 10.0;
    run_case("newton-mu", K, mu, 0.0, reps, b, x, y, tf, ts);
    free(b);
    free(x);
    free(y);
    free(tf);
    free(ts);
    ev_sparse_free(K);
}

int main(int argc, char **argv)
{
    const char *path = argc > 1 ? argv[1] : "data/tissue_d0.437.h5";
    int reps = argc > 2 ? atoi(argv[2]) : 21;
    if (reps < 1) reps = 1;
    const int layers = argc > 3 ? atoi(argv[3]) : 0;
    ev_h5_init();
    ev_tissue *t = NULL;
    if (ev_tissue_load(path, &t, NULL)) {
        fprintf(stderr, "bench_sparse: %s\n", ev_error_message());
        return 1;
    }
    if (!t->edge_v && ev_tissue_build_edges(t)) {
        fprintf(stderr, "bench_sparse: %s\n", ev_error_message());
        return 1;
    }
    if (layers != 2) bench_pattern(path, t, 1, reps);
    if (layers != 1) bench_pattern(path, t, 2, reps);
    ev_tissue_free(t);
    return 0;
}
