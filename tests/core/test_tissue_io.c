/* Tissue file contract: round trip, byte determinism, schema refusal,
 * foreign integer widths, atomic output. */
#include "epivae.h"
#include "../ev_test.h"

#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static unsigned char *read_all(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    long sz = ftell(f);
    fseek(f, 0, SEEK_SET);
    unsigned char *b = malloc((size_t)sz + 1);
    *n = fread(b, 1, (size_t)sz, f);
    fclose(f);
    return b;
}

static int write_tissue(const char *path, const ev_tissue *t, const char *schema)
{
    ev_h5out *o;
    char *argv[] = {"test", "x y"};
    int st = ev_h5out_open(path, &o);
    if (st) return st;
    if (schema) st = ev_h5_write_provenance(o->file, schema, 1, "test", 2, argv);
    if (!st) st = ev_tissue_write(o->file, t);
    if (st) {
        ev_h5out_abort(o);
        return st;
    }
    return ev_h5out_commit(o);
}

int main(void)
{
    char dir[] = "/tmp/ev_test_io_XXXXXX";
    CHECK(mkdtemp(dir) != NULL, "mkdtemp");
    char a[256], b[256], c[256];
    snprintf(a, sizeof a, "%s/a.h5", dir);
    snprintf(b, sizeof b, "%s/b.h5", dir);
    snprintf(c, sizeof c, "%s/c.h5", dir);

    ev_tissue *t = ev_tissue_hex_lattice(6, 4);
    t->height = 1.25;
    CHECK(write_tissue(a, t, EV_TISSUE_SCHEMA) == EV_OK, "write: %s", ev_error_message());
    CHECK(write_tissue(b, t, EV_TISSUE_SCHEMA) == EV_OK, "write: %s", ev_error_message());
    size_t na, nb;
    unsigned char *ba = read_all(a, &na), *bb = read_all(b, &nb);
    CHECK(ba && bb && na == nb && memcmp(ba, bb, na) == 0, "two writes differ in bytes (%zu vs %zu)", na, nb);
    free(ba);
    free(bb);

    ev_tissue *r = NULL;
    CHECK(ev_tissue_load(a, &r, NULL) == EV_OK, "load: %s", ev_error_message());
    if (r) {
        CHECK(r->nc == t->nc && r->nv == t->nv && r->ne == t->ne, "counts differ");
        CHECK(memcmp(r->pos, t->pos, sizeof(double) * 2 * t->nv) == 0, "positions differ");
        CHECK(r->height == 1.25, "height %g", r->height);
        for (int k = 0; k < t->nc; k++) CHECK(r->cell_n[k] == t->cell_n[k], "cell %d", k);
    }
    ev_tissue_free(r);

    /* Wrong and missing schema. */
    CHECK(write_tissue(c, t, "epivae-sweep") == EV_OK, "write c");
    CHECK(ev_tissue_load(c, &r, NULL) == EV_ESCHEMA, "wrong schema accepted");
    CHECK(strstr(ev_error_message(), c) != NULL && strstr(ev_error_message(), "epivae-sweep"), "message: %s", ev_error_message());
    CHECK(write_tissue(c, t, NULL) == EV_OK, "write c");
    CHECK(ev_tissue_load(c, &r, NULL) == EV_ESCHEMA, "missing schema accepted");
    CHECK(ev_tissue_load("/nonexistent/x.h5", &r, NULL) == EV_EIO, "missing file");
    CHECK(ev_tissue_load("/etc/passwd", &r, NULL) == EV_EFORMAT, "text file accepted");

    /* Foreign widths: offsets as int32, vertices as int64, minimal file. */
    {
        ev_h5out *o;
        char *argv[] = {"test"};
        CHECK(ev_h5out_open(c, &o) == EV_OK, "open");
        ev_h5_write_provenance(o->file, EV_TISSUE_SCHEMA, 1, "other", 1, argv);
        hsize_t d2[1] = {2}, dp[2] = {(hsize_t)t->nv, 2}, doff[1] = {(hsize_t)t->nc + 1}, dv[1] = {(hsize_t)t->nc * 6};
        int32_t *off = malloc(sizeof(int32_t) * (t->nc + 1));
        int64_t *vx = malloc(sizeof(int64_t) * t->nc * 6);
        off[0] = 0;
        for (int k = 0; k < t->nc; k++) {
            off[k + 1] = off[k] + 6;
            for (int j = 0; j < 6; j++) vx[6 * k + j] = t->cell_v[k * EV_MAX_SIDES + j];
        }
        ev_h5_write_double(o->file, "box", 1, d2, t->box);
        ev_h5_write_double(o->file, "vertices/position", 2, dp, t->pos);
        ev_h5_write_int32(o->file, "cells/offset", 1, doff, off);
        ev_h5_write_int64(o->file, "cells/vertex", 1, dv, vx);
        CHECK(ev_h5out_commit(o) == EV_OK, "commit");
        free(off);
        free(vx);
        CHECK(ev_tissue_load(c, &r, NULL) == EV_OK, "foreign widths refused: %s", ev_error_message());
        CHECK(r && isnan(r->height), "2D state expected");
        ev_tissue_free(r);
    }

    /* Abort leaves nothing behind, commit leaves no temp file. */
    {
        char d[256];
        snprintf(d, sizeof d, "%s/d.h5", dir);
        ev_h5out *o;
        CHECK(ev_h5out_open(d, &o) == EV_OK, "open");
        ev_tissue_write(o->file, t);
        ev_h5out_abort(o);
        CHECK(access(d, F_OK) != 0, "aborted output exists");
        char cmd[512];
        snprintf(cmd, sizeof cmd, "test $(ls -A %s | wc -l) -eq 3", dir);
        CHECK(system(cmd) == 0, "temporary files left in %s", dir);
    }
    ev_h5out *o;
    CHECK(ev_h5out_open("/nonexistent-dir/x.h5", &o) == EV_EIO, "output into a missing folder");

    ev_tissue_free(t);
    char cmd[512];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    if (system(cmd) != 0) return 1;
    return ev_test_finish("test_tissue_io");
}
