/* ev_hessian_asym — the exact Hessian of the asymmetric-prism VAE energy
 * (SM I geometry, apical and basal vertices independent); see ev_hessian.h.
 *
 * Cell energy E = kV (V - 1)^2 + (S - S0)^2 - gamma/2 A_lat + kP (P - L0)^2
 * (P the apical in-plane perimeter; the height penalty kh (h - h0)^2 per
 * cell is added to the h-h corner). With the cell's local unknowns u
 * (layout below) and q in {V, S, P},
 *     d2E/du2 = sum_q E_qq grad q grad q^T
 *               + cV d2V/du2 + cS d2S/du2 + cL d2A_lat/du2 + cP d2P/du2,
 * where E_qq = 2 kV, 2, 2 kP and cV = 2 kV (V - 1), cS = 2 (S - S0),
 * cL = -gamma/2, cP = 2 kP (P - L0). Every term is analytic: the second
 * derivatives of V, S and A_lat of the triangulated prism come from
 * ev_prism_cell_hess (in the 2n points' 3D coordinates; the apical z
 * coordinates are all h, so their rows and columns add up into the height
 * entry, and the basal ones, fixed at z = 0, drop out), and d2P is the sum
 * over the apical sides of the length Hessian (I - e e^T)/l.
 *
 * Local unknowns of a cell with n sides (m = 4n + 1): apical vertex j,
 * coordinate k -> 2j + k; basal vertex j -> 2n + 2j + k; the height -> 4n. */
#include "ev_hessian.h"

#include "ev_error.h"
#include "ev_geom.h"
#include "ev_prism.h"
#include "hessian_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int ev_hessian_eval_asym(const ev_tissue *t, const ev_vae_params *p, const double *pos, const double *basal, double h,
                         ev_sparse *K, const ev_hessian_map *map, double *hcol, double *hh)
{
    int nmax = 0;
    for (int c = 0; c < t->nc; c++) nmax = t->cell_n[c] > nmax ? t->cell_n[c] : nmax;
    const size_t mm = 4 * (size_t)nmax + 1, pm = 6 * (size_t)nmax;
    /* H [mm][mm] (local unknowns), G [pm][pm] (point coordinates), three local vectors [mm] */
    double *H = malloc((mm * mm + pm * pm + 3 * mm) * sizeof *H);
    if (!H) return ev_error_set(EV_ENOMEM, "out of memory for the asymmetric Hessian (%zu unknowns per cell)", mm);
    double *G = H + mm * mm, *LV = G + pm * pm, *LS = LV + mm, *LP = LS + mm;
    double a[2 * EV_MAX_SIDES], b[2 * EV_MAX_SIDES], gP[2 * EV_MAX_SIDES];
    int loc[6 * EV_MAX_SIDES];
    ev_prism_cell pc;
    ev_sparse_zero(K);
    const int nv = t->nv;
    if (hcol) memset(hcol, 0, (size_t)nv * 4 * sizeof *hcol);
    double dhh = 2.0 * p->kh * t->nc;
    for (int c = 0; c < t->nc; c++) {
        const int *cv = t->cell_v + (size_t)c * EV_MAX_SIDES;
        const int n = ev_prism_unwrap(t, c, pos, basal, a, b, NULL), m = 4 * n + 1, ld = 6 * n;
        ev_prism_cell_eval(n, a, b, h, 1, &pc);
        const double P = ev_polygon_perimeter_grad(n, a, gP);
        const double cV = 2.0 * p->kV * (pc.V - 1.0), cS = 2.0 * (pc.S - p->S0), cL = -0.5 * p->gamma,
                     cP = 2.0 * p->kP * (P - p->L0);
        ev_hessian_local_grad(n, pc.gV, LV);
        ev_hessian_local_grad(n, pc.gS, LS);
        memset(LP, 0, (size_t)m * sizeof *LP);
        memcpy(LP, gP, (size_t)2 * n * sizeof *LP);
        /* curvature of V, S, A_lat: point coordinate 3q + k -> local unknown loc (-1: basal z) */
        ev_prism_cell_hess(n, a, b, h, cV, cS, cL, G);
        for (int q = 0; q < 2 * n; q++)
            for (int k = 0; k < 3; k++) loc[3 * q + k] = k < 2 ? 2 * q + k : q < n ? 4 * n : -1;
        memset(H, 0, (size_t)m * m * sizeof *H);
        for (int i = 0; i < ld; i++) {
            if (loc[i] < 0) continue;
            double *Hi = H + (size_t)loc[i] * m;
            const double *Gi = G + (size_t)i * ld;
            for (int j = 0; j < ld; j++)
                if (loc[j] >= 0) Hi[loc[j]] += Gi[j];
        }
        /* curvature of P (apical sides), then the outer products; upper triangle from here on */
        for (int j = 0; j < n; j++) {
            const int nx = (j + 1 == n) ? 0 : j + 1;
            const double ex = a[2 * nx] - a[2 * j], ey = a[2 * nx + 1] - a[2 * j + 1], l = sqrt(ex * ex + ey * ey);
            if (l > 0.0) ev_hessian_add_side(H, m, 2 * j, 2 * j + 1, 2 * nx, 2 * nx + 1, ex, ey, l, cP);
        }
        const double kVV = 2.0 * p->kV, kSS = 2.0, kPP = 2.0 * p->kP;
        for (int i = 0; i < m; i++)
            for (int k = i; k < m; k++)
                H[(size_t)i * m + k] += kVV * LV[i] * LV[k] + kSS * LS[i] * LS[k] + kPP * LP[i] * LP[k];
        dhh += ev_hessian_add_cell_asym(t, cv, n, H, K, map ? ev_hessian_map_cell(map, c) : NULL, hcol);
    }
    free(H);
    if (hh) *hh = dhh;
    return EV_OK;
}
