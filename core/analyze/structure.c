/* ev_structure — see ev_structure.h. */
#include "ev_structure.h"

#include "ev_error.h"

#include <fftw3.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static const double PI = 3.14159265358979323846;

typedef struct {
    double *grid;         /* [mx][my] real density */
    fftw_complex *spec;   /* [mx][my/2+1] */
    fftw_plan plan;
    double *ksum, *ssum, *swk; /* accumulators per bin */
} ev_structure_priv;

int ev_structure_good_size(double need)
{
    if (need < 32) need = 32;
    if (need > (1 << 14)) need = 1 << 14;
    for (int n = (int)ceil(need);; n++) {
        if (n % 2) continue;
        int m = n;
        for (int p = 2; p <= 7; p++)
            while (m % p == 0) m /= p;
        if (m == 1) return n;
    }
}

void ev_structure_free(ev_structure *s)
{
    if (!s) return;
    ev_structure_priv *p = s->priv;
    if (p) {
        if (p->plan) fftw_destroy_plan(p->plan);
        fftw_free(p->grid);
        fftw_free(p->spec);
        free(p->ksum);
        free(p->ssum);
        free(p->swk);
        free(p);
    }
    free(s->k);
    free(s->S);
    free(s->count);
    free(s);
}

ev_structure *ev_structure_alloc(const double box[2], int mx, int my, double spacing)
{
    if (!(box[0] > 0 && box[1] > 0 && isfinite(box[0]) && isfinite(box[1]))) {
        ev_error_set(EV_EINVAL, "structure factor needs a positive box");
        return NULL;
    }
    if (mx <= 0 || my <= 0) {
        if (!(spacing > 0)) {
            ev_error_set(EV_EINVAL, "structure factor needs a grid or a positive spacing");
            return NULL;
        }
        mx = ev_structure_good_size(box[0] / spacing);
        my = ev_structure_good_size(box[1] / spacing);
    }
    if (mx < 32 || my < 32 || mx % 2 || my % 2 || (double)mx * my > 1 << 26) {
        ev_error_set(EV_EINVAL, "structure factor grid %d x %d must be even, >= 32 and not huge", mx, my);
        return NULL;
    }
    ev_structure *s = calloc(1, sizeof *s);
    ev_structure_priv *p = calloc(1, sizeof *p);
    if (!s || !p) goto nomem;
    s->priv = p;
    s->box[0] = box[0];
    s->box[1] = box[1];
    s->mx = mx;
    s->my = my;
    double hx = box[0] / mx, hy = box[1] / my;
    s->kmax = 0.5 * PI / fmax(hx, hy);
    s->dk = 2 * PI / fmin(box[0], box[1]);
    s->nbins = (int)floor(s->kmax / s->dk + 0.5) + 1;
    s->k = malloc((size_t)s->nbins * sizeof *s->k);
    s->S = malloc((size_t)s->nbins * sizeof *s->S);
    s->count = malloc((size_t)s->nbins * sizeof *s->count);
    p->ksum = malloc((size_t)s->nbins * sizeof *p->ksum);
    p->ssum = malloc((size_t)s->nbins * sizeof *p->ssum);
    p->swk = malloc((size_t)s->nbins * sizeof *p->swk);
    p->grid = fftw_malloc(sizeof(double) * (size_t)mx * my);
    p->spec = fftw_malloc(sizeof(fftw_complex) * (size_t)mx * (my / 2 + 1));
    if (!s->k || !s->S || !s->count || !p->ksum || !p->ssum || !p->swk || !p->grid || !p->spec) goto nomem;
    p->plan = fftw_plan_dft_r2c_2d(mx, my, p->grid, p->spec, FFTW_ESTIMATE);
    if (!p->plan) {
        ev_structure_free(s);
        ev_error_set(EV_ENOMEM, "FFTW could not plan a %d x %d transform", mx, my);
        return NULL;
    }
    return s;
nomem:
    if (s && !s->priv) free(p);
    ev_structure_free(s);
    ev_error_set(EV_ENOMEM, "out of memory for the structure factor");
    return NULL;
}

/* Gaussian gridding (type-1 NUFFT, Greengard & Lee 2004): each point is
 * spread over (2 SPREAD + 1)^2 grid points with exp(-d^2 / (2 sigma^2)),
 * sigma = SIGMA_H grid spacings; the transform is divided by the Gaussian's
 * Fourier transform sigma sqrt(2 pi) exp(-k^2 sigma^2 / 2) per axis.
 * Truncation error exp(-(SPREAD/SIGMA_H)^2/2) ~ 1e-13; aliasing at
 * |k| <= kmax (half the Nyquist wave number) exp(-(pi SIGMA_H)^2) ~ 1e-12,
 * amplified at most exp((pi SIGMA_H / 2)^2 / 2) ~ 35 times. */
#define SPREAD 13
#define SIGMA_H 1.7

static double gauss_ft(double k, double sigma) { return sigma * sqrt(2 * PI) * exp(-0.5 * k * k * sigma * sigma); }

int ev_structure_compute(ev_structure *s, int n, const double *r)
{
    if (n < 1) return ev_error_set(EV_EINVAL, "structure factor of no points");
    ev_structure_priv *p = s->priv;
    const int mx = s->mx, my = s->my;
    const double hx = s->box[0] / mx, hy = s->box[1] / my;
    const double sx = SIGMA_H * hx, sy = SIGMA_H * hy;
    memset(p->grid, 0, sizeof(double) * (size_t)mx * my);
    double wx[2 * SPREAD + 1], wy[2 * SPREAD + 1];
    int ix[2 * SPREAD + 1], iy[2 * SPREAD + 1];
    for (int j = 0; j < n; j++) {
        double x = r[2 * j], y = r[2 * j + 1];
        if (!isfinite(x) || !isfinite(y)) return ev_error_set(EV_EINVAL, "point %d is not finite", j);
        x -= s->box[0] * floor(x / s->box[0]);
        y -= s->box[1] * floor(y / s->box[1]);
        long gx = (long)floor(x / hx), gy = (long)floor(y / hy);
        for (int o = -SPREAD; o <= SPREAD; o++) {
            double dx = x - (double)(gx + o) * hx, dy = y - (double)(gy + o) * hy;
            wx[o + SPREAD] = exp(-0.5 * dx * dx / (sx * sx));
            wy[o + SPREAD] = exp(-0.5 * dy * dy / (sy * sy));
            ix[o + SPREAD] = (int)(((gx + o) % mx + mx) % mx);
            iy[o + SPREAD] = (int)(((gy + o) % my + my) % my);
        }
        for (int a = 0; a <= 2 * SPREAD; a++) {
            double *row = p->grid + (size_t)ix[a] * my;
            for (int b = 0; b <= 2 * SPREAD; b++) row[iy[b]] += wx[a] * wy[b];
        }
    }
    fftw_execute(p->plan);
    for (int b = 0; b < s->nbins; b++) {
        p->ksum[b] = p->ssum[b] = p->swk[b] = 0;
        s->count[b] = 0;
    }
    const int nyh = my / 2 + 1;
    for (int i = 0; i < mx; i++) {
        int m = i <= mx / 2 ? i : i - mx;
        double kx = 2 * PI * m / s->box[0];
        double wx = gauss_ft(kx, sx) / hx;
        for (int j = 0; j < nyh; j++) {
            if (m == 0 && j == 0) continue;
            double ky = 2 * PI * j / s->box[1];
            double kk = hypot(kx, ky);
            if (kk > s->kmax) continue;
            int b = (int)floor(kk / s->dk + 0.5);
            if (b >= s->nbins) continue;
            double w = wx * gauss_ft(ky, sy) / hy;
            double re = p->spec[(size_t)i * nyh + j][0] / w, im = p->spec[(size_t)i * nyh + j][1] / w;
            double S = (re * re + im * im) / n;
            /* j = 0 and j = my/2 columns hold both k and -k themselves
             * (as i runs over all rows); others stand for the pair. */
            int mult = (j == 0 || j == my / 2) ? 1 : 2;
            s->count[b] += mult;
            p->ksum[b] += mult * kk;
            p->ssum[b] += mult * S;
            p->swk[b] += mult * S * kk;
        }
    }
    int best = -1;
    for (int b = 0; b < s->nbins; b++) {
        if (s->count[b]) {
            s->k[b] = p->ksum[b] / s->count[b];
            s->S[b] = p->ssum[b] / s->count[b];
            if (best < 0 || s->S[b] > s->S[best]) best = b;
        } else {
            s->k[b] = s->S[b] = NAN;
        }
    }
    s->peak_S = best >= 0 ? s->S[best] : NAN;
    s->peak_k = best >= 0 && p->ssum[best] > 0 ? p->swk[best] / p->ssum[best] : NAN;
    return EV_OK;
}
