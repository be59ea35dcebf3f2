/* ev_hessian_asym — the Hessian of the asymmetric-prism VAE energy (SM I
 * geometry, apical and basal vertices independent); see ev_hessian.h.
 *
 * Cell energy E = kV (V - 1)^2 + (S - S0)^2 - gamma/2 A_lat + kP (P - L0)^2
 * (P the apical in-plane perimeter; the height penalty kh (h - h0)^2 per
 * cell is added to the h-h corner). With the cell's local unknowns u
 * (layout below) and q in {V, S, P},
 *     d2E/du2 = sum_q E_qq grad q grad q^T + d/du [ C(u) ],
 *     C(u) = cV grad V + cS grad S + cL grad A_lat + cP grad P,
 * where E_qq = 2 kV, 2, 2 kP and the coefficients cV = 2 kV (V - 1),
 * cS = 2 (S - S0), cL = -gamma/2, cP = 2 kP (P - L0) are held at the point of
 * evaluation. The outer products (which carry the stiff kV term) are exact;
 * the curvature part d C / du is a central difference of the analytic
 * gradients (ev_prism_cell_eval, ev_polygon_perimeter_grad) with step
 * EV_HESSIAN_ASYM_STEP, made symmetric. Its error is O(step^2 |C'''|) +
 * O(eps |C| / step): ~1e-10 relative to the Hessian's diagonal on unit
 * cells, far below what a Newton step needs (tests/relax3d/test_hessian
 * compares the whole Hessian with differences of the full gradient).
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

#define EV_HESSIAN_ASYM_STEP 7.62939453125e-06 /* 2^-17 [V0^(1/3)]: exact in binary */

/* The weighted gradient C(u) [4n+1] of the cell at (a, b, h) with the
 * coefficients c = {cV, cS, cL, cP}; pc, gP [2n] and *P are scratch (left
 * holding the geometry, the apical perimeter gradient and perimeter there). */
static void weighted_grad(int n, const double *a, const double *b, double h, const double c[4], double *out,
                          ev_prism_cell *pc, double *gP, double *P)
{
    *P = ev_polygon_perimeter_grad(n, a, gP);
    ev_prism_cell_eval(n, a, b, h, 1, pc);
    double gh = 0.0;
    for (int i = 0; i < 2 * n; i++) {
        for (int k = 0; k < 2; k++)
            out[2 * i + k] = c[0] * pc->gV[3 * i + k] + c[1] * pc->gS[3 * i + k] + c[2] * pc->gL[3 * i + k];
        if (i < n) gh += c[0] * pc->gV[3 * i + 2] + c[1] * pc->gS[3 * i + 2] + c[2] * pc->gL[3 * i + 2];
    }
    for (int i = 0; i < 2 * n; i++) out[i] += c[3] * gP[i];
    out[4 * n] = gh;
}

/* Local gradient [4n+1] of one geometric quantity from its point gradient
 * g[2n][3] (apical z components summed into the height entry). */
static void local_grad(int n, const double *g, double *out)
{
    double gh = 0.0;
    for (int i = 0; i < 2 * n; i++) {
        out[2 * i] = g[3 * i];
        out[2 * i + 1] = g[3 * i + 1];
        if (i < n) gh += g[3 * i + 2];
    }
    out[4 * n] = gh;
}

int ev_hessian_eval_asym(const ev_tissue *t, const ev_vae_params *p, const double *pos, const double *basal, double h,
                         ev_sparse *K, const ev_hessian_map *map, double *hcol, double *hh)
{
    int nmax = 0;
    for (int c = 0; c < t->nc; c++) nmax = t->cell_n[c] > nmax ? t->cell_n[c] : nmax;
    const size_t mm = 4 * (size_t)nmax + 1;
    /* H [mm][mm] (full), five local vectors [mm] */
    double *H = malloc((mm * mm + 5 * mm) * sizeof *H);
    if (!H) return ev_error_set(EV_ENOMEM, "out of memory for the asymmetric Hessian (%zu unknowns per cell)", mm);
    double *LV = H + mm * mm, *LS = LV + mm, *LP = LS + mm, *Cp = LP + mm, *Cm = Cp + mm;
    double a[2 * EV_MAX_SIDES], b[2 * EV_MAX_SIDES], gP[2 * EV_MAX_SIDES];
    ev_prism_cell pc;
    ev_sparse_zero(K);
    double *Kx = ev_sparse_values(K);
    const int nv = t->nv;
    if (hcol) memset(hcol, 0, (size_t)nv * 4 * sizeof *hcol);
    double dhh = 2.0 * p->kh * t->nc;
    const double step = EV_HESSIAN_ASYM_STEP;
    for (int c = 0; c < t->nc; c++) {
        const int *cv = t->cell_v + (size_t)c * EV_MAX_SIDES;
        const int n = ev_prism_unwrap(t, c, pos, basal, a, b, NULL), m = 4 * n + 1;
        double P;
        ev_prism_cell_eval(n, a, b, h, 1, &pc);
        P = ev_polygon_perimeter_grad(n, a, gP);
        const double coef[4] = {2.0 * p->kV * (pc.V - 1.0), 2.0 * (pc.S - p->S0), -0.5 * p->gamma,
                                2.0 * p->kP * (P - p->L0)};
        local_grad(n, pc.gV, LV);
        local_grad(n, pc.gS, LS);
        memset(LP, 0, (size_t)m * sizeof *LP);
        memcpy(LP, gP, (size_t)2 * n * sizeof *LP);
        /* curvature part, column by column: H[i][*] = dC/du_i */
        for (int i = 0; i < m; i++) {
            double *ui = i < 2 * n ? a + i : i < 4 * n ? b + (i - 2 * n) : NULL;
            double u0 = ui ? *ui : h, Pd;
            if (ui) *ui = u0 + step;
            weighted_grad(n, a, b, ui ? h : h + step, coef, Cp, &pc, gP, &Pd);
            if (ui) *ui = u0 - step;
            weighted_grad(n, a, b, ui ? h : h - step, coef, Cm, &pc, gP, &Pd);
            if (ui) *ui = u0;
            for (int k = 0; k < m; k++) H[(size_t)i * m + k] = (Cp[k] - Cm[k]) / (2.0 * step);
        }
        const double kVV = 2.0 * p->kV, kSS = 2.0, kPP = 2.0 * p->kP;
        for (int i = 0; i < m; i++)
            for (int k = i; k < m; k++) {
                double v = 0.5 * (H[(size_t)i * m + k] + H[(size_t)k * m + i]) + kVV * LV[i] * LV[k] +
                           kSS * LS[i] * LS[k] + kPP * LP[i] * LP[k];
                H[(size_t)i * m + k] = v; /* upper triangle, i <= k */
            }
        const int *q = map ? ev_hessian_map_cell(map, c) : NULL;
        for (int i = 0; i < 4 * n; i++) {
            const int gi = ev_hessian_local_unknown(t, cv, n, i);
            if (q)
                for (int k = i; k < 4 * n; k++) Kx[*q++] += H[(size_t)i * m + k];
            else
                for (int k = i; k < 4 * n; k++)
                    ev_sparse_add(K, gi, ev_hessian_local_unknown(t, cv, n, k), H[(size_t)i * m + k]);
            if (hcol) hcol[gi] += H[(size_t)i * m + 4 * n];
        }
        dhh += H[(size_t)(4 * n) * m + 4 * n];
    }
    free(H);
    if (hh) *hh = dhh;
    return EV_OK;
}
