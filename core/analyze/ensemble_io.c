/* ev_ensemble_read — the samples of an /ensemble group back into an
 * accumulator (see ev_ensemble.h). */
#include "ev_ensemble.h"

#include "ev_error.h"
#include "ev_h5.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define SAMPLES "ensemble/samples"

/* The [n] variable-length string dataset SAMPLES/name: *out[n] malloc'ed
 * copies (free each and the array). */
static int read_strings(hid_t file, const char *name, size_t n, char ***out)
{
    *out = NULL;
    char path[128];
    snprintf(path, sizeof path, SAMPLES "/%s", name);
    if (!ev_h5_exists(file, path)) return ev_error_set(EV_EFORMAT, "missing dataset /%s", path);
    hid_t d = H5Dopen2(file, path, H5P_DEFAULT);
    hid_t ft = d >= 0 ? H5Dget_type(d) : H5I_INVALID_HID;
    hid_t sp = d >= 0 ? H5Dget_space(d) : H5I_INVALID_HID;
    hid_t mt = H5Tcopy(H5T_C_S1);
    char **v = calloc(n + 1, sizeof *v), **c = calloc(n + 1, sizeof *c);
    int st = EV_OK;
    hsize_t dims[1] = {0};
    if (d < 0 || ft < 0 || sp < 0 || mt < 0 || H5Tget_class(ft) != H5T_STRING || H5Tis_variable_str(ft) <= 0 ||
        H5Sget_simple_extent_ndims(sp) != 1 || H5Sget_simple_extent_dims(sp, dims, NULL) < 0 || dims[0] != n) {
        st = ev_error_set(EV_EFORMAT, "/%s is not a [%zu] string dataset", path, n);
        goto done;
    }
    if (!v || !c) {
        st = ev_error_set(EV_ENOMEM, "out of memory");
        goto done;
    }
    H5Tset_size(mt, H5T_VARIABLE);
    H5Tset_cset(mt, H5Tget_cset(ft));
    if (n && H5Dread(d, mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) < 0) {
        st = ev_error_set(EV_EFORMAT, "cannot read /%s", path);
        goto done;
    }
    for (size_t i = 0; i < n && !st; i++)
        if (!(c[i] = strdup(v[i] ? v[i] : ""))) st = ev_error_set(EV_ENOMEM, "out of memory");
    if (n) H5Dvlen_reclaim(mt, sp, H5P_DEFAULT, v);
done:
    free(v);
    if (st) {
        for (size_t i = 0; c && i < n; i++) free(c[i]);
        free(c);
    } else {
        *out = c;
    }
    if (mt >= 0) H5Tclose(mt);
    if (sp >= 0) H5Sclose(sp);
    if (ft >= 0) H5Tclose(ft);
    if (d >= 0) H5Dclose(d);
    return st;
}

enum { NNUM = 10 };

int ev_ensemble_read(hid_t file, ev_ensemble *e)
{
    static const char *const num[NNUM] = {"d",       "p4",      "n_quads", "q_min", "q_star", "n_critical",
                                          "n_capped", "xi_star", "S0_star", "N"};
    if (!ev_h5_exists(file, SAMPLES))
        return ev_error_set(EV_EFORMAT, "no /" SAMPLES ": not written by epivae-analyze --ensemble");
    double *v[NNUM] = {NULL};
    char **files = NULL, **pns = NULL;
    size_t n = 0;
    int st = EV_OK;
    for (int j = 0; j < NNUM && !st; j++) {
        char path[128];
        hsize_t dims[1];
        snprintf(path, sizeof path, SAMPLES "/%s", num[j]);
        st = ev_h5_read_double(file, path, 1, dims, &v[j]);
        if (!st && j == 0) n = (size_t)dims[0];
        if (!st && (size_t)dims[0] != n) st = ev_error_set(EV_EFORMAT, "/%s: %zu rows, /%s/d has %zu", path,
                                                             (size_t)dims[0], SAMPLES, n);
    }
    if (!st) st = read_strings(file, "file", n, &files);
    if (!st) st = read_strings(file, "P_n", n, &pns);
    for (size_t i = 0; i < n && !st; i++) {
        for (int j = 2; j < NNUM && !st; j++) /* the counts: n_quads, n_critical, n_capped, N */
            if ((j == 2 || j == 5 || j == 6 || j == 9) && !(v[j][i] >= (j == 9) && v[j][i] < 2147483647.0))
                st = ev_error_set(EV_EFORMAT, "/" SAMPLES "/%s[%zu] = %g is not a count", num[j], i, v[j][i]);
        if (st) break;
        ev_ensemble_sample s = {.file = files[i],
                                .nc = (int)v[9][i],
                                .d = v[0][i],
                                .p4 = v[1][i],
                                .n_quads = (int)v[2][i],
                                .q_min = v[3][i],
                                .q_star = v[4][i],
                                .n_critical = (int)v[5][i],
                                .n_capped = (int)v[6][i],
                                .xi_star = v[7][i],
                                .S0_star = v[8][i],
                                .P_n = pns[i]};
        st = ev_ensemble_add_sample(e, &s);
    }
    for (int j = 0; j < NNUM; j++) free(v[j]);
    for (size_t i = 0; i < n; i++) {
        if (files) free(files[i]);
        if (pns) free(pns[i]);
    }
    free(files);
    free(pns);
    return st;
}
