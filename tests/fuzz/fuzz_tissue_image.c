/* libFuzzer harness: arbitrary bytes as an HDF5 file image, through the same
 * path a tool takes for "-" (schema check, tissue read, validation). */
#include "epivae.h"

#include <hdf5_hl.h>
#include <stdint.h>
#include <stdlib.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    ev_h5_init();
    if (size == 0) return 0;
    hid_t f = H5LTopen_file_image((void *)data, size, 0);
    if (f < 0) return 0;
    ev_tissue *t = NULL;
    if (ev_h5_check_schema(f, EV_TISSUE_SCHEMA, NULL) == EV_OK && ev_tissue_read(f, &t) == EV_OK) {
        /* An accepted tissue must satisfy its own invariants. */
        if (ev_tissue_validate(t) != EV_OK) abort();
        ev_tissue_free(t);
    }
    H5Fclose(f);
    return 0;
}
