/* ev_atable — see ev_atable.h. */
#include "ev_atable.h"

#include "ev_error.h"
#include "ev_h5.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

enum { KIND_NUM, KIND_INT, KIND_STR };

typedef struct {
    char *key;
    int kind;
    double num;
    int64_t i;
    char *str;
} scalar;

typedef struct {
    char *name;
    int ncol;
    size_t nrow;
    char **names;
    double **cols;
    char ***strs; /* [ncol] NULL for a number column, else [nrow] strings */
} table;

struct ev_atable_section {
    char *name;
    scalar *sc;
    int nsc, capsc;
    table *tb;
    int ntb, captb;
};

ev_atable_section *ev_atable_alloc(const char *name)
{
    ev_atable_section *s = calloc(1, sizeof *s);
    if (s) s->name = strdup(name ? name : "");
    if (!s || !s->name) {
        free(s);
        ev_error_set(EV_ENOMEM, "out of memory");
        return NULL;
    }
    return s;
}

const char *ev_atable_name(const ev_atable_section *s) { return s->name; }

void ev_atable_free(ev_atable_section *s)
{
    if (!s) return;
    for (int i = 0; i < s->nsc; i++) {
        free(s->sc[i].key);
        free(s->sc[i].str);
    }
    for (int i = 0; i < s->ntb; i++) {
        for (int c = 0; c < s->tb[i].ncol; c++) {
            free(s->tb[i].names[c]);
            free(s->tb[i].cols[c]);
            if (s->tb[i].strs && s->tb[i].strs[c]) {
                for (size_t r = 0; r < s->tb[i].nrow; r++) free(s->tb[i].strs[c][r]);
                free(s->tb[i].strs[c]);
            }
        }
        free(s->tb[i].strs);
        free(s->tb[i].names);
        free(s->tb[i].cols);
        free(s->tb[i].name);
    }
    free(s->sc);
    free(s->tb);
    free(s->name);
    free(s);
}

static scalar *slot(ev_atable_section *s, const char *key)
{
    for (int i = 0; i < s->nsc; i++)
        if (strcmp(s->sc[i].key, key) == 0) {
            free(s->sc[i].str);
            s->sc[i].str = NULL;
            return &s->sc[i];
        }
    if (s->nsc == s->capsc) {
        int cap = s->capsc ? 2 * s->capsc : 32;
        scalar *n = realloc(s->sc, (size_t)cap * sizeof *n);
        if (!n) return NULL;
        s->sc = n;
        s->capsc = cap;
    }
    scalar *x = &s->sc[s->nsc];
    memset(x, 0, sizeof *x);
    x->key = strdup(key);
    if (!x->key) return NULL;
    s->nsc++;
    return x;
}

int ev_atable_num(ev_atable_section *s, const char *key, double v)
{
    scalar *x = slot(s, key);
    if (!x) return ev_error_set(EV_ENOMEM, "out of memory");
    x->kind = KIND_NUM;
    x->num = v;
    return EV_OK;
}

int ev_atable_int(ev_atable_section *s, const char *key, int64_t v)
{
    scalar *x = slot(s, key);
    if (!x) return ev_error_set(EV_ENOMEM, "out of memory");
    x->kind = KIND_INT;
    x->i = v;
    return EV_OK;
}

int ev_atable_str(ev_atable_section *s, const char *key, const char *v)
{
    scalar *x = slot(s, key);
    if (!x) return ev_error_set(EV_ENOMEM, "out of memory");
    x->kind = KIND_STR;
    x->str = strdup(v ? v : "");
    return x->str ? EV_OK : ev_error_set(EV_ENOMEM, "out of memory");
}

int ev_atable_strf(ev_atable_section *s, const char *key, const char *fmt, ...)
{
    char buf[4096];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    return ev_atable_str(s, key, buf);
}

int ev_atable_table(ev_atable_section *s, const char *name, int ncol, const char *const *names, size_t nrow,
                    const double *const *cols)
{
    if (s->ntb == s->captb) {
        int cap = s->captb ? 2 * s->captb : 8;
        table *n = realloc(s->tb, (size_t)cap * sizeof *n);
        if (!n) return ev_error_set(EV_ENOMEM, "out of memory");
        s->tb = n;
        s->captb = cap;
    }
    table *t = &s->tb[s->ntb];
    memset(t, 0, sizeof *t);
    t->name = strdup(name);
    t->names = calloc((size_t)ncol, sizeof *t->names);
    t->cols = calloc((size_t)ncol, sizeof *t->cols);
    t->strs = calloc((size_t)ncol + 1, sizeof *t->strs);
    t->ncol = ncol;
    t->nrow = nrow;
    s->ntb++;
    if (!t->name || !t->names || !t->cols || !t->strs) return ev_error_set(EV_ENOMEM, "out of memory");
    for (int c = 0; c < ncol; c++) {
        t->names[c] = strdup(names[c]);
        t->cols[c] = malloc((nrow + 1) * sizeof(double));
        if (!t->names[c] || !t->cols[c]) return ev_error_set(EV_ENOMEM, "out of memory");
        if (nrow) memcpy(t->cols[c], cols[c], nrow * sizeof(double));
    }
    return EV_OK;
}

/* the last table called name, or NULL */
static table *find_table(const ev_atable_section *s, const char *name)
{
    table *t = NULL;
    for (int i = 0; i < s->ntb; i++)
        if (strcmp(s->tb[i].name, name) == 0) t = &s->tb[i];
    return t;
}

int ev_atable_table_set_strings(ev_atable_section *s, const char *name, const char *col, const char *const *values)
{
    table *t = find_table(s, name);
    if (!t) return ev_error_set(EV_EINVAL, "no table %s", name);
    int c = 0;
    while (c < t->ncol && strcmp(t->names[c], col) != 0) c++;
    if (c == t->ncol) return ev_error_set(EV_EINVAL, "table %s has no column %s", name, col);
    if (t->strs[c]) return ev_error_set(EV_EINVAL, "column %s of table %s holds strings already", col, name);
    t->strs[c] = calloc(t->nrow + 1, sizeof(char *));
    if (!t->strs[c]) return ev_error_set(EV_ENOMEM, "out of memory");
    for (size_t r = 0; r < t->nrow; r++) {
        t->cols[c][r] = NAN;
        t->strs[c][r] = strdup(values[r] ? values[r] : "");
        if (!t->strs[c][r]) return ev_error_set(EV_ENOMEM, "out of memory");
    }
    return EV_OK;
}

int ev_atable_table_strcol(ev_atable_section *s, const char *name, const char *col, const char *const *values)
{
    table *t = find_table(s, name);
    if (!t) return ev_error_set(EV_EINVAL, "no table %s", name);
    char **nn = realloc(t->names, (size_t)(t->ncol + 1) * sizeof *nn);
    if (!nn) return ev_error_set(EV_ENOMEM, "out of memory");
    t->names = nn;
    double **nc = realloc(t->cols, (size_t)(t->ncol + 1) * sizeof *nc);
    if (!nc) return ev_error_set(EV_ENOMEM, "out of memory");
    t->cols = nc;
    char ***ns = realloc(t->strs, (size_t)(t->ncol + 1) * sizeof *ns);
    if (!ns) return ev_error_set(EV_ENOMEM, "out of memory");
    t->strs = ns;
    int c = t->ncol;
    t->names[c] = strdup(col);
    t->cols[c] = calloc(t->nrow + 1, sizeof(double));
    t->strs[c] = calloc(t->nrow + 1, sizeof(char *));
    t->ncol++;
    if (!t->names[c] || !t->cols[c] || !t->strs[c]) return ev_error_set(EV_ENOMEM, "out of memory");
    for (size_t r = 0; r < t->nrow; r++) {
        t->cols[c][r] = NAN;
        t->strs[c][r] = strdup(values[r] ? values[r] : "");
        if (!t->strs[c][r]) return ev_error_set(EV_ENOMEM, "out of memory");
    }
    return EV_OK;
}

int ev_atable_get_num(const ev_atable_section *s, const char *key, double *v)
{
    for (int i = 0; i < s->nsc; i++)
        if (strcmp(s->sc[i].key, key) == 0) {
            if (s->sc[i].kind == KIND_NUM) *v = s->sc[i].num;
            else if (s->sc[i].kind == KIND_INT) *v = (double)s->sc[i].i;
            else return 0;
            return 1;
        }
    return 0;
}

const char *ev_atable_get_str(const ev_atable_section *s, const char *key)
{
    for (int i = 0; i < s->nsc; i++)
        if (strcmp(s->sc[i].key, key) == 0) return s->sc[i].kind == KIND_STR ? s->sc[i].str : NULL;
    return NULL;
}

static void put_num(FILE *f, double v)
{
    if (isnan(v)) fputs("nan", f);
    else if (isinf(v)) fputs(v > 0 ? "inf" : "-inf", f);
    else fprintf(f, "%.10g", v);
}

int ev_atable_write_text(FILE *f, const ev_atable_section *s)
{
    for (int i = 0; i < s->nsc; i++) {
        const scalar *x = &s->sc[i];
        fprintf(f, "%s: ", x->key);
        if (x->kind == KIND_NUM) put_num(f, x->num);
        else if (x->kind == KIND_INT) fprintf(f, "%lld", (long long)x->i);
        else fputs(x->str, f);
        fputc('\n', f);
    }
    return ferror(f) ? ev_error_set(EV_EIO, "cannot write the summary") : EV_OK;
}

static void json_str(FILE *f, const char *v)
{
    fputc('"', f);
    for (const unsigned char *p = (const unsigned char *)v; *p; p++) {
        if (*p == '"' || *p == '\\') fprintf(f, "\\%c", *p);
        else if (*p == '\n') fputs("\\n", f);
        else if (*p == '\t') fputs("\\t", f);
        else if (*p < 0x20) fprintf(f, "\\u%04x", *p);
        else fputc(*p, f);
    }
    fputc('"', f);
}

static void json_num(FILE *f, double v)
{
    if (isfinite(v)) fprintf(f, "%.17g", v);
    else fputs("null", f);
}

int ev_atable_write_json(FILE *f, const ev_atable_section *s, const char *ind)
{
    fputs("{", f);
    const char *sep = "\n";
    for (int i = 0; i < s->nsc; i++) {
        const scalar *x = &s->sc[i];
        fprintf(f, "%s%s  ", sep, ind);
        json_str(f, x->key);
        fputs(": ", f);
        if (x->kind == KIND_NUM) json_num(f, x->num);
        else if (x->kind == KIND_INT) fprintf(f, "%lld", (long long)x->i);
        else json_str(f, x->str);
        sep = ",\n";
    }
    if (s->ntb) {
        fprintf(f, "%s%s  \"tables\": {", sep, ind);
        for (int i = 0; i < s->ntb; i++) {
            const table *t = &s->tb[i];
            fprintf(f, "%s\n%s    ", i ? "," : "", ind);
            json_str(f, t->name);
            fputs(": {", f);
            for (int c = 0; c < t->ncol; c++) {
                fprintf(f, "%s", c ? ", " : "");
                json_str(f, t->names[c]);
                fputs(": [", f);
                for (size_t r = 0; r < t->nrow; r++) {
                    if (r) fputs(", ", f);
                    if (t->strs[c]) json_str(f, t->strs[c][r]);
                    else json_num(f, t->cols[c][r]);
                }
                fputs("]", f);
            }
            fputs("}", f);
        }
        fprintf(f, "\n%s  }", ind);
    }
    fprintf(f, "\n%s}", ind);
    return ferror(f) ? ev_error_set(EV_EIO, "cannot write JSON") : EV_OK;
}

static hid_t make_group(hid_t loc, const char *name)
{
    if (H5Lexists(loc, name, H5P_DEFAULT) > 0) return H5Gopen2(loc, name, H5P_DEFAULT);
    hid_t gcpl = H5Pcreate(H5P_GROUP_CREATE);
    if (gcpl < 0) return H5I_INVALID_HID;
    H5Pset_obj_track_times(gcpl, 0);
    hid_t g = H5Gcreate2(loc, name, H5P_DEFAULT, gcpl, H5P_DEFAULT);
    H5Pclose(gcpl);
    return g;
}

/* A [n] dataset of variable-length UTF-8 strings (what h5py reads as str). */
static int write_strings(hid_t loc, const char *name, size_t n, char *const *v)
{
    hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, H5T_VARIABLE);
    H5Tset_cset(type, H5T_CSET_UTF8);
    hsize_t dims[1] = {(hsize_t)n};
    hid_t space = H5Screate_simple(1, dims, NULL);
    hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    if (dcpl >= 0) H5Pset_obj_track_times(dcpl, 0);
    hid_t d = (space >= 0 && dcpl >= 0) ? H5Dcreate2(loc, name, type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT)
                                        : H5I_INVALID_HID;
    int st = (d < 0 || (n && H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) < 0))
                 ? ev_error_set(EV_EIO, "cannot write dataset %s", name)
                 : EV_OK;
    if (d >= 0) H5Dclose(d);
    if (dcpl >= 0) H5Pclose(dcpl);
    if (space >= 0) H5Sclose(space);
    H5Tclose(type);
    return st;
}

int ev_atable_write_h5(hid_t loc, const char *group, const ev_atable_section *s)
{
    hid_t g = make_group(loc, group);
    if (g < 0) return ev_error_set(EV_EIO, "cannot create group %s", group);
    int st = EV_OK;
    for (int i = 0; i < s->nsc && !st; i++) {
        const scalar *x = &s->sc[i];
        if (x->kind == KIND_NUM) st = ev_h5_attr_write_double(g, x->key, x->num);
        else if (x->kind == KIND_INT) st = ev_h5_attr_write_int(g, x->key, x->i);
        else st = ev_h5_attr_write_string(g, x->key, x->str);
    }
    for (int i = 0; i < s->ntb && !st; i++) {
        const table *t = &s->tb[i];
        hid_t tg = make_group(g, t->name);
        if (tg < 0) {
            st = ev_error_set(EV_EIO, "cannot create group %s/%s", group, t->name);
            break;
        }
        hsize_t dims[1] = {(hsize_t)t->nrow};
        for (int c = 0; c < t->ncol && !st; c++)
            st = t->strs[c] ? write_strings(tg, t->names[c], t->nrow, t->strs[c])
                            : ev_h5_write_double(tg, t->names[c], 1, dims, t->cols[c]);
        H5Gclose(tg);
    }
    H5Gclose(g);
    return st;
}

static FILE *open_tsv(const char *dir, const char *prefix, const char *name, char *path, size_t n)
{
    snprintf(path, n, "%s/%s%s.tsv", dir, prefix, name);
    return fopen(path, "w");
}

/* a scalar's value as TSV text (numbers %.10g, nan/inf) */
static void put_scalar(FILE *f, const scalar *x)
{
    if (x->kind == KIND_NUM) put_num(f, x->num);
    else if (x->kind == KIND_INT) fprintf(f, "%lld", (long long)x->i);
    else fputs(x->str, f);
}

/* table t into the open file f (header, then rows; numbers %.17g), closed here */
static int put_table(FILE *f, const table *t, const char *path)
{
    for (int c = 0; c < t->ncol; c++) fprintf(f, "%s%s", c ? "\t" : "", t->names[c]);
    fputc('\n', f);
    for (size_t r = 0; r < t->nrow; r++) {
        for (int c = 0; c < t->ncol; c++) {
            if (c) fputc('\t', f);
            double v = t->cols[c][r];
            if (t->strs[c]) fputs(t->strs[c][r], f);
            else if (isfinite(v)) fprintf(f, "%.17g", v);
            else put_num(f, v);
        }
        fputc('\n', f);
    }
    if ((ferror(f) | fclose(f)) != 0) return ev_error_set(EV_EIO, "cannot write %s", path);
    return EV_OK;
}

int ev_atable_write_tsv(const char *dir, const char *prefix, const ev_atable_section *s)
{
    char path[4096];
    FILE *f = open_tsv(dir, prefix, "summary", path, sizeof path);
    if (!f) return ev_error_set(EV_EIO, "cannot write %s: %s", path, strerror(errno));
    fputs("key\tvalue\n", f);
    for (int i = 0; i < s->nsc; i++) {
        fprintf(f, "%s\t", s->sc[i].key);
        put_scalar(f, &s->sc[i]);
        fputc('\n', f);
    }
    if (fclose(f) != 0) return ev_error_set(EV_EIO, "cannot write %s", path);
    for (int i = 0; i < s->ntb; i++) {
        f = open_tsv(dir, prefix, s->tb[i].name, path, sizeof path);
        if (!f) return ev_error_set(EV_EIO, "cannot write %s: %s", path, strerror(errno));
        int st = put_table(f, &s->tb[i], path);
        if (st) return st;
    }
    return EV_OK;
}

int ev_atable_write_tsv_row(const char *path, const ev_atable_section *s)
{
    FILE *f = fopen(path, "w");
    if (!f) return ev_error_set(EV_EIO, "cannot write %s: %s", path, strerror(errno));
    for (int i = 0; i < s->nsc; i++) fprintf(f, "%s%s", i ? "\t" : "", s->sc[i].key);
    fputc('\n', f);
    for (int i = 0; i < s->nsc; i++) {
        const scalar *x = &s->sc[i];
        if (i) fputc('\t', f);
        if (x->kind == KIND_NUM && isfinite(x->num)) fprintf(f, "%.17g", x->num);
        else put_scalar(f, x);
    }
    fputc('\n', f);
    if ((ferror(f) | fclose(f)) != 0) return ev_error_set(EV_EIO, "cannot write %s", path);
    return EV_OK;
}

int ev_atable_write_tsv_table(const char *path, const ev_atable_section *s, const char *name)
{
    const table *t = find_table(s, name);
    if (!t) return ev_error_set(EV_EINVAL, "no table %s", name);
    FILE *f = fopen(path, "w");
    if (!f) return ev_error_set(EV_EIO, "cannot write %s: %s", path, strerror(errno));
    return put_table(f, t, path);
}
