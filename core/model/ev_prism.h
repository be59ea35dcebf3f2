/* ev_prism — general 3D geometry of prismatic cells (SM I), with analytic
 * gradients.
 *
 * A cell with n sides is a polyhedron with 2n points: apical points
 * A_j = (a_j, h), j < n, and basal points B_j = (b_j, 0), where a_j, b_j are
 * the unwrapped in-plane positions (counter-clockwise seen from +z). Its
 * faces, all oriented with outward normals, are
 *   apical   A_0 A_1 ... A_{n-1}            (normal +z)
 *   basal    B_{n-1} ... B_1 B_0            (normal -z)
 *   lateral  B_j B_{j+1} A_{j+1} A_j        (one quad per side; non-planar
 *                                             when a and b differ)
 * Point indexing in every gradient array: point j < n is A_j, point n + j is
 * B_j; array g[2n][3] holds d(quantity)/d(x, y, z) of each point.
 *
 * Face area (SM I): sum over the fan of triangles (r_mu, r_mu+1, c) about the
 * vertex mean c = (1/m) sum r_mu, each counted by its unsigned area
 * |(r_mu - c) x (r_mu+1 - c)|/2. For a planar polygon that is star-shaped
 * about c (every convex polygon) this is the polygon's area exactly.
 * Cell volume (SM I): sum over faces and fan triangles of
 * (1/6) c . (r_mu x r_mu+1), exact for the closed triangulated surface and
 * independent of the origin. Units: lengths [V0^(1/3)]. */
#ifndef EV_PRISM_H
#define EV_PRISM_H

#include "ev_tissue.h"

/* Area of a polygon of m points r[m][3] by the centroid fan. If g is not
 * NULL, g[m][3] receives dA/dr (overwritten). */
double ev_prism_polygon_area(int m, const double *r, double *g);

/* Signed volume term (1/6) sum_mu c . (r_mu x r_mu+1) of one outward-oriented
 * face r[m][3]. If g is not NULL, g[m][3] receives its gradient (overwritten). */
double ev_prism_face_volume(int m, const double *r, double *g);

/* Geometry of one prism cell and, if wanted, the gradients of V, S and the
 * lateral area with respect to its 2n points (layout above). */
typedef struct ev_prism_cell {
    int n;          /* sides */
    double V;       /* volume */
    double S;       /* total surface area = A_ap + A_bas + A_lat */
    double A_ap;    /* apical face area (centroid fan) */
    double A_bas;   /* basal face area (centroid fan) */
    double A_lat;   /* lateral area, sum of the n quads */
    double gV[2 * EV_MAX_SIDES * 3];
    double gS[2 * EV_MAX_SIDES * 3];
    double gL[2 * EV_MAX_SIDES * 3];
} ev_prism_cell;

/* Fill pc for the prism with apical a[n][2] at z = h and basal b[n][2] at
 * z = 0 (unwrapped, the same periodic image). want_grad = 0 skips the
 * gradients. */
void ev_prism_cell_eval(int n, const double *a, const double *b, double h, int want_grad, ev_prism_cell *pc);

/* Second derivatives of the same prism: H [6n][6n] (row-major, full,
 * symmetric; row and column 3p + k = coordinate k of point p) is overwritten
 * with cV d2V + cS d2S + cL d2A_lat. Exact, from the fan triangulation:
 * a triangle's area |t|/2, t = u x w (u, w its corners relative to the face
 * centre), has d2|t| = J^T (I - th th^T) J / |t| plus the bilinear part
 * th . (du x dw' + du' x dw) (J = dt/d(u, w), th = t/|t|); a triangle's
 * volume (1/6) c . (r x r') is trilinear; the centre c = (1/m) sum r enters
 * linearly. Triangles of zero area add no area curvature (their area
 * gradient is taken as 0). */
void ev_prism_cell_hess(int n, const double *a, const double *b, double h, double cV, double cS, double cL, double *H);

/* Unwrapped apical a[n][2] and basal b[n][2] coordinates of cell c, shifted
 * so that a_0 is the origin (cell-local coordinates, so that results do not
 * depend on where the cell sits in the box): a by minimum-image steps along
 * the cell, b_j = a_j + minimg(basal[v_j] - pos[v_j]). basal NULL means
 * b = a (symmetric). origin (may be NULL) receives the absolute position of
 * a_0. Returns n. */
int ev_prism_unwrap(const ev_tissue *t, int c, const double *pos, const double *basal, double *a, double *b,
                    double origin[2]);

/* Edge-based workspace for the closed-form energies (symmetric prisms, the
 * projected model): every edge vector and length is computed once per
 * evaluation instead of once per cell side. Needs t's derived edges. */
typedef struct ev_prism_ws {
    int ne, nc;
    double *edge; /* [ne][4]: minimum-image dx, dy of tail -> head, length l, 1/l */
    double *cP;   /* [nc] per-cell coefficient of the perimeter gradient (caller fills) */
    const double *eref; /* [ne][2] or NULL (borrowed): when set, ev_prism_edges takes
                         * displacements u[nv][2] from a reference state and sets
                         * d_e = eref_e + (u_head - u_tail), no minimum image; eref_e
                         * is the reference state's minimum-image edge vector */
} ev_prism_ws;

ev_prism_ws *ev_prism_ws_alloc(const ev_tissue *t); /* NULL on failure (message set) */
void ev_prism_ws_free(ev_prism_ws *ws);              /* NULL is a no-op */

/* Fill ws->edge from positions pos[nv][2] (or, with ws->eref set, from
 * displacements pos[nv][2] of the reference state: then the edge vectors carry
 * no round-off of the absolute coordinates, whose spacing ulp(L) limits how
 * small a force a state written as positions can have). */
void ev_prism_edges(const ev_tissue *t, const double *pos, ev_prism_ws *ws);

/* Cell c unwrapped from the edge vectors into cell-local xy[n][2] (xy[0] = 0);
 * *P receives its perimeter. Returns n. */
int ev_prism_cell_from_edges(const ev_tissue *t, int c, const ev_prism_ws *ws, double *xy, double *P);

/* g[v] += sum over edges of (cP[left] + cP[right]) dl_e/dr_v: the perimeter
 * part of a gradient whose per-cell perimeter coefficients are ws->cP. */
void ev_prism_scatter_perimeter(const ev_tissue *t, const ev_prism_ws *ws, double *g);

#endif
