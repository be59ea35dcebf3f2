/* ev_structure — structure factor S(k) of points (cell centroids) in a
 * periodic box, with FFTW.
 *
 * S(k) = |sum_j exp(-i k.r_j)|^2 / N on the wave vectors compatible with the
 * box, k = 2 pi (m / Lx, n / Ly). The points are spread onto an mx x my grid
 * with a truncated Gaussian (Gaussian gridding, a type-1 non-uniform FFT),
 * the grid is Fourier transformed (one r2c plan made at alloc with
 * FFTW_ESTIMATE, so results are deterministic), and the Gaussian's transform
 * is divided out. S(k) is reported for 0 < |k| <= kmax = (pi / max(hx, hy))/2
 * (half the Nyquist wave number), where the result equals the direct sum to
 * ~1e-10 N (see structure.c).
 *
 * Radial average: bins of width dk = 2 pi / min(Lx, Ly) centred on multiples
 * of dk; bin b covers [(b - 1/2) dk, (b + 1/2) dk) (lattice shells whose |k|
 * is a multiple of 2 pi / L sit in a bin's middle, not on an edge) and holds the mean of S over its wave vectors (the
 * full k plane, both k and -k), their count, and their mean |k|. The first
 * peak is the bin with the largest mean S; peak_k is the S-weighted mean |k|
 * of the wave vectors in it (exact for a lattice: all its Bragg vectors have
 * one length). Units: k in 1/length. */
#ifndef EV_STRUCTURE_H
#define EV_STRUCTURE_H

#include <stddef.h>

typedef struct ev_structure ev_structure;

struct ev_structure {
    double box[2];
    int mx, my;       /* FFT grid */
    double kmax, dk;  /* reported range, radial bin width [1/length] */
    int nbins;        /* radial bins */
    double *k;        /* [nbins] mean |k| of the bin's wave vectors (NAN if empty) */
    double *S;        /* [nbins] mean S(k) (NAN if empty) */
    long *count;      /* [nbins] number of wave vectors */
    double peak_k, peak_S; /* first-peak position and height */
    void *priv;       /* FFTW grids and plan */
};

/* Smallest n >= max(need, 32), even, of the form 2^a 3^b 5^c 7^d (fast FFT). */
int ev_structure_good_size(double need);

/* Plan for a box; mx, my <= 0 choose a grid with spacing <= spacing
 * (length; e.g. a tenth of the cell spacing). NULL on failure. */
ev_structure *ev_structure_alloc(const double box[2], int mx, int my, double spacing);
void ev_structure_free(ev_structure *s); /* NULL is a no-op */

/* S(k) of n points r[n][2] (any coordinates; wrapped internally). */
int ev_structure_compute(ev_structure *s, int n, const double *r);

#endif
