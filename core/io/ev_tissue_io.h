/* ev_tissue_io — the tissue part of the file contract (docs/FORMAT.md).
 *
 * Layout under a location loc (the file root, or a group such as /input):
 *   box                 float64[2]        Lx, Ly
 *   vertices/position   float64[nv,2]     in-plane (apical) positions
 *   vertices/position_basal float64[nv,2] only for an asymmetric state
 *   cells/offset        int64[nc+1]       cell c's vertices are vertex[offset[c]..offset[c+1])
 *   cells/vertex        int32[offset[nc]] counter-clockwise vertex indices
 *   state (group)       attribute height  only for a 3D state
 * Readers accept any integer width and fixed/variable strings. */
#ifndef EV_TISSUE_IO_H
#define EV_TISSUE_IO_H

#include "ev_tissue.h"

#include <hdf5.h>

#define EV_TISSUE_SCHEMA "epivae-tissue"
#define EV_TISSUE_SCHEMA_VERSION 1

/* Write t's datasets under loc. */
int ev_tissue_write(hid_t loc, const ev_tissue *t);

/* Read a tissue from loc, build its edges and validate it (ev_tissue_validate).
 * *t is NULL on failure. */
int ev_tissue_read(hid_t loc, ev_tissue **t);

/* Open path ("-" = stdin), check schema epivae-tissue, read the tissue. On
 * failure the message is prefixed with the path ("<stdin>" for "-"). If file
 * is not NULL the open file id is returned in it (caller closes), else closed. */
int ev_tissue_load(const char *path, ev_tissue **t, hid_t *file);

/* Write a whole tissue file: provenance attributes (schema epivae-tissue),
 * then the tissue; the caller adds parameters and /history before commit. */
int ev_tissue_write_file(hid_t file, const ev_tissue *t, const char *producer, int argc, char **argv);

#endif
