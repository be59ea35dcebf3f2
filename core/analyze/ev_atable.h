/* ev_atable — the analyzer's results as named scalars and column tables,
 * written identically as "key: value" text, JSON, HDF5 and TSV.
 *
 * A section (one input file, or a cross-file result) holds ordered scalars
 * (number, integer or string) and tables (named columns of doubles, all of one
 * length). Writers:
 *   text  "key: value" lines, scalars only (numbers with %.10g);
 *   JSON  {"key": value, ..., "tables": {"name": {"col": [..], ..}}};
 *   HDF5  a group: scalars as attributes, table T as group T with one dataset per
 *         column (shape [nrows]; float64, int64 for counts, flags and indices);
 *   TSV   one file <dir>/<prefix><table>.tsv per table (header line of column
 *         names, then rows) and <dir>/<prefix>summary.tsv (key<TAB>value);
 *         or single files: the scalars as one row, one table.
 * String columns: HDF5 variable-length UTF-8 datasets, JSON strings, TSV text.
 * Non-finite numbers are written as nan/inf in text and TSV, null in JSON.
 * HDF5 datasets carry `units` and `description` attributes (a table in atable.c); counts,
 * flags and indices are int64 datasets.
 * Ownership: a section owns copies of everything added to it. */
#ifndef EV_ATABLE_H
#define EV_ATABLE_H

#include <hdf5.h>
#include <stdint.h>
#include <stdio.h>

typedef struct ev_atable_section ev_atable_section;

ev_atable_section *ev_atable_alloc(const char *name);
void ev_atable_free(ev_atable_section *s); /* NULL is a no-op */
const char *ev_atable_name(const ev_atable_section *s);

/* Scalars (a later value for an existing key replaces it). */
int ev_atable_num(ev_atable_section *s, const char *key, double v);
int ev_atable_int(ev_atable_section *s, const char *key, int64_t v);
int ev_atable_str(ev_atable_section *s, const char *key, const char *v);
/* A distribution over the integers n = lo..hi, v indexed by n (v[lo..hi]; NaN entries left out),
 * such as P(n): JSON an object {"n": value, ...}; text, TSV and HDF5 the string "n:value ..."
 * (%.6g), which ev_atable_get_str returns. */
int ev_atable_nmap(ev_atable_section *s, const char *key, int lo, int hi, const double *v);
int ev_atable_strf(ev_atable_section *s, const char *key, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

/* Table with ncol columns of nrow values: cols[c][r]; names[c]. */
int ev_atable_table(ev_atable_section *s, const char *name, int ncol, const char *const *names, size_t nrow,
                    const double *const *cols);

/* Add a string column to the existing table `name` (values[nrow]). */
int ev_atable_table_strcol(ev_atable_section *s, const char *name, const char *col, const char *const *values);

/* Make the existing number column col of table name a string column
 * holding values[nrow] (so a string column can stand first). */
int ev_atable_table_set_strings(ev_atable_section *s, const char *name, const char *col, const char *const *values);

/* Look a scalar up: 1 and *v if key is a number or integer, else 0. */
int ev_atable_get_num(const ev_atable_section *s, const char *key, double *v);
/* The string value of key, or NULL. */
const char *ev_atable_get_str(const ev_atable_section *s, const char *key);

int ev_atable_write_text(FILE *f, const ev_atable_section *s);
/* JSON object of the section (no trailing newline); indent is a prefix. */
int ev_atable_write_json(FILE *f, const ev_atable_section *s, const char *indent);
int ev_atable_write_h5(hid_t loc, const char *group, const ev_atable_section *s);
int ev_atable_write_tsv(const char *dir, const char *prefix, const ev_atable_section *s);
/* One TSV file: the scalars as one row under a header line of their keys
 * (numbers %.17g), or the table name (as in ev_atable_write_tsv). */
int ev_atable_write_tsv_row(const char *path, const ev_atable_section *s);
int ev_atable_write_tsv_table(const char *path, const ev_atable_section *s, const char *name);

#endif
