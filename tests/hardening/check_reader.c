/* Run the core tissue reader on every file named in a manifest and check the
 * contract: each damaged file is refused with a message that names the file;
 * "benign" entries (bit flips that leave the content as HDF5 sees it
 * unchanged, see make_corpus.py) may be accepted but must then validate.
 * usage: check_reader MANIFEST.tsv   (lines: path<TAB>category<TAB>expect) */
#include "epivae.h"

#include <stdio.h>
#include <string.h>

int main(int argc, char **argv)
{
    if (argc != 2) return 2;
    FILE *m = fopen(argv[1], "r");
    if (!m) return 2;
    char line[4096];
    int refused = 0, benign_ok = 0, bad = 0, total = 0;
    while (fgets(line, sizeof line, m)) {
        char path[2048], cat[128], expect[64];
        if (sscanf(line, "%2047[^\t]\t%127[^\t]\t%63s", path, cat, expect) != 3) continue;
        total++;
        ev_tissue *t = NULL;
        ev_error_clear();
        int st = ev_tissue_load(path, &t, NULL);
        if (st == EV_OK) {
            if (strcmp(expect, "benign") == 0 && ev_tissue_validate(t) == EV_OK) benign_ok++;
            else {
                bad++;
                fprintf(stderr, "ACCEPTED damaged input %s (%s)\n", path, cat);
            }
            ev_tissue_free(t);
            continue;
        }
        const char *msg = ev_error_message();
        if (!strstr(msg, path) || strchr(msg, '\n')) {
            bad++;
            fprintf(stderr, "message does not name the file or is not one line: %s: '%s'\n", path, msg);
            continue;
        }
        refused++;
    }
    fclose(m);
    fprintf(stderr, "reader corpus: %d inputs, %d refused, %d benign accepted, %d wrong\n", total, refused, benign_ok, bad);
    return (bad == 0 && total >= 1000) ? 0 : 1;
}
