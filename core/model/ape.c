/* ev_ape — see ev_ape.h.
 *
 * Each pass has a scalar element function (the reference, used for the
 * remainders and on processors without SIMD) and, on x86-64, SSE2 (always
 * present there) and AVX2 (chosen at run time) loops that perform exactly
 * the same IEEE operations lane by lane. */
#include "ev_ape.h"

#include "ev_cpu.h"
#include "ev_error.h"

#include <limits.h>
#include <stdint.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#if defined(__x86_64__) && defined(__SSE2__) && (defined(__GNUC__) || defined(__clang__))
#define APE_X86 1
#include <immintrin.h>
#else
#define APE_X86 0
#endif

#define S EV_MAX_SIDES
/* Spare rows per block beyond its largest cell when the table is laid out:
 * a T1 changes side counts by +-1, so most T1s fit in place. */
#define SIDE_SLACK 1

/* Position of side j of cell c in the side table. */
static inline int side_offset(const ev_ape_work *w, int c, int j) { return w->boff[c >> 2] + j * 4 + (c & 3); }

/* Rows (sides) that block b of the table has room for. */
static inline int block_cap(const ev_ape_work *w, int b) { return (w->boff[b + 1] - w->boff[b]) / 4; }

/* Code of the side entry that holds zeros (cell sides beyond cell_n). */
static inline int zero_entry(const ev_ape_work *w) { return 4 * w->ne; }

static inline int nblocks(int nc) { return (nc + 3) / 4; }

/* ---- scalar element functions ---- */

/* Minimum image of one component; a single branch when |x| < 1.5 L (wrapped
 * positions), the general formula otherwise. */
static inline double min_image1(double x, double L)
{
    double h = 0.5 * L;
    if (x > h) {
        x -= L;
        if (x > h) x -= L * nearbyint(x / L);
    } else if (x < -h) {
        x += L;
        if (x < -h) x -= L * nearbyint(x / L);
    }
    return x;
}

void ev_ape_edge_vector1(const ev_tissue *t, const double *p, ev_ape_work *w, int e)
{
    int a = t->edge_v[2 * e], b = t->edge_v[2 * e + 1];
    double dx = min_image1(p[2 * b] - p[2 * a], t->box[0]);
    double dy = min_image1(p[2 * b + 1] - p[2 * a + 1], t->box[1]);
    double l = sqrt(dx * dx + dy * dy);
    double *r = w->es + 4 * (size_t)e;
    r[0] = dx;
    r[1] = dy;
    r[2] = r[3] = l;
}

/* Area and perimeter of cell c from its side entries. */
static inline void cell1(const ev_ape_work *w, int c, int n)
{
    const int *q = w->sidx + side_offset(w, c, 0);
    double X = 0.0, Y = 0.0, A = 0.0, P = 0.0;
    for (int j = 0; j < n; j++, q += 4) {
        const double *s = w->es + (*q & ~1);
        double sx = s[0], sy = s[1];
        if (*q & 1) { /* the right cell's side: -d_e */
            sx = -sx;
            sy = -sy;
        }
        A += X * sy - Y * sx;
        X += sx;
        Y += sy;
        P += s[2];
    }
    w->area[c] = 0.5 * A;
    w->perim[c] = P;
    w->ap[2 * c] = w->area[c];
    w->ap[2 * c + 1] = P;
}

/* Constants of pass 3, computed once per call exactly as the formulas say. */
typedef struct grad_const {
    double kAh;  /* (2 kA) / 2: c_L - c_R over 2 = kAh (A_L - A_R) */
    double P02;  /* 2 P0 */
} grad_const;

static inline grad_const grad_const_make(const ev_ape_params *par)
{
    grad_const k;
    double kA2 = 2.0 * par->kA;
    k.kAh = 0.5 * kA2;
    k.P02 = 2.0 * par->P0;
    return k;
}

/* Pass 3 for edge e. */
static inline void contrib1(const ev_tissue *t, const grad_const *k, const double *tension, ev_ape_work *w, int e)
{
    int cl = t->edge_c[2 * e], cr = t->edge_c[2 * e + 1];
    double T = 2.0 * (w->perim[cl] + w->perim[cr] - k->P02);
    if (tension) T += tension[e];
    double ca = k->kAh * (w->area[cl] - w->area[cr]); /* (c_L - c_R)/2 */
    const double *r = w->es + 4 * (size_t)e;
    double dx = r[0], dy = r[1], l = r[2];
    double s = l > 0.0 ? T / l : 0.0;
    double ux = s * dx, uy = s * dy;    /* T u */
    double rx = ca * dy, ry = -ca * dx; /* (c_L - c_R)/2 rot(d) */
    double *g = w->contrib + 4 * (size_t)e;
    g[0] = rx - ux;
    g[1] = ry - uy;
    g[2] = rx + ux;
    g[3] = ry + uy;
}

/* Pass 4 for vertex v: its gradient (gx, gy). */
static inline void vertex1(const ev_ape_work *w, int v, double *gx, double *gy)
{
    double x = 0.0, y = 0.0;
    for (int k = w->vh_off[v]; k < w->vh_off[v + 1]; k++) {
        const double *g = w->contrib + w->vh[k];
        x += g[0];
        y += g[1];
    }
    *gx = x;
    *gy = y;
}

static inline double wrap_once(double x, double L)
{
    if (x < 0) x += L;
    else if (x >= L) x -= L;
    return x;
}

/* ---- x86-64 kernels ---- */
#if APE_X86

/* The second stage of min_image1 for a component x already moved by +-L once. */
static inline double min_image_rest(double x, double L)
{
    if (x > 0.5 * L || x < -0.5 * L) x -= L * nearbyint(x / L);
    return x;
}

/* Minimum image of a (dx, dy) pair: the first correction (+-L) without a
 * branch; the general formula for components still outside (rare). */
static inline __m128d min_image2(__m128d d, __m128d L, __m128d H, __m128d NH, __m128d NL, const double box[2])
{
    __m128d o = _mm_or_pd(_mm_and_pd(_mm_cmpgt_pd(d, H), L), _mm_and_pd(_mm_cmplt_pd(d, NH), NL));
    d = _mm_sub_pd(d, o); /* x - L, x - (-L) = x + L, or x - 0 = x */
    if (__builtin_expect(_mm_movemask_pd(_mm_or_pd(_mm_cmpgt_pd(d, H), _mm_cmplt_pd(d, NH))), 0)) {
        double v[2];
        _mm_storeu_pd(v, d);
        for (int i = 0; i < 2; i++) v[i] = min_image_rest(v[i], box[i]);
        d = _mm_loadu_pd(v);
    }
    return d;
}

/* Side entry of edge e from (dx, dy) and lane `hi` of a length pair. */
static inline void side_store2(double *es, int e, __m128d d, __m128d l, int hi)
{
    double *r = es + 4 * (size_t)e;
    _mm_storeu_pd(r, d);
    _mm_storeu_pd(r + 2, hi ? _mm_unpackhi_pd(l, l) : _mm_unpacklo_pd(l, l));
}

/* Append the edges in [e0, e1) with l_e < lth to the list. */
static int list_short(const ev_ape_work *w, int e0, int e1, double lth, int *list, int n)
{
    for (int e = e0; e < e1; e++)
        if (ev_ape_edge_len(w, e) < lth) list[n++] = e;
    return n;
}

/* Edges [0, ne rounded down to even): vectors, lengths, side table, short list. */
static int edges_sse2(const ev_tissue *t, const double *p, ev_ape_work *w, double lth, int *shortlist, int *nshort)
{
    const ptrdiff_t *ev = w->pv;
    const __m128d L = _mm_loadu_pd(t->box), H = _mm_mul_pd(_mm_set1_pd(0.5), L);
    const __m128d NH = _mm_sub_pd(_mm_setzero_pd(), H), NL = _mm_sub_pd(_mm_setzero_pd(), L);
    const __m128d LT = _mm_set1_pd(lth);
    double *restrict es = w->es;
    int e = 0, ns = *nshort, ne = t->ne;
    unsigned m = 0;
    for (; e + 1 < ne; e += 2) {
        const ptrdiff_t *v = ev + 2 * e;
        __m128d d0 = _mm_sub_pd(_mm_loadu_pd(p + v[1]), _mm_loadu_pd(p + v[0]));
        __m128d d1 = _mm_sub_pd(_mm_loadu_pd(p + v[3]), _mm_loadu_pd(p + v[2]));
        d0 = min_image2(d0, L, H, NH, NL, t->box);
        d1 = min_image2(d1, L, H, NH, NL, t->box);
        __m128d q0 = _mm_mul_pd(d0, d0), q1 = _mm_mul_pd(d1, d1);
        __m128d l = _mm_sqrt_pd(_mm_add_pd(_mm_unpacklo_pd(q0, q1), _mm_unpackhi_pd(q0, q1)));
        side_store2(es, e, d0, l, 0);
        side_store2(es, e + 1, d1, l, 1);
        m |= (unsigned)_mm_movemask_pd(_mm_cmplt_pd(l, LT)) << (e & 31);
        if ((e & 31) == 30 && m) { /* short edges among the last 32 */
            if (shortlist) ns = list_short(w, e - 30, e + 2, lth, shortlist, ns);
            m = 0;
        }
    }
    if (m && shortlist) ns = list_short(w, e & ~31, e, lth, shortlist, ns);
    *nshort = ns;
    return e;
}

/* Cells in pairs (half blocks). Returns the first cell not done. */
static int cells_sse2(const ev_tissue *t, ev_ape_work *w)
{
    const __m128d half = _mm_set1_pd(0.5);
    int c = 0;
    const double *es = w->es;
    for (; c + 1 < t->nc; c += 2) {
        int n0 = t->cell_n[c], n1 = t->cell_n[c + 1], n = n0 > n1 ? n0 : n1;
        const int *q = w->sidx + side_offset(w, c, 0);
        __m128d X = _mm_setzero_pd(), Y = X, A = X, P = X;
        for (int j = 0; j < n; j++, q += 4) {
            const double *r0 = es + (q[0] & ~1), *r1 = es + (q[1] & ~1);
            /* sign bits of the two sides (code bit 0 -> bit 63) */
            __m128d sg = _mm_castsi128_pd(_mm_slli_epi64(_mm_set_epi64x(q[1], q[0]), 63));
            __m128d v0 = _mm_loadu_pd(r0), v1 = _mm_loadu_pd(r1);
            __m128d sx = _mm_xor_pd(_mm_unpacklo_pd(v0, v1), sg), sy = _mm_xor_pd(_mm_unpackhi_pd(v0, v1), sg);
            A = _mm_add_pd(A, _mm_sub_pd(_mm_mul_pd(X, sy), _mm_mul_pd(Y, sx)));
            X = _mm_add_pd(X, sx);
            Y = _mm_add_pd(Y, sy);
            P = _mm_add_pd(P, _mm_unpacklo_pd(_mm_load_sd(r0 + 2), _mm_load_sd(r1 + 2)));
        }
        _mm_storeu_pd(w->area + c, _mm_mul_pd(half, A));
        _mm_storeu_pd(w->perim + c, P); /* no ap: only the AVX2 passes, which run together, use it */
    }
    return c;
}

/* Pass 3 for edge pairs. Returns the first edge not done. */
static int contrib_sse2(const ev_tissue *t, const grad_const *k, const double *tension, ev_ape_work *w)
{
    const int *ec = t->edge_c;
    const double *area = w->area, *perim = w->perim;
    const __m128d two = _mm_set1_pd(2.0), P02 = _mm_set1_pd(k->P02), kAh = _mm_set1_pd(k->kAh);
    const __m128d zero = _mm_setzero_pd(), sign = _mm_set1_pd(-0.0);
    int e = 0;
    for (; e + 1 < t->ne; e += 2) {
        const int *c = ec + 2 * e; /* cl0 cr0 cl1 cr1 */
        __m128d pl = _mm_set_pd(perim[c[2]], perim[c[0]]), pr = _mm_set_pd(perim[c[3]], perim[c[1]]);
        __m128d al = _mm_set_pd(area[c[2]], area[c[0]]), ar = _mm_set_pd(area[c[3]], area[c[1]]);
        __m128d T = _mm_mul_pd(two, _mm_sub_pd(_mm_add_pd(pl, pr), P02));
        if (tension) T = _mm_add_pd(T, _mm_loadu_pd(tension + e));
        __m128d ca = _mm_mul_pd(kAh, _mm_sub_pd(al, ar));
        const double *r = w->es + 4 * (size_t)e;
        __m128d d0 = _mm_loadu_pd(r), d1 = _mm_loadu_pd(r + 4);
        __m128d dx = _mm_unpacklo_pd(d0, d1), dy = _mm_unpackhi_pd(d0, d1);
        __m128d l = _mm_unpacklo_pd(_mm_load_sd(r + 2), _mm_load_sd(r + 6));
        __m128d s = _mm_and_pd(_mm_div_pd(T, l), _mm_cmpgt_pd(l, zero));
        __m128d ux = _mm_mul_pd(s, dx), uy = _mm_mul_pd(s, dy);
        __m128d rx = _mm_mul_pd(ca, dy), ry = _mm_mul_pd(_mm_xor_pd(ca, sign), dx);
        __m128d tx = _mm_sub_pd(rx, ux), ty = _mm_sub_pd(ry, uy), hx = _mm_add_pd(rx, ux), hy = _mm_add_pd(ry, uy);
        double *g = w->contrib + 4 * (size_t)e;
        _mm_storeu_pd(g, _mm_unpacklo_pd(tx, ty));
        _mm_storeu_pd(g + 2, _mm_unpacklo_pd(hx, hy));
        _mm_storeu_pd(g + 4, _mm_unpackhi_pd(tx, ty));
        _mm_storeu_pd(g + 6, _mm_unpackhi_pd(hx, hy));
    }
    return e;
}

/* Sum of contributions in [k0, k1) of the incidence list vh (three-fold
 * vertices, nearly all of them, without a loop; same order and bits). */
static inline __m128d vertex2(const double *restrict contrib, const int *restrict vh, int k0, int k1)
{
    __m128d g = _mm_setzero_pd();
    if (k1 - k0 == 3) {
        g = _mm_add_pd(g, _mm_loadu_pd(contrib + vh[k0]));
        g = _mm_add_pd(g, _mm_loadu_pd(contrib + vh[k0 + 1]));
        return _mm_add_pd(g, _mm_loadu_pd(contrib + vh[k0 + 2]));
    }
    for (int k = k0; k < k1; k++) g = _mm_add_pd(g, _mm_loadu_pd(contrib + vh[k]));
    return g;
}

static void descend_sse2(const ev_tissue *t, ev_ape_work *w, double *restrict p, double dt, int v0)
{
    const __m128d L = _mm_loadu_pd(t->box), DT = _mm_set1_pd(dt), zero = _mm_setzero_pd();
    const double *restrict contrib = w->contrib;
    const int *restrict vh = w->vh, *restrict off = w->vh_off;
    const int nv = t->nv;
    for (int v = v0; v < nv; v++) {
        __m128d x = _mm_sub_pd(_mm_loadu_pd(p + 2 * v), _mm_mul_pd(DT, vertex2(contrib, vh, off[v], off[v + 1])));
        /* x < 0: x - (-L); x >= L: x - L; else x - 0 */
        __m128d o = _mm_or_pd(_mm_and_pd(_mm_cmpge_pd(x, L), L), _mm_and_pd(_mm_cmplt_pd(x, zero), _mm_sub_pd(zero, L)));
        _mm_storeu_pd(p + 2 * v, _mm_sub_pd(x, o));
    }
}

/* ---- AVX2 variants (4 lanes), chosen at run time ---- */
#define AVX2 __attribute__((target("avx2")))

/* (p[i], p[i+1], p[j], p[j+1]): i, j offsets in doubles. */
AVX2 static inline __m256d pair2(const double *p, ptrdiff_t i, ptrdiff_t j)
{
    return _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(p + i)), _mm_loadu_pd(p + j), 1);
}

/* As edges_sse2, four edges per iteration: lanes (x0, y0, x1, y1), (x2, y2,
 * x3, y3). Components still outside [-L/2, L/2] after the first correction
 * (only for positions far outside the box) are only noted in the loop; if
 * there were any, 0 is returned (nothing counted done) and the caller's
 * scalar loop does the whole pass again (same bits). */
AVX2 static int edges_avx2(const ev_tissue *t, const double *p, ev_ape_work *w, double lth, int *shortlist, int *nshort)
{
    const ptrdiff_t *ev = w->pv;
    const __m256d L = _mm256_setr_pd(t->box[0], t->box[1], t->box[0], t->box[1]);
    const __m256d H = _mm256_mul_pd(_mm256_set1_pd(0.5), L), zero = _mm256_setzero_pd();
    const __m256d NH = _mm256_sub_pd(zero, H), NL = _mm256_sub_pd(zero, L), LT = _mm256_set1_pd(lth);
    const __m256d absmask = _mm256_castsi256_pd(_mm256_set1_epi64x(INT64_MAX));
    __m256d out = zero;
    double *restrict es = w->es;
    int e = 0, ns0 = *nshort, ns = ns0, ne = t->ne;
    for (; e + 3 < ne; e += 4) {
        const ptrdiff_t *v = ev + 2 * e;
        __m256d D[2] = {_mm256_sub_pd(pair2(p, v[1], v[3]), pair2(p, v[0], v[2])),
                        _mm256_sub_pd(pair2(p, v[5], v[7]), pair2(p, v[4], v[6]))};
        for (int k = 0; k < 2; k++) {
            __m256d o = _mm256_or_pd(_mm256_and_pd(_mm256_cmp_pd(D[k], H, _CMP_GT_OQ), L),
                                     _mm256_and_pd(_mm256_cmp_pd(D[k], NH, _CMP_LT_OQ), NL));
            D[k] = _mm256_sub_pd(D[k], o);
            out = _mm256_or_pd(out, _mm256_cmp_pd(_mm256_and_pd(D[k], absmask), H, _CMP_GT_OQ));
        }
        __m256d D0 = _mm256_mul_pd(D[0], D[0]), D1 = _mm256_mul_pd(D[1], D[1]);
        /* x^2 + y^2 in the lane order (0, 2, 1, 3) that unpacking leaves */
        __m256d l = _mm256_sqrt_pd(_mm256_add_pd(_mm256_unpacklo_pd(D0, D1), _mm256_unpackhi_pd(D0, D1)));
        /* side entries (x, y, l, l), contiguous for the four edges */
        __m256d l01 = _mm256_unpacklo_pd(l, l), l23 = _mm256_unpackhi_pd(l, l); /* (l0 l0 l1 l1), (l2 l2 l3 l3) */
        double *r = es + 4 * (size_t)e;
        _mm256_storeu_pd(r, _mm256_permute2f128_pd(D[0], l01, 0x20));
        _mm256_storeu_pd(r + 4, _mm256_permute2f128_pd(D[0], l01, 0x31));
        _mm256_storeu_pd(r + 8, _mm256_permute2f128_pd(D[1], l23, 0x20));
        _mm256_storeu_pd(r + 12, _mm256_permute2f128_pd(D[1], l23, 0x31));
        int m = _mm256_movemask_pd(_mm256_cmp_pd(l, LT, _CMP_LT_OQ)); /* bits: edges 0, 2, 1, 3 */
        if (__builtin_expect(m, 0) && shortlist) {
            static const int lane_bit[4] = {1, 4, 2, 8};
            for (int i = 0; i < 4; i++)
                if (m & lane_bit[i]) shortlist[ns++] = e + i;
        }
    }
    if (__builtin_expect(_mm256_movemask_pd(out), 0)) { /* far outside the box: all again, by the scalar loop */
        *nshort = ns0;
        return 0;
    }
    *nshort = ns;
    return e;
}

/* As cells_sse2, one block of four cells per iteration. */
AVX2 static int cells_avx2(const ev_tissue *t, ev_ape_work *w)
{
    const __m256d half = _mm256_set1_pd(0.5);
    const double *es = w->es;
    int c = 0;
    for (; c + 3 < t->nc; c += 4) {
        const int *cn = t->cell_n + c;
        int n01 = cn[0] > cn[1] ? cn[0] : cn[1], n23 = cn[2] > cn[3] ? cn[2] : cn[3], n = n01 > n23 ? n01 : n23;
        const int *q = w->sidx + side_offset(w, c, 0);
        __m256d X = _mm256_setzero_pd(), Y = X, A = X, P = X;
        for (int j = 0; j < n; j++, q += 4) {
            /* rows (x, y, l, l) of the four cells' side j, transposed, and
             * their signs (code bit 0 -> bit 63) */
            __m256d sg = _mm256_castsi256_pd(_mm256_slli_epi64(_mm256_cvtepi32_epi64(_mm_loadu_si128((const __m128i *)q)), 63));
            __m256d r0 = _mm256_loadu_pd(es + (q[0] & ~1)), r1 = _mm256_loadu_pd(es + (q[1] & ~1));
            __m256d r2 = _mm256_loadu_pd(es + (q[2] & ~1)), r3 = _mm256_loadu_pd(es + (q[3] & ~1));
            __m256d t0 = _mm256_unpacklo_pd(r0, r1), t1 = _mm256_unpackhi_pd(r0, r1); /* x0 x1 l0 l1, y0 y1 l0 l1 */
            __m256d t2 = _mm256_unpacklo_pd(r2, r3), t3 = _mm256_unpackhi_pd(r2, r3);
            __m256d sx = _mm256_xor_pd(_mm256_permute2f128_pd(t0, t2, 0x20), sg);
            __m256d sy = _mm256_xor_pd(_mm256_permute2f128_pd(t1, t3, 0x20), sg);
            A = _mm256_add_pd(A, _mm256_sub_pd(_mm256_mul_pd(X, sy), _mm256_mul_pd(Y, sx)));
            X = _mm256_add_pd(X, sx);
            Y = _mm256_add_pd(Y, sy);
            P = _mm256_add_pd(P, _mm256_permute2f128_pd(t0, t2, 0x31));
        }
        A = _mm256_mul_pd(half, A);
        _mm256_storeu_pd(w->area + c, A);
        _mm256_storeu_pd(w->perim + c, P);
        __m256d lo = _mm256_unpacklo_pd(A, P), hi = _mm256_unpackhi_pd(A, P); /* (A0 P0 A2 P2), (A1 P1 A3 P3) */
        _mm256_storeu_pd(w->ap + 2 * c, _mm256_permute2f128_pd(lo, hi, 0x20));
        _mm256_storeu_pd(w->ap + 2 * c + 4, _mm256_permute2f128_pd(lo, hi, 0x31));
    }
    return c;
}

/* As contrib_sse2, four edges per iteration (lane i: edge e + i). */
AVX2 static int contrib_avx2(const ev_tissue *t, const grad_const *k, const double *tension, ev_ape_work *w)
{
    const int *ec = t->edge_c;
    const double *restrict ap = w->ap;
    const __m256d two = _mm256_set1_pd(2.0), P02 = _mm256_set1_pd(k->P02), kAh = _mm256_set1_pd(k->kAh);
    const __m256d zero = _mm256_setzero_pd(), sign = _mm256_set1_pd(-0.0);
    double *restrict g = w->contrib;
    int e = 0;
    for (; e + 3 < t->ne; e += 4) {
        const int *c = ec + 2 * e; /* cl0 cr0 cl1 cr1 cl2 cr2 cl3 cr3 */
        /* (area, perim) of the left / right cells of edges (0, 2) and (1, 3):
         * unpacking gives the lanes in edge order */
#define AP(j) (2 * (ptrdiff_t)c[j])
        __m256d l02 = pair2(ap, AP(0), AP(4)), l13 = pair2(ap, AP(2), AP(6));
        __m256d r02 = pair2(ap, AP(1), AP(5)), r13 = pair2(ap, AP(3), AP(7));
#undef AP
        __m256d al = _mm256_unpacklo_pd(l02, l13), pl = _mm256_unpackhi_pd(l02, l13);
        __m256d ar = _mm256_unpacklo_pd(r02, r13), pr = _mm256_unpackhi_pd(r02, r13);
        __m256d T = _mm256_mul_pd(two, _mm256_sub_pd(_mm256_add_pd(pl, pr), P02));
        if (tension) T = _mm256_add_pd(T, _mm256_loadu_pd(tension + e));
        __m256d ca = _mm256_mul_pd(kAh, _mm256_sub_pd(al, ar));
        /* side entries (x, y, l, l) of the four edges, transposed */
        const double *r = w->es + 4 * (size_t)e;
        __m256d R0 = _mm256_loadu_pd(r), R1 = _mm256_loadu_pd(r + 4), R2 = _mm256_loadu_pd(r + 8), R3 = _mm256_loadu_pd(r + 12);
        __m256d d02 = _mm256_permute2f128_pd(R0, R2, 0x20), d13 = _mm256_permute2f128_pd(R1, R3, 0x20); /* (x, y) of 0, 2 / 1, 3 */
        __m256d n02 = _mm256_permute2f128_pd(R0, R2, 0x31), n13 = _mm256_permute2f128_pd(R1, R3, 0x31); /* (l, l) */
        __m256d dx = _mm256_unpacklo_pd(d02, d13), dy = _mm256_unpackhi_pd(d02, d13);
        __m256d l = _mm256_unpacklo_pd(n02, n13);
        __m256d s = _mm256_and_pd(_mm256_div_pd(T, l), _mm256_cmp_pd(l, zero, _CMP_GT_OQ));
        __m256d ux = _mm256_mul_pd(s, dx), uy = _mm256_mul_pd(s, dy);
        __m256d rx = _mm256_mul_pd(ca, dy), ry = _mm256_mul_pd(_mm256_xor_pd(ca, sign), dx);
        __m256d tx = _mm256_sub_pd(rx, ux), ty = _mm256_sub_pd(ry, uy), hx = _mm256_add_pd(rx, ux), hy = _mm256_add_pd(ry, uy);
        __m256d t02 = _mm256_unpacklo_pd(tx, ty), h02 = _mm256_unpacklo_pd(hx, hy); /* edges 0, 2 */
        __m256d t13 = _mm256_unpackhi_pd(tx, ty), h13 = _mm256_unpackhi_pd(hx, hy); /* edges 1, 3 */
        double *o = g + 4 * (size_t)e;
        _mm256_storeu_pd(o, _mm256_permute2f128_pd(t02, h02, 0x20));
        _mm256_storeu_pd(o + 4, _mm256_permute2f128_pd(t13, h13, 0x20));
        _mm256_storeu_pd(o + 8, _mm256_permute2f128_pd(t02, h02, 0x31));
        _mm256_storeu_pd(o + 12, _mm256_permute2f128_pd(t13, h13, 0x31));
    }
    return e;
}
/* As descend_sse2 for tissues whose vertices are all three-fold (lists at
 * 3 v), two vertices per iteration: lanes (x_v, y_v, x_v+1, y_v+1), each lane
 * with the operations of the SSE2 loop. Returns the first vertex not done. */
AVX2 static int descend_avx2_deg3(const ev_tissue *t, ev_ape_work *w, double *restrict p, double dt)
{
    const __m256d L = _mm256_setr_pd(t->box[0], t->box[1], t->box[0], t->box[1]), DT = _mm256_set1_pd(dt);
    const __m256d zero = _mm256_setzero_pd(), NL = _mm256_sub_pd(zero, L);
    const double *restrict c = w->contrib;
    const int *restrict vh = w->vh;
    const int nv = t->nv;
    int v = 0;
    for (; v + 1 < nv; v += 2) {
        const int *h = vh + 3 * v;
        __m256d g = _mm256_add_pd(zero, pair2(c, h[0], h[3]));
        g = _mm256_add_pd(g, pair2(c, h[1], h[4]));
        g = _mm256_add_pd(g, pair2(c, h[2], h[5]));
        __m256d x = _mm256_sub_pd(_mm256_loadu_pd(p + 2 * v), _mm256_mul_pd(DT, g));
        __m256d o = _mm256_or_pd(_mm256_and_pd(_mm256_cmp_pd(x, L, _CMP_GE_OQ), L), _mm256_and_pd(_mm256_cmp_pd(x, zero, _CMP_LT_OQ), NL));
        _mm256_storeu_pd(p + 2 * v, _mm256_sub_pd(x, o));
    }
    return v;
}
#undef AVX2

#endif /* APE_X86 */

/* ---- passes ---- */

int ev_ape_edge_vectors(const ev_tissue *t, const double *p, ev_ape_work *w, double lth, int *shortlist)
{
    int e = 0, ns = 0;
#if APE_X86
    e = ev_cpu_avx2() ? edges_avx2(t, p, w, lth, shortlist, &ns) : edges_sse2(t, p, w, lth, shortlist, &ns);
#endif
    for (; e < t->ne; e++) {
        ev_ape_edge_vector1(t, p, w, e);
        if (shortlist && ev_ape_edge_len(w, e) < lth) shortlist[ns++] = e;
    }
    return ns;
}

void ev_ape_cell_geometry(const ev_tissue *t, ev_ape_work *w)
{
    int c = 0;
#if APE_X86
    c = ev_cpu_avx2() ? cells_avx2(t, w) : cells_sse2(t, w);
#endif
    for (; c < t->nc; c++) cell1(w, c, t->cell_n[c]);
}

double ev_ape_energy_geom(const ev_tissue *t, const ev_ape_params *par, const double *tension,
                          const ev_ape_work *w)
{
    const double *area = w->area, *perim = w->perim;
    double E = 0.0;
    for (int c = 0; c < t->nc; c++) {
        double da = area[c] - 1.0, dp = perim[c] - par->P0;
        E += par->kA * da * da + dp * dp;
    }
    if (tension)
        for (int e = 0; e < t->ne; e++) E += tension[e] * ev_ape_edge_len(w, e);
    return E;
}

static void contributions(const ev_tissue *t, const ev_ape_params *par, const double *tension, ev_ape_work *w)
{
    grad_const k = grad_const_make(par);
    int e = 0;
#if APE_X86
    e = ev_cpu_avx2() ? contrib_avx2(t, &k, tension, w) : contrib_sse2(t, &k, tension, w);
#endif
    for (; e < t->ne; e++) contrib1(t, &k, tension, w, e);
}

void ev_ape_gradient(const ev_tissue *t, const ev_ape_params *par, const double *tension, ev_ape_work *w,
                     double *grad)
{
    contributions(t, par, tension, w);
    for (int v = 0; v < t->nv; v++) vertex1(w, v, grad + 2 * v, grad + 2 * v + 1);
}

void ev_ape_descend(const ev_tissue *t, const ev_ape_params *par, const double *tension, ev_ape_work *w,
                    double *p, double dt)
{
    contributions(t, par, tension, w);
#if APE_X86
    int v0 = ev_cpu_avx2() && w->deg3 ? descend_avx2_deg3(t, w, p, dt) : 0;
    descend_sse2(t, w, p, dt, v0);
#else
    for (int v = 0; v < t->nv; v++) {
        double gx, gy;
        vertex1(w, v, &gx, &gy);
        p[2 * v] = wrap_once(p[2 * v] - dt * gx, t->box[0]);
        p[2 * v + 1] = wrap_once(p[2 * v + 1] - dt * gy, t->box[1]);
    }
#endif
}

/* ---- workspace and topology tables ---- */

ev_ape_work *ev_ape_work_alloc(int ne, int nc)
{
    ev_ape_work *w = calloc(1, sizeof *w);
    if (!w || ne < 0 || nc < 0 || ne > INT_MAX / 8 - 1) goto fail; /* side codes 4 ne + 1 and vh codes fit an int */
    w->ne = ne;
    w->nc = nc;
    size_t nc4 = 4 * (size_t)nblocks(nc);
    w->area = calloc(nc4 + 1, sizeof *w->area);
    w->perim = calloc(nc4 + 1, sizeof *w->perim);
    w->ap = calloc(2 * nc4 + 2, sizeof *w->ap);
    w->boff = calloc((size_t)nblocks(nc) + 1, sizeof *w->boff); /* side table: by ev_ape_work_bind */
    w->es = calloc(4 * (size_t)ne + 4, sizeof *w->es);           /* row ne: the zero row */
    w->pv = calloc((size_t)ne * 2 + 1, sizeof *w->pv);
    w->contrib = calloc((size_t)ne * 4 + 4, sizeof *w->contrib);
    w->vh = calloc((size_t)ne * 2 + 1, sizeof *w->vh);
    if (!w->area || !w->perim || !w->ap || !w->boff || !w->es || !w->pv || !w->contrib || !w->vh) goto fail;
    return w;
fail:
    ev_ape_work_free(w);
    ev_error_set(EV_ENOMEM, "out of memory for the APE workspace (%d edges, %d cells)", ne, nc);
    return NULL;
}

void ev_ape_work_free(ev_ape_work *w)
{
    if (!w) return;
    free(w->area);
    free(w->perim);
    free(w->ap);
    free(w->sidx);
    free(w->boff);
    free(w->es);
    free(w->pv);
    free(w->contrib);
    free(w->vh_off);
    free(w->vh);
    free(w);
}

/* Side-table rows of cell c: the codes of its sides (4 e for the left cell of
 * edge e, 4 e + 1 for the right), the zero entry beyond them (up to its
 * block's capacity). Requires cell_n[c] <= block_cap(w, c / 4). */
static void set_sides(ev_ape_work *w, const ev_tissue *t, int c)
{
    int n = t->cell_n[c], cap = block_cap(w, c >> 2);
    const int *ce = t->cell_e + (size_t)c * S;
    for (int j = 0; j < cap; j++)
        w->sidx[side_offset(w, c, j)] = j < n ? 4 * ce[j] + (t->edge_c[2 * ce[j]] == c ? 0 : 1) : zero_entry(w);
}

/* Lay the side table out for t's current side counts (block b gets
 * min(largest cell_n in b + SIDE_SLACK, EV_MAX_SIDES) rows) and fill it. */
static int layout(ev_ape_work *w, const ev_tissue *t)
{
    int nb = nblocks(t->nc);
    w->boff[0] = 0;
    for (int b = 0; b < nb; b++) {
        int m = 0;
        for (int c = 4 * b; c < 4 * b + 4 && c < t->nc; c++)
            if (t->cell_n[c] > m) m = t->cell_n[c];
        m += SIDE_SLACK;
        if (m > S) m = S;
        if (w->boff[b] > INT_MAX - 4 * m)
            return ev_error_set(EV_ENOMEM, "APE side table too large (%d cells)", t->nc);
        w->boff[b + 1] = w->boff[b] + 4 * m;
    }
    size_t need = (size_t)w->boff[nb] + 1;
    if (need > w->sidx_n) {
        int *s = realloc(w->sidx, need * sizeof *s);
        if (!s) return ev_error_set(EV_ENOMEM, "out of memory for the APE side table (%d cells)", t->nc);
        w->sidx = s;
        w->sidx_n = need;
    }
    for (size_t i = 0; i < need; i++) w->sidx[i] = zero_entry(w);
    for (int c = 0; c < t->nc; c++) set_sides(w, t, c);
    w->layouts++;
    return EV_OK;
}

int ev_ape_work_rebind_cells(ev_ape_work *w, const ev_tissue *t, const int *cells, int ncells)
{
    for (int i = 0; i < ncells; i++)
        if (t->cell_n[cells[i]] > block_cap(w, cells[i] >> 2)) return layout(w, t); /* no room: lay out anew */
    for (int i = 0; i < ncells; i++) set_sides(w, t, cells[i]);
    return EV_OK;
}

void ev_ape_work_rebind_vertices(ev_ape_work *w, const ev_tissue *t, const int *verts, int nverts)
{
    for (int i = 0; i < nverts; i++) {
        int v = verts[i], k0 = w->vh_off[v], deg = t->vert_deg[v];
        const int *ve = t->vert_e + (size_t)v * EV_MAX_DEGREE;
        int *h = w->vh + k0;
        for (int k = 0; k < deg; k++) { /* end-point offsets of v's edges */
            int e = ve[k];
            w->pv[2 * e] = 2 * (ptrdiff_t)t->edge_v[2 * e];
            w->pv[2 * e + 1] = 2 * (ptrdiff_t)t->edge_v[2 * e + 1];
        }
        for (int k = 0; k < deg; k++) { /* insertion sort by edge index */
            int e = ve[k], code = 4 * e + (t->edge_v[2 * e] == v ? 0 : 2), m = k;
            while (m > 0 && h[m - 1] > code) {
                h[m] = h[m - 1];
                m--;
            }
            h[m] = code;
        }
    }
}

int ev_ape_work_bind(ev_ape_work *w, const ev_tissue *t)
{
    if (!t->edge_v || w->ne < t->ne || w->nc < t->nc)
        return ev_error_set(EV_EINVAL, "APE workspace does not fit the tissue (or edges not built)");
    for (int e = 0; e < t->ne; e++)
        if (t->edge_c[2 * e] == t->edge_c[2 * e + 1])
            return ev_error_set(EV_ETOPOLOGY, "edge %d has cell %d on both sides", e, t->edge_c[2 * e]);
    if (w->nv < t->nv || !w->vh_off) {
        int *o = realloc(w->vh_off, ((size_t)t->nv + 1) * sizeof *o);
        if (!o) return ev_error_set(EV_ENOMEM, "out of memory for the APE vertex lists (%d vertices)", t->nv);
        w->vh_off = o;
    }
    w->nv = t->nv;
    w->vh_off[0] = 0;
    w->deg3 = 1;
    for (int v = 0; v < t->nv; v++) {
        w->vh_off[v + 1] = w->vh_off[v] + t->vert_deg[v];
        if (t->vert_deg[v] != 3) w->deg3 = 0;
    }
    if (w->vh_off[t->nv] != 2 * t->ne)
        return ev_error_set(EV_ETOPOLOGY, "vertex degrees add up to %d, not twice the %d edges", w->vh_off[t->nv], t->ne);
    int st = layout(w, t); /* the entries: by the edge pass */
    if (st) return st;
    for (int v = 0; v < t->nv; v++) ev_ape_work_rebind_vertices(w, t, &v, 1);
    return EV_OK;
}

double ev_ape_energy(const ev_tissue *t, const double *p, const ev_ape_params *par,
                     const double *tension, ev_ape_work *w, double *grad)
{
    if (ev_ape_work_bind(w, t)) return NAN;
    ev_ape_edge_vectors(t, p, w, 0.0, NULL);
    ev_ape_cell_geometry(t, w);
    if (grad) ev_ape_gradient(t, par, tension, w, grad);
    return ev_ape_energy_geom(t, par, tension, w);
}
