/* ev_sparse numeric factorization (left-looking supernodal Cholesky with
 * dense kernels) and the solve; see sparse_impl.h for the storage.
 *
 * Supernode S is assembled from A (+ shift on its diagonal), then updated by
 * every earlier supernode d whose rows meet S's columns: C = L_d[r,:] L_d[c,:]^T
 * (r = d's rows from the first one in S to the end, c = those inside S),
 * computed into a dense buffer by a register-blocked kernel and subtracted
 * through the row map. Then its dense block is factored column by column.
 * The supernodes waiting to update S are kept in linked lists (head/next,
 * pos = the first row not yet used), as in every left-looking code.
 *
 * Rounding: every entry of every update is one sequential sum over the
 * inner index (products rounded, then added; no fused multiply-add), so the
 * AVX2 build of the kernels (chosen at run time) and the portable build give
 * the same bits, and the result depends only on the input. */
#include "sparse_impl.h"

#include "ev_error.h"

#include <math.h>
#include <string.h>

typedef double ev_v4d __attribute__((vector_size(32)));

#define LD4(p) __extension__({ ev_v4d v_; memcpy(&v_, (p), sizeof v_); v_; })
#define ST4(p, v) do { ev_v4d v_ = (v); memcpy((p), &v_, sizeof v_); } while (0)

/* C[i + j ldc] = sum_{t<k} A[i + t lda] A[j + t lda] for j < n2 (rounded up
 * to 4) and i from 8 floor(j/8) to n1 (rounded up to 8): the lower part of
 * the product of A's rows [0, n1) with its rows [0, n2). Rows beyond n1 or
 * n2 are read (up to 7 doubles past the last column's n1-th row) and give
 * entries the caller ignores. ldc >= n1 rounded up to 8. */
static inline __attribute__((always_inline)) void syrk_body(int n1, int n2, int k, const double *A, int lda,
                                                            double *C, int ldc)
{
    for (int j = 0; j < n2; j += 4) {
        const double *B = A + j;
        for (int i = (j / 8) * 8; i < n1; i += 8) {
            ev_v4d c00 = {0}, c01 = {0}, c02 = {0}, c03 = {0}, c10 = {0}, c11 = {0}, c12 = {0}, c13 = {0};
            const double *a = A + i, *b = B;
            for (int t = 0; t < k; t++, a += lda, b += lda) {
                ev_v4d a0 = LD4(a), a1 = LD4(a + 4);
                double b0 = b[0], b1 = b[1], b2 = b[2], b3 = b[3];
                c00 += a0 * b0;
                c10 += a1 * b0;
                c01 += a0 * b1;
                c11 += a1 * b1;
                c02 += a0 * b2;
                c12 += a1 * b2;
                c03 += a0 * b3;
                c13 += a1 * b3;
            }
            double *c = C + i + (size_t)j * ldc;
            ST4(c, c00);
            ST4(c + 4, c10);
            ST4(c + ldc, c01);
            ST4(c + ldc + 4, c11);
            ST4(c + 2 * ldc, c02);
            ST4(c + 2 * ldc + 4, c12);
            ST4(c + 3 * ldc, c03);
            ST4(c + 3 * ldc + 4, c13);
        }
    }
}

/* Factor the dense nr x w block X (column-major, ld nr) in place: the
 * leading w x w block becomes its Cholesky factor (lower), the rows below
 * are multiplied by its inverse transpose. By panels of 8 columns: the
 * panel's rows from its first column down get the product with all earlier
 * columns (syrk_body into C, [(nr + 8) x 8]), then inside the panel column j
 * gets axpys from its earlier panel columns, then the pivot rule. Returns
 * the failing column or -1; *nmod counts modified pivots. */
static inline __attribute__((always_inline)) int dense_body(int nr, int w, double *X, double delta, int *nmod,
                                                            double *dfail, double *C)
{
    for (int jb = 0; jb < w; jb += 8) {
        const int je = jb + 8 < w ? jb + 8 : w, n1 = nr - jb, ldc = (n1 + 7) & ~7;
        if (jb > 0) {
            syrk_body(n1, je - jb, jb, X + jb, nr, C, ldc);
            for (int jj = 0; jj < je - jb; jj++) {
                double *xc = X + (size_t)(jb + jj) * nr + jb;
                const double *cc = C + (size_t)jj * ldc;
                int i = jj;
                for (; i + 4 <= n1; i += 4) ST4(xc + i, LD4(xc + i) - LD4(cc + i));
                for (; i < n1; i++) xc[i] -= cc[i];
            }
        }
        for (int j = jb; j < je; j++) {
            double *xj = X + (size_t)j * nr;
            const int n = nr - j;
            for (int t = jb; t < j; t++) {
                const double *xt = X + (size_t)t * nr + j;
                const double a = xt[0];
                double *y = xj + j;
                int i = 0;
                for (; i + 4 <= n; i += 4) ST4(y + i, LD4(y + i) - LD4(xt + i) * a);
                for (; i < n; i++) y[i] -= xt[i] * a;
            }
            double d = xj[j];
            if (delta > 0.0 && !(d >= delta)) { /* modified factor: pivot max(|d|, delta) */
                d = isfinite(d) ? fmax(fabs(d), delta) : delta;
                (*nmod)++;
            }
            if (!(d > 0.0)) {
                *dfail = d;
                return j;
            }
            const double r = sqrt(d), inv = 1.0 / r;
            xj[j] = r;
            double *y = xj + j + 1;
            int i = 0;
            for (; i + 4 <= n - 1; i += 4) ST4(y + i, LD4(y + i) * inv);
            for (; i < n - 1; i++) y[i] *= inv;
        }
    }
    return -1;
}

static void syrk_generic(int n1, int n2, int k, const double *A, int lda, double *C, int ldc)
{
    syrk_body(n1, n2, k, A, lda, C, ldc);
}
static int dense_generic(int nr, int w, double *X, double delta, int *nmod, double *dfail, double *C)
{
    return dense_body(nr, w, X, delta, nmod, dfail, C);
}
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
__attribute__((target("avx2"))) static void syrk_avx2(int n1, int n2, int k, const double *A, int lda, double *C,
                                                      int ldc)
{
    syrk_body(n1, n2, k, A, lda, C, ldc);
}
__attribute__((target("avx2"))) static int dense_avx2(int nr, int w, double *X, double delta, int *nmod,
                                                      double *dfail, double *C)
{
    return dense_body(nr, w, X, delta, nmod, dfail, C);
}
#else
#define syrk_avx2 syrk_generic
#define dense_avx2 dense_generic
#endif

int ev_sparse_factor_numeric(ev_sparse *s, double shift, double delta, int *nmod)
{
    int nm = 0;
    if (nmod) *nmod = 0;
    const int ns = s->ns;
    const int *rows = s->rows, *rowp = s->rowp, *sfirst = s->sfirst;
    int *map = s->map, *rel = s->rel, *head = s->head, *next = s->next, *pos = s->pos;
    double *C = s->C;
    void (*syrk)(int, int, int, const double *, int, double *, int) = s->avx2 ? syrk_avx2 : syrk_generic;
    int (*dense)(int, int, double *, double, int *, double *, double *) = s->avx2 ? dense_avx2 : dense_generic;
    for (int S = 0; S < ns; S++) head[S] = -1;
    for (int S = 0; S < ns; S++) {
        const int f = sfirst[S], l = sfirst[S + 1], w = l - f, nr = rowp[S + 1] - rowp[S];
        const int *R = rows + rowp[S];
        double *X = s->Lx + s->lxp[S];
        /* assemble A + shift I */
        memset(X, 0, (size_t)nr * (size_t)w * sizeof *X);
        for (int q = s->ap[S]; q < s->ap[S + 1]; q++) X[s->adst[q]] = s->Ax[s->asrc[q]];
        for (int j = 0; j < w; j++) X[(size_t)j * nr + j] += shift;
        for (int i = 0; i < nr; i++) map[R[i]] = i;
        /* updates from the waiting supernodes */
        for (int d = head[S], dn; d >= 0; d = dn) {
            dn = next[d];
            const int nrd = rowp[d + 1] - rowp[d], wd = sfirst[d + 1] - sfirst[d], p0 = pos[d];
            const int *Rd = rows + rowp[d];
            int p1 = p0;
            while (p1 < nrd && Rd[p1] < l) p1++;
            const int n1 = nrd - p0, n2 = p1 - p0, ldc = (n1 + 7) & ~7;
            syrk(n1, n2, wd, s->Lx + s->lxp[d] + p0, nrd, C, ldc);
            int contiguous = 1; /* d's rows are consecutive rows of S */
            for (int ii = 0; ii < n1; ii++) {
                rel[ii] = map[Rd[p0 + ii]];
                contiguous &= rel[ii] == rel[0] + ii;
            }
            for (int jj = 0; jj < n2; jj++) {
                double *xc = X + (size_t)(Rd[p0 + jj] - f) * nr;
                const double *cc = C + (size_t)jj * ldc;
                if (contiguous) {
                    double *xr = xc + rel[0];
                    for (int ii = jj; ii < n1; ii++) xr[ii] -= cc[ii];
                } else
                    for (int ii = jj; ii < n1; ii++) xc[rel[ii]] -= cc[ii];
            }
            pos[d] = p1;
            if (p1 < nrd) {
                int T = s->colsup[Rd[p1]];
                next[d] = head[T];
                head[T] = d;
            }
        }
        double dfail = 0.0;
        int jf = dense(nr, w, X, delta, &nm, &dfail, C);
        if (nmod) *nmod = nm;
        if (jf >= 0)
            return ev_error_set(EV_ENOCONV, "matrix not positive definite (pivot %d of %d: %g)", f + jf, s->m,
                                dfail);
        if (nr > w) {
            int T = s->colsup[R[w]];
            pos[S] = w;
            next[S] = head[T];
            head[T] = S;
        }
    }
    return EV_OK;
}

/* The triangular solves with the supernodal factor, in place on y [m] (the
 * permuted right-hand side), t [maxnr + 8] scratch. Each supernode works on
 * dense pieces: its w x w diagonal block (a dense triangular solve on the
 * contiguous y[f .. f+w)) and its nr - w rows below, whose update
 * (forward: y[R[i]] -= sum_j X[i,j] y_j, one sum per row accumulated over j
 * in order; backward: y_j -= sum_i X[i,j] y[R[i]], gathered, four partial
 * sums i mod 4 added as (s0 + s1) + (s2 + s3) + tail) is a dense
 * matrix-vector product. The order of every sum is fixed by this code, so the
 * AVX2 and portable builds give the same bits. */
static inline __attribute__((always_inline)) void solve_body(const ev_sparse *s, double *y, double *t)
{
    const int ns = s->ns;
    for (int S = 0; S < ns; S++) { /* L y = Pb */
        const int f = s->sfirst[S], w = s->sfirst[S + 1] - f, nr = s->rowp[S + 1] - s->rowp[S], nb = nr - w;
        const int *R = s->rows + s->rowp[S] + w;
        const double *X = s->Lx + s->lxp[S];
        double *yS = y + f;
        for (int j = 0; j < w; j++) {
            const double *xj = X + (size_t)j * nr;
            const double yj = yS[j] / xj[j];
            yS[j] = yj;
            for (int i = j + 1; i < w; i++) yS[i] -= xj[i] * yj;
        }
        if (nb <= 0) continue;
        memset(t, 0, (size_t)nb * sizeof *t);
        for (int j = 0; j < w; j++) {
            const double *xb = X + (size_t)j * nr + w;
            const double yj = yS[j];
            int i = 0;
            for (; i + 4 <= nb; i += 4) ST4(t + i, LD4(t + i) + LD4(xb + i) * yj);
            for (; i < nb; i++) t[i] += xb[i] * yj;
        }
        for (int i = 0; i < nb; i++) y[R[i]] -= t[i];
    }
    for (int S = ns - 1; S >= 0; S--) { /* L^T z = y */
        const int f = s->sfirst[S], w = s->sfirst[S + 1] - f, nr = s->rowp[S + 1] - s->rowp[S], nb = nr - w;
        const int *R = s->rows + s->rowp[S] + w;
        const double *X = s->Lx + s->lxp[S];
        double *yS = y + f;
        for (int i = 0; i < nb; i++) t[i] = y[R[i]];
        for (int j = w - 1; j >= 0; j--) {
            const double *xj = X + (size_t)j * nr, *xb = xj + w;
            ev_v4d acc = {0};
            int i = 0;
            for (; i + 4 <= nb; i += 4) acc += LD4(xb + i) * LD4(t + i);
            double tail = 0.0;
            for (; i < nb; i++) tail += xb[i] * t[i];
            double yj = yS[j] - ((acc[0] + acc[1]) + (acc[2] + acc[3]) + tail);
            for (int q = j + 1; q < w; q++) yj -= xj[q] * yS[q];
            yS[j] = yj / xj[j];
        }
    }
}

static void solve_generic(const ev_sparse *s, double *y, double *t) { solve_body(s, y, t); }
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
__attribute__((target("avx2"))) static void solve_avx2(const ev_sparse *s, double *y, double *t)
{
    solve_body(s, y, t);
}
#else
#define solve_avx2 solve_generic
#endif

void ev_sparse_solve(ev_sparse *s, const double *b, double *x)
{
    const int m = s->m;
    double *y = s->w;
    for (int k = 0; k < m; k++) y[k] = b[s->perm[k]];
    if (s->avx2) solve_avx2(s, y, s->C);
    else solve_generic(s, y, s->C);
    for (int k = 0; k < m; k++) x[s->perm[k]] = y[k];
}
