/* ev_tissue — a planar tissue of polygonal cells in a periodic rectangle.
 *
 * Units: lengths in V0^(1/3) (2D runs: unit cell area), dimensionless.
 * Positions are stored as given (not necessarily wrapped into the box); every
 * edge vector is the minimum image of the difference of its end points, so an
 * edge must be shorter than half the box in each direction.
 *
 * Cells hold up to EV_MAX_SIDES vertices, counter-clockwise, in fixed-stride
 * rows (cell_v[c*EV_MAX_SIDES + j], j < cell_n[c]) so that T1 transitions edit a
 * cell in O(1). Edges and vertex incidences are derived from the cells by
 * ev_tissue_build_edges() and kept consistent by every topology operation.
 *
 * Edge e runs from edge_v[2e] (tail) to edge_v[2e+1] (head); edge_c[2e] is the
 * cell that traverses it tail->head (the cell on its left), edge_c[2e+1] the
 * cell that traverses it head->tail. cell_e[c*EV_MAX_SIDES + j] is the edge
 * between the cell's vertices j and j+1. vert_e[v*EV_MAX_DEGREE + k],
 * k < vert_deg[v], lists the edges touching vertex v.
 *
 * Ownership: an ev_tissue owns all of its arrays; ev_tissue_free releases them. */
#ifndef EV_TISSUE_H
#define EV_TISSUE_H

#include <stddef.h>

#define EV_MAX_SIDES 32
#define EV_MAX_DEGREE 16

typedef struct ev_tissue {
    double box[2];      /* Lx, Ly of the periodic rectangle [length] */
    int nv;             /* number of vertices */
    double *pos;        /* [nv][2] in-plane (apical) positions [length] */
    double *pos_basal;  /* [nv][2] basal positions, or NULL (symmetric state) */
    double height;      /* prism height h [length]; NAN for a 2D state */

    int nc;             /* number of cells */
    int *cell_n;        /* [nc] number of sides, 3..EV_MAX_SIDES */
    int *cell_v;        /* [nc][EV_MAX_SIDES] vertex indices, counter-clockwise */

    int ne;             /* number of edges (derived) */
    int *edge_v;        /* [ne][2] tail, head vertex */
    int *edge_c;        /* [ne][2] left cell (tail->head), right cell */
    int *cell_e;        /* [nc][EV_MAX_SIDES] edge of side j (vertex j -> j+1) */
    int *vert_deg;      /* [nv] number of edges at each vertex */
    int *vert_e;        /* [nv][EV_MAX_DEGREE] edges at each vertex */
} ev_tissue;

/* Allocate a tissue with nv vertices and nc cells; positions zero, cells empty,
 * height NAN, no edges. NULL on failure (message set). */
ev_tissue *ev_tissue_alloc(int nv, int nc);
void ev_tissue_free(ev_tissue *t); /* NULL is a no-op */
ev_tissue *ev_tissue_copy(const ev_tissue *t); /* deep copy, NULL on failure */

/* Allocate pos_basal as a copy of pos (asymmetric state). */
int ev_tissue_make_asymmetric(ev_tissue *t);

/* Derive edges, cell_e and vertex incidences from the cells. Fails with
 * EV_ETOPOLOGY when a directed side appears twice, a side has no opposite twin
 * or appears in one cell only, or a vertex exceeds EV_MAX_DEGREE. */
int ev_tissue_build_edges(ev_tissue *t);

/* Contract sides to points (the closure of a fixed topology: a side of zero
 * length is a vertex of degree 4 or more). edges[nside] are edge indices of t
 * (t's edges must be built); the two end vertices of each are merged (groups
 * through chains of such sides are merged as one). vmap[t->nv] receives each
 * old vertex's index in the result; a group keeps the position of its member
 * with the lowest old index, and the new indices follow the old order of
 * those members. Cells keep their order and lose the contracted sides; the
 * result has its edges built. NULL (message set) when a cell would be left
 * with fewer than 3 sides, or on a bad edge index or no memory. */
ev_tissue *ev_tissue_contract(const ev_tissue *t, int nside, const int *edges, int *vmap);

/* Full consistency check (what a reader validates, docs/FORMAT.md): box positive and finite, coordinates
 * finite, indices in range, 3 <= sides <= EV_MAX_SIDES, no repeated vertex in a
 * cell, every edge in exactly two cells with opposite orientation, every edge
 * shorter than half the box, V - E + F = 0, every cell counter-clockwise with
 * positive area, cell areas summing to the box area (rel. 1e-8), and (if
 * present) derived edge arrays consistent with the cells. EV_ETOPOLOGY + message. */
int ev_tissue_validate(const ev_tissue *t);

/* Embedding diagnostics (not part of validation: the melt of SM II makes
 * short-lived folds, a tiny notch where a short edge's neighbour crosses it):
 * the number of cells whose polygon intersects itself, and of vertices where
 * the cells' interior angles do not add up to 2 pi (cells overlap). */
int ev_tissue_count_folds(const ev_tissue *t, const double *p, int *folded_cells, int *overlap_vertices);

/* Minimum image of a displacement (dx, dy) in a box: in place. */
static inline void ev_min_image(const double box[2], double d[2])
{
    d[0] -= box[0] * __builtin_nearbyint(d[0] / box[0]);
    d[1] -= box[1] * __builtin_nearbyint(d[1] / box[1]);
}

/* Unwrapped coordinates of cell c from positions p ([nv][2], t->pos or
 * t->pos_basal): xy[0] = p[v0], xy[j+1] = xy[j] + minimg(p[v_{j+1}] - p[v_j]).
 * xy has room for [cell_n[c]][2]. Returns the number of vertices. */
int ev_cell_unwrap(const ev_tissue *t, int c, const double *p, double *xy);

/* Signed area and perimeter of cell c from positions p. */
double ev_cell_area(const ev_tissue *t, int c, const double *p);
double ev_cell_perimeter(const ev_tissue *t, int c, const double *p);

/* Minimum-image vector of edge e (tail -> head) from positions p; returns length. */
double ev_edge_vector(const ev_tissue *t, int e, const double *p, double d[2]);

/* Fraction of non-hexagons d = 1 - f6. */
double ev_tissue_disorder(const ev_tissue *t);

/* Number of cells with exactly n sides (n = 4: quadrilaterals). */
int ev_tissue_count_sided(const ev_tissue *t, int n);

/* Length of the shortest edge (minimum image; edges built), INFINITY without edges. */
double ev_tissue_min_side(const ev_tissue *t);

/* Translate every position by (dx, dy) and wrap into [0, L). */
void ev_tissue_translate(ev_tissue *t, double dx, double dy);

/* Wrap every position into [0, L) (does not change any edge vector). */
void ev_tissue_wrap(ev_tissue *t);

/* Regular hexagonal lattice of nx * ny unit-area cells (ny even, both >= 2):
 * box Lx = nx*sqrt(3)*a, Ly = ny*1.5*a with hexagon side a = sqrt(2/(3*sqrt(3))),
 * so Lx*Ly = nx*ny. Pointy-top hexagons, nv = 2*nx*ny, edges built. */
ev_tissue *ev_tissue_hex_lattice(int nx, int ny);

#endif
