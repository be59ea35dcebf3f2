/* The sparse LDL^T solver and the analytic Hessians (ev_sparse, ev_hessian).
 *  1. Sparse: a random symmetric diagonally dominant matrix on the Hessian
 *     pattern of a disordered tissue: (A + s I) x = b solved to a relative
 *     residual <= 1e-12 for s = 0 and s = 0.5; a matrix with a negative
 *     diagonal entry is refused (EV_ENOCONV); the pattern holds exactly the
 *     vertex pairs that share a cell.
 *  2. Hessian = central finite differences of the analytic gradient, column
 *     by column (every vertex coordinate and h), relative error <= 1e-6, for
 *     the symmetric-prism VAE energy with every term on (kV, S0, gamma, kh,
 *     kP) and for the projected model, on a disordered tissue whose cells
 *     straddle the periodic boundary; entries outside the pattern vanish.
 *  2b. Asymmetric prisms (ev_hessian_eval_asym, exact): the same comparison,
 *     every apical and basal coordinate and h, all terms on, on a disordered
 *     tissue with random apical/basal offsets straddling the boundary, against
 *     the five-point stencil of the gradient (step 1e-3: its error, truncation
 *     O(step^4) plus round-off O(eps |g| / step), is ~3e-11), relative error
 *     <= 1e-10; the pattern of two layers holds both layers of every vertex
 *     pair sharing a cell, and the mapped assembly equals the searched one
 *     bit for bit.
 *  2c. Free box (ev_hessian_eval_box through the relaxer's Newton Hessian,
 *     relax_impl.h): the full bordered Hessian K, B [2][m], D [2][2] in the
 *     minimizer's unknowns (x, x_h = h sqrt(nv), x_s = ln(lambda) sqrt(nv))
 *     against central differences of the minimizer's gradient, column by
 *     column, at lambda != 1, relative error (to max(1, max|diag|)) <= 1e-7,
 *     for several S0 and gamma, kV 10 .. 1e4, with and without kh and kP, on
 *     a disordered tissue straddling the boundary; entries outside the
 *     pattern vanish, D is symmetric.
 *  3. Supernodal factor (sparse_impl.h internals): on the 6x6 and a
 *     1024-cell (32x32) tissue pattern and on torus grid graphs with block 1
 *     and 3 (odd supernode and update sizes, kernel tails), random diagonally
 *     dominant matrices solve to a relative residual <= 1e-12; the supernodes
 *     span widths 1 .. 64; a negative pivot planted at the first, a middle,
 *     the last permuted position and inside the widest supernode is refused
 *     (EV_ENOCONV) and the factor works again afterwards; the modified factor
 *     counts no modification on a positive definite matrix and gives the same
 *     bits as the plain one, and on an indefinite one its solution satisfies
 *     (A + E) x = b with E diagonal, >= 0, nonzero on at most nmod unknowns;
 *     two factorizations, and the AVX2 and portable kernels, give the same
 *     bits.
 *  4. Fill-reducing order (ev_sparse_fill_order): perm is a permutation that
 *     keeps every node's unknowns together and in order, the same on a
 *     second allocation; on tiny graphs (1, 2, 3 nodes, isolated nodes, no
 *     edges at all, self loops and duplicate neighbours) the factor solves a
 *     random diagonally dominant system to a relative residual <= 1e-12; the
 *     projected-model Hessian of the 6x6 tissue (shifted to twice the first
 *     shift 1e-3 max|diag| 2^k that factors) solves to the dense Cholesky solution within 1e-12
 *     relative; nnz(L) of the 32x32 tissue pattern is at most 110 m (nested
 *     dissection: 104 m; an exact minimum-degree order: 101 m). */
#include "rx_common.h"
#include "../ev_test.h"

#include "relax_impl.h"
#include "sparse_impl.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <string.h>

static void test_sparse(const ev_tissue *t)
{
    ev_sparse *K = ev_hessian_pattern(t);
    CHECK(K != NULL, "pattern: %s", ev_error_message());
    const int m = ev_sparse_order(K);
    CHECK(m == 2 * t->nv, "order %d, expected %d", m, 2 * t->nv);
    /* the pattern: vertex pairs sharing a cell, and only those */
    int *share = calloc((size_t)t->nv * t->nv, sizeof *share), npairs = 0;
    for (int c = 0; c < t->nc; c++)
        for (int j = 0; j < t->cell_n[c]; j++)
            for (int k = 0; k < t->cell_n[c]; k++)
                share[t->cell_v[c * EV_MAX_SIDES + j] * t->nv + t->cell_v[c * EV_MAX_SIDES + k]] = 1;
    for (int u = 0; u < t->nv; u++)
        for (int v = u; v < t->nv; v++) {
            int in = ev_sparse_add(K, 2 * u, 2 * v + 1, 0.0) == 0;
            CHECK(in == share[u * t->nv + v], "pattern: pair (%d, %d) %s", u, v, in ? "extra" : "missing");
            npairs += share[u * t->nv + v];
        }
    /* entries: 3 per diagonal vertex block, 4 per off-diagonal vertex pair */
    CHECK(ev_sparse_nnz(K) == (size_t)(4 * npairs - t->nv), "nnz %zu, expected %d", ev_sparse_nnz(K),
          4 * npairs - t->nv);
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(r, 11);
    ev_sparse_zero(K);
    double *rowsum = calloc(m, sizeof *rowsum);
    for (int u = 0; u < t->nv; u++)
        for (int v = u; v < t->nv; v++) {
            if (!share[u * t->nv + v]) continue;
            for (int a = 0; a < 2; a++)
                for (int b = 0; b < 2; b++) {
                    int i = 2 * u + a, j = 2 * v + b;
                    if (u == v && b < a) continue;
                    if (i == j) continue;
                    double x = 2 * gsl_rng_uniform(r) - 1;
                    ev_sparse_add(K, i, j, x);
                    rowsum[i] += fabs(x);
                    rowsum[j] += fabs(x);
                }
        }
    for (int i = 0; i < m; i++) ev_sparse_add(K, i, i, rowsum[i] + 0.1 + gsl_rng_uniform(r));
    double *b = malloc(m * sizeof *b), *x = malloc(m * sizeof *x), *y = malloc(m * sizeof *y);
    for (int i = 0; i < m; i++) b[i] = 2 * gsl_rng_uniform(r) - 1;
    const double shifts[2] = {0.0, 0.5};
    for (int s = 0; s < 2; s++) {
        CHECK(ev_sparse_factor(K, shifts[s]) == EV_OK, "factor (shift %g): %s", shifts[s], ev_error_message());
        ev_sparse_solve(K, b, x);
        ev_sparse_mul(K, x, y);
        double res = 0, nb = 0;
        for (int i = 0; i < m; i++) {
            double d = y[i] + shifts[s] * x[i] - b[i];
            res += d * d;
            nb += b[i] * b[i];
        }
        res = sqrt(res / nb);
        fprintf(stderr, "sparse: m %d, nnz(A) %zu, nnz(L) %zu, shift %g: residual %.2g\n", m, ev_sparse_nnz(K),
                ev_sparse_nnz_L(K), shifts[s], res);
        CHECK(res <= 1e-12, "solve residual %.3g (shift %g)", res, shifts[s]);
    }
    ev_sparse_add(K, 7, 7, -3.0 * rowsum[7] - 5.0);
    CHECK(ev_sparse_factor(K, 0.0) == EV_ENOCONV, "an indefinite matrix was factored");
    free(share);
    free(rowsum);
    free(b);
    free(x);
    free(y);
    gsl_rng_free(r);
    ev_sparse_free(K);
}

/* relative residual |(A + shift I) x - b| / |b| */
static double sp_residual(const ev_sparse *K, double shift, const double *b, const double *x)
{
    const int m = ev_sparse_order(K);
    double *y = malloc(m * sizeof *y), r = 0, nb = 0;
    ev_sparse_mul(K, x, y);
    for (int i = 0; i < m; i++) {
        double d = y[i] + shift * x[i] - b[i];
        r += d * d;
        nb += b[i] * b[i];
    }
    free(y);
    return sqrt(r / nb);
}

/* random symmetric values on K's whole pattern, diagonal = dom * (sum of the
 * row's |off-diagonal|) + 0.1 + U(0,1) */
static void sp_fill(ev_sparse *K, gsl_rng *r, double dom)
{
    const int m = K->m;
    double *rs = calloc(m, sizeof *rs);
    for (int k = 0; k < m; k++)
        for (int p = K->Ap[k]; p < K->Ap[k + 1]; p++) {
            int i = K->Ai[p];
            if (i == k) continue;
            K->Ax[p] = 2 * gsl_rng_uniform(r) - 1;
            rs[i] += fabs(K->Ax[p]);
            rs[k] += fabs(K->Ax[p]);
        }
    for (int k = 0; k < m; k++) K->Ax[K->Ap[k + 1] - 1] = dom * rs[k] + 0.1 + gsl_rng_uniform(r); /* rows sorted: last is the diagonal */
    free(rs);
}

static void test_supernodal(const char *name, ev_sparse *K, int want_wide)
{
    const int m = ev_sparse_order(K);
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(r, 23);
    sp_fill(K, r, 1.0);
    /* supernode widths */
    int wmin = m, wmax = 0, Swide = 0;
    for (int S = 0; S < K->ns; S++) {
        int w = K->sfirst[S + 1] - K->sfirst[S];
        if (w < wmin) wmin = w;
        if (w > wmax) {
            wmax = w;
            Swide = S;
        }
    }
    fprintf(stderr, "%s: m %d, nnz(L) %zu, %d supernodes of widths %d .. %d, largest row count %d\n", name, m,
            ev_sparse_nnz_L(K), K->ns, wmin, wmax, K->maxnr);
    CHECK(wmax <= 64, "%s: supernode of width %d > 64", name, wmax);
    if (want_wide) CHECK(wmax == 64, "%s: no supernode of the maximal width (widest %d)", name, wmax);
    double *b = malloc(m * sizeof *b), *x = malloc(m * sizeof *x), *x2 = malloc(m * sizeof *x2);
    for (int i = 0; i < m; i++) b[i] = 2 * gsl_rng_uniform(r) - 1;
    const double shifts[2] = {0.0, 0.7};
    for (int q = 0; q < 2; q++) {
        CHECK(ev_sparse_factor(K, shifts[q]) == EV_OK, "%s: factor: %s", name, ev_error_message());
        ev_sparse_solve(K, b, x);
        double res = sp_residual(K, shifts[q], b, x);
        fprintf(stderr, "%s: shift %g: residual %.2g\n", name, shifts[q], res);
        CHECK(res <= 1e-12, "%s: residual %.3g (shift %g)", name, res, shifts[q]);
    }
    /* same bits: again, with the other kernel build, and the modified factor */
    ev_sparse_factor(K, 0.7);
    ev_sparse_solve(K, b, x2);
    CHECK(memcmp(x, x2, m * sizeof *x) == 0, "%s: two factorizations differ", name);
    int avx2 = K->avx2;
    K->avx2 = !avx2;
    if (K->avx2 && !ev_cpu_avx2()) K->avx2 = 0;
    ev_sparse_factor(K, 0.7);
    ev_sparse_solve(K, b, x2);
    CHECK(memcmp(x, x2, m * sizeof *x) == 0, "%s: the AVX2 and portable kernels differ", name);
    K->avx2 = avx2;
    int nmod = -1;
    CHECK(ev_sparse_factor_modified(K, 0.7, 1e-8, &nmod) == EV_OK && nmod == 0, "%s: modified factor: nmod %d",
          name, nmod);
    ev_sparse_solve(K, b, x2);
    CHECK(memcmp(x, x2, m * sizeof *x) == 0, "%s: modified factor differs from the plain one", name);
    /* a negative pivot at several permuted positions */
    int Kpos[4] = {0, m / 2, m - 1, K->sfirst[Swide] + (K->sfirst[Swide + 1] - K->sfirst[Swide]) / 2};
    for (int q = 0; q < 4; q++) {
        int u = K->perm[Kpos[q]];
        double a = ev_sparse_get(K, u, u);
        ev_sparse_add(K, u, u, -2.0 * a - 1.0);
        CHECK(ev_sparse_factor(K, 0.0) == EV_ENOCONV, "%s: negative pivot at position %d accepted", name, Kpos[q]);
        /* the modified factor: (A + E) x = b, E >= 0 diagonal on <= nmod unknowns */
        nmod = 0;
        CHECK(ev_sparse_factor_modified(K, 0.0, 1e-3, &nmod) == EV_OK && nmod >= 1, "%s: modified: nmod %d", name,
              nmod);
        ev_sparse_solve(K, b, x2);
        double *y = malloc(m * sizeof *y);
        ev_sparse_mul(K, x2, y);
        int nE = 0, bad = 0;
        for (int i = 0; i < m; i++) {
            double e = b[i] - y[i]; /* = E_ii x_i */
            if (fabs(e) <= 1e-10 * (1 + fabs(b[i]))) continue;
            nE++;
            if (!(e / x2[i] > 0)) bad++;
        }
        CHECK(nE <= nmod && bad == 0, "%s: modified factor: E nonzero on %d unknowns (nmod %d), %d negative", name,
              nE, nmod, bad);
        free(y);
        ev_sparse_add(K, u, u, 2.0 * a + 1.0);
        CHECK(ev_sparse_factor(K, 0.7) == EV_OK, "%s: factor after a refusal: %s", name, ev_error_message());
        ev_sparse_solve(K, b, x2);
        CHECK(memcmp(x, x2, m * sizeof *x) == 0, "%s: factor after a refusal differs", name);
    }
    free(b);
    free(x);
    free(x2);
    gsl_rng_free(r);
}

/* nx x ny torus grid with the 8 neighbours of every node, block unknowns each */
static ev_sparse *grid_pattern(int nx, int ny, int block)
{
    int n = nx * ny, *ptr = malloc((n + 1) * sizeof *ptr), *adj = malloc(8 * n * sizeof *adj);
    for (int v = 0; v < n; v++) {
        int x = v % nx, y = v / nx;
        ptr[v] = 8 * v;
        int q = 0;
        for (int dy = -1; dy <= 1; dy++)
            for (int dx = -1; dx <= 1; dx++)
                if (dx || dy) adj[8 * v + q++] = (x + dx + nx) % nx + ((y + dy + ny) % ny) * nx;
    }
    ptr[n] = 8 * n;
    ev_sparse *K = ev_sparse_alloc_graph(n, block, ptr, adj);
    free(ptr);
    free(adj);
    return K;
}

/* The model's gradient at unknowns x [m] (apical, then basal when asymmetric)
 * and height h: g [m], *gh. */
typedef struct fd_model {
    const ev_tissue *t;
    const ev_vae_params *vp;      /* NULL: projected */
    const ev_projected_params *pp;
} fd_model;

static void grad(const fd_model *md, const double *x, double h, double *g, double *gh)
{
    const ev_tissue *t = md->t;
    if (md->vp && md->vp->asymmetric) ev_vae_energy(md->vp, t, x, x + 2 * t->nv, h, g, g + 2 * t->nv, gh, NULL);
    else if (md->vp) ev_vae_energy(md->vp, t, x, NULL, h, g, NULL, gh, NULL);
    else {
        ev_projected_energy(md->pp, t, x, g);
        *gh = 0;
    }
}

/* K (order m; hcol [m], hh: the h column and corner when md has a height)
 * against differences of the gradient, column by column from x0 [m], relative
 * error (to max|diag K|, at least 1) <= tol: central (step eps) with order 2,
 * the five-point stencil (g(-2e) - 8 g(-e) + 8 g(e) - g(2e)) / 12e with order 4. */
static void check_fd(const char *name, const fd_model *md, const ev_sparse *K, const double *hcol, double hh,
                     const double *x0, double h, int order, double eps, double tol)
{
    const int m = ev_sparse_order(K), withh = md->vp != NULL, nu = m + withh;
    double *x = malloc(m * sizeof *x), *fd = calloc(nu, sizeof *fd), *g = malloc(m * sizeof *g);
    double scale = 0, maxerr = 0;
    for (int i = 0; i < m; i++) scale = fmax(scale, fabs(ev_sparse_get(K, i, i)));
    static const double off2[2] = {1, -1}, w2[2] = {0.5, -0.5};
    static const double off4[4] = {2, 1, -1, -2}, w4[4] = {-1.0 / 12, 8.0 / 12, -8.0 / 12, 1.0 / 12};
    const int ns = order == 4 ? 4 : 2;
    const double *off = order == 4 ? off4 : off2, *wt = order == 4 ? w4 : w2;
    for (int j = 0; j < nu; j++) {
        memset(fd, 0, nu * sizeof *fd);
        for (int q = 0; q < ns; q++) {
            double gh, hq = h;
            memcpy(x, x0, m * sizeof *x);
            if (j < m) x[j] += off[q] * eps;
            else hq += off[q] * eps;
            grad(md, x, hq, g, &gh);
            for (int i = 0; i < m; i++) fd[i] += wt[q] * g[i] / eps;
            if (withh) fd[m] += wt[q] * gh / eps;
        }
        for (int i = 0; i < nu; i++) {
            double an = (i < m && j < m) ? ev_sparse_get(K, i, j) : (i < m) ? hcol[i] : (j < m) ? hcol[j] : hh;
            double err = fabs(fd[i] - an) / fmax(1.0, scale);
            if (err > maxerr) maxerr = err;
            CHECK(err <= tol, "%s: H[%d][%d] FD %.10g analytic %.10g", name, i, j, fd[i], an);
        }
    }
    fprintf(stderr, "%s: Hessian vs FD (order %d, step %g) of the gradient: max error %.2g (relative to max|diag| %.3g)\n",
            name, order, eps, maxerr, scale);
    free(x);
    free(fd);
    free(g);
}

/* Two assemblies of one pattern give the same bits. */
static void check_same(const char *name, const ev_sparse *K, const ev_sparse *K2)
{
    const size_t nz = ev_sparse_nnz(K);
    size_t ndiff = 0;
    for (size_t q = 0; q < nz; q++) ndiff += ev_sparse_values((ev_sparse *)K)[q] != ev_sparse_values((ev_sparse *)K2)[q];
    CHECK(ndiff == 0 && nz == ev_sparse_nnz(K2), "%s: mapped assembly differs in %zu of %zu entries", name, ndiff, nz);
}

static void test_fd(const char *name, const ev_tissue *t, const ev_vae_params *vp, const ev_projected_params *pp,
                    double h)
{
    const int m = 2 * t->nv;
    ev_sparse *K = ev_hessian_pattern(t);
    double *hcol = calloc(m, sizeof *hcol), hh = 0;
    ev_hessian_eval(t, vp, pp, t->pos, h, K, NULL, vp ? hcol : NULL, vp ? &hh : NULL);
    { /* the cell map gives the same values as the searched assembly, bit for bit */
        ev_sparse *K2 = ev_hessian_pattern(t);
        ev_hessian_map *map = K2 ? ev_hessian_map_alloc(t, K2) : NULL;
        CHECK(map != NULL, "%s: Hessian map", name);
        if (map) {
            ev_hessian_eval(t, vp, pp, t->pos, h, K2, map, NULL, NULL);
            check_same(name, K, K2);
        }
        ev_hessian_map_free(map);
        ev_sparse_free(K2);
    }
    fd_model md = {t, vp, pp};
    check_fd(name, &md, K, hcol, hh, t->pos, h, 2, 1e-6, 1e-6);
    free(hcol);
    ev_sparse_free(K);
}

/* Asymmetric prisms: the two-layer pattern, the mapped assembly, and the
 * Hessian against differences of the full analytic gradient (ev_vae_energy). */
static void test_fd_asym(const char *name, ev_tissue *t, const ev_vae_params *vp, double h)
{
    const int nv = t->nv, m = 4 * nv;
    ev_sparse *K = ev_hessian_pattern_layers(t, 2), *K2 = ev_hessian_pattern_layers(t, 2);
    CHECK(K && K2 && ev_sparse_order(K) == m, "%s: two-layer pattern: %s", name, ev_error_message());
    if (!K || !K2) return;
    /* pattern: apical-apical, apical-basal and basal-basal pairs of vertices sharing a cell */
    int missing = 0;
    for (int c = 0; c < t->nc; c++)
        for (int j = 0; j < t->cell_n[c]; j++)
            for (int k = 0; k < t->cell_n[c]; k++) {
                int u = t->cell_v[c * EV_MAX_SIDES + j], v = t->cell_v[c * EV_MAX_SIDES + k];
                for (int la = 0; la < 2; la++)
                    for (int lb = 0; lb < 2; lb++)
                        missing += ev_sparse_index(K, 2 * (la * nv + u), 2 * (lb * nv + v) + 1) < 0;
            }
    CHECK(missing == 0, "%s: %d vertex-layer pairs missing from the pattern", name, missing);
    double *hcol = calloc(m, sizeof *hcol), hh = 0, *x0 = malloc(m * sizeof *x0);
    CHECK(ev_hessian_eval_asym(t, vp, t->pos, t->pos_basal, h, K, NULL, hcol, &hh) == EV_OK, "%s: eval", name);
    ev_hessian_map *map = ev_hessian_map_alloc_layers(t, K2, 2);
    CHECK(map != NULL, "%s: Hessian map: %s", name, ev_error_message());
    if (map) {
        ev_hessian_eval_asym(t, vp, t->pos, t->pos_basal, h, K2, map, NULL, NULL);
        check_same(name, K, K2);
    }
    memcpy(x0, t->pos, 2 * nv * sizeof *x0);
    memcpy(x0 + 2 * nv, t->pos_basal, 2 * nv * sizeof *x0);
    fd_model md = {t, vp, NULL};
    check_fd(name, &md, K, hcol, hh, x0, h, 4, 1e-3, 1e-10);
    free(hcol);
    free(x0);
    ev_hessian_map_free(map);
    ev_sparse_free(K);
    ev_sparse_free(K2);
}

/* perm of K (nnode nodes of block unknowns): a permutation moving whole nodes */
static void check_perm(const char *name, const ev_sparse *K, int nnode, int block)
{
    const int m = ev_sparse_order(K);
    CHECK(m == nnode * block, "%s: order %d, expected %d", name, m, nnode * block);
    int *seen = calloc(m, sizeof *seen), bad = 0;
    for (int q = 0; q < m; q++) {
        int u = K->perm[q];
        if (u < 0 || u >= m || seen[u]++ || K->iperm[u] != q) bad++;
        else if (q % block && u != K->perm[q - 1] + 1) bad++; /* a node's unknowns stay together, in order */
    }
    CHECK(bad == 0, "%s: perm is not a node permutation (%d bad positions)", name, bad);
    free(seen);
}

/* a graph of n nodes from an edge list (e[k][0], e[k][1]), both directions */
static ev_sparse *edge_pattern(int n, int block, int ne, const int (*e)[2])
{
    int *ptr = calloc(n + 1, sizeof *ptr), *adj = malloc((2 * ne + 1) * sizeof *adj), *c = calloc(n, sizeof *c);
    for (int k = 0; k < ne; k++) {
        ptr[e[k][0] + 1]++;
        ptr[e[k][1] + 1]++;
    }
    for (int v = 0; v < n; v++) ptr[v + 1] += ptr[v];
    for (int k = 0; k < ne; k++) {
        adj[ptr[e[k][0]] + c[e[k][0]]++] = e[k][1];
        adj[ptr[e[k][1]] + c[e[k][1]]++] = e[k][0];
    }
    ev_sparse *K = ev_sparse_alloc_graph(n, block, ptr, adj);
    free(ptr);
    free(adj);
    free(c);
    return K;
}

static void test_order(void)
{
    /* tiny graphs */
    static const int e2[][2] = {{0, 1}}, e3path[][2] = {{0, 1}, {1, 2}, {1, 2}, {1, 1}}, e3iso[][2] = {{0, 2}},
                     e3tri[][2] = {{0, 1}, {1, 2}, {2, 0}}, e7[][2] = {{0, 3}, {3, 5}, {1, 6}, {6, 1}, {4, 4}};
    struct {
        const char *name;
        int n, ne;
        const int (*e)[2];
    } g[] = {{"1 node", 1, 0, NULL},           {"2 nodes", 2, 1, e2},         {"3-path (duplicate, self loop)", 3, 4, e3path},
             {"3 nodes, 1 isolated", 3, 1, e3iso}, {"triangle", 3, 3, e3tri},  {"5 isolated nodes", 5, 0, NULL},
             {"7 nodes, 2 components, isolated", 7, 5, e7}};
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(r, 31);
    for (size_t k = 0; k < sizeof g / sizeof g[0]; k++)
        for (int block = 1; block <= 2; block++) {
            ev_sparse *K = edge_pattern(g[k].n, block, g[k].ne, g[k].e);
            CHECK(K != NULL, "%s: alloc: %s", g[k].name, ev_error_message());
            if (!K) continue;
            check_perm(g[k].name, K, g[k].n, block);
            const int m = ev_sparse_order(K);
            sp_fill(K, r, 1.0);
            double b[16], x[16];
            for (int i = 0; i < m; i++) b[i] = 2 * gsl_rng_uniform(r) - 1;
            CHECK(ev_sparse_factor(K, 0.0) == EV_OK, "%s: factor: %s", g[k].name, ev_error_message());
            ev_sparse_solve(K, b, x);
            double res = sp_residual(K, 0.0, b, x);
            CHECK(res <= 1e-12, "%s (block %d): residual %.3g", g[k].name, block, res);
            ev_sparse_free(K);
        }
    gsl_rng_free(r);

    /* a Hessian against the dense Cholesky solve */
    ev_tissue *t = rx_disordered(6, 6, 0.12, 0.0, 0.37, 0.61, 5);
    ev_sparse *K = ev_hessian_pattern(t);
    CHECK(K != NULL, "6x6 pattern: %s", ev_error_message());
    check_perm("6x6 tissue", K, t->nv, 2);
    const int m = ev_sparse_order(K);
    ev_projected_params pp = {.kA = 100, .p0 = 3.9};
    ev_hessian_eval(t, NULL, &pp, t->pos, 0.0, K, NULL, NULL, NULL);
    double dmax = 0;
    for (int i = 0; i < m; i++) dmax = fmax(dmax, fabs(ev_sparse_get(K, i, i)));
    /* twice the first shift 1e-3 max|diag| 2^k at which the sparse factor exists */
    double shift = 1e-3 * dmax;
    while (ev_sparse_factor(K, shift) != EV_OK && shift < dmax) shift *= 2.0;
    shift *= 2.0;
    gsl_set_error_handler_off();
    gsl_matrix *A = gsl_matrix_alloc(m, m);
    gsl_vector *bv = gsl_vector_alloc(m), *xv = gsl_vector_alloc(m);
    for (int i = 0; i < m; i++) {
        for (int j = 0; j < m; j++) gsl_matrix_set(A, i, j, ev_sparse_get(K, i, j) + (i == j ? shift : 0.0));
        gsl_vector_set(bv, i, sin(1.0 + 0.37 * i));
    }
    CHECK(gsl_linalg_cholesky_decomp1(A) == 0, "6x6 Hessian + shift is not positive definite (dense)");
    gsl_linalg_cholesky_solve(A, bv, xv);
    double *x = malloc(m * sizeof *x), dx = 0, nx = 0;
    CHECK(ev_sparse_factor(K, shift) == EV_OK, "6x6 Hessian: factor: %s", ev_error_message());
    ev_sparse_solve(K, bv->data, x);
    for (int i = 0; i < m; i++) {
        dx = fmax(dx, fabs(x[i] - gsl_vector_get(xv, i)));
        nx = fmax(nx, fabs(gsl_vector_get(xv, i)));
    }
    fprintf(stderr, "order: 6x6 Hessian + %.3g I: sparse vs dense solve %.2g (relative)\n", shift, dx / nx);
    CHECK(dx <= 1e-12 * nx, "6x6 Hessian: sparse and dense solves differ by %.3g (max |x| %.3g)", dx, nx);
    free(x);
    gsl_matrix_free(A);
    gsl_vector_free(bv);
    gsl_vector_free(xv);
    ev_sparse_free(K);
    ev_tissue_free(t);

    /* 32x32 tissue: fill and the same order twice */
    t = rx_disordered(32, 32, 0.1, 0.0, 0.21, 0.43, 9);
    K = ev_hessian_pattern(t);
    ev_sparse *K2 = ev_hessian_pattern(t);
    CHECK(K && K2, "32x32 pattern: %s", ev_error_message());
    check_perm("32x32 tissue", K, t->nv, 2);
    const int m2 = ev_sparse_order(K);
    fprintf(stderr, "order: 32x32 tissue: m %d, nnz(L) %zu (%.1f m)\n", m2, ev_sparse_nnz_L(K),
            (double)ev_sparse_nnz_L(K) / m2);
    CHECK(ev_sparse_nnz_L(K) <= (size_t)110 * m2, "32x32 tissue: nnz(L) %zu > 110 m", ev_sparse_nnz_L(K));
    CHECK(memcmp(K->perm, K2->perm, m2 * sizeof *K->perm) == 0, "32x32 tissue: two allocations order differently");
    ev_sparse_free(K);
    ev_sparse_free(K2);
    ev_tissue_free(t);
}

/* Free box: the relaxer's bordered Hessian at its unknowns (positions scaled
 * by lambda = exp(sigma), h scaled by hfac) against central differences of
 * its gradient. */
static void test_fd_box(const char *name, const ev_tissue *t, const ev_vae_params *vp, double sigma, double hfac)
{
    ev_relax_params p = rx_params(EV_MODEL_VAE, vp->S0, vp->gamma);
    p.vae = *vp;
    p.free_box = 1;
    p.xi = 0.93;
    p.method = EV_MIN_NEWTON;
    ev_minimize_defaults(EV_MIN_NEWTON, &p.mopts);
    ev_relax *r = ev_relax_alloc(t, &p);
    CHECK(r != NULL, "%s: relaxer: %s", name, ev_error_message());
    if (!r) return;
    const int n = (int)r->ndof, m = (int)(2 * r->npair), k = n - m;
    CHECK(k == 2 && r->is == (size_t)m + 1, "%s: %d collective unknowns", name, k);
    double f, *g = malloc(n * sizeof *g), *x0 = malloc(n * sizeof *x0), *x = malloc(n * sizeof *x);
    double *gp = malloc(n * sizeof *gp), *gm = malloc(n * sizeof *gm), *B = malloc(2 * m * sizeof *B), D[4];
    CHECK(ev_relax_gradient(r, &f, g) == EV_OK, "%s: gradient: %s", name, ev_error_message());
    memcpy(x0, r->x, n * sizeof *x0);
    x0[r->ih] *= hfac;
    x0[r->is] = sigma * r->sq;
    CHECK(ev_relax_eval(r, x0, &f, g, B, D) == EV_OK, "%s: Hessian: %s", name, ev_error_message());
    CHECK(D[1] == D[2], "%s: D not symmetric", name);
    double scale = fmax(fabs(D[0]), fabs(D[3])), maxerr = 0;
    for (int i = 0; i < m; i++) scale = fmax(scale, fabs(ev_sparse_get(r->K, i, i)));
    const double eps = 1e-6;
    int bad = 0;
    for (int j = 0; j < n; j++) {
        memcpy(x, x0, n * sizeof *x);
        x[j] += eps;
        ev_relax_eval(r, x, &f, gp, NULL, NULL);
        x[j] -= 2 * eps;
        ev_relax_eval(r, x, &f, gm, NULL, NULL);
        for (int i = 0; i < n; i++) {
            double fd = (gp[i] - gm[i]) / (2 * eps);
            double an = (i < m && j < m) ? ev_sparse_get(r->K, i, j)
                        : (i < m)        ? B[(j - m) * m + i]
                        : (j < m)        ? B[(i - m) * m + j]
                                         : D[(i - m) * 2 + (j - m)];
            double err = fabs(fd - an) / fmax(1.0, scale);
            if (err > maxerr) maxerr = err;
            if (err > 1e-7 && bad++ < 5) CHECK(0, "%s: H[%d][%d] FD %.10g analytic %.10g", name, i, j, fd, an);
        }
    }
    CHECK(bad == 0, "%s: %d entries off by more than 1e-7", name, bad);
    fprintf(stderr, "%s: free-box Hessian vs FD of the gradient: max error %.2g (relative to max|diag| %.3g), "
                    "D = [%.6g %.6g; %.6g]\n", name, maxerr, scale, D[0], D[1], D[3]);
    free(g);
    free(x0);
    free(x);
    free(gp);
    free(gm);
    free(B);
    ev_relax_free(r);
}

int main(void)
{
    ev_tissue *t = rx_disordered(6, 6, 0.12, 0.0, 0.37, 0.61, 5);
    CHECK(ev_tissue_validate(t) == EV_OK, "tissue invalid: %s", ev_error_message());
    if (!t->edge_v) ev_tissue_build_edges(t);
    /* at a non-unit mean area, so that no term vanishes */
    for (int i = 0; i < 2 * t->nv; i++) t->pos[i] *= 0.93;
    t->box[0] *= 0.93;
    t->box[1] *= 0.93;
    test_sparse(t);
    ev_vae_params vp = {.S0 = 5.8, .gamma = 0.4, .kV = 100, .kh = 0.7, .h0 = 1.3, .kP = 0.8, .L0 = 3.5};
    test_fd("vae (all terms)", t, &vp, NULL, 1.1);
    ev_vae_params v0 = {.S0 = 5.7, .gamma = -0.3, .kV = 10, .h0 = 1};
    test_fd("vae (kV, S0, gamma)", t, &v0, NULL, 0.8);
    ev_projected_params pp = {.kA = 100, .p0 = 3.75};
    test_fd("projected", t, NULL, &pp, 0);
    test_fd_box("free box (all terms)", t, &vp, 0.07, 1.1);
    test_fd_box("free box (kV, S0, gamma)", t, &v0, -0.05, 0.9);
    ev_vae_params vb = {.S0 = 5.85, .gamma = 0.15, .kV = 10000, .h0 = 1};
    test_fd_box("free box (kV 1e4, S0 5.85)", t, &vb, 0.03, 1.02);
    ev_vae_params vc = {.S0 = 5.4, .gamma = -0.2, .kV = 100, .kh = 2.0, .h0 = 0.8, .kP = 0.3, .L0 = 3.9};
    test_fd_box("free box (S0 5.4, kh, kP)", t, &vc, -0.1, 1.0);
    {
        ev_tissue *ta = rx_disordered(5, 6, 0.1, 0.12, 0.41, 0.67, 13);
        CHECK(ta && ev_tissue_validate(ta) == EV_OK, "asymmetric tissue invalid: %s", ev_error_message());
        if (!ta->edge_v) ev_tissue_build_edges(ta);
        ev_vae_params va = {.S0 = 5.8, .gamma = 0.4, .kV = 100, .kh = 0.7, .h0 = 1.3, .kP = 0.8, .L0 = 3.5,
                            .asymmetric = 1};
        test_fd_asym("asymmetric vae (all terms)", ta, &va, 1.1);
        ev_tissue_free(ta);
    }
    ev_sparse *K = ev_hessian_pattern(t);
    test_supernodal("supernodal 6x6 tissue", K, 0);
    ev_sparse_free(K);
    ev_tissue_free(t);
    t = rx_disordered(32, 32, 0.1, 0.0, 0.21, 0.43, 9);
    CHECK(t && ev_tissue_validate(t) == EV_OK, "32x32 tissue invalid: %s", ev_error_message());
    K = ev_hessian_pattern(t);
    CHECK(K != NULL, "32x32 pattern: %s", ev_error_message());
    test_supernodal("supernodal 32x32 tissue", K, 1);
    ev_sparse_free(K);
    ev_tissue_free(t);
    K = grid_pattern(23, 19, 1);
    test_supernodal("supernodal grid 23x19 block 1", K, 0);
    ev_sparse_free(K);
    K = grid_pattern(17, 13, 3);
    test_supernodal("supernodal grid 17x13 block 3", K, 1);
    ev_sparse_free(K);
    test_order();
    return ev_test_finish("test_hessian");
}
