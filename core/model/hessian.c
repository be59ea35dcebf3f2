/* ev_hessian — see ev_hessian.h. */
#include "ev_hessian.h"

#include "ev_error.h"
#include "hessian_impl.h"
#include "ev_geom.h"
#include "ev_prism.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void ev_hessian_vae_cell(const ev_vae_params *p, double A, double P, double h, ev_cell_d2 *d)
{
    /* W = kV (A h - 1)^2 + (2A + P h - S0)^2 - gamma/2 P h + kP (P - L0)^2 + kh (h - h0)^2 */
    double dV = A * h - 1.0, dS = 2.0 * A + P * h - p->S0;
    double cV = 2.0 * p->kV * dV, cS = 2.0 * dS, g2 = 0.5 * p->gamma;
    d->A = cV * h + 2.0 * cS;
    d->P = cS * h - g2 * h + 2.0 * p->kP * (P - p->L0);
    d->h = cV * A + cS * P - g2 * P + 2.0 * p->kh * (h - p->h0);
    d->AA = 2.0 * p->kV * h * h + 8.0;
    d->AP = 4.0 * h;
    d->PP = 2.0 * h * h + 2.0 * p->kP;
    d->Ah = 2.0 * p->kV * A * h + cV + 4.0 * P;
    d->Ph = 2.0 * P * h + cS - g2;
    d->hh = 2.0 * p->kV * A * A + 2.0 * P * P + 2.0 * p->kh;
}

void ev_hessian_projected_cell(const ev_projected_params *p, double A, double P, ev_cell_d2 *d)
{
    memset(d, 0, sizeof *d);
    d->A = 2.0 * p->kA * (A - 1.0);
    d->P = 2.0 * (P - p->p0);
    d->AA = 2.0 * p->kA;
    d->PP = 2.0;
}

ev_sparse *ev_hessian_pattern(const ev_tissue *t) { return ev_hessian_pattern_layers(t, 1); }

ev_sparse *ev_hessian_pattern_layers(const ev_tissue *t, int layers)
{
    const int nv = t->nv;
    if (layers != 1 && layers != 2) {
        ev_error_set(EV_EINVAL, "a Hessian pattern has 1 or 2 vertex layers (got %d)", layers);
        return NULL;
    }
    int *cnt = calloc((size_t)nv + 1, sizeof *cnt), *ptr = NULL, *adj = NULL;
    ev_sparse *s = NULL;
    if (!cnt) goto nomem;
    for (int c = 0; c < t->nc; c++)
        for (int j = 0; j < t->cell_n[c]; j++) cnt[t->cell_v[(size_t)c * EV_MAX_SIDES + j]] += t->cell_n[c] - 1;
    ptr = malloc(((size_t)nv + 1) * sizeof *ptr);
    if (!ptr) goto nomem;
    ptr[0] = 0;
    for (int v = 0; v < nv; v++) ptr[v + 1] = ptr[v] + cnt[v];
    adj = malloc(((size_t)ptr[nv] + 1) * sizeof *adj);
    if (!adj) goto nomem;
    memset(cnt, 0, (size_t)nv * sizeof *cnt);
    for (int c = 0; c < t->nc; c++) {
        const int *cv = t->cell_v + (size_t)c * EV_MAX_SIDES, n = t->cell_n[c];
        for (int j = 0; j < n; j++)
            for (int k = 0; k < n; k++)
                if (k != j) adj[ptr[cv[j]] + cnt[cv[j]]++] = cv[k];
    }
    /* two vertices sharing two cells are listed twice: ev_sparse_alloc_graph ignores duplicates */
    if (layers == 1) {
        s = ev_sparse_alloc_graph(nv, 2, ptr, adj);
    } else {
        /* apical node v and basal node nv + v: each couples to both layers of every vertex of its
         * cells, and to its own other layer */
        int *ptr2 = malloc(((size_t)2 * nv + 1) * sizeof *ptr2);
        int *adj2 = malloc(((size_t)4 * ptr[nv] + 2 * (size_t)nv + 1) * sizeof *adj2);
        if (!ptr2 || !adj2) {
            free(ptr2);
            free(adj2);
            goto nomem;
        }
        int q = 0;
        for (int node = 0; node < 2 * nv; node++) {
            const int v = node % nv;
            ptr2[node] = q;
            adj2[q++] = node < nv ? nv + v : v;
            for (int k = ptr[v]; k < ptr[v + 1]; k++) {
                adj2[q++] = adj[k];
                adj2[q++] = nv + adj[k];
            }
        }
        ptr2[2 * nv] = q;
        s = ev_sparse_alloc_graph(2 * nv, 2, ptr2, adj2);
        free(ptr2);
        free(adj2);
    }
    free(cnt);
    free(ptr);
    free(adj);
    return s;
nomem:
    free(cnt);
    free(ptr);
    free(adj);
    ev_error_set(EV_ENOMEM, "out of memory building the Hessian pattern of %d vertices", nv);
    return NULL;
}

ev_hessian_map *ev_hessian_map_alloc(const ev_tissue *t, const ev_sparse *K)
{
    return ev_hessian_map_alloc_layers(t, K, 1);
}

ev_hessian_map *ev_hessian_map_alloc_layers(const ev_tissue *t, const ev_sparse *K, int layers)
{
    ev_hessian_map *map = calloc(1, sizeof *map);
    if (!map || !(map->start = malloc(((size_t)t->nc + 1) * sizeof *map->start))) goto nomem;
    map->start[0] = 0;
    for (int c = 0; c < t->nc; c++) {
        size_t m = 2 * (size_t)layers * t->cell_n[c];
        map->start[c + 1] = map->start[c] + m * (m + 1) / 2;
    }
    if (!(map->idx = malloc((map->start[t->nc] + 1) * sizeof *map->idx))) goto nomem;
    for (int c = 0; c < t->nc; c++) {
        const int *cv = t->cell_v + (size_t)c * EV_MAX_SIDES, n = t->cell_n[c], m = 2 * layers * n;
        int *q = map->idx + map->start[c];
        for (int i = 0; i < m; i++)
            for (int k = i; k < m; k++) {
                *q = ev_sparse_index(K, ev_hessian_local_unknown(t, cv, n, i), ev_hessian_local_unknown(t, cv, n, k));
                if (*q++ < 0) {
                    ev_hessian_map_free(map);
                    ev_error_set(EV_EINVAL, "cell %d is not in the Hessian pattern", c);
                    return NULL;
                }
            }
    }
    return map;
nomem:
    ev_hessian_map_free(map);
    ev_error_set(EV_ENOMEM, "out of memory mapping the Hessian of %d cells", t->nc);
    return NULL;
}

void ev_hessian_map_free(ev_hessian_map *map)
{
    if (!map) return;
    free(map->start);
    free(map->idx);
    free(map);
}

/* The sums of ev_hessian_eval and ev_hessian_eval_box: pos are the positions
 * r (in t's box), K receives lambda^2 d2W/dr2, hcol lambda d2W/dr dh, and
 * when scol is not NULL it receives d2W/dx dsigma and corner[3] the
 * d2W/dh2, d2W/dh dsigma, d2W/dsigma2 of the scaled energy (ev_hessian.h);
 * otherwise *hh (may be NULL) receives d2W/dh2. */
static void eval_cells(const ev_tissue *t, const ev_vae_params *vae, const ev_projected_params *proj,
                       const double *pos, double h, double lambda, ev_sparse *K, const ev_hessian_map *map,
                       double *hcol, double *hh, double *scol, double *corner, int gauss_newton)
{
    enum { M = 2 * EV_MAX_SIDES };
    double a[M], b[M], gA[M], gP[M];
    double H[M * M]; /* upper triangle of the cell block, row-major [m][m] */
    const double l2 = lambda * lambda;
    ev_sparse_zero(K);
    double *Kx = ev_sparse_values(K);
    if (hcol) memset(hcol, 0, (size_t)t->nv * 2 * sizeof *hcol);
    if (scol) memset(scol, 0, (size_t)t->nv * 2 * sizeof *scol);
    double dhh = 0.0, dhs = 0.0, dss = 0.0;
    for (int c = 0; c < t->nc; c++) {
        const int *cv = t->cell_v + (size_t)c * EV_MAX_SIDES;
        int n = ev_prism_unwrap(t, c, pos, NULL, a, b, NULL), m = 2 * n;
        double A, P;
        ev_polygon_area_perimeter_grad(n, a, &A, &P, gA, gP);
        ev_cell_d2 d;
        if (vae) ev_hessian_vae_cell(vae, A, P, h, &d);
        else ev_hessian_projected_cell(proj, A, P, &d);
        if (gauss_newton) d.A = d.P = 0.0; /* the residuals' second derivatives are dropped */
        for (int i = 0; i < m; i++)
            for (int k = i; k < m; k++)
                H[i * m + k] = d.AA * gA[i] * gA[k] + d.AP * (gA[i] * gP[k] + gP[i] * gA[k]) + d.PP * gP[i] * gP[k];
        for (int j = 0; j < n; j++) {
            int nx = (j + 1 == n) ? 0 : j + 1;
            /* shoelace: d2A/dx_j dy_nx = +1/2, d2A/dy_j dx_nx = -1/2 (stored upper: row < column) */
            int xj = 2 * j, yj = 2 * j + 1, xn = 2 * nx, yn = 2 * nx + 1;
            double hA = 0.5 * d.A;
            if (xj < yn) H[xj * m + yn] += hA;
            else H[yn * m + xj] += hA;
            if (yj < xn) H[yj * m + xn] -= hA;
            else H[xn * m + yj] -= hA;
            /* side j -> nx: length Hessian (I - e e^T)/l, times E_P */
            double ex = a[xn] - a[xj], ey = a[yn] - a[yj], l = sqrt(ex * ex + ey * ey);
            if (!(l > 0.0) || gauss_newton) continue; /* a collapsed side: no length Hessian (its gradient is taken as 0 too) */
            ev_hessian_add_side(H, m, xj, yj, xn, yn, ex, ey, l, d.P);
        }
        const int *q = map ? ev_hessian_map_cell(map, c) : NULL;
        /* sigma = ln lambda: dA/dsigma = 2A, dP/dsigma = P, d gA/dsigma = gA, d gP/dsigma = 0 */
        const double sA = 2.0 * d.A + 2.0 * A * d.AA + P * d.AP, sP = d.P + 2.0 * A * d.AP + P * d.PP;
        for (int i = 0; i < m; i++) {
            int gi = ev_hessian_local_unknown(t, cv, n, i);
            if (q)
                for (int k = i; k < m; k++) Kx[*q++] += l2 * H[i * m + k];
            else
                for (int k = i; k < m; k++)
                    ev_sparse_add(K, gi, ev_hessian_local_unknown(t, cv, n, k), l2 * H[i * m + k]);
            if (hcol) hcol[gi] += lambda * (d.Ah * gA[i] + d.Ph * gP[i]);
            if (scol) scol[gi] += lambda * (sA * gA[i] + sP * gP[i]);
        }
        dhh += d.hh;
        if (scol) {
            dhs += 2.0 * A * d.Ah + P * d.Ph;
            dss += 4.0 * A * A * d.AA + 4.0 * A * P * d.AP + P * P * d.PP + 4.0 * A * d.A + P * d.P;
        }
    }
    if (hh) *hh = dhh;
    if (corner) {
        corner[0] = dhh;
        corner[1] = dhs;
        corner[2] = dss;
    }
}

void ev_hessian_eval(const ev_tissue *t, const ev_vae_params *vae, const ev_projected_params *proj,
                     const double *pos, double h, ev_sparse *K, const ev_hessian_map *map, double *hcol,
                     double *hh)
{
    eval_cells(t, vae, proj, pos, h, 1.0, K, map, hcol, hh, NULL, NULL, 0);
}

void ev_hessian_eval_gauss_newton(const ev_tissue *t, const ev_projected_params *proj, const double *pos,
                                  ev_sparse *K, const ev_hessian_map *map)
{
    eval_cells(t, NULL, proj, pos, 0.0, 1.0, K, map, NULL, NULL, NULL, NULL, 1);
}

void ev_hessian_eval_box(const ev_tissue *t, const ev_vae_params *p, const double *pos, double lambda, double h,
                         ev_sparse *K, const ev_hessian_map *map, double *hcol, double *scol, double corner[3])
{
    eval_cells(t, p, NULL, pos, h, lambda, K, map, hcol, NULL, scol, corner, 0);
}
