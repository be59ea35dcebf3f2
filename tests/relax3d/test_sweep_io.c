/* The sweep writer and reader agree (every dataset round-trips exactly, the
 * asymmetric extras included), and the reader refuses a non-sweep file. */
#include "rx_common.h"
#include "../ev_test.h"

#include <string.h>
#include <unistd.h>

int main(void)
{
    ev_h5_init();
    ev_tissue *t = rx_disordered(4, 4, 0.05, 0.03, 0.2, 0.4, 8);
    ev_relax_params p = rx_params(EV_MODEL_VAE, 5.8, 0.1);
    p.vae.asymmetric = 1;
    p.ftol = 1e-8;
    ev_relax *r = ev_relax_alloc(t, &p);
    ev_sweep *s = ev_sweep_alloc(t->nc, t->nv, 1);
    snprintf(s->model, sizeof s->model, "vae");
    snprintf(s->control, sizeof s->control, "xi");
    double v[3] = {0.9, 1.0, 1.1};
    CHECK(ev_relax_sweep(r, EV_CONTROL_XI, v, 3, 0, s, NULL, NULL) == EV_OK, "sweep: %s", ev_error_message());
    char path[] = "/tmp/rx_sweep_io_XXXXXX";
    int fd = mkstemp(path);
    close(fd);
    ev_h5out *out;
    int st = ev_h5out_open(path, &out);
    char *argv[] = {"test_sweep_io", NULL};
    if (!st) st = ev_h5_write_provenance(out->file, EV_SWEEP_SCHEMA, EV_SWEEP_SCHEMA_VERSION, "test", 1, argv);
    if (!st) st = ev_h5_attr_write_string(out->file, "model", "vae");
    if (!st) st = ev_h5_attr_write_string(out->file, "control", "xi");
    if (!st) st = ev_sweep_write(out->file, s);
    if (!st) {
        hid_t g = H5Gcreate2(out->file, "input", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        st = ev_tissue_write(g, t);
        H5Gclose(g);
    }
    if (!st) st = ev_h5out_commit(out);
    CHECK(st == EV_OK, "write: %s", ev_error_message());
    ev_sweep *b = NULL;
    ev_tissue *in = NULL;
    st = ev_sweep_load(path, &b, &in, NULL);
    CHECK(st == EV_OK && b && in, "read: %s", ev_error_message());
    if (b) {
        CHECK(b->n == 3 && b->nc == t->nc && b->nv == t->nv && b->asymmetric, "shape");
        CHECK(strcmp(b->model, "vae") == 0 && strcmp(b->control, "xi") == 0, "model/control attributes");
        int same = 1;
        for (int i = 0; i < 3; i++) {
            const ev_sweep_row *x = &s->rows[i], *y = &b->rows[i];
            same &= x->control == y->control && x->xi == y->xi && x->p0 == y->p0 && x->energy == y->energy &&
                    x->w == y->w && x->mean_p == y->mean_p && x->box[0] == y->box[0] && x->box[1] == y->box[1] &&
                    x->height == y->height && x->max_force == y->max_force && x->xi_measured == y->xi_measured &&
                    x->converged == y->converged && x->refined == y->refined && x->iterations == y->iterations;
            size_t nc = (size_t)t->nc * sizeof(double), nv = (size_t)t->nv * 2 * sizeof(double);
            same &= !memcmp(x->cell_p, y->cell_p, nc) && !memcmp(x->cell_area, y->cell_area, nc) &&
                    !memcmp(x->cell_volume, y->cell_volume, nc) && !memcmp(x->position, y->position, nv) &&
                    !memcmp(x->position_basal, y->position_basal, nv) && !memcmp(x->cell_p_basal, y->cell_p_basal, nc) &&
                    !memcmp(x->cell_q_apical, y->cell_q_apical, nc) && !memcmp(x->cell_q_basal, y->cell_q_basal, nc);
        }
        CHECK(same, "sweep rows differ after a round trip");
        CHECK(in->nc == t->nc && in->nv == t->nv && !memcmp(in->pos, t->pos, (size_t)t->nv * 2 * sizeof(double)),
              "input tissue differs after a round trip");
    }
    ev_sweep_free(b);
    ev_tissue_free(in);
    /* a tissue file is not a sweep */
    st = ev_h5out_open(path, &out);
    if (!st) st = ev_tissue_write_file(out->file, t, "test", 1, argv);
    if (!st) st = ev_h5out_commit(out);
    st = ev_sweep_load(path, &b, NULL, NULL);
    CHECK(st != EV_OK && b == NULL && strstr(ev_error_message(), path), "tissue accepted as sweep (%s)",
          ev_error_message());
    unlink(path);
    ev_sweep_free(s);
    ev_relax_free(r);
    ev_tissue_free(t);
    return ev_test_finish("test_sweep_io");
}
