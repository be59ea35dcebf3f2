/* ev_t1 — see ev_t1.h. */
#include "ev_t1.h"

#include "ev_error.h"

#include <math.h>
#include <string.h>

#define S EV_MAX_SIDES

/* Position of vertex v in cell c, or -1. */
static int find_in_cell(const ev_tissue *t, int c, int v)
{
    const int *cv = t->cell_v + (size_t)c * S;
    for (int j = 0; j < t->cell_n[c]; j++)
        if (cv[j] == v) return j;
    return -1;
}

static int other_cell(const ev_tissue *t, int e, int c)
{
    return t->edge_c[2 * e] == c ? t->edge_c[2 * e + 1] : t->edge_c[2 * e];
}

/* The local configuration of a T1 on edge e. */
typedef struct t1_site {
    int a, b, L, R, Ca, Cb;
    int ja, jb;                  /* index of a in L, of b in R */
    int e_pa, e_bq, e_rb, e_as;  /* the four wing edges */
} t1_site;

static int t1_site_find(const ev_tissue *t, int e, t1_site *s)
{
    s->a = t->edge_v[2 * e];
    s->b = t->edge_v[2 * e + 1];
    s->L = t->edge_c[2 * e];
    s->R = t->edge_c[2 * e + 1];
    if (t->vert_deg[s->a] != 3 || t->vert_deg[s->b] != 3)
        return ev_error_set(EV_EREFUSED, "T1 on edge %d: vertices %d, %d are not both threefold", e, s->a, s->b);
    int nL = t->cell_n[s->L], nR = t->cell_n[s->R];
    if (nL <= 3 || nR <= 3)
        return ev_error_set(EV_EREFUSED, "T1 on edge %d refused: cell %d would have %d sides", e,
                            nL <= 3 ? s->L : s->R, (nL <= 3 ? nL : nR) - 1);
    s->ja = find_in_cell(t, s->L, s->a);
    s->jb = find_in_cell(t, s->R, s->b);
    if (s->ja < 0 || s->jb < 0 || t->cell_e[(size_t)s->L * S + s->ja] != e ||
        t->cell_e[(size_t)s->R * S + s->jb] != e)
        return ev_error_set(EV_ETOPOLOGY, "T1 on edge %d: cells and edge disagree", e);
    s->e_pa = t->cell_e[(size_t)s->L * S + (s->ja + nL - 1) % nL];
    s->e_bq = t->cell_e[(size_t)s->L * S + (s->ja + 1) % nL];
    s->e_rb = t->cell_e[(size_t)s->R * S + (s->jb + nR - 1) % nR];
    s->e_as = t->cell_e[(size_t)s->R * S + (s->jb + 1) % nR];
    s->Ca = other_cell(t, s->e_pa, s->L);
    s->Cb = other_cell(t, s->e_bq, s->L);
    if (other_cell(t, s->e_as, s->R) != s->Ca || other_cell(t, s->e_rb, s->R) != s->Cb)
        return ev_error_set(EV_EREFUSED, "T1 on edge %d: vertex neighbourhood is not a simple threefold star", e);
    if (s->Ca == s->Cb || s->Ca == s->L || s->Ca == s->R || s->Cb == s->L || s->Cb == s->R)
        return ev_error_set(EV_EREFUSED, "T1 on edge %d refused: the four cells around it are not distinct", e);
    if (t->cell_n[s->Ca] >= S || t->cell_n[s->Cb] >= S)
        return ev_error_set(EV_EREFUSED, "T1 on edge %d refused: a cell would exceed %d sides", e, S);
    return EV_OK;
}

int ev_t1_allowed(const ev_tissue *t, int e)
{
    t1_site s;
    return t1_site_find(t, e, &s) == EV_OK;
}

/* Remove entry j of a fixed-stride row of n entries. */
static void row_remove(int *row, int n, int j)
{
    memmove(row + j, row + j + 1, (size_t)(n - 1 - j) * sizeof *row);
}

/* Insert value at position j of a row of n entries (room for n+1). */
static void row_insert(int *row, int n, int j, int value)
{
    memmove(row + j + 1, row + j, (size_t)(n - j) * sizeof *row);
    row[j] = value;
}

/* Rotate the first n entries of a row left by one. */
static void row_rotate_left(int *row, int n)
{
    int first = row[0];
    memmove(row, row + 1, (size_t)(n - 1) * sizeof *row);
    row[n - 1] = first;
}

/* Cell c: remove the vertex after position j and the side j -> j+1, so that
 * side j then runs from vertex j to the old vertex j+2. */
static void drop_after(ev_tissue *t, int c, int j)
{
    int n = t->cell_n[c];
    int *cv = t->cell_v + (size_t)c * S, *ce = t->cell_e + (size_t)c * S;
    if (j == n - 1) { /* keep j+1 inside the row */
        row_rotate_left(cv, n);
        row_rotate_left(ce, n);
        j--;
    }
    row_remove(cv, n, j + 1);
    row_remove(ce, n, j);
    t->cell_n[c] = n - 1;
}

/* In vertex v's edge list, replace edge from by edge to. */
static void vert_replace(ev_tissue *t, int v, int from, int to)
{
    int *ve = t->vert_e + (size_t)v * EV_MAX_DEGREE;
    for (int k = 0; k < t->vert_deg[v]; k++)
        if (ve[k] == from) {
            ve[k] = to;
            return;
        }
}

static void edge_replace_vertex(ev_tissue *t, int e, int from, int to)
{
    if (t->edge_v[2 * e] == from) t->edge_v[2 * e] = to;
    else if (t->edge_v[2 * e + 1] == from) t->edge_v[2 * e + 1] = to;
}

static double wrap1(double x, double L)
{
    double y = x - L * floor(x / L);
    return (y >= L || y < 0) ? 0.0 : y;
}

int ev_t1_apply(ev_tissue *t, int e, double length) { return ev_t1_apply_event(t, e, length, NULL); }

int ev_t1_apply_event(ev_tissue *t, int e, double length, ev_t1_event *ev)
{
    if (!(length > 0)) return ev_error_set(EV_EINVAL, "T1 needs a positive new edge length (got %g)", length);
    t1_site s;
    int st = t1_site_find(t, e, &s);
    if (st) return st;
    const int a = s.a, b = s.b;
    double d[2] = {t->pos[2 * b] - t->pos[2 * a], t->pos[2 * b + 1] - t->pos[2 * a + 1]};
    ev_min_image(t->box, d);
    double l = hypot(d[0], d[1]);
    if (!(l > 0)) return ev_error_set(EV_EREFUSED, "T1 on edge %d refused: zero length, no direction", e);

    /* Cells. L: p a b q -> p a q (drop vertex b and side a->b). */
    drop_after(t, s.L, s.ja);
    /* R: r b a s -> r b s (drop vertex a and side b->a). */
    drop_after(t, s.R, s.jb);
    /* Ca: s a p -> s b a p (insert b before a, side b->a = e before a->p). */
    int ka = find_in_cell(t, s.Ca, a), nCa = t->cell_n[s.Ca];
    row_insert(t->cell_v + (size_t)s.Ca * S, nCa, ka, b);
    row_insert(t->cell_e + (size_t)s.Ca * S, nCa, ka, e);
    t->cell_n[s.Ca] = nCa + 1;
    /* Cb: q b r -> q a b r. */
    int kb = find_in_cell(t, s.Cb, b), nCb = t->cell_n[s.Cb];
    row_insert(t->cell_v + (size_t)s.Cb * S, nCb, kb, a);
    row_insert(t->cell_e + (size_t)s.Cb * S, nCb, kb, e);
    t->cell_n[s.Cb] = nCb + 1;

    /* Edges and incidences. */
    t->edge_c[2 * e] = s.Cb;
    t->edge_c[2 * e + 1] = s.Ca;
    edge_replace_vertex(t, s.e_bq, b, a);
    edge_replace_vertex(t, s.e_as, a, b);
    vert_replace(t, a, s.e_as, s.e_bq);
    vert_replace(t, b, s.e_bq, s.e_as);

    /* Geometry: perpendicular edge through the midpoint, a towards L. */
    double mx = t->pos[2 * a] + 0.5 * d[0], my = t->pos[2 * a + 1] + 0.5 * d[1];
    double h = 0.5 * length / l;
    double nx = -d[1] * h, ny = d[0] * h; /* (length/2) * unit left normal */
    t->pos[2 * a] = wrap1(mx + nx, t->box[0]);
    t->pos[2 * a + 1] = wrap1(my + ny, t->box[1]);
    t->pos[2 * b] = wrap1(mx - nx, t->box[0]);
    t->pos[2 * b + 1] = wrap1(my - ny, t->box[1]);
    if (ev) {
        double dn[2] = {t->pos[2 * b] - t->pos[2 * a], t->pos[2 * b + 1] - t->pos[2 * a + 1]};
        ev_min_image(t->box, dn);
        *ev = (ev_t1_event){.edge = e, .vertices = {a, b}, .cells = {s.L, s.R, s.Cb, s.Ca}, .length = hypot(dn[0], dn[1])};
    }
    return EV_OK;
}
