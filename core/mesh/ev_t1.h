/* ev_t1 — T1 (neighbour-exchange) transitions on threefold vertices.
 *
 * Edge e = (a -> b) between cell L (left of a->b, traverses a->b) and R
 * (traverses b->a); Ca is the third cell at a, Cb the third cell at b:
 *
 *        L: ... p a b q ...        R: ... r b a s ...
 *       Ca: ... s a p ...         Cb: ... q b r ...
 *
 * After the T1, L and R no longer touch and Ca, Cb share the edge e:
 *
 *        L: ... p a q ...          R: ... r b s ...
 *       Ca: ... s b a p ...       Cb: ... q a b r ...
 *
 * Edge e keeps its index and now runs a -> b with Cb on its left, Ca on its
 * right; edge b-q becomes a-q and edge a-s becomes b-s (same indices, same
 * cells); every other edge is untouched, so edge-indexed data (tensions)
 * stay attached to their edges. Geometry: with m the midpoint of the old edge
 * and n the unit normal pointing into L, a moves to m + (length/2) n and b to
 * m - (length/2) n (the new edge is perpendicular to the old one through its
 * midpoint), both wrapped into the box. cell_n, cell_v, cell_e, edge_v,
 * edge_c and vert_e are updated in O(EV_MAX_SIDES) operations, independent of
 * the tissue size; the edge and vertex counts do not change.
 *
 * Applying the T1 twice to the same edge gives back the original tiling with
 * the labels a and b exchanged (the edge has turned by 180 degrees).
 *
 * Refused (EV_EREFUSED, tissue unchanged) when L or R has only 3 sides (it
 * would become a 2-gon), when a or b is not threefold, when Ca or Cb would
 * exceed EV_MAX_SIDES, when the four cells are not distinct, or when the
 * edge has zero length. */
#ifndef EV_T1_H
#define EV_T1_H

#include "ev_tissue.h"

/* Perform the T1 on edge e; the new edge has the given length (> 0). */
int ev_t1_apply(ev_tissue *t, int e, double length);

/* What a T1 did, for a log of the transitions. */
typedef struct ev_t1_event {
    int edge;      /* the edge (it keeps its index) */
    int vertices[2]; /* its end points a, b (they keep their indices; a moves into L) */
    int cells[4];  /* L, R: the cells that lost their contact (left, right of the old edge);
                      Cb, Ca: the cells that gained it (left, right of the new edge) */
    double length; /* the new edge's length (minimum image of its end points) */
} ev_t1_event;

/* ev_t1_apply that, when it succeeds and ev is not NULL, fills *ev. */
int ev_t1_apply_event(ev_tissue *t, int e, double length, ev_t1_event *ev);

/* 1 if ev_t1_apply(t, e, .) would be accepted on topological grounds. */
int ev_t1_allowed(const ev_tissue *t, int e);

#endif
