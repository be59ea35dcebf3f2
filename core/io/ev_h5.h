/* ev_h5 — HDF5 helpers: files or pipes ("-"), atomic output, checked
 * datasets and attributes, provenance. All functions switch HDF5's automatic
 * error printing off and report through ev_error (messages name the object;
 * callers prefix the file name with ev_error_prefix).
 *
 * Files are written in the HDF5 1.10 format (checksummed metadata); datasets
 * in chunks of at most 1 MiB with Fletcher-32 checksums, so a damaged file is
 * refused rather than misread; no object timestamps, so the same data give
 * the same bytes. */
#ifndef EV_H5_H
#define EV_H5_H

#include <hdf5.h>
#include <stdint.h>

/* Largest number of elements any reader accepts in one dataset (guards
 * against headers claiming absurd sizes). */
#define EV_H5_MAX_ELEMENTS ((hsize_t)1 << 31)

/* Call once per process: turns HDF5 error printing off. Idempotent. */
void ev_h5_init(void);

/* Open path read-only; "-" reads the whole of standard input as a file image.
 * On success *file is an open file id (close with H5Fclose). */
int ev_h5_open_read(const char *path, hid_t *file);

/* Output file written atomically: to path's folder under a temporary name and
 * renamed into place by ev_h5out_commit; "-" builds the file under a temporary
 * name in $TMPDIR (default /tmp) and commit copies it to standard output. */
typedef struct ev_h5out {
    hid_t file;   /* open file id to write into */
    char *target; /* final path, or NULL for stdout */
    char *tmp;    /* temporary path being written */
    int sync;     /* 0 (open's default); 1: commit flushes the file to disk (fsync) before the rename and
                   * the folder after it, for a file that must survive a crash (checkpoints) */
} ev_h5out;

int ev_h5out_open(const char *path, ev_h5out **out);
int ev_h5out_commit(ev_h5out *out);  /* closes, renames/writes, frees */
void ev_h5out_abort(ev_h5out *out);  /* closes, removes the temp file, frees; NULL ok */
/* Remove the temporary file of the output being written now (async-signal-safe;
 * for signal handlers). */
void ev_h5out_unlink_pending(void);

/* Root attributes every file carries: schema, schema_version, producer
 * ("epivae-xxx VERSION", ev_cli_producer), command (argv joined with spaces,
 * ev_h5_write_command). */
int ev_h5_write_provenance(hid_t file, const char *schema, int version, const char *producer,
                           int argc, char **argv);
/* Attribute `name` of file: argv[0..argc) joined with spaces, each word that
 * a POSIX shell would split or expand in single quotes, so that the string
 * pasted into sh runs the same command. */
int ev_h5_write_command(hid_t file, const char *name, int argc, char **argv);
/* Refuse a file whose root "schema" is missing or differs from expected;
 * *version (may be NULL) receives schema_version. */
int ev_h5_check_schema(hid_t file, const char *expected, int *version);

/* Datasets. Names may contain '/', intermediate groups are created.
 * dims has rank entries. */
int ev_h5_write_double(hid_t loc, const char *name, int rank, const hsize_t *dims, const double *data);
int ev_h5_write_int32(hid_t loc, const char *name, int rank, const hsize_t *dims, const int32_t *data);
int ev_h5_write_int64(hid_t loc, const char *name, int rank, const hsize_t *dims, const int64_t *data);
int ev_h5_write_uint8(hid_t loc, const char *name, int rank, const hsize_t *dims, const uint8_t *data);

/* Self-description of a dataset (docs/FORMAT*.md): the string attributes `units` and
 * `description`. Units: "V0^(1/3)" lengths, "V0^(2/3)" areas, "V0" volumes, "kS V0^(4/3)"
 * energies, "kS V0" forces, "1" dimensionless numbers, "" counts, flags, codes and indices. */
int ev_h5_describe(hid_t dset, const char *units, const char *description);

/* One entry of a file type's description table: name is the dataset's path under the location
 * the table is applied to. */
typedef struct ev_h5_desc {
    const char *name;
    const char *units;
    const char *description;
} ev_h5_desc;

/* Describe every dataset of table[0..n) that exists under loc; absent ones are skipped. */
int ev_h5_describe_table(hid_t loc, const ev_h5_desc *table, size_t n);

/* 1 if loc has a link called name (any depth), 0 otherwise. */
int ev_h5_exists(hid_t loc, const char *name);

/* Read a floating-point (any width) dataset of the given rank; dims receives
 * its shape; *data is malloc'ed (caller frees). Fails on a missing dataset,
 * wrong class or rank, or more than EV_H5_MAX_ELEMENTS elements. */
int ev_h5_read_double(hid_t loc, const char *name, int rank, hsize_t *dims, double **data);
/* The same for an integer dataset of any width, converted to int64. */
int ev_h5_read_int64(hid_t loc, const char *name, int rank, hsize_t *dims, int64_t **data);

/* Attributes on an object (loc = file or group id, attached to loc itself). */
int ev_h5_attr_write_string(hid_t loc, const char *name, const char *value);
int ev_h5_attr_write_double(hid_t loc, const char *name, double value);
int ev_h5_attr_write_int(hid_t loc, const char *name, int64_t value);
/* Fixed- or variable-length strings; value truncated to size-1 bytes. */
int ev_h5_attr_read_string(hid_t loc, const char *name, char *value, size_t size);
int ev_h5_attr_read_double(hid_t loc, const char *name, double *value);
int ev_h5_attr_read_int(hid_t loc, const char *name, int64_t *value);

#endif
