/* ev_atable — see ev_atable.h. */
#include "ev_atable.h"

#include "ev_error.h"
#include "ev_h5.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

enum { KIND_NUM, KIND_INT, KIND_STR, KIND_NMAP };

typedef struct {
    char *key;
    int kind;
    double num;
    int64_t i;
    char *str;   /* KIND_STR; KIND_NMAP: its text form */
    int nmap;    /* KIND_NMAP: entries */
    int *map_n;  /* [nmap] */
    double *map_v;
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
        free(s->sc[i].map_n);
        free(s->sc[i].map_v);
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
            free(s->sc[i].map_n);
            free(s->sc[i].map_v);
            s->sc[i].str = NULL;
            s->sc[i].map_n = NULL;
            s->sc[i].map_v = NULL;
            s->sc[i].nmap = 0;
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

int ev_atable_nmap(ev_atable_section *s, const char *key, int lo, int hi, const double *v)
{
    scalar *x = slot(s, key);
    if (!x) return ev_error_set(EV_ENOMEM, "out of memory");
    x->kind = KIND_NMAP;
    size_t m = hi >= lo ? (size_t)(hi - lo + 1) : 0, cap = 32 * m + 1, k = 0;
    x->map_n = malloc((m + 1) * sizeof *x->map_n);
    x->map_v = malloc((m + 1) * sizeof *x->map_v);
    x->str = malloc(cap);
    if (!x->map_n || !x->map_v || !x->str) return ev_error_set(EV_ENOMEM, "out of memory");
    x->str[0] = '\0';
    for (int n = lo; n <= hi; n++) {
        if (isnan(v[n])) continue;
        x->map_n[x->nmap] = n;
        x->map_v[x->nmap++] = v[n];
        k += (size_t)snprintf(x->str + k, cap - k, "%s%d:%.6g", k ? " " : "", n, v[n]);
    }
    return EV_OK;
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

/* Column c of t (its strs[c] allocated) holds the strings values[nrow]; its numbers are NaN. */
static int fill_strings(table *t, int c, const char *const *values)
{
    for (size_t r = 0; r < t->nrow; r++) {
        t->cols[c][r] = NAN;
        t->strs[c][r] = strdup(values[r] ? values[r] : "");
        if (!t->strs[c][r]) return ev_error_set(EV_ENOMEM, "out of memory");
    }
    return EV_OK;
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
    return fill_strings(t, c, values);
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
    return fill_strings(t, c, values);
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
        if (strcmp(s->sc[i].key, key) == 0)
            return s->sc[i].kind == KIND_STR || s->sc[i].kind == KIND_NMAP ? s->sc[i].str : NULL;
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
        else if (x->kind == KIND_NMAP) {
            fputc('{', f);
            for (int k = 0; k < x->nmap; k++) {
                fprintf(f, "%s\"%d\": ", k ? ", " : "", x->map_n[k]);
                json_num(f, x->map_v[k]);
            }
            fputc('}', f);
        } else json_str(f, x->str);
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

/* Units and descriptions of the table columns written to HDF5 (docs/FORMAT-analysis.md): tables
 * is a space-separated list of the tables the entry applies to; integer columns (counts, flags,
 * indices) are stored as int64. Every column written must have an entry. */
typedef struct {
    const char *tables, *column, *units, *description;
    int integer;
} col_desc;

#define HIST_AREA "hist_area step_hist_area"
#define HIST_ONE "hist_shape step_hist_p"
#define HISTS "hist_area hist_perimeter hist_shape step_hist_area step_hist_p"
#define SIDED "sidedness input_sidedness"
static const col_desc col_descs[] = {
    {SIDED, "n", "", "number of sides (rows n_min..n_max)", 1},
    {SIDED, "count", "", "cells with n sides", 1},
    {SIDED, "P", "1", "fraction P(n) of cells with n sides", 0},
    {SIDED, "lewis_area", "V0^(2/3)", "mean area of the n-sided cells (Lewis's law); NaN where no cell", 0},
    {SIDED, "lewis_area_sd", "V0^(2/3)", "standard deviation of the n-sided cells' areas; NaN where no cell", 0},
    {SIDED, "aboav_m", "1", "mean number of sides of the neighbours of n-sided cells, m(n) (Aboav-Weaire)", 0},
    {HIST_AREA, "lower", "V0^(2/3)", "lower edge of the area bin", 0},
    {HIST_AREA, "upper", "V0^(2/3)", "upper edge of the area bin", 0},
    {HIST_AREA, "density", "V0^(-2/3)", "count / (nc width): probability density of the area", 0},
    {"hist_perimeter", "lower", "V0^(1/3)", "lower edge of the perimeter bin", 0},
    {"hist_perimeter", "upper", "V0^(1/3)", "upper edge of the perimeter bin", 0},
    {"hist_perimeter", "density", "V0^(-1/3)", "count / (nc width): probability density of the perimeter", 0},
    {HIST_ONE, "lower", "1", "lower edge of the shape-index bin", 0},
    {HIST_ONE, "upper", "1", "upper edge of the shape-index bin", 0},
    {HIST_ONE, "density", "1", "count / (nc width): probability density of the shape index", 0},
    {HISTS, "count", "", "cells in the bin", 1},
    {"structure_factor", "k", "V0^(-1/3)", "mean |k| of the radial bin", 0},
    {"structure_factor", "S", "1", "structure factor S(k) of the cell centroids, bin mean", 0},
    {"structure_factor", "count", "", "wave vectors in the radial bin", 1},
    {"cells", "n", "", "number of sides of the cell", 1},
    {"cells", "area", "V0^(2/3)", "cell area", 0},
    {"cells", "perimeter", "V0^(1/3)", "cell perimeter", 0},
    {"cells", "shape", "1", "shape index P / sqrt(A) of the cell", 0},
    {"cells", "psi6", "1", "local hexatic order |psi6| of the cell", 0},
    {"cells", "cx", "V0^(1/3)", "area centroid x, in [0, Lx)", 0},
    {"cells", "cy", "V0^(1/3)", "area centroid y, in [0, Ly)", 0},
    {"steps", "row", "", "row of the state in the sweep file", 1},
    {"steps", "control", "1", "the swept value (xi, p0 or gamma)", 0},
    {"steps", "xi", "1", "aspect ratio xi of the state", 0},
    {"steps", "p0", "1", "preferred renormalized perimeter p0 of the state", 0},
    {"steps", "mean_p", "1", "shape index <p> of the state", 0},
    {"steps", "dev_mean", "1", "|<p> - p0|", 0},
    {"steps", "dev_max", "1", "max_k |p_k - p0|", 0},
    {"steps", "converged", "", "1 converged, 0 not (never classified)", 1},
    {"steps", "compatible", "", "1 compatible (dev_mean < threshold), 0 not, -1 not classified (unconverged)", 1},
    {"steps", "all_match", "", "1 every cell matches p0 (dev_max < threshold), 0 not, -1 not classified", 1},
    {"steps", "refined", "", "1: state added by --refine bisection, 0: a sweep step", 1},
    {"steps", "energy", "kS V0^(4/3)", "total energy W of the state", 0},
    {"steps", "energy_cell", "kS V0^(4/3)", "energy per cell W/nc", 0},
    {"steps", "F", "kS V0^(4/3)", "mean-field rigid energy per cell F(xi); NaN without S0", 0},
    {"steps", "W_floppy", "kS V0^(4/3)", "floppy-phase energy per cell W_floppy(xi); NaN without S0", 0},
    {"steps", "max_force", "kS V0", "largest force at the end of the relaxation; NaN when absent", 0},
    {"steps", "collapsed_sides", "", "sides at zero length, resolved as vertices of degree 4", 1},
    {"steps", "status", "", "outcome code: 0 converged, 1 with collapsed sides, 2 critical, 3 capped", 1},
    {"boundary", "xi", "1", "aspect ratio xi = 0.2, 0.21, ..., 3.0", 0},
    {"boundary", "S0_gamma0", "1", "phase boundary S0(xi) of Eq. 7 from q_ref at gamma = 0", 0},
    {"boundary", "S0_gamma", "1", "phase boundary S0(xi) of Eq. 7 from q_ref at the file's gamma", 0},
    {"files", "index", "", "input file's position in the argument list", 1},
    {"files", "nc", "", "number of cells", 1},
    {"files", "d", "1", "disorder d = 1 - f6 (a sweep: of its /input)", 0},
    {"files", "mean_n", "1", "mean number of sides <n>", 0},
    {"files", "psi6_global", "1", "global hexatic order |<psi6>|", 0},
    {"files", "n_rows", "", "states in the sweep; NaN for a tissue", 0},
    {"files", "S0", "1", "preferred surface area S0 of the sweep; NaN when absent", 0},
    {"files", "gamma", "1", "lateral tension gamma of the sweep; NaN when absent", 0},
    {"files", "free_box", "", "1 free box, 0 fixed, -1 absent; NaN for a tissue", 0},
    {"files", "q_min", "1", "smallest <p> over converged incompatible steps", 0},
    {"files", "q_min_control", "1", "control value of the q_min step", 0},
    {"files", "q_star", "1", "lowest p0 of the all-matching run reaching the highest p0", 0},
    {"files", "q_star_lower", "1", "p0 of the step below q*", 0},
    {"files", "q_star_err", "1", "bracket width of q*", 0},
    {"files", "q_star_extrap", "1", "zero of the line through dev_max of the two steps below q*", 0},
    {"files", "q_star_bound", "1", "max over the cells of q_n = (4 n tan(pi/n))^(1/2): q* >= this bound", 0},
    {"files", "xi_star", "1", "xi* = q_ref/4", 0},
    {"files", "S0_star", "1", "S0* = 3 2^(-1/3) q_ref^(2/3)", 0},
    {"files", "xi_minus", "1", "first compatible xi of the longest compatible run", 0},
    {"files", "xi_minus_est", "1", "estimate of the lower window edge xi-", 0},
    {"files", "xi_minus_err", "1", "half the bracket of xi-", 0},
    {"files", "xi_plus", "1", "last compatible xi of the longest compatible run", 0},
    {"files", "xi_plus_est", "1", "estimate of the upper window edge xi+", 0},
    {"files", "xi_plus_err", "1", "half the bracket of xi+", 0},
    {"files", "theory_xi_minus_qref", "1", "xi- of Eq. 7 from q_ref", 0},
    {"files", "theory_xi_plus_qref", "1", "xi+ of Eq. 7 from q_ref", 0},
    {"files", "theory_xi_minus_q6", "1", "xi- of Eq. 7 from q6", 0},
    {"files", "theory_xi_plus_q6", "1", "xi+ of Eq. 7 from q6", 0},
    {"files", "n_unconverged", "", "unconverged states of the sweep; NaN for a tissue", 0},
    {"files", "sk_peak_k", "V0^(-1/3)", "|k| of the structure factor's peak", 0},
    {"files", "shape_mean", "1", "mean shape index P / sqrt(A)", 0},
    {"files", "file", "", "input file name", 0},
    {"files", "schema", "", "input file's schema", 0},
    {"files", "model", "", "sweep model (vae | projected); empty for a tissue", 0},
    {"files", "control", "", "sweep control (xi | p0 | gamma); empty for a tissue", 0},
    {"window susceptibility", "S0", "1", "preferred surface area S0 of the group", 0},
    {"window susceptibility", "T", "1", "T = S0 - S0*(q, gamma = 0)", 0},
    {"window", "xi_minus", "1", "lower window edge xi- (estimate)", 0},
    {"window", "xi_plus", "1", "upper window edge xi+ (estimate)", 0},
    {"window", "Xi_minus", "1", "Xi- = xi* - xi-", 0},
    {"window", "Xi_minus_err", "1", "half bracket of Xi-", 0},
    {"window", "Xi_plus", "1", "Xi+ = xi+ - xi*", 0},
    {"window", "Xi_plus_err", "1", "half bracket of Xi+", 0},
    {"window", "Xi_half", "1", "half width (xi+ - xi-)/2", 0},
    {"window", "Xi_half_err", "1", "half bracket of the half width", 0},
    {"susceptibility", "n", "", "equilibrium states in the group", 1},
    {"susceptibility", "chi", "1", "susceptibility chi = dxi/dgamma (T > 0: mean of the two branches)", 0},
    {"susceptibility", "chi_err", "1", "standard error of chi", 0},
    {"susceptibility", "chi_gamma_pos", "1", "chi of the gamma > 0 branch", 0},
    {"susceptibility", "chi_gamma_neg", "1", "chi of the gamma < 0 branch", 0},
    {"susceptibility", "chi_T", "1", "chi |T|", 0},
    {"susceptibility", "theory_chi", "1", "mean-field chi", 0},
    {"window_local", "T_lo", "1", "the lower of two neighbouring T", 0},
    {"window_local", "T_hi", "1", "the higher of two neighbouring T", 0},
    {"window_local", "T_mean", "1", "logarithmic mean of T_lo and T_hi", 0},
    {"window_local", "beta_local", "1", "local exponent d ln Xi_half / d ln T between T_lo and T_hi", 0},
    {"window_local", "beta_local_err", "1", "error of beta_local from the half brackets", 0},
    {"samples", "file", "", "the sample's p0 sweep (or kept ensemble file) it came from", 0},
    {"samples", "d", "1", "disorder d = 1 - f6 of the sample's /input", 0},
    {"samples", "p4", "1", "fraction P(4) of quadrilaterals", 0},
    {"samples", "n_quads", "", "number of quadrilaterals", 1},
    {"samples", "q_min", "1", "smallest <p> over converged incompatible steps (NaN: undefined)", 0},
    {"samples", "q_star", "1", "lowest p0 of the all-matching run reaching the highest p0 (NaN: undefined)", 0},
    {"samples", "n_critical", "", "critical states of the sweep", 1},
    {"samples", "n_capped", "", "capped states of the sweep", 1},
    {"samples", "xi_star", "1", "xi* = q*/4 of the sample", 0},
    {"samples", "S0_star", "1", "S0* = 3 2^(-1/3) q*^(2/3) of the sample", 0},
    {"samples", "level", "", "the --label of the ensemble (disorder level)", 0},
    {"samples", "N", "", "number of cells", 1},
    {"samples", "P_n", "", "sidedness distribution P(n) as n:P pairs", 0},
};

static const col_desc *find_desc(const char *tab, const char *col)
{
    size_t lt = strlen(tab);
    for (size_t i = 0; i < sizeof col_descs / sizeof col_descs[0]; i++) {
        if (strcmp(col_descs[i].column, col) != 0) continue;
        for (const char *p = col_descs[i].tables; (p = strstr(p, tab)) != NULL; p += lt)
            if ((p == col_descs[i].tables || p[-1] == ' ') && (p[lt] == ' ' || p[lt] == '\0')) return &col_descs[i];
    }
    return NULL;
}

/* Write the column: an integer column as int64 when every value is a finite integer (else,
 * defensively, float64), then its units and description. */
static int write_column(hid_t tg, const table *t, int c, const col_desc *cd)
{
    hsize_t dims[1] = {(hsize_t)t->nrow};
    int st;
    int as_int = cd->integer;
    for (size_t r = 0; r < t->nrow && as_int; r++)
        as_int = isfinite(t->cols[c][r]) && t->cols[c][r] == (double)(int64_t)t->cols[c][r];
    if (as_int) {
        int64_t *v = malloc((t->nrow + 1) * sizeof *v);
        if (!v) return ev_error_set(EV_ENOMEM, "out of memory");
        for (size_t r = 0; r < t->nrow; r++) v[r] = (int64_t)t->cols[c][r];
        st = ev_h5_write_int64(tg, t->names[c], 1, dims, v);
        free(v);
    } else {
        st = ev_h5_write_double(tg, t->names[c], 1, dims, t->cols[c]);
    }
    if (st) return st;
    hid_t d = H5Dopen2(tg, t->names[c], H5P_DEFAULT);
    if (d < 0) return ev_error_set(EV_EIO, "cannot open dataset %s", t->names[c]);
    st = ev_h5_describe(d, cd->units, cd->description);
    H5Dclose(d);
    return st;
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
        for (int c = 0; c < t->ncol && !st; c++) {
            const col_desc *cd = find_desc(t->name, t->names[c]);
            if (!cd) {
                st = ev_error_set(EV_EINVAL, "column %s of table %s has no description (core/analyze/atable.c)",
                                  t->names[c], t->name);
            } else if (t->strs[c]) {
                st = write_strings(tg, t->names[c], t->nrow, t->strs[c]);
                hid_t d = st ? H5I_INVALID_HID : H5Dopen2(tg, t->names[c], H5P_DEFAULT);
                if (!st && d < 0) st = ev_error_set(EV_EIO, "cannot open dataset %s", t->names[c]);
                if (!st) st = ev_h5_describe(d, cd->units, cd->description);
                if (d >= 0) H5Dclose(d);
            } else {
                st = write_column(tg, t, c, cd);
            }
        }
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
