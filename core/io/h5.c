/* ev_h5 — see ev_h5.h. */
#include "ev_h5.h"

#include "ev_error.h"

#include <errno.h>
#include <fcntl.h>
#include <hdf5_hl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* Set when closing an output file failed (e.g. disk full): HDF5 1.10 then
 * keeps a half-closed file that crashes its own library shutdown, so the
 * shutdown is skipped (the process is exiting anyway). */
static int ev_h5_close_failed;

static void ev_h5_shutdown(void)
{
    if (!ev_h5_close_failed) H5close();
}

void ev_h5_init(void)
{
    static int done;
    if (done) return;
    /* Our own exit handler instead of HDF5's, see ev_h5_close_failed. */
    if (H5dont_atexit() >= 0) atexit(ev_h5_shutdown);
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    done = 1;
}

/* Read all of a stream into a malloc'ed buffer. */
static int slurp(FILE *f, unsigned char **buf, size_t *size)
{
    size_t cap = 1 << 16, n = 0;
    unsigned char *b = malloc(cap);
    if (!b) return ev_error_set(EV_ENOMEM, "out of memory reading standard input");
    for (;;) {
        if (n == cap) {
            unsigned char *nb = realloc(b, cap *= 2);
            if (!nb) {
                free(b);
                return ev_error_set(EV_ENOMEM, "out of memory reading standard input");
            }
            b = nb;
        }
        size_t got = fread(b + n, 1, cap - n, f);
        n += got;
        if (got == 0) break;
    }
    if (ferror(f)) {
        free(b);
        return ev_error_set(EV_EIO, "read error: %s", strerror(errno));
    }
    *buf = b;
    *size = n;
    return EV_OK;
}

int ev_h5_open_read(const char *path, hid_t *file)
{
    ev_h5_init();
    *file = H5I_INVALID_HID;
    if (strcmp(path, "-") == 0) {
        unsigned char *buf = NULL;
        size_t size = 0;
        int st = slurp(stdin, &buf, &size);
        if (st) return st;
        if (size == 0) {
            free(buf);
            return ev_error_set(EV_EFORMAT, "standard input is empty, expected an HDF5 file");
        }
        hid_t f = H5LTopen_file_image(buf, size, 0);
        free(buf);
        if (f < 0) return ev_error_set(EV_EFORMAT, "standard input is not an HDF5 file");
        *file = f;
        return EV_OK;
    }
    if (access(path, R_OK) != 0) return ev_error_set(EV_EIO, "cannot open: %s", strerror(errno));
    htri_t is = H5Fis_hdf5(path);
    if (is <= 0) return ev_error_set(EV_EFORMAT, "not an HDF5 file (or truncated)");
    hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    if (f < 0) return ev_error_set(EV_EFORMAT, "HDF5 file cannot be opened (truncated or damaged)");
    *file = f;
    return EV_OK;
}

static char ev_pending_tmp[4096];

void ev_h5out_unlink_pending(void)
{
    if (ev_pending_tmp[0]) unlink(ev_pending_tmp);
}

static hid_t make_fcpl(void)
{
    hid_t fcpl = H5Pcreate(H5P_FILE_CREATE);
    if (fcpl >= 0) H5Pset_obj_track_times(fcpl, 0);
    return fcpl;
}

/* Create the temporary file "<prefix>XXXXXX" (prefix = folder + name stem)
 * with mkstemp; out->tmp receives its path. */
static int make_temp(ev_h5out *out, const char *prefix, const char *what)
{
    size_t len = strlen(prefix) + 8;
    out->tmp = malloc(len);
    if (!out->tmp) return ev_error_set(EV_ENOMEM, "out of memory");
    snprintf(out->tmp, len, "%sXXXXXX", prefix);
    int fd = mkstemp(out->tmp);
    if (fd < 0) {
        int e = errno;
        free(out->tmp);
        out->tmp = NULL;
        return ev_error_set(EV_EIO, "cannot create a temporary file %s: %s", what, strerror(e));
    }
    close(fd);
    if (strlen(out->tmp) < sizeof ev_pending_tmp) strcpy(ev_pending_tmp, out->tmp);
    return EV_OK;
}

int ev_h5out_open(const char *path, ev_h5out **outp)
{
    ev_h5_init();
    *outp = NULL;
    ev_h5out *out = calloc(1, sizeof *out);
    if (!out) return ev_error_set(EV_ENOMEM, "out of memory");
    out->file = H5I_INVALID_HID;
    int st = EV_OK;
    char *prefix = NULL, *what = NULL;
    hid_t fcpl = make_fcpl(), fapl = H5Pcreate(H5P_FILE_ACCESS);
    if (fcpl < 0 || fapl < 0) {
        st = ev_error_set(EV_EIO, "cannot create HDF5 output '%s'", path);
        goto done;
    }
    H5Pset_fclose_degree(fapl, H5F_CLOSE_STRONG);
    /* 1.10 format: checksummed superblock, object headers and chunk indexes,
     * so that damaged files are refused instead of misread. */
    H5Pset_libver_bounds(fapl, H5F_LIBVER_V110, H5F_LIBVER_V110);
    if (strcmp(path, "-") == 0) {
        /* Standard output: built under a temporary name in TMPDIR, copied to
         * stdout and removed on commit. (An in-memory image taken with
         * H5Fget_file_image from a 1.10-format file still open for writing
         * carries an inconsistent superblock.) */
        const char *dir = getenv("TMPDIR");
        if (!dir || !*dir) dir = "/tmp";
        prefix = malloc(strlen(dir) + 32);
        what = malloc(strlen(dir) + 64);
        if (prefix && what) {
            sprintf(prefix, "%s/epivae-stdout.", dir);
            sprintf(what, "in %s for standard output", dir);
        }
    } else {
        const char *slash = strrchr(path, '/');
        size_t dirlen = slash ? (size_t)(slash - path) + 1 : 0;
        const char *base = slash ? slash + 1 : path;
        if (*base == '\0') {
            st = ev_error_set(EV_EINVAL, "output path '%s' names a folder", path);
            goto done;
        }
        out->target = strdup(path);
        prefix = malloc(strlen(path) + 16);
        what = malloc(strlen(path) + 16);
        if (prefix && what) {
            sprintf(prefix, "%.*s.%s.tmp.", (int)dirlen, path, base);
            sprintf(what, "beside '%s'", path);
        }
        if (!out->target) st = ev_error_set(EV_ENOMEM, "out of memory");
    }
    if (!st && (!prefix || !what)) st = ev_error_set(EV_ENOMEM, "out of memory");
    if (!st) st = make_temp(out, prefix, what);
    if (!st) {
        out->file = H5Fcreate(out->tmp, H5F_ACC_TRUNC, fcpl, fapl);
        if (out->file < 0) st = ev_error_set(EV_EIO, "cannot create HDF5 output '%s'", path);
    }
done:
    free(prefix);
    free(what);
    if (fcpl >= 0) H5Pclose(fcpl);
    if (fapl >= 0) H5Pclose(fapl);
    if (st) {
        ev_h5out_abort(out);
        return st;
    }
    *outp = out;
    return EV_OK;
}

static void out_free(ev_h5out *out)
{
    free(out->target);
    free(out->tmp);
    free(out);
    ev_pending_tmp[0] = '\0';
}

/* fsync a file or (folder = 1) a folder: 0, or -1 with errno set. */
static int sync_path(const char *path, int folder)
{
    int fd = open(path, folder ? O_RDONLY | O_DIRECTORY : O_RDONLY);
    if (fd < 0) return -1;
    int rc = fsync(fd);
    int e = errno;
    close(fd);
    errno = e;
    return rc;
}

int ev_h5out_commit(ev_h5out *out)
{
    int st = EV_OK;
    if (!out->target) {
        if (H5Fclose(out->file) < 0) {
            ev_h5_close_failed = 1;
            st = ev_error_set(EV_EIO, "cannot finish the output file for standard output (disk full?)");
        }
        out->file = H5I_INVALID_HID;
        FILE *f = st ? NULL : fopen(out->tmp, "rb");
        if (!st && !f) st = ev_error_set(EV_EIO, "cannot reopen the temporary output: %s", strerror(errno));
        char buf[1 << 16];
        size_t n;
        while (f && !st && (n = fread(buf, 1, sizeof buf, f)) > 0)
            if (fwrite(buf, 1, n, stdout) != n) st = ev_error_set(EV_EIO, "cannot write to standard output: %s", strerror(errno));
        if (f && ferror(f) && !st) st = ev_error_set(EV_EIO, "cannot read the temporary output");
        if (f) fclose(f);
        if (!st && fflush(stdout) != 0) st = ev_error_set(EV_EIO, "cannot write to standard output: %s", strerror(errno));
        unlink(out->tmp);
        out_free(out);
        return st;
    }
    if (H5Fclose(out->file) < 0) {
        ev_h5_close_failed = 1;
        st = ev_error_set(EV_EIO, "cannot finish writing '%s' (disk full?)", out->target);
    }
    out->file = H5I_INVALID_HID;
    if (!st) {
        /* mkstemp made the file 0600; give the output the usual 0666 & ~umask. */
        mode_t mask = umask(0);
        umask(mask);
        chmod(out->tmp, 0666 & ~mask);
    }
    if (!st && out->sync && sync_path(out->tmp, 0))
        st = ev_error_set(EV_EIO, "cannot flush '%s' to disk: %s", out->tmp, strerror(errno));
    if (!st && rename(out->tmp, out->target) != 0)
        st = ev_error_set(EV_EIO, "cannot move output into place as '%s': %s", out->target, strerror(errno));
    if (!st && out->sync) {
        /* the rename itself: flush the folder (ignored where a folder cannot be opened for it) */
        const char *slash = strrchr(out->target, '/');
        char *dir = slash ? strndup(out->target, slash == out->target ? 1 : (size_t)(slash - out->target)) : strdup(".");
        if (dir) sync_path(dir, 1);
        free(dir);
    }
    if (st) unlink(out->tmp);
    out_free(out);
    return st;
}

void ev_h5out_abort(ev_h5out *out)
{
    if (!out) return;
    if (out->file >= 0 && H5Fclose(out->file) < 0) ev_h5_close_failed = 1;
    if (out->tmp) unlink(out->tmp);
    out_free(out);
}

int ev_h5_exists(hid_t loc, const char *name)
{
    char buf[1024];
    size_t n = strlen(name);
    if (n >= sizeof buf) return 0;
    memcpy(buf, name, n + 1);
    for (size_t i = 1; i <= n; i++) {
        if (buf[i] == '/' || buf[i] == '\0') {
            char c = buf[i];
            buf[i] = '\0';
            if (H5Lexists(loc, buf, H5P_DEFAULT) <= 0) return 0;
            buf[i] = c;
        }
    }
    return 1;
}

int ev_h5_describe(hid_t dset, const char *units, const char *description)
{
    int st = ev_h5_attr_write_string(dset, "units", units);
    if (!st) st = ev_h5_attr_write_string(dset, "description", description);
    return st;
}

int ev_h5_describe_table(hid_t loc, const ev_h5_desc *table, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        if (!ev_h5_exists(loc, table[i].name)) continue;
        hid_t d = H5Dopen2(loc, table[i].name, H5P_DEFAULT);
        if (d < 0) return ev_error_set(EV_EIO, "cannot open dataset %s", table[i].name);
        int st = ev_h5_describe(d, table[i].units, table[i].description);
        H5Dclose(d);
        if (st) return ev_error_prefix(st, "%s", table[i].name);
    }
    return EV_OK;
}

/* Create missing parent groups of name (without timestamps). */
static int make_parents(hid_t loc, const char *name)
{
    char buf[1024];
    size_t n = strlen(name);
    if (n >= sizeof buf) return ev_error_set(EV_EINVAL, "name too long: %s", name);
    memcpy(buf, name, n + 1);
    hid_t gcpl = H5Pcreate(H5P_GROUP_CREATE);
    if (gcpl < 0) return ev_error_set(EV_EIO, "HDF5 property list");
    H5Pset_obj_track_times(gcpl, 0);
    for (size_t i = 1; i < n; i++) {
        if (buf[i] != '/') continue;
        buf[i] = '\0';
        if (H5Lexists(loc, buf, H5P_DEFAULT) <= 0) {
            hid_t g = H5Gcreate2(loc, buf, H5P_DEFAULT, gcpl, H5P_DEFAULT);
            if (g < 0) {
                H5Pclose(gcpl);
                return ev_error_set(EV_EIO, "cannot create group %s", buf);
            }
            H5Gclose(g);
        }
        buf[i] = '/';
    }
    H5Pclose(gcpl);
    return EV_OK;
}

static int write_dataset(hid_t loc, const char *name, int rank, const hsize_t *dims, hid_t file_type,
                         hid_t mem_type, const void *data)
{
    int st = make_parents(loc, name);
    if (st) return st;
    if (H5Lexists(loc, name, H5P_DEFAULT) > 0) H5Ldelete(loc, name, H5P_DEFAULT);
    hid_t space = H5Screate_simple(rank, dims, NULL);
    hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    hsize_t total = 1;
    for (int i = 0; i < rank; i++) total *= dims[i];
    if (dcpl >= 0) {
        H5Pset_obj_track_times(dcpl, 0);
        if (total > 0 && rank <= 8) {
            /* Chunks of at most ~1 MiB, each with a Fletcher-32 checksum. */
            hsize_t chunk[8];
            size_t el = H5Tget_size(file_type);
            for (int i = 0; i < rank; i++) chunk[i] = dims[i];
            for (int i = 0; i < rank; i++) {
                hsize_t bytes = el;
                for (int k = 0; k < rank; k++) bytes *= chunk[k];
                while (bytes > ((hsize_t)1 << 20) && chunk[i] > 1) {
                    chunk[i] = (chunk[i] + 1) / 2;
                    bytes = el;
                    for (int k = 0; k < rank; k++) bytes *= chunk[k];
                }
            }
            H5Pset_chunk(dcpl, rank, chunk);
            H5Pset_fletcher32(dcpl);
        }
    }
    hid_t d = (space >= 0 && dcpl >= 0)
                  ? H5Dcreate2(loc, name, file_type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT)
                  : H5I_INVALID_HID;
    if (d < 0 || (total > 0 && H5Dwrite(d, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0))
        st = ev_error_set(EV_EIO, "cannot write dataset %s (disk full?)", name);
    if (d >= 0) H5Dclose(d);
    if (dcpl >= 0) H5Pclose(dcpl);
    if (space >= 0) H5Sclose(space);
    return st;
}

int ev_h5_write_double(hid_t loc, const char *name, int rank, const hsize_t *dims, const double *data)
{
    return write_dataset(loc, name, rank, dims, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, data);
}
int ev_h5_write_int32(hid_t loc, const char *name, int rank, const hsize_t *dims, const int32_t *data)
{
    return write_dataset(loc, name, rank, dims, H5T_STD_I32LE, H5T_NATIVE_INT32, data);
}
int ev_h5_write_int64(hid_t loc, const char *name, int rank, const hsize_t *dims, const int64_t *data)
{
    return write_dataset(loc, name, rank, dims, H5T_STD_I64LE, H5T_NATIVE_INT64, data);
}
int ev_h5_write_uint8(hid_t loc, const char *name, int rank, const hsize_t *dims, const uint8_t *data)
{
    return write_dataset(loc, name, rank, dims, H5T_STD_U8LE, H5T_NATIVE_UINT8, data);
}

static int read_dataset(hid_t loc, const char *name, int rank, hsize_t *dims, H5T_class_t want,
                        hid_t mem_type, size_t elsize, void **data)
{
    *data = NULL;
    if (!ev_h5_exists(loc, name)) return ev_error_set(EV_EFORMAT, "missing dataset %s", name);
    hid_t d = H5Dopen2(loc, name, H5P_DEFAULT);
    if (d < 0) return ev_error_set(EV_EFORMAT, "%s is not a readable dataset", name);
    int st = EV_OK;
    hid_t type = H5Dget_type(d), space = H5Dget_space(d);
    H5T_class_t cls = type >= 0 ? H5Tget_class(type) : H5T_NO_CLASS;
    int r = space >= 0 ? H5Sget_simple_extent_ndims(space) : -1;
    if (cls != want && !(want == H5T_FLOAT && cls == H5T_INTEGER)) {
        st = ev_error_set(EV_EFORMAT, "dataset %s has the wrong type (expected %s)", name,
                          want == H5T_FLOAT ? "floating point" : "integer");
    } else if (r != rank) {
        st = ev_error_set(EV_EFORMAT, "dataset %s has rank %d, expected %d", name, r, rank);
    } else {
        H5Sget_simple_extent_dims(space, dims, NULL);
        hsize_t total = 1;
        for (int i = 0; i < rank && !st; i++) {
            if (dims[i] > 0 && total > EV_H5_MAX_ELEMENTS / dims[i]) total = EV_H5_MAX_ELEMENTS + 1;
            else total *= dims[i];
        }
        if (total > EV_H5_MAX_ELEMENTS) {
            st = ev_error_set(EV_EFORMAT, "dataset %s claims an absurd size", name);
        } else {
            *data = malloc((size_t)(total ? total : 1) * elsize);
            if (!*data)
                st = ev_error_set(EV_ENOMEM, "out of memory reading %s", name);
            else if (total && H5Dread(d, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, *data) < 0)
                st = ev_error_set(EV_EFORMAT, "cannot read dataset %s (truncated or damaged)", name);
        }
    }
    if (st) {
        free(*data);
        *data = NULL;
    }
    if (type >= 0) H5Tclose(type);
    if (space >= 0) H5Sclose(space);
    H5Dclose(d);
    return st;
}

int ev_h5_read_double(hid_t loc, const char *name, int rank, hsize_t *dims, double **data)
{
    return read_dataset(loc, name, rank, dims, H5T_FLOAT, H5T_NATIVE_DOUBLE, sizeof(double), (void **)data);
}

int ev_h5_read_int64(hid_t loc, const char *name, int rank, hsize_t *dims, int64_t **data)
{
    return read_dataset(loc, name, rank, dims, H5T_INTEGER, H5T_NATIVE_INT64, sizeof(int64_t), (void **)data);
}

static hid_t attr_create(hid_t loc, const char *name, hid_t type)
{
    if (H5Aexists(loc, name) > 0) H5Adelete(loc, name);
    hid_t space = H5Screate(H5S_SCALAR);
    if (space < 0) return H5I_INVALID_HID;
    hid_t a = H5Acreate2(loc, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
    H5Sclose(space);
    return a;
}

/* Strings are written fixed-length (UTF-8, NUL-terminated): they then live in
 * the checksummed object header. Variable-length strings live in the global
 * heap, which has no checksum, and HDF5 1.10 overruns buffers reading a
 * damaged one (found by tests/fuzz). */
int ev_h5_attr_write_string(hid_t loc, const char *name, const char *value)
{
    hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, strlen(value) + 1);
    H5Tset_strpad(type, H5T_STR_NULLTERM);
    H5Tset_cset(type, H5T_CSET_UTF8);
    hid_t a = attr_create(loc, name, type);
    int st = (a < 0 || H5Awrite(a, type, value) < 0) ? ev_error_set(EV_EIO, "cannot write attribute %s", name) : EV_OK;
    if (a >= 0) H5Aclose(a);
    H5Tclose(type);
    return st;
}

int ev_h5_attr_write_double(hid_t loc, const char *name, double value)
{
    hid_t a = attr_create(loc, name, H5T_IEEE_F64LE);
    int st = (a < 0 || H5Awrite(a, H5T_NATIVE_DOUBLE, &value) < 0) ? ev_error_set(EV_EIO, "cannot write attribute %s", name) : EV_OK;
    if (a >= 0) H5Aclose(a);
    return st;
}

int ev_h5_attr_write_int(hid_t loc, const char *name, int64_t value)
{
    hid_t a = attr_create(loc, name, H5T_STD_I64LE);
    int st = (a < 0 || H5Awrite(a, H5T_NATIVE_INT64, &value) < 0) ? ev_error_set(EV_EIO, "cannot write attribute %s", name) : EV_OK;
    if (a >= 0) H5Aclose(a);
    return st;
}

/* Open a scalar (or one-element) attribute of the wanted class. */
static hid_t attr_open(hid_t loc, const char *name, H5T_class_t want, hid_t *type)
{
    *type = H5I_INVALID_HID;
    if (H5Aexists(loc, name) <= 0) {
        ev_error_set(EV_EFORMAT, "missing attribute %s", name);
        return H5I_INVALID_HID;
    }
    hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
    if (a < 0) {
        ev_error_set(EV_EFORMAT, "cannot open attribute %s", name);
        return H5I_INVALID_HID;
    }
    hid_t space = H5Aget_space(a);
    hssize_t np = space >= 0 ? H5Sget_simple_extent_npoints(space) : -1;
    if (space >= 0) H5Sclose(space);
    *type = H5Aget_type(a);
    H5T_class_t cls = *type >= 0 ? H5Tget_class(*type) : H5T_NO_CLASS;
    int ok = (cls == want) || (want == H5T_FLOAT && cls == H5T_INTEGER) || (want == H5T_INTEGER && cls == H5T_INTEGER);
    if (np != 1 || !ok) {
        ev_error_set(EV_EFORMAT, "attribute %s has the wrong type or shape", name);
        if (*type >= 0) H5Tclose(*type);
        *type = H5I_INVALID_HID;
        H5Aclose(a);
        return H5I_INVALID_HID;
    }
    return a;
}

int ev_h5_attr_read_string(hid_t loc, const char *name, char *value, size_t size)
{
    hid_t type;
    hid_t a = attr_open(loc, name, H5T_STRING, &type);
    if (a < 0) return EV_EFORMAT;
    int st = EV_OK;
    value[0] = '\0';
    if (H5Tis_variable_str(type) > 0) {
        hid_t mem = H5Tcopy(H5T_C_S1);
        H5Tset_size(mem, H5T_VARIABLE);
        H5Tset_cset(mem, H5Tget_cset(type));
        char *s = NULL;
        if (H5Aread(a, mem, &s) < 0 || !s) {
            st = ev_error_set(EV_EFORMAT, "cannot read attribute %s", name);
        } else {
            snprintf(value, size, "%s", s);
            H5free_memory(s);
        }
        H5Tclose(mem);
    } else {
        size_t n = H5Tget_size(type);
        char *buf = (n > 0 && n < (1u << 24)) ? calloc(n + 1, 1) : NULL;
        hid_t mem = H5Tcopy(H5T_C_S1);
        H5Tset_size(mem, n ? n : 1);
        H5Tset_strpad(mem, H5T_STR_NULLTERM);
        H5Tset_cset(mem, H5Tget_cset(type));
        if (!buf || H5Aread(a, mem, buf) < 0) st = ev_error_set(EV_EFORMAT, "cannot read attribute %s", name);
        else snprintf(value, size, "%s", buf);
        free(buf);
        H5Tclose(mem);
    }
    H5Tclose(type);
    H5Aclose(a);
    return st;
}

/* Read a scalar numeric attribute converted to mem_type. */
static int attr_read_number(hid_t loc, const char *name, H5T_class_t cls, hid_t mem_type, void *value)
{
    hid_t type;
    hid_t a = attr_open(loc, name, cls, &type);
    if (a < 0) return EV_EFORMAT;
    int st = H5Aread(a, mem_type, value) < 0 ? ev_error_set(EV_EFORMAT, "cannot read attribute %s", name) : EV_OK;
    H5Tclose(type);
    H5Aclose(a);
    return st;
}

int ev_h5_attr_read_double(hid_t loc, const char *name, double *value)
{
    return attr_read_number(loc, name, H5T_FLOAT, H5T_NATIVE_DOUBLE, value);
}

int ev_h5_attr_read_int(hid_t loc, const char *name, int64_t *value)
{
    return attr_read_number(loc, name, H5T_INTEGER, H5T_NATIVE_INT64, value);
}

int ev_h5_write_command(hid_t file, const char *name, int argc, char **argv)
{
    size_t len = 1;
    for (int i = 0; i < argc; i++) len += strlen(argv[i]) * 4 + 3;
    char *cmd = malloc(len);
    if (!cmd) return ev_error_set(EV_ENOMEM, "out of memory");
    char *p = cmd;
    for (int i = 0; i < argc; i++) {
        const char *a = argv[i];
        int plain = a[0] != '\0' && strpbrk(a, " \t\n'\"\\$`*?;&|<>()") == NULL;
        if (i) *p++ = ' ';
        if (plain) {
            p += sprintf(p, "%s", a);
        } else {
            *p++ = '\'';
            for (; *a; a++) {
                if (*a == '\'') p += sprintf(p, "'\\''");
                else *p++ = *a;
            }
            *p++ = '\'';
        }
    }
    *p = '\0';
    int st = ev_h5_attr_write_string(file, name, cmd);
    free(cmd);
    return st;
}

int ev_h5_write_provenance(hid_t file, const char *schema, int version, const char *producer, int argc, char **argv)
{
    int st = ev_h5_attr_write_string(file, "schema", schema);
    if (!st) st = ev_h5_attr_write_int(file, "schema_version", version);
    if (!st) st = ev_h5_attr_write_string(file, "producer", producer);
    if (!st) st = ev_h5_write_command(file, "command", argc, argv);
    return st;
}

int ev_h5_check_schema(hid_t file, const char *expected, int *version)
{
    char s[256];
    if (H5Aexists(file, "schema") <= 0)
        return ev_error_set(EV_ESCHEMA, "no 'schema' attribute: not an epivae file (expected schema %s)", expected);
    if (ev_h5_attr_read_string(file, "schema", s, sizeof s))
        return ev_error_set(EV_ESCHEMA, "unreadable 'schema' attribute (expected %s)", expected);
    if (strcmp(s, expected) != 0)
        return ev_error_set(EV_ESCHEMA, "schema is '%s', expected '%s'", s, expected);
    int64_t v = 0;
    if (ev_h5_attr_read_int(file, "schema_version", &v))
        return ev_error_set(EV_ESCHEMA, "missing or unreadable 'schema_version' attribute");
    if (v < 1 || v > 1000) return ev_error_set(EV_ESCHEMA, "schema_version %lld is not supported", (long long)v);
    if (version) *version = (int)v;
    return EV_OK;
}
