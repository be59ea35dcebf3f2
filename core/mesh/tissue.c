/* ev_tissue — see ev_tissue.h. */
#include "ev_tissue.h"

#include "ev_error.h"
#include "ev_geom.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

ev_tissue *ev_tissue_alloc(int nv, int nc)
{
    if (nv < 0 || nc < 0) {
        ev_error_set(EV_EINVAL, "negative vertex or cell count");
        return NULL;
    }
    ev_tissue *t = calloc(1, sizeof *t);
    if (!t) goto fail;
    t->nv = nv;
    t->nc = nc;
    t->height = NAN;
    t->pos = calloc((size_t)nv * 2 + 1, sizeof *t->pos);
    t->cell_n = calloc((size_t)nc + 1, sizeof *t->cell_n);
    t->cell_v = calloc((size_t)nc * EV_MAX_SIDES + 1, sizeof *t->cell_v);
    if (!t->pos || !t->cell_n || !t->cell_v) goto fail;
    return t;
fail:
    ev_tissue_free(t);
    ev_error_set(EV_ENOMEM, "out of memory allocating a tissue of %d vertices, %d cells", nv, nc);
    return NULL;
}

static void free_derived(ev_tissue *t)
{
    free(t->edge_v);
    free(t->edge_c);
    free(t->cell_e);
    free(t->vert_deg);
    free(t->vert_e);
    t->edge_v = t->edge_c = t->cell_e = t->vert_deg = t->vert_e = NULL;
    t->ne = 0;
}

void ev_tissue_free(ev_tissue *t)
{
    if (!t) return;
    free(t->pos);
    free(t->pos_basal);
    free(t->cell_n);
    free(t->cell_v);
    free_derived(t);
    free(t);
}

static int *dup_ints(const int *src, size_t n)
{
    if (!src) return NULL;
    int *d = malloc((n + 1) * sizeof *d);
    if (d) memcpy(d, src, n * sizeof *d);
    return d;
}

ev_tissue *ev_tissue_copy(const ev_tissue *t)
{
    ev_tissue *c = ev_tissue_alloc(t->nv, t->nc);
    if (!c) return NULL;
    c->box[0] = t->box[0];
    c->box[1] = t->box[1];
    c->height = t->height;
    memcpy(c->pos, t->pos, (size_t)t->nv * 2 * sizeof *c->pos);
    memcpy(c->cell_n, t->cell_n, (size_t)t->nc * sizeof *c->cell_n);
    memcpy(c->cell_v, t->cell_v, (size_t)t->nc * EV_MAX_SIDES * sizeof *c->cell_v);
    if (t->pos_basal) {
        c->pos_basal = malloc(((size_t)t->nv * 2 + 1) * sizeof *c->pos_basal);
        if (!c->pos_basal) goto fail;
        memcpy(c->pos_basal, t->pos_basal, (size_t)t->nv * 2 * sizeof *c->pos_basal);
    }
    if (t->edge_v) {
        c->ne = t->ne;
        c->edge_v = dup_ints(t->edge_v, (size_t)t->ne * 2);
        c->edge_c = dup_ints(t->edge_c, (size_t)t->ne * 2);
        c->cell_e = dup_ints(t->cell_e, (size_t)t->nc * EV_MAX_SIDES);
        c->vert_deg = dup_ints(t->vert_deg, (size_t)t->nv);
        c->vert_e = dup_ints(t->vert_e, (size_t)t->nv * EV_MAX_DEGREE);
        if (!c->edge_v || !c->edge_c || !c->cell_e || !c->vert_deg || !c->vert_e) goto fail;
    }
    return c;
fail:
    ev_tissue_free(c);
    ev_error_set(EV_ENOMEM, "out of memory copying a tissue");
    return NULL;
}

int ev_tissue_make_asymmetric(ev_tissue *t)
{
    if (t->pos_basal) return EV_OK;
    t->pos_basal = malloc(((size_t)t->nv * 2 + 1) * sizeof *t->pos_basal);
    if (!t->pos_basal) return ev_error_set(EV_ENOMEM, "out of memory");
    memcpy(t->pos_basal, t->pos, (size_t)t->nv * 2 * sizeof *t->pos);
    return EV_OK;
}

/* Basic index checks that must hold before any derived structure is built. */
static int check_cells(const ev_tissue *t)
{
    for (int c = 0; c < t->nc; c++) {
        int n = t->cell_n[c];
        if (n < 3 || n > EV_MAX_SIDES)
            return ev_error_set(EV_ETOPOLOGY, "cell %d has %d sides (allowed 3..%d)", c, n,
                                EV_MAX_SIDES);
        const int *cv = t->cell_v + (size_t)c * EV_MAX_SIDES;
        for (int j = 0; j < n; j++) {
            if (cv[j] < 0 || cv[j] >= t->nv)
                return ev_error_set(EV_ETOPOLOGY, "cell %d vertex index %d out of range [0, %d)",
                                    c, cv[j], t->nv);
            for (int k = 0; k < j; k++)
                if (cv[k] == cv[j])
                    return ev_error_set(EV_ETOPOLOGY, "cell %d visits vertex %d twice", c, cv[j]);
        }
    }
    return EV_OK;
}

int ev_tissue_build_edges(ev_tissue *t)
{
    int st = check_cells(t);
    if (st) return st;
    free_derived(t);
    size_t nh = 0;
    for (int c = 0; c < t->nc; c++) nh += (size_t)t->cell_n[c];
    if (nh % 2)
        return ev_error_set(EV_ETOPOLOGY, "odd number of cell sides (%zu): some edge lies in one cell only", nh);
    /* Outgoing half-edges per vertex in CSR: out_start[v] .. out_start[v+1]. */
    int *out_start = calloc((size_t)t->nv + 1, sizeof *out_start);
    int *out_cell = malloc((nh + 1) * sizeof *out_cell);
    int *out_side = malloc((nh + 1) * sizeof *out_side);
    int *fill = calloc((size_t)t->nv + 1, sizeof *fill);
    t->ne = (int)(nh / 2);
    t->edge_v = malloc(((size_t)t->ne * 2 + 1) * sizeof *t->edge_v);
    t->edge_c = malloc(((size_t)t->ne * 2 + 1) * sizeof *t->edge_c);
    t->cell_e = malloc(((size_t)t->nc * EV_MAX_SIDES + 1) * sizeof *t->cell_e);
    t->vert_deg = calloc((size_t)t->nv + 1, sizeof *t->vert_deg);
    t->vert_e = malloc(((size_t)t->nv * EV_MAX_DEGREE + 1) * sizeof *t->vert_e);
    if (!out_start || !out_cell || !out_side || !fill || !t->edge_v || !t->edge_c || !t->cell_e ||
        !t->vert_deg || !t->vert_e) {
        st = ev_error_set(EV_ENOMEM, "out of memory building edges");
        goto done;
    }
    for (size_t i = 0; i < (size_t)t->nc * EV_MAX_SIDES; i++) t->cell_e[i] = -1;
    for (int c = 0; c < t->nc; c++)
        for (int j = 0; j < t->cell_n[c]; j++) out_start[t->cell_v[(size_t)c * EV_MAX_SIDES + j] + 1]++;
    for (int v = 0; v < t->nv; v++) out_start[v + 1] += out_start[v];
    for (int c = 0; c < t->nc; c++)
        for (int j = 0; j < t->cell_n[c]; j++) {
            int v = t->cell_v[(size_t)c * EV_MAX_SIDES + j];
            int slot = out_start[v] + fill[v]++;
            out_cell[slot] = c;
            out_side[slot] = j;
        }
    int ne = 0;
    for (int c = 0; c < t->nc && !st; c++) {
        const int *cv = t->cell_v + (size_t)c * EV_MAX_SIDES;
        int n = t->cell_n[c];
        for (int j = 0; j < n; j++) {
            if (t->cell_e[(size_t)c * EV_MAX_SIDES + j] >= 0) continue;
            int a = cv[j], b = cv[(j + 1) % n];
            int twin = -1, same = 0;
            for (int s = out_start[b]; s < out_start[b + 1]; s++) {
                int c2 = out_cell[s], j2 = out_side[s];
                int n2 = t->cell_n[c2];
                if (t->cell_v[(size_t)c2 * EV_MAX_SIDES + (j2 + 1) % n2] == a) {
                    if (twin >= 0) same = 1;
                    twin = s;
                }
            }
            for (int s = out_start[a]; s < out_start[a + 1]; s++) {
                int c2 = out_cell[s], j2 = out_side[s];
                if (c2 == c && j2 == j) continue;
                int n2 = t->cell_n[c2];
                if (t->cell_v[(size_t)c2 * EV_MAX_SIDES + (j2 + 1) % n2] == b) same = 1;
            }
            if (same) {
                st = ev_error_set(EV_ETOPOLOGY, "edge %d-%d lies in more than two cells or twice in one orientation", a, b);
                break;
            }
            if (twin < 0) {
                st = ev_error_set(EV_ETOPOLOGY, "edge %d-%d of cell %d lies in one cell only (no opposite twin)", a, b, c);
                break;
            }
            int c2 = out_cell[twin], j2 = out_side[twin];
            if (c2 == c) {
                st = ev_error_set(EV_ETOPOLOGY, "cell %d borders itself along edge %d-%d", c, a, b);
                break;
            }
            if (ne >= t->ne) {
                st = ev_error_set(EV_ETOPOLOGY, "inconsistent side count");
                break;
            }
            t->edge_v[2 * ne] = a;
            t->edge_v[2 * ne + 1] = b;
            t->edge_c[2 * ne] = c;
            t->edge_c[2 * ne + 1] = c2;
            t->cell_e[(size_t)c * EV_MAX_SIDES + j] = ne;
            t->cell_e[(size_t)c2 * EV_MAX_SIDES + j2] = ne;
            for (int k = 0; k < 2 && !st; k++) {
                int v = t->edge_v[2 * ne + k];
                if (t->vert_deg[v] >= EV_MAX_DEGREE)
                    st = ev_error_set(EV_ETOPOLOGY, "vertex %d has more than %d edges", v, EV_MAX_DEGREE);
                else
                    t->vert_e[(size_t)v * EV_MAX_DEGREE + t->vert_deg[v]++] = ne;
            }
            ne++;
        }
    }
done:
    free(out_start);
    free(out_cell);
    free(out_side);
    free(fill);
    if (st) free_derived(t);
    return st;
}

int ev_cell_unwrap(const ev_tissue *t, int c, const double *p, double *xy)
{
    const int *cv = t->cell_v + (size_t)c * EV_MAX_SIDES;
    int n = t->cell_n[c];
    xy[0] = p[2 * cv[0]];
    xy[1] = p[2 * cv[0] + 1];
    for (int j = 1; j < n; j++) {
        double d[2] = {p[2 * cv[j]] - p[2 * cv[j - 1]], p[2 * cv[j] + 1] - p[2 * cv[j - 1] + 1]};
        ev_min_image(t->box, d);
        xy[2 * j] = xy[2 * j - 2] + d[0];
        xy[2 * j + 1] = xy[2 * j - 1] + d[1];
    }
    return n;
}

double ev_cell_area(const ev_tissue *t, int c, const double *p)
{
    double xy[2 * EV_MAX_SIDES];
    int n = ev_cell_unwrap(t, c, p, xy);
    return ev_polygon_area(n, xy);
}

double ev_cell_perimeter(const ev_tissue *t, int c, const double *p)
{
    double xy[2 * EV_MAX_SIDES];
    int n = ev_cell_unwrap(t, c, p, xy);
    return ev_polygon_perimeter(n, xy);
}

double ev_edge_vector(const ev_tissue *t, int e, const double *p, double d[2])
{
    int a = t->edge_v[2 * e], b = t->edge_v[2 * e + 1];
    d[0] = p[2 * b] - p[2 * a];
    d[1] = p[2 * b + 1] - p[2 * a + 1];
    ev_min_image(t->box, d);
    return hypot(d[0], d[1]);
}

int ev_tissue_count_sided(const ev_tissue *t, int n)
{
    int k = 0;
    for (int c = 0; c < t->nc; c++) k += (t->cell_n[c] == n);
    return k;
}

double ev_tissue_min_side(const ev_tissue *t)
{
    double m = INFINITY, d[2];
    for (int e = 0; e < t->ne; e++) {
        double l = ev_edge_vector(t, e, t->pos, d);
        if (l < m) m = l;
    }
    return m;
}

double ev_tissue_disorder(const ev_tissue *t)
{
    if (t->nc == 0) return 0.0;
    return 1.0 - (double)ev_tissue_count_sided(t, 6) / (double)t->nc;
}

static double wrap1(double x, double L)
{
    double y = x - L * floor(x / L);
    return (y >= L) ? 0.0 : y;
}

void ev_tissue_wrap(ev_tissue *t)
{
    for (int v = 0; v < t->nv; v++)
        for (int k = 0; k < 2; k++) {
            t->pos[2 * v + k] = wrap1(t->pos[2 * v + k], t->box[k]);
            if (t->pos_basal) t->pos_basal[2 * v + k] = wrap1(t->pos_basal[2 * v + k], t->box[k]);
        }
}

void ev_tissue_translate(ev_tissue *t, double dx, double dy)
{
    for (int v = 0; v < t->nv; v++) {
        t->pos[2 * v] += dx;
        t->pos[2 * v + 1] += dy;
        if (t->pos_basal) {
            t->pos_basal[2 * v] += dx;
            t->pos_basal[2 * v + 1] += dy;
        }
    }
    ev_tissue_wrap(t);
}

static int validate_positions(const ev_tissue *t, const double *p, const char *which)
{
    if (!p) return EV_OK;
    for (int v = 0; v < t->nv; v++)
        if (!isfinite(p[2 * v]) || !isfinite(p[2 * v + 1]))
            return ev_error_set(EV_ETOPOLOGY, "%s position of vertex %d is not finite", which, v);
    return EV_OK;
}

/* 1 if no two non-adjacent sides of the polygon intersect. */
static int polygon_is_simple(int n, const double *xy)
{
    for (int i = 0; i < n; i++) {
        const double *a = xy + 2 * i, *b = xy + 2 * ((i + 1) % n);
        for (int j = i + 2; j < n; j++) {
            if (i == 0 && j == n - 1) continue;
            const double *c = xy + 2 * j, *d = xy + 2 * ((j + 1) % n);
            double d1 = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
            double d2 = (b[0] - a[0]) * (d[1] - a[1]) - (b[1] - a[1]) * (d[0] - a[0]);
            double d3 = (d[0] - c[0]) * (a[1] - c[1]) - (d[1] - c[1]) * (a[0] - c[0]);
            double d4 = (d[0] - c[0]) * (b[1] - c[1]) - (d[1] - c[1]) * (b[0] - c[0]);
            if (((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0)) && d1 * d2 != 0 && d3 * d4 != 0) return 0;
        }
    }
    return 1;
}

static int validate_geometry(const ev_tissue *t, const double *p, const char *which)
{
    if (!p) return EV_OK;
    for (int c = 0; c < t->nc; c++) {
        const int *cv = t->cell_v + (size_t)c * EV_MAX_SIDES;
        int n = t->cell_n[c];
        for (int j = 0; j < n; j++) {
            int a = cv[j], b = cv[(j + 1) % n];
            double d[2] = {p[2 * b] - p[2 * a], p[2 * b + 1] - p[2 * a + 1]};
            ev_min_image(t->box, d);
            if (fabs(d[0]) >= 0.5 * t->box[0] * (1 - 1e-12) || fabs(d[1]) >= 0.5 * t->box[1] * (1 - 1e-12))
                return ev_error_set(EV_ETOPOLOGY, "%s edge %d-%d of cell %d is not shorter than half the box", which, a, b, c);
        }
    }
    double sum = 0.0;
    for (int c = 0; c < t->nc; c++) {
        double a = ev_cell_area(t, c, p);
        if (!(a > 0.0))
            return ev_error_set(EV_ETOPOLOGY, "%s polygon of cell %d is not counter-clockwise (area %g)", which, c, a);
        sum += a;
    }
    double box_area = t->box[0] * t->box[1];
    if (fabs(sum - box_area) > 1e-8 * box_area)
        return ev_error_set(EV_ETOPOLOGY, "%s cell areas sum to %.12g, box area is %.12g: cells overlap or leave gaps",
                            which, sum, box_area);
    return EV_OK;
}

int ev_tissue_validate(const ev_tissue *t)
{
    int st;
    if (!(isfinite(t->box[0]) && isfinite(t->box[1]) && t->box[0] > 0 && t->box[1] > 0))
        return ev_error_set(EV_ETOPOLOGY, "box %g x %g is not positive and finite", t->box[0], t->box[1]);
    if (t->nc < 1 || t->nv < 3) return ev_error_set(EV_ETOPOLOGY, "tissue has %d cells and %d vertices", t->nc, t->nv);
    if (!isnan(t->height) && !(isfinite(t->height) && t->height > 0))
        return ev_error_set(EV_ETOPOLOGY, "height %g is not positive and finite", t->height);
    if ((st = validate_positions(t, t->pos, "apical"))) return st;
    if ((st = validate_positions(t, t->pos_basal, "basal"))) return st;
    if ((st = check_cells(t))) return st;
    /* Edge structure on a scratch copy of the cells (t stays const). */
    ev_tissue probe = *t;
    probe.edge_v = probe.edge_c = probe.cell_e = probe.vert_deg = probe.vert_e = NULL;
    probe.ne = 0;
    if ((st = ev_tissue_build_edges(&probe))) return st;
    int ne = probe.ne;
    /* Every vertex used by some cell. */
    for (int v = 0; v < t->nv && !st; v++)
        if (probe.vert_deg[v] == 0) st = ev_error_set(EV_ETOPOLOGY, "vertex %d belongs to no edge", v);
    if (!st && t->edge_v) {
        if (t->ne != ne) st = ev_error_set(EV_ETOPOLOGY, "stored edge count %d, cells imply %d", t->ne, ne);
        for (int c = 0; c < t->nc && !st; c++)
            for (int j = 0; j < t->cell_n[c] && !st; j++) {
                int e = t->cell_e[(size_t)c * EV_MAX_SIDES + j];
                int a = t->cell_v[(size_t)c * EV_MAX_SIDES + j];
                int b = t->cell_v[(size_t)c * EV_MAX_SIDES + (j + 1) % t->cell_n[c]];
                if (e < 0 || e >= t->ne) {
                    st = ev_error_set(EV_ETOPOLOGY, "cell %d side %d has no edge", c, j);
                    break;
                }
                int ok = (t->edge_v[2 * e] == a && t->edge_v[2 * e + 1] == b && t->edge_c[2 * e] == c) ||
                         (t->edge_v[2 * e] == b && t->edge_v[2 * e + 1] == a && t->edge_c[2 * e + 1] == c);
                if (!ok) st = ev_error_set(EV_ETOPOLOGY, "edge %d does not match side %d of cell %d", e, j, c);
            }
        for (int v = 0; v < t->nv && !st; v++) {
            if (t->vert_deg[v] != probe.vert_deg[v])
                st = ev_error_set(EV_ETOPOLOGY, "vertex %d: stored degree %d, cells imply %d", v, t->vert_deg[v], probe.vert_deg[v]);
            for (int k = 0; k < t->vert_deg[v] && !st; k++) {
                int e = t->vert_e[(size_t)v * EV_MAX_DEGREE + k];
                if (e < 0 || e >= t->ne || (t->edge_v[2 * e] != v && t->edge_v[2 * e + 1] != v))
                    st = ev_error_set(EV_ETOPOLOGY, "vertex %d lists edge %d that does not touch it", v, e);
            }
        }
    }
    free_derived(&probe);
    if (st) return st;
    long chi = (long)t->nv - ne + t->nc;
    if (chi != 0)
        return ev_error_set(EV_ETOPOLOGY, "Euler characteristic V-E+F = %d-%d+%d = %ld, a torus needs 0", t->nv, ne, t->nc, chi);
    if ((st = validate_geometry(t, t->pos, "apical"))) return st;
    if ((st = validate_geometry(t, t->pos_basal, "basal"))) return st;
    return EV_OK;
}

int ev_tissue_count_folds(const ev_tissue *t, const double *p, int *folded_cells, int *overlap_vertices)
{
    double *angle = calloc((size_t)t->nv + 1, sizeof *angle);
    if (!angle) return ev_error_set(EV_ENOMEM, "out of memory");
    int nf = 0, no = 0;
    for (int c = 0; c < t->nc; c++) {
        double xy[2 * EV_MAX_SIDES];
        int n = ev_cell_unwrap(t, c, p, xy);
        nf += !polygon_is_simple(n, xy);
        for (int j = 0; j < n; j++) {
            /* Interior angle at vertex j of a CCW polygon, in (0, 2 pi]. */
            int jp = (j + n - 1) % n, jn = (j + 1) % n;
            double ux = xy[2 * jn] - xy[2 * j], uy = xy[2 * jn + 1] - xy[2 * j + 1];
            double wx = xy[2 * jp] - xy[2 * j], wy = xy[2 * jp + 1] - xy[2 * j + 1];
            double ang = atan2(ux * wy - uy * wx, ux * wx + uy * wy);
            if (ang <= 0) ang += 2 * M_PI;
            angle[t->cell_v[(size_t)c * EV_MAX_SIDES + j]] += ang;
        }
    }
    for (int v = 0; v < t->nv; v++) no += fabs(angle[v] - 2 * M_PI) > 1e-6;
    free(angle);
    if (folded_cells) *folded_cells = nf;
    if (overlap_vertices) *overlap_vertices = no;
    return EV_OK;
}

ev_tissue *ev_tissue_hex_lattice(int nx, int ny)
{
    if (nx < 2 || ny < 2 || ny % 2 || (int64_t)nx * ny > (1 << 26)) {
        ev_error_set(EV_EINVAL, "hexagonal lattice needs nx >= 2 and an even ny >= 2 (got %d x %d)", nx, ny);
        return NULL;
    }
    int nc = nx * ny;
    ev_tissue *t = ev_tissue_alloc(2 * nc, nc);
    if (!t) return NULL;
    const double a = sqrt(2.0 / (3.0 * sqrt(3.0)));
    const double w = sqrt(3.0) * a;
    t->box[0] = nx * w;
    t->box[1] = ny * 1.5 * a;
#define TV(i, j) (2 * ((((j) + ny) % ny) * nx + (((i) + nx) % nx)))
#define RV(i, j) (TV(i, j) + 1)
    for (int j = 0; j < ny; j++)
        for (int i = 0; i < nx; i++) {
            double cx = w * (i + 0.5 * (j % 2)) + 0.25 * w, cy = 1.5 * a * j + 0.5 * a;
            int c = j * nx + i;
            t->pos[2 * TV(i, j)] = cx;
            t->pos[2 * TV(i, j) + 1] = cy + a;
            t->pos[2 * RV(i, j)] = cx + 0.5 * w;
            t->pos[2 * RV(i, j) + 1] = cy + 0.5 * a;
            int odd = j % 2;
            int *cv = t->cell_v + (size_t)c * EV_MAX_SIDES;
            cv[0] = TV(i, j);                              /* top */
            cv[1] = RV(i - 1, j);                          /* upper left */
            cv[2] = odd ? TV(i, j - 1) : TV(i - 1, j - 1); /* lower left */
            cv[3] = odd ? RV(i, j - 1) : RV(i - 1, j - 1); /* bottom */
            cv[4] = odd ? TV(i + 1, j - 1) : TV(i, j - 1); /* lower right */
            cv[5] = RV(i, j);                              /* upper right */
            t->cell_n[c] = 6;
        }
#undef TV
#undef RV
    ev_tissue_wrap(t);
    if (ev_tissue_build_edges(t)) {
        ev_tissue_free(t);
        return NULL;
    }
    return t;
}
