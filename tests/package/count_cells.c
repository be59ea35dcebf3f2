/* count_cells FILE: the cell count of an epivae tissue file, read through the installed libepivae
 * (built by test_install.sh with `pkg-config --cflags --libs epivae` against a --destdir copy). */
#include <epivae.h>

#include <stdio.h>

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: count_cells FILE\n");
        return 2;
    }
    ev_tissue *t = NULL;
    if (ev_tissue_load(argv[1], &t, NULL) != EV_OK) {
        fprintf(stderr, "count_cells: %s\n", ev_error_message());
        return 1;
    }
    printf("%s %d\n", EV_VERSION, t->nc);
    ev_tissue_free(t);
    return 0;
}
