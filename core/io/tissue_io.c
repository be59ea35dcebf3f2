/* ev_tissue_io — see ev_tissue_io.h. */
#include "ev_tissue_io.h"

#include "ev_error.h"
#include "ev_h5.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The tissue datasets' units and descriptions (docs/FORMAT.md). */
static const ev_h5_desc tissue_desc[] = {
    {"box", "V0^(1/3)", "Lx, Ly of the periodic rectangle"},
    {"vertices/position", "V0^(1/3)", "in-plane (apical) vertex positions [nv,2]"},
    {"vertices/position_basal", "V0^(1/3)", "basal vertex positions [nv,2] of an asymmetric 3D state"},
    {"cells/offset", "", "cell c has the vertices cells/vertex[offset[c] : offset[c+1]] [nc+1]"},
    {"cells/vertex", "", "vertex indices of each cell, counter-clockwise, cell after cell"},
};

int ev_tissue_write(hid_t loc, const ev_tissue *t)
{
    int st;
    hsize_t d2[1] = {2};
    if ((st = ev_h5_write_double(loc, "box", 1, d2, t->box))) return st;
    hsize_t dp[2] = {(hsize_t)t->nv, 2};
    if ((st = ev_h5_write_double(loc, "vertices/position", 2, dp, t->pos))) return st;
    if (t->pos_basal && (st = ev_h5_write_double(loc, "vertices/position_basal", 2, dp, t->pos_basal))) return st;
    int64_t *off = malloc(((size_t)t->nc + 1) * sizeof *off);
    if (!off) return ev_error_set(EV_ENOMEM, "out of memory");
    off[0] = 0;
    for (int c = 0; c < t->nc; c++) off[c + 1] = off[c] + t->cell_n[c];
    int32_t *vx = malloc(((size_t)off[t->nc] + 1) * sizeof *vx);
    if (!vx) {
        free(off);
        return ev_error_set(EV_ENOMEM, "out of memory");
    }
    for (int c = 0; c < t->nc; c++)
        for (int j = 0; j < t->cell_n[c]; j++) vx[off[c] + j] = t->cell_v[(size_t)c * EV_MAX_SIDES + j];
    hsize_t doff[1] = {(hsize_t)t->nc + 1}, dvx[1] = {(hsize_t)off[t->nc]};
    st = ev_h5_write_int64(loc, "cells/offset", 1, doff, off);
    if (!st) st = ev_h5_write_int32(loc, "cells/vertex", 1, dvx, vx);
    free(off);
    free(vx);
    if (!st) st = ev_h5_describe_table(loc, tissue_desc, sizeof tissue_desc / sizeof tissue_desc[0]);
    if (st) return st;
    if (!isnan(t->height)) {
        hid_t gcpl = H5Pcreate(H5P_GROUP_CREATE);
        H5Pset_obj_track_times(gcpl, 0);
        hid_t g = H5Lexists(loc, "state", H5P_DEFAULT) > 0 ? H5Gopen2(loc, "state", H5P_DEFAULT)
                                                            : H5Gcreate2(loc, "state", H5P_DEFAULT, gcpl, H5P_DEFAULT);
        H5Pclose(gcpl);
        if (g < 0) return ev_error_set(EV_EIO, "cannot create group state");
        st = ev_h5_attr_write_double(g, "height", t->height);
        H5Gclose(g);
    }
    return st;
}

int ev_tissue_read(hid_t loc, ev_tissue **out)
{
    *out = NULL;
    hsize_t dims[2];
    double *box = NULL, *pos = NULL, *basal = NULL;
    int64_t *off = NULL, *vx = NULL;
    ev_tissue *t = NULL;
    int st;
    if ((st = ev_h5_read_double(loc, "box", 1, dims, &box))) goto done;
    if (dims[0] != 2) {
        st = ev_error_set(EV_EFORMAT, "box has %llu entries, expected 2", (unsigned long long)dims[0]);
        goto done;
    }
    if ((st = ev_h5_read_double(loc, "vertices/position", 2, dims, &pos))) goto done;
    if (dims[1] != 2) {
        st = ev_error_set(EV_EFORMAT, "vertices/position has shape [%llu,%llu], expected [nv,2]",
                          (unsigned long long)dims[0], (unsigned long long)dims[1]);
        goto done;
    }
    hsize_t nv = dims[0];
    if (nv > (1u << 28)) {
        st = ev_error_set(EV_EFORMAT, "vertices/position claims %llu vertices", (unsigned long long)nv);
        goto done;
    }
    if (ev_h5_exists(loc, "vertices/position_basal")) {
        if ((st = ev_h5_read_double(loc, "vertices/position_basal", 2, dims, &basal))) goto done;
        if (dims[0] != nv || dims[1] != 2) {
            st = ev_error_set(EV_EFORMAT, "vertices/position_basal has a shape unlike vertices/position");
            goto done;
        }
    }
    if ((st = ev_h5_read_int64(loc, "cells/offset", 1, dims, &off))) goto done;
    hsize_t noff = dims[0];
    if (noff < 2 || noff - 1 > (1u << 27)) {
        st = ev_error_set(EV_EFORMAT, "cells/offset has %llu entries (need nc+1 >= 2)", (unsigned long long)noff);
        goto done;
    }
    if ((st = ev_h5_read_int64(loc, "cells/vertex", 1, dims, &vx))) goto done;
    int nc = (int)(noff - 1);
    if (off[0] != 0) {
        st = ev_error_set(EV_EFORMAT, "cells/offset[0] is %lld, expected 0", (long long)off[0]);
        goto done;
    }
    for (int c = 0; c < nc; c++) {
        int64_t n = off[c + 1] - off[c];
        if (n < 3 || n > EV_MAX_SIDES) {
            st = ev_error_set(EV_ETOPOLOGY, "cell %d has %lld sides (cells/offset; allowed 3..%d)", c, (long long)n, EV_MAX_SIDES);
            goto done;
        }
    }
    if ((hsize_t)off[nc] != dims[0]) {
        st = ev_error_set(EV_EFORMAT, "cells/offset ends at %lld but cells/vertex has %llu entries", (long long)off[nc],
                          (unsigned long long)dims[0]);
        goto done;
    }
    t = ev_tissue_alloc((int)nv, nc);
    if (!t) {
        st = EV_ENOMEM;
        goto done;
    }
    t->box[0] = box[0];
    t->box[1] = box[1];
    memcpy(t->pos, pos, nv * 2 * sizeof *pos);
    if (basal) {
        t->pos_basal = basal;
        basal = NULL;
    }
    for (int c = 0; c < nc; c++) {
        t->cell_n[c] = (int)(off[c + 1] - off[c]);
        for (int j = 0; j < t->cell_n[c]; j++) {
            int64_t v = vx[off[c] + j];
            if (v < 0 || v >= (int64_t)nv) {
                st = ev_error_set(EV_ETOPOLOGY, "cell %d vertex index %lld out of range [0, %llu)", c, (long long)v,
                                  (unsigned long long)nv);
                goto done;
            }
            t->cell_v[(size_t)c * EV_MAX_SIDES + j] = (int)v;
        }
    }
    if (H5Lexists(loc, "state", H5P_DEFAULT) > 0) {
        hid_t g = H5Gopen2(loc, "state", H5P_DEFAULT);
        if (g < 0) {
            st = ev_error_set(EV_EFORMAT, "state is not a group");
            goto done;
        }
        if (H5Aexists(g, "height") > 0) st = ev_h5_attr_read_double(g, "height", &t->height);
        H5Gclose(g);
        if (st) goto done;
    }
    if ((st = ev_tissue_validate(t))) goto done;
    if ((st = ev_tissue_build_edges(t))) goto done;
done:
    free(box);
    free(pos);
    free(basal);
    free(off);
    free(vx);
    if (st) ev_tissue_free(t);
    else *out = t;
    return st;
}

int ev_tissue_load(const char *path, ev_tissue **t, hid_t *file)
{
    *t = NULL;
    if (file) *file = H5I_INVALID_HID;
    const char *name = strcmp(path, "-") == 0 ? "<stdin>" : path;
    hid_t f;
    int st = ev_h5_open_read(path, &f);
    if (st) return ev_error_prefix(st, "%s", name);
    if ((st = ev_h5_check_schema(f, EV_TISSUE_SCHEMA, NULL)) || (st = ev_tissue_read(f, t))) {
        H5Fclose(f);
        return ev_error_prefix(st, "%s", name);
    }
    if (file) *file = f;
    else H5Fclose(f);
    return EV_OK;
}

int ev_tissue_write_file(hid_t file, const ev_tissue *t, const char *producer, int argc, char **argv)
{
    int st = ev_h5_write_provenance(file, EV_TISSUE_SCHEMA, EV_TISSUE_SCHEMA_VERSION, producer, argc, argv);
    if (!st) st = ev_tissue_write(file, t);
    return st;
}
