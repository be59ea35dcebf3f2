/* libFuzzer harness for the topology layer: bytes decoded as a small tissue
 * (box, positions, cell vertex lists) and fed to the validator and the edge
 * builder; whatever is accepted must be consistent. */
#include "epivae.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 4) return 0;
    int nv = 3 + data[0] % 61, nc = 1 + data[1] % 31;
    size_t p = 2;
    ev_tissue *t = ev_tissue_alloc(nv, nc);
    if (!t) return 0;
    t->box[0] = 1.0 + data[2] % 16;
    t->box[1] = 1.0 + data[3] % 16;
    p = 4;
    for (int v = 0; v < nv; v++)
        for (int k = 0; k < 2; k++) {
            uint16_t raw = 0;
            if (p + 2 <= size) {
                memcpy(&raw, data + p, 2);
                p += 2;
            }
            t->pos[2 * v + k] = t->box[k] * raw / 65536.0;
        }
    for (int c = 0; c < nc; c++) {
        int n = p < size ? data[p++] % (EV_MAX_SIDES + 3) : 3;
        t->cell_n[c] = n;
        for (int j = 0; j < n && j < EV_MAX_SIDES; j++)
            t->cell_v[c * EV_MAX_SIDES + j] = p < size ? (int)(data[p++]) - 2 : j;
    }
    if (ev_tissue_validate(t) == EV_OK) {
        if (ev_tissue_build_edges(t) != EV_OK) abort();
        if (t->nv - t->ne + t->nc != 0) abort();
        if (ev_tissue_validate(t) != EV_OK) abort();
    } else {
        (void)ev_tissue_build_edges(t);
    }
    ev_tissue_free(t);
    return 0;
}
