/* ev_ou, generator kind "xoshiro256ss-x8": eight interleaved xoshiro256**
 * streams, so that eight Gaussians are drawn side by side in one AVX-512
 * register.
 *
 * Definition (the scalar code below is the reference; the AVX-512 and AVX2
 * loops perform the same integer and IEEE operations lane by lane and give
 * the same bits):
 *   - state: eight xoshiro256** states, lane l = 0..7, stored component-major
 *     (s[j][l], j = 0..3), seeded by one splitmix64 sequence from the seed:
 *     word 4 l + j goes to s[j][l] (lane 0 is seeded as the xoshiro256ss kind);
 *   - a draw's first word w gives the layer i = w >> 57 (top 7 bits), the
 *     abscissa x = u zx[i] with u = (w mod 2^52) 2^-52 (the low 52 bits: a
 *     double in [1, 2) minus 1, which is what the SIMD code builds), and the
 *     sign, bit 56; x < zx[i+1] accepts (the fast test, ~98.8 % of draws);
 *   - one OU step over n edges has two passes. Pass 1: edge k takes one word
 *     from lane k mod 8, in edge order; accepted draws update their edge at
 *     once. Pass 2: the edges whose first word missed the fast test are
 *     completed in edge order from further words of their own lane: the
 *     wedge or tail test of zig_impl.h, and on rejection whole new draws
 *     until one is accepted (sign from the accepted draw's word). Deferring
 *     the rare misses keeps the SIMD loop free of scalar work; every draw
 *     still uses fresh words, so each is an exact N(0,1) deviate;
 *   - single draws (ev_ou_gaussian: a T1's new tension, stationary fills) and
 *     gsl_rng_get / gsl_rng_uniform use lane 0, completed at once.
 * The eight streams are eight points of one generator's 2^256 period picked
 * by splitmix64 (as recommended for seeding xoshiro); they are not
 * guaranteed disjoint, but an overlap within 2^64 draws has probability
 * below 2^-180. */
#include "ev_cpu.h"
#include "ev_ou.h"
#include "zig_impl.h"

#include <string.h>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define X8_SIMD 1
#include <immintrin.h>
#else
#define X8_SIMD 0
#endif

#define LANES 8

typedef struct x8_state {
    uint64_t s[4][LANES]; /* component j of lane l */
} x8_state;

static void lane_get(const x8_state *st, int l, xoshiro_state *one)
{
    for (int j = 0; j < 4; j++) one->s[j] = st->s[j][l];
}

static void lane_put(x8_state *st, int l, const xoshiro_state *one)
{
    for (int j = 0; j < 4; j++) st->s[j][l] = one->s[j];
}

static void lanes_get(const x8_state *st, xoshiro_state one[LANES])
{
    for (int l = 0; l < LANES; l++) lane_get(st, l, &one[l]);
}

static void lanes_put(x8_state *st, const xoshiro_state one[LANES])
{
    for (int l = 0; l < LANES; l++) lane_put(st, l, &one[l]);
}

static inline double u52(uint64_t w) { return (double)(w & 0xfffffffffffffULL) * 0x1.0p-52; }

/* Abscissa of first word w (layer w >> 57). */
static inline double abscissa(uint64_t w) { return u52(w) * ev_zig_x[w >> 57]; }

static inline int fast_accepts(uint64_t w) { return abscissa(w) < ev_zig_x[(w >> 57) + 1]; }

/* The rest of a draw whose first word w missed the fast test: wedge/tail
 * test, then whole new draws until one is accepted. The signed deviate. */
static double finish_draw(xoshiro_state *st, uint64_t w)
{
    for (;;) {
        double r;
        if (zig_slow(st, (int)(w >> 57), abscissa(w), &r)) return zig_sign(r, w);
        w = xoshiro_next(st);
        if (fast_accepts(w)) return zig_sign(abscissa(w), w);
    }
}

/* Pass 1 for edges [k0, n) in scalar code: accepted draws applied, misses
 * appended to (pk, pw) from index np; returns the new count. */
static int pass1_scalar(xoshiro_state lane[LANES], int k0, int n, double *x, double f, double s, int *pk, uint64_t *pw,
                        int np)
{
    for (int k = k0; k < n; k++) {
        uint64_t w = xoshiro_next(&lane[k % LANES]);
        if (fast_accepts(w)) {
            x[k] = f * x[k] + s * zig_sign(abscissa(w), w);
        } else {
            pk[np] = k;
            pw[np++] = w;
        }
    }
    return np;
}

#if X8_SIMD

/* ---- AVX2 (two registers of four lanes) ---- */
#define AVX2 __attribute__((target("avx2")))

AVX2 static inline __m256i rotl4(__m256i x, int k) { return _mm256_or_si256(_mm256_slli_epi64(x, k), _mm256_srli_epi64(x, 64 - k)); }

/* One xoshiro256** step of four lanes; the output words. */
AVX2 static inline __m256i next4(__m256i *s0, __m256i *s1, __m256i *s2, __m256i *s3)
{
    __m256i a = rotl4(_mm256_add_epi64(_mm256_slli_epi64(*s1, 2), *s1), 7); /* rotl(s1 * 5, 7) */
    __m256i w = _mm256_add_epi64(_mm256_slli_epi64(a, 3), a);                 /* * 9 */
    __m256i t = _mm256_slli_epi64(*s1, 17);
    *s2 = _mm256_xor_si256(*s2, *s0);
    *s3 = _mm256_xor_si256(*s3, *s1);
    *s1 = _mm256_xor_si256(*s1, *s2);
    *s0 = _mm256_xor_si256(*s0, *s3);
    *s2 = _mm256_xor_si256(*s2, t);
    *s3 = rotl4(*s3, 45);
    return w;
}

/* Four lanes' fast test and update of x[k .. k+3]: accepted lanes stored,
 * missed ones appended to (pk, pw); returns the new count. Table values by
 * one 16-byte load per lane of (zx[i], zx[i+1]) (AVX2 gathers are slower:
 * 54 against 39 us per melt step on Zen 2). */
AVX2 static inline int draw4(__m256i w, double *x, int k, __m256d F, __m256d Sg, int *pk, uint64_t *pw, int np)
{
    const __m256i mant = _mm256_set1_epi64x(0xfffffffffffffLL), one = _mm256_set1_epi64x(0x3ff0000000000000LL);
    const __m256i sbit = _mm256_set1_epi64x(INT64_MIN);
    __m256i i = _mm256_srli_epi64(w, 57);
    __m128i lo = _mm256_castsi256_si128(i), hi = _mm256_extracti128_si256(i, 1);
    long long i0 = _mm_cvtsi128_si64(lo), i1 = _mm_extract_epi64(lo, 1), i2 = _mm_cvtsi128_si64(hi), i3 = _mm_extract_epi64(hi, 1);
    /* (zx[i], zx[i+1]) of each lane in one load, transposed */
    __m256d p02 = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(ev_zig_x + i0)), _mm_loadu_pd(ev_zig_x + i2), 1);
    __m256d p13 = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(ev_zig_x + i1)), _mm_loadu_pd(ev_zig_x + i3), 1);
    __m256d zi = _mm256_unpacklo_pd(p02, p13), zi1 = _mm256_unpackhi_pd(p02, p13);
    __m256d u = _mm256_sub_pd(_mm256_castsi256_pd(_mm256_or_si256(_mm256_and_si256(w, mant), one)), _mm256_set1_pd(1.0));
    __m256d xa = _mm256_mul_pd(u, zi);
    __m256d g = _mm256_xor_pd(xa, _mm256_castsi256_pd(_mm256_and_si256(_mm256_slli_epi64(w, 7), sbit)));
    __m256d okv = _mm256_cmp_pd(xa, zi1, _CMP_LT_OQ);
    /* missed lanes keep their old value (pass 2 completes them): a blend and a
     * plain store, since masked stores are slow on some processors (Zen 2) */
    __m256d x0 = _mm256_loadu_pd(x + k);
    __m256d y = _mm256_add_pd(_mm256_mul_pd(F, x0), _mm256_mul_pd(Sg, g));
    _mm256_storeu_pd(x + k, _mm256_blendv_pd(x0, y, okv));
    int ok = _mm256_movemask_pd(okv);
    if (__builtin_expect(ok != 0xf, 0)) {
        uint64_t wv[4];
        _mm256_storeu_si256((__m256i *)wv, w);
        for (int l = 0; l < 4; l++)
            if (!(ok & (1 << l))) {
                pk[np] = k + l;
                pw[np++] = wv[l];
            }
    }
    return np;
}

/* Pass 1 for edges [0, n rounded down to 8): lanes 0-3 and 4-7 in two registers. */
AVX2 static int pass1_avx2(x8_state *st, int n, double *x, double f, double s, int *pk, uint64_t *pw, int *np_out)
{
    __m256i a0 = _mm256_loadu_si256((const __m256i *)st->s[0]), b0 = _mm256_loadu_si256((const __m256i *)(st->s[0] + 4));
    __m256i a1 = _mm256_loadu_si256((const __m256i *)st->s[1]), b1 = _mm256_loadu_si256((const __m256i *)(st->s[1] + 4));
    __m256i a2 = _mm256_loadu_si256((const __m256i *)st->s[2]), b2 = _mm256_loadu_si256((const __m256i *)(st->s[2] + 4));
    __m256i a3 = _mm256_loadu_si256((const __m256i *)st->s[3]), b3 = _mm256_loadu_si256((const __m256i *)(st->s[3] + 4));
    const __m256d F = _mm256_set1_pd(f), Sg = _mm256_set1_pd(s);
    int k = 0, np = 0;
    for (; k + LANES <= n; k += LANES) {
        __m256i wa = next4(&a0, &a1, &a2, &a3), wb = next4(&b0, &b1, &b2, &b3);
        np = draw4(wa, x, k, F, Sg, pk, pw, np);
        np = draw4(wb, x, k + 4, F, Sg, pk, pw, np);
    }
    _mm256_storeu_si256((__m256i *)st->s[0], a0), _mm256_storeu_si256((__m256i *)(st->s[0] + 4), b0);
    _mm256_storeu_si256((__m256i *)st->s[1], a1), _mm256_storeu_si256((__m256i *)(st->s[1] + 4), b1);
    _mm256_storeu_si256((__m256i *)st->s[2], a2), _mm256_storeu_si256((__m256i *)(st->s[2] + 4), b2);
    _mm256_storeu_si256((__m256i *)st->s[3], a3), _mm256_storeu_si256((__m256i *)(st->s[3] + 4), b3);
    *np_out = np;
    return k;
}
#undef AVX2

#define AVX512 __attribute__((target("avx512f,avx512dq")))

/* t[i] for the eight 7-bit indices in i, t = 128 doubles (64-byte aligned):
 * permutes within 16-entry register pairs, then blends on bits 4, 5, 6 (no
 * gather: gathers are several times slower here). */
AVX512 static inline __m512d lookup128(const double *t, __m512i i)
{
    __m512d r[8];
    for (int m = 0; m < 8; m++) r[m] = _mm512_permutex2var_pd(_mm512_load_pd(t + 16 * m), i, _mm512_load_pd(t + 16 * m + 8));
    __mmask8 b4 = _mm512_test_epi64_mask(i, _mm512_set1_epi64(16)), b5 = _mm512_test_epi64_mask(i, _mm512_set1_epi64(32)),
             b6 = _mm512_test_epi64_mask(i, _mm512_set1_epi64(64));
    for (int m = 0; m < 4; m++) r[m] = _mm512_mask_blend_pd(b4, r[2 * m], r[2 * m + 1]);
    for (int m = 0; m < 2; m++) r[m] = _mm512_mask_blend_pd(b5, r[2 * m], r[2 * m + 1]);
    return _mm512_mask_blend_pd(b6, r[0], r[1]);
}

/* Pass 1 for edges [0, n rounded down to 8), all eight lanes at once. */
AVX512 static int pass1_avx512(x8_state *st, int n, double *x, double f, double s, int *pk, uint64_t *pw, int *np_out)
{
    __m512i s0 = _mm512_loadu_si512(st->s[0]), s1 = _mm512_loadu_si512(st->s[1]);
    __m512i s2 = _mm512_loadu_si512(st->s[2]), s3 = _mm512_loadu_si512(st->s[3]);
    const __m512i mant = _mm512_set1_epi64(0xfffffffffffffLL), one = _mm512_set1_epi64(0x3ff0000000000000LL);
    const __m512i sbit = _mm512_set1_epi64(INT64_MIN);
    const __m512d F = _mm512_set1_pd(f), Sg = _mm512_set1_pd(s), ONE = _mm512_set1_pd(1.0);
    const __m512i lane_id = _mm512_setr_epi64(0, 1, 2, 3, 4, 5, 6, 7);
    int k = 0, np = 0;
    for (; k + LANES <= n; k += LANES) {
        __m512i a = _mm512_add_epi64(_mm512_slli_epi64(s1, 2), s1); /* s1 * 5 */
        a = _mm512_rol_epi64(a, 7);
        __m512i w = _mm512_add_epi64(_mm512_slli_epi64(a, 3), a); /* * 9 */
        __m512i t = _mm512_slli_epi64(s1, 17);
        s2 = _mm512_xor_si512(s2, s0);
        s3 = _mm512_xor_si512(s3, s1);
        s1 = _mm512_xor_si512(s1, s2);
        s0 = _mm512_xor_si512(s0, s3);
        s2 = _mm512_xor_si512(s2, t);
        s3 = _mm512_rol_epi64(s3, 45);
        __m512i i = _mm512_srli_epi64(w, 57);
        __m512d u = _mm512_sub_pd(_mm512_castsi512_pd(_mm512_or_si512(_mm512_and_si512(w, mant), one)), ONE);
        __m512d xa = _mm512_mul_pd(u, lookup128(ev_zig_x, i));
        __m512d g = _mm512_castsi512_pd(_mm512_xor_si512(_mm512_castpd_si512(xa), _mm512_and_si512(_mm512_slli_epi64(w, 7), sbit)));
        __mmask8 ok = _mm512_cmp_pd_mask(xa, lookup128(ev_zig_x1, i), _CMP_LT_OQ);
        __m512d y = _mm512_add_pd(_mm512_mul_pd(F, _mm512_loadu_pd(x + k)), _mm512_mul_pd(Sg, g));
        _mm512_mask_storeu_pd(x + k, ok, y);
        /* the missed lanes' words and edges, packed to the front of a register
         * and stored whole (no branch; pk, pw have 8 spare entries) */
        __mmask8 miss = (__mmask8)~ok;
        _mm512_storeu_si512(pw + np, _mm512_maskz_compress_epi64(miss, w));
        _mm256_storeu_si256((__m256i *)(pk + np), _mm256_add_epi32(_mm256_set1_epi32(k), _mm512_cvtepi64_epi32(_mm512_maskz_compress_epi64(miss, lane_id))));
        np += __builtin_popcount(miss);
    }
    _mm512_storeu_si512(st->s[0], s0), _mm512_storeu_si512(st->s[1], s1);
    _mm512_storeu_si512(st->s[2], s2), _mm512_storeu_si512(st->s[3], s3);
    *np_out = np;
    return k;
}
#undef AVX512
#endif

void ev_ou_x8_fill(void *state, int n, double *x, double f, double s, int simd, int *pk, uint64_t *pw)
{
    x8_state *st = state;
    int k = 0, np = 0;
#if X8_SIMD
    if (simd >= EV_OU_SIMD_AVX512 && ev_cpu_avx512()) k = pass1_avx512(st, n, x, f, s, pk, pw, &np);
    else if (simd >= EV_OU_SIMD_AVX2 && ev_cpu_avx2()) k = pass1_avx2(st, n, x, f, s, pk, pw, &np);
#else
    (void)simd;
#endif
    xoshiro_state lane[LANES];
    lanes_get(st, lane);
    np = pass1_scalar(lane, k, n, x, f, s, pk, pw, np);
    for (int m = 0; m < np; m++) { /* pass 2 */
        int e = pk[m];
        x[e] = f * x[e] + s * finish_draw(&lane[e % LANES], pw[m]);
    }
    lanes_put(st, lane);
}

double ev_ou_x8_draw(void *state)
{
    xoshiro_state one;
    lane_get(state, 0, &one);
    uint64_t w = xoshiro_next(&one);
    double g = fast_accepts(w) ? zig_sign(abscissa(w), w) : finish_draw(&one, w);
    lane_put(state, 0, &one);
    return g;
}

/* ---- as a gsl_rng_type ---- */

static void x8_set(void *vstate, unsigned long seed)
{
    x8_state *st = vstate;
    uint64_t z = (uint64_t)seed;
    for (int l = 0; l < LANES; l++)
        for (int j = 0; j < 4; j++) st->s[j][l] = splitmix64_next(&z);
}

static uint64_t x8_word(void *vstate)
{
    xoshiro_state one;
    lane_get(vstate, 0, &one);
    uint64_t w = xoshiro_next(&one);
    lane_put(vstate, 0, &one);
    return w;
}

static unsigned long x8_get(void *vstate) { return (unsigned long)(x8_word(vstate) >> 32); }

static double x8_get_double(void *vstate) { return (double)(x8_word(vstate) >> 11) * 0x1.0p-53; }

static const gsl_rng_type x8_type = {"xoshiro256ss-x8", 0xffffffffUL, 0, sizeof(x8_state), x8_set, x8_get, x8_get_double};
const gsl_rng_type *ev_ou_rng_xoshiro256ss_x8 = &x8_type;
