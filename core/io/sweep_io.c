/* ev_sweep_io — see ev_sweep_io.h. */
#include "ev_sweep_io.h"

#include "ev_error.h"
#include "ev_h5.h"
#include "ev_tissue_io.h"

#include <hdf5_hl.h>
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

/* Scalar column of the rows, by byte offset of a double field. */
static int write_scalar(hid_t loc, const char *name, const ev_sweep *s, size_t off, double *buf)
{
    for (int i = 0; i < s->n; i++) buf[i] = *(const double *)((const char *)&s->rows[i] + off);
    hsize_t d[1] = {(hsize_t)s->n};
    return ev_h5_write_double(loc, name, 1, d, buf);
}

/* Per-cell or per-vertex array column (pointer field at off, m doubles per row). */
static int write_block(hid_t loc, const char *name, const ev_sweep *s, size_t off, size_t m, int rank,
                       const hsize_t *dims)
{
    double *buf = malloc(((size_t)s->n * m + 1) * sizeof *buf);
    if (!buf) return ev_error_set(EV_ENOMEM, "out of memory writing %s", name);
    for (int i = 0; i < s->n; i++) {
        const double *src = *(double *const *)((const char *)&s->rows[i] + off);
        memcpy(buf + (size_t)i * m, src, m * sizeof *buf);
    }
    int st = ev_h5_write_double(loc, name, rank, dims, buf);
    free(buf);
    return st;
}

/* The sweep datasets' units and descriptions (docs/FORMAT-sweep.md); every one but control has
 * one row per state, tied to sweep/control as its dimension scale (axis 0). */
static const ev_h5_desc sweep_desc[] = {
    {"sweep/control", "1", "the swept value, one row per relaxed state (root attribute control names it: xi, p0 or gamma)"},
    {"sweep/xi", "1", "nominal aspect ratio (box area/N)^(3/2) (3D); projected: the xi that set p0; NaN in a p0 sweep"},
    {"sweep/p0", "1", "preferred renormalized perimeter: Eq. 5 from (xi, S0, gamma), or the swept p0"},
    {"sweep/energy", "kS V0^(4/3)", "total 3D energy W (projected: (w + N w0)/A, A = xi^(2/3); NaN in a p0 sweep)"},
    {"sweep/w", "kS V0^(4/3)", "projected energy w = sum_k [kA (A_k-1)^2 + (P_k-p0)^2]; 3D runs: A W - N w0, A = box area/N"},
    {"sweep/mean_p", "1", "shape index <p> = <P_k / sqrt(A)>, A = box area/N, apical perimeters"},
    {"sweep/box", "V0^(1/3)", "Lx, Ly of each state [n,2]"},
    {"sweep/height", "V0^(1/3)", "prism height h (3D); projected: xi^(-2/3), NaN in a p0 sweep"},
    {"sweep/converged", "", "1 when max force <= ftol was reached within max-steps (status 0 or 1), else 0"},
    {"sweep/status", "", "outcome code: " EV_SWEEP_STATUS_CODES " (attribute codes)"},
    {"sweep/lowest_curvature", "1",
     "upper bound of the lowest Hessian eigenvalue over max|diag H|, for states tested for criticality; else NaN"},
    {"sweep/saddle", "", "newton: 1 the converged state is a saddle, 0 a minimum, -1 not checked"},
    {"sweep/n_compatible", "", "cells with |p_k - p0| <= threshold (attribute threshold)"},
    {"sweep/decision", "",
     "compatibility solve from this state (Gauss-Newton on A_k = 1, P_k = p0): 1 reached, 0 not reached "
     "(decided incompatible), -1 not made"},
    {"sweep/max_force", "kS V0", "largest force at the end (vertex forces; height and box-scale forces over sqrt(nv))"},
    {"sweep/xi_measured", "1", "sqrt(A)/h with A = box area/N (3D); projected: = xi"},
    {"sweep/iterations", "", "minimizer iterations of this state"},
    {"sweep/refined", "", "1: state added by --refine bisection, 0: a sweep step"},
    {"sweep/collapsed_sides", "", "sides at zero length, resolved as vertices of degree 4"},
    {"sweep/start_control", "1", "control value of the relaxed state this one started from; NaN: from the input tissue"},
    {"sweep/cell_p", "1", "apical shape index P_k / sqrt(A) of each cell [n,nc]"},
    {"sweep/cell_area", "V0^(2/3)", "apical in-plane area A_k of each cell [n,nc]"},
    {"sweep/cell_volume", "V0", "volume V_k of each cell [n,nc] (3D); NaN in the projected model"},
    {"sweep/position", "V0^(1/3)", "apical in-plane vertex positions, wrapped into the box [n,nv,2]"},
    {"sweep/position_basal", "V0^(1/3)", "asymmetric runs: basal vertex positions [n,nv,2]"},
    {"sweep/cell_p_basal", "1", "asymmetric runs: basal P_k / sqrt(A) [n,nc]"},
    {"sweep/cell_q_apical", "1", "asymmetric runs: apical shape factor P / sqrt(A_apical,k) with the cell's own area [n,nc]"},
    {"sweep/cell_q_basal", "1", "asymmetric runs: basal shape factor P / sqrt(A_basal,k) [n,nc]"},
};
#define N_SWEEP_DESC (sizeof sweep_desc / sizeof sweep_desc[0])

/* Describe the sweep datasets and make sweep/control the dimension scale of every row dataset. */
static int describe_sweep(hid_t loc)
{
    int st = ev_h5_describe_table(loc, sweep_desc, N_SWEEP_DESC);
    if (st) return st;
    hid_t ctl = H5Dopen2(loc, "sweep/control", H5P_DEFAULT);
    if (ctl < 0) return ev_error_set(EV_EIO, "cannot open sweep/control");
    if (H5DSset_scale(ctl, "control") < 0) st = ev_error_set(EV_EIO, "cannot make sweep/control a dimension scale");
    for (size_t i = 1; i < N_SWEEP_DESC && !st; i++) {
        if (!ev_h5_exists(loc, sweep_desc[i].name)) continue;
        hid_t d = H5Dopen2(loc, sweep_desc[i].name, H5P_DEFAULT);
        if (d < 0 || H5DSattach_scale(d, ctl, 0) < 0)
            st = ev_error_set(EV_EIO, "cannot attach sweep/control to %s", sweep_desc[i].name);
        if (d >= 0) H5Dclose(d);
    }
    H5Dclose(ctl);
    return st;
}

#define SCALARS(X)                                                                                    \
    X("sweep/control", control) X("sweep/xi", xi) X("sweep/p0", p0) X("sweep/energy", energy)           \
    X("sweep/w", w) X("sweep/mean_p", mean_p) X("sweep/height", height) X("sweep/max_force", max_force) \
    X("sweep/xi_measured", xi_measured)

int ev_sweep_write(hid_t loc, const ev_sweep *s)
{
    int st = EV_OK;
    size_t n = (size_t)s->n;
    double *buf = malloc((2 * n + 1) * sizeof *buf);
    int32_t *ib = malloc((n + 1) * sizeof *ib);
    int64_t *lb = malloc((n + 1) * sizeof *lb);
    if (!buf || !ib || !lb) {
        st = ev_error_set(EV_ENOMEM, "out of memory writing the sweep");
        goto done;
    }
#define W1(name, field) \
    if (!st) st = write_scalar(loc, name, s, offsetof(ev_sweep_row, field), buf);
    SCALARS(W1)
#undef W1
    hsize_t d1[1] = {n}, d2[2] = {n, 2};
    if (st) goto done;
    for (size_t i = 0; i < n; i++) {
        buf[2 * i] = s->rows[i].box[0];
        buf[2 * i + 1] = s->rows[i].box[1];
    }
    if ((st = ev_h5_write_double(loc, "sweep/box", 2, d2, buf))) goto done;
    if ((st = write_scalar(loc, "sweep/start_control", s, offsetof(ev_sweep_row, start_control), buf))) goto done;
    for (size_t i = 0; i < n; i++) ib[i] = s->rows[i].converged;
    if ((st = ev_h5_write_int32(loc, "sweep/converged", 1, d1, ib))) goto done;
    for (size_t i = 0; i < n; i++) ib[i] = s->rows[i].refined;
    if ((st = ev_h5_write_int32(loc, "sweep/refined", 1, d1, ib))) goto done;
    for (size_t i = 0; i < n; i++) lb[i] = s->rows[i].iterations;
    if ((st = ev_h5_write_int64(loc, "sweep/iterations", 1, d1, lb))) goto done;
    for (size_t i = 0; i < n; i++) ib[i] = s->rows[i].collapsed_sides;
    if ((st = ev_h5_write_int32(loc, "sweep/collapsed_sides", 1, d1, ib))) goto done;
    for (size_t i = 0; i < n; i++) ib[i] = s->rows[i].status;
    if ((st = ev_h5_write_int32(loc, "sweep/status", 1, d1, ib))) goto done;
    {
        hid_t ds = H5Dopen2(loc, "sweep/status", H5P_DEFAULT);
        if (ds < 0) {
            st = ev_error_set(EV_EIO, "cannot reopen sweep/status");
            goto done;
        }
        st = ev_h5_attr_write_string(ds, "codes", EV_SWEEP_STATUS_CODES);
        H5Dclose(ds);
        if (st) goto done;
    }
    for (size_t i = 0; i < n; i++) ib[i] = s->rows[i].saddle;
    if ((st = ev_h5_write_int32(loc, "sweep/saddle", 1, d1, ib))) goto done;
    for (size_t i = 0; i < n; i++) ib[i] = s->rows[i].n_compatible;
    if ((st = ev_h5_write_int32(loc, "sweep/n_compatible", 1, d1, ib))) goto done;
    for (size_t i = 0; i < n; i++) ib[i] = s->rows[i].decision;
    if ((st = ev_h5_write_int32(loc, "sweep/decision", 1, d1, ib))) goto done;
    if ((st = write_scalar(loc, "sweep/lowest_curvature", s, offsetof(ev_sweep_row, lowest_curvature), buf)))
        goto done;
    hsize_t dc[2] = {n, (hsize_t)s->nc}, dv[3] = {n, (hsize_t)s->nv, 2};
    size_t nc = (size_t)s->nc, nv2 = (size_t)s->nv * 2;
    if ((st = write_block(loc, "sweep/cell_p", s, offsetof(ev_sweep_row, cell_p), nc, 2, dc))) goto done;
    if ((st = write_block(loc, "sweep/cell_area", s, offsetof(ev_sweep_row, cell_area), nc, 2, dc))) goto done;
    if ((st = write_block(loc, "sweep/cell_volume", s, offsetof(ev_sweep_row, cell_volume), nc, 2, dc))) goto done;
    if ((st = write_block(loc, "sweep/position", s, offsetof(ev_sweep_row, position), nv2, 3, dv))) goto done;
    if (s->asymmetric) {
        if ((st = write_block(loc, "sweep/position_basal", s, offsetof(ev_sweep_row, position_basal), nv2, 3, dv)))
            goto done;
        if ((st = write_block(loc, "sweep/cell_p_basal", s, offsetof(ev_sweep_row, cell_p_basal), nc, 2, dc))) goto done;
        if ((st = write_block(loc, "sweep/cell_q_apical", s, offsetof(ev_sweep_row, cell_q_apical), nc, 2, dc)))
            goto done;
        if ((st = write_block(loc, "sweep/cell_q_basal", s, offsetof(ev_sweep_row, cell_q_basal), nc, 2, dc))) goto done;
    }
    st = describe_sweep(loc);
done:
    free(buf);
    free(ib);
    free(lb);
    return st;
}

/* Read a float dataset that must have exactly the given shape. */
static int read_shaped(hid_t f, const char *name, int rank, const hsize_t *want, double **data)
{
    hsize_t dims[3];
    int st = ev_h5_read_double(f, name, rank, dims, data);
    if (st) return st;
    for (int i = 0; i < rank; i++)
        if (dims[i] != want[i]) {
            free(*data);
            *data = NULL;
            return ev_error_set(EV_EFORMAT, "%s has a shape inconsistent with sweep/control (axis %d: %llu, expected %llu)",
                                name, i, (unsigned long long)dims[i], (unsigned long long)want[i]);
        }
    return EV_OK;
}

int ev_sweep_read(hid_t file, ev_sweep **out)
{
    *out = NULL;
    ev_sweep *s = NULL;
    double *col = NULL, *blk = NULL;
    int64_t *ic = NULL;
    hsize_t dims[3];
    int st;
    if ((st = ev_h5_read_double(file, "sweep/control", 1, dims, &col))) return st;
    hsize_t n = dims[0];
    free(col);
    col = NULL;
    if ((st = ev_h5_read_double(file, "sweep/cell_p", 2, dims, &blk))) return st;
    hsize_t nc = dims[1];
    free(blk);
    blk = NULL;
    if (dims[0] != n) return ev_error_set(EV_EFORMAT, "sweep/cell_p has %llu rows, sweep/control %llu",
                                          (unsigned long long)dims[0], (unsigned long long)n);
    if ((st = ev_h5_read_double(file, "sweep/position", 3, dims, &blk))) return st;
    hsize_t nv = dims[1];
    free(blk);
    blk = NULL;
    if (dims[0] != n || dims[2] != 2)
        return ev_error_set(EV_EFORMAT, "sweep/position has shape [%llu,%llu,%llu], expected [%llu,nv,2]",
                            (unsigned long long)dims[0], (unsigned long long)dims[1], (unsigned long long)dims[2],
                            (unsigned long long)n);
    int asym = ev_h5_exists(file, "sweep/position_basal");
    s = ev_sweep_alloc((int)nc, (int)nv, asym);
    if (!s) return EV_ENOMEM;
    for (hsize_t i = 0; i < n; i++)
        if (!ev_sweep_append(s)) {
            st = EV_ENOMEM;
            goto fail;
        }
    hsize_t d1[1] = {n}, d2[2] = {n, 2}, dc[2] = {n, nc}, dv[3] = {n, nv, 2};
#define R1(name, field)                                                                  \
    if ((st = read_shaped(file, name, 1, d1, &col))) goto fail;                          \
    for (hsize_t i = 0; i < n; i++) s->rows[i].field = col[i];                           \
    free(col);                                                                           \
    col = NULL;
    SCALARS(R1)
#undef R1
    if (ev_h5_exists(file, "sweep/start_control")) { /* files before version 0.2.1 lack it */
        if ((st = read_shaped(file, "sweep/start_control", 1, d1, &col))) goto fail;
        for (hsize_t i = 0; i < n; i++) s->rows[i].start_control = col[i];
        free(col);
        col = NULL;
    } /* else NAN, as ev_sweep_append leaves it */
    if ((st = read_shaped(file, "sweep/box", 2, d2, &col))) goto fail;
    for (hsize_t i = 0; i < n; i++) {
        s->rows[i].box[0] = col[2 * i];
        s->rows[i].box[1] = col[2 * i + 1];
    }
    free(col);
    col = NULL;
    /* integer datasets; the last five are optional: collapsed_sides (before 0.4.0: 0), status (before 0.5.0:
     * derived from converged and collapsed_sides), saddle (before 0.5.0: -1, not checked), n_compatible and
     * decision (before 0.6.0: -1); status, saddle, n_compatible and decision are range-checked */
    const struct {
        const char *name;
        int optional;
        int64_t lo, hi;
    } ints[8] = {{"sweep/converged", 0, INT64_MIN, INT64_MAX},     {"sweep/refined", 0, INT64_MIN, INT64_MAX},
                 {"sweep/iterations", 0, INT64_MIN, INT64_MAX},    {"sweep/collapsed_sides", 1, INT64_MIN, INT64_MAX},
                 {"sweep/status", 1, EV_STATUS_CONVERGED, EV_STATUS_CAPPED}, {"sweep/saddle", 1, -1, 1},
                 {"sweep/n_compatible", 1, -1, (int64_t)nc},                 {"sweep/decision", 1, -1, 1}};
    for (int k = 0; k < 8; k++) {
        if (ints[k].optional && !ev_h5_exists(file, ints[k].name)) {
            for (hsize_t i = 0; i < n && k == 4; i++)
                s->rows[i].status = ev_sweep_status_of(s->rows[i].converged, s->rows[i].collapsed_sides);
            continue;
        }
        if ((st = ev_h5_read_int64(file, ints[k].name, 1, dims, &ic))) goto fail;
        if (dims[0] != n) {
            st = ev_error_set(EV_EFORMAT, "%s has %llu rows, expected %llu", ints[k].name, (unsigned long long)dims[0],
                              (unsigned long long)n);
            goto fail;
        }
        for (hsize_t i = 0; i < n; i++) {
            const int64_t v = ic[i];
            if (v < ints[k].lo || v > ints[k].hi) {
                st = ev_error_set(EV_EFORMAT, "%s row %llu is %lld, expected %lld to %lld", ints[k].name,
                                  (unsigned long long)i, (long long)v, (long long)ints[k].lo, (long long)ints[k].hi);
                goto fail;
            }
            switch (k) {
            case 0: s->rows[i].converged = (int)v; break;
            case 1: s->rows[i].refined = (int)v; break;
            case 2: s->rows[i].iterations = (long)v; break;
            case 3: s->rows[i].collapsed_sides = (int)v; break;
            case 4: s->rows[i].status = (int)v; break;
            case 5: s->rows[i].saddle = (int)v; break;
            case 6: s->rows[i].n_compatible = (int)v; break;
            default: s->rows[i].decision = (int)v;
            }
        }
        free(ic);
        ic = NULL;
    }
    if (ev_h5_exists(file, "sweep/lowest_curvature")) {
        if ((st = read_shaped(file, "sweep/lowest_curvature", 1, d1, &col))) goto fail;
        for (hsize_t i = 0; i < n; i++) s->rows[i].lowest_curvature = col[i];
        free(col);
        col = NULL;
    }
    struct {
        const char *name;
        size_t off;
        int rank;
        const hsize_t *d;
        size_t m;
        int asym_only;
    } blocks[] = {
        {"sweep/cell_p", offsetof(ev_sweep_row, cell_p), 2, dc, nc, 0},
        {"sweep/cell_area", offsetof(ev_sweep_row, cell_area), 2, dc, nc, 0},
        {"sweep/cell_volume", offsetof(ev_sweep_row, cell_volume), 2, dc, nc, 0},
        {"sweep/position", offsetof(ev_sweep_row, position), 3, dv, 2 * nv, 0},
        {"sweep/position_basal", offsetof(ev_sweep_row, position_basal), 3, dv, 2 * nv, 1},
        {"sweep/cell_p_basal", offsetof(ev_sweep_row, cell_p_basal), 2, dc, nc, 1},
        {"sweep/cell_q_apical", offsetof(ev_sweep_row, cell_q_apical), 2, dc, nc, 1},
        {"sweep/cell_q_basal", offsetof(ev_sweep_row, cell_q_basal), 2, dc, nc, 1},
    };
    for (size_t k = 0; k < sizeof blocks / sizeof blocks[0]; k++) {
        if (blocks[k].asym_only && !asym) continue;
        if ((st = read_shaped(file, blocks[k].name, blocks[k].rank, blocks[k].d, &blk))) goto fail;
        for (hsize_t i = 0; i < n; i++) {
            double *dst = *(double **)((char *)&s->rows[i] + blocks[k].off);
            memcpy(dst, blk + i * blocks[k].m, blocks[k].m * sizeof *blk);
        }
        free(blk);
        blk = NULL;
    }
    if (H5Aexists(file, "model") > 0 && (st = ev_h5_attr_read_string(file, "model", s->model, sizeof s->model)))
        goto fail;
    if (H5Aexists(file, "control") > 0 &&
        (st = ev_h5_attr_read_string(file, "control", s->control, sizeof s->control)))
        goto fail;
    *out = s;
    return EV_OK;
fail:
    free(col);
    free(blk);
    free(ic);
    ev_sweep_free(s);
    return st;
}

int ev_sweep_load(const char *path, ev_sweep **s, ev_tissue **input, hid_t *file)
{
    *s = NULL;
    if (input) *input = NULL;
    if (file) *file = H5I_INVALID_HID;
    const char *name = strcmp(path, "-") == 0 ? "<stdin>" : path;
    hid_t f;
    int st = ev_h5_open_read(path, &f);
    if (st) return ev_error_prefix(st, "%s", name);
    if ((st = ev_h5_check_schema(f, EV_SWEEP_SCHEMA, NULL)) || (st = ev_sweep_read(f, s))) goto fail;
    if (input) {
        hid_t g = H5Gopen2(f, "input", H5P_DEFAULT);
        if (g < 0) {
            st = ev_error_set(EV_EFORMAT, "no /input group (the tissue the sweep started from)");
            goto fail;
        }
        st = ev_tissue_read(g, input);
        H5Gclose(g);
        if (st) {
            ev_error_prefix(st, "input");
            goto fail;
        }
    }
    if (file) *file = f;
    else H5Fclose(f);
    return EV_OK;
fail:
    ev_sweep_free(*s);
    *s = NULL;
    H5Fclose(f);
    return ev_error_prefix(st, "%s", name);
}
