/* ev_sparse symbolic analysis: elimination tree, column counts, relaxed
 * supernodes, their row lists and the assembly map (see sparse_impl.h). */
#include "sparse_impl.h"

#include "ev_cpu.h"
#include "ev_error.h"

#include <stdlib.h>
#include <string.h>

/* Relaxed amalgamation: a supernode is merged with its parent when the merged
 * width is at most RELAX_W0, or the merged block's fraction of explicit zeros
 * is below RELAX_Z1 with width <= RELAX_W1, or below RELAX_Z2 with width <=
 * RELAX_W2, or below RELAX_Z3. Supernodes wider than SUPER_WMAX are then cut
 * into pieces of at most that width (bounds the dense diagonal work and the
 * update buffer). */
#define RELAX_W0 8
#define RELAX_W1 16
#define RELAX_Z1 0.5
#define RELAX_W2 48
#define RELAX_Z2 0.1
#define RELAX_Z3 0.03
#define SUPER_WMAX 64

int ev_sparse_cmp_int(const void *a, const void *b)
{
    int x = *(const int *)a, y = *(const int *)b;
    return (x > y) - (x < y);
}

/* entries of a dense lower trapezoid of width w and nr rows */
static double trap(double w, double nr) { return w * nr - 0.5 * w * (w - 1.0); }

int ev_sparse_analyse(ev_sparse *s)
{
    const int m = s->m;
    const int nnz = s->Ap[m];
    int st = EV_ENOMEM;
    int *parent = malloc((size_t)m * sizeof(int)), *cnt = malloc((size_t)m * sizeof(int));
    int *flag = malloc((size_t)m * sizeof(int)), *nchild = calloc((size_t)m, sizeof(int));
    int *fs = malloc(((size_t)m + 1) * sizeof(int)), *cut = calloc((size_t)m + 1, sizeof(int));
    int *Tp = calloc((size_t)m + 1, sizeof(int)), *Tk = malloc(((size_t)nnz + 1) * sizeof(int));
    int *Tq = malloc(((size_t)nnz + 1) * sizeof(int)), *sparent = NULL, *chead = NULL, *cnext = NULL;
    if (!parent || !cnt || !flag || !nchild || !fs || !cut || !Tp || !Tk || !Tq) goto done;

    /* elimination tree and strictly lower column counts (walk up the tree from
     * every off-diagonal row of column k until a node already seen for k) */
    for (int k = 0; k < m; k++) {
        parent[k] = -1;
        flag[k] = k;
        cnt[k] = 0;
        for (int p = s->Ap[k]; p < s->Ap[k + 1]; p++) {
            int i = s->Ai[p];
            while (i < k && flag[i] != k) {
                if (parent[i] == -1) parent[i] = k;
                cnt[i]++;
                flag[i] = k;
                i = parent[i];
            }
        }
    }
    s->nnz_L = 0;
    s->flops = 0.0;
    for (int j = 0; j < m; j++) {
        double c = cnt[j];
        s->nnz_L += (size_t)cnt[j];
        s->flops += c * (c + 3.0); /* c divisions-ish + c(c+1)/2 multiply-adds, 2 flops each */
        if (parent[j] >= 0) nchild[parent[j]]++;
    }

    /* fundamental supernodes: j+1 continues j's when it is j's parent, has no
     * other child and the structure of j minus j */
    int nf = 0;
    for (int j = 0; j < m; j++)
        if (j == 0 || !(parent[j - 1] == j && nchild[j] == 1 && cnt[j - 1] == cnt[j] + 1)) fs[nf++] = j;
    fs[nf] = m;
    /* relaxed amalgamation, from the root end down: fundamental j joins the
     * group that starts at j+1 when its parent column lies in j+1 (the
     * postorder makes them contiguous). cut[f] = 1 marks a group start. */
    {
        double gw = 0, gnr = 0, gz = 0; /* group starting at fundamental j+1 */
        for (int j = nf - 1; j >= 0; j--) {
            int f = fs[j], l = fs[j + 1];
            double w = l - f, nr = cnt[f] + 1.0;
            int pj = parent[l - 1];
            int merge = 0;
            double mw = 0, mnr = 0, mz = 0;
            if (j + 1 < nf && pj >= fs[j + 1] && pj < fs[j + 2]) {
                mw = w + gw;
                mnr = w + gnr;
                mz = gz + trap(mw, mnr) - trap(w, nr) - trap(gw, gnr);
                double zf = mz / trap(mw, mnr);
                merge = mw <= RELAX_W0 || (mw <= RELAX_W1 && zf < RELAX_Z1) || (mw <= RELAX_W2 && zf < RELAX_Z2) ||
                        zf < RELAX_Z3;
            }
            if (merge) {
                gw = mw;
                gnr = mnr;
                gz = mz;
            } else {
                cut[l] = 1; /* the group above starts at l */
                gw = w;
                gnr = nr;
                gz = 0;
            }
        }
        cut[0] = 1;
        cut[m] = 1;
    }
    /* final supernodes: the groups, cut into pieces of at most SUPER_WMAX */
    int ns = 0;
    for (int j = 0, start = 0; j < m; j++) {
        if (cut[j]) start = j;
        if ((j - start) % SUPER_WMAX == 0) fs[ns++] = j;
    }
    fs[ns] = m;
    s->ns = ns;
    s->sfirst = malloc(((size_t)ns + 1) * sizeof(int));
    s->colsup = malloc((size_t)m * sizeof(int));
    s->rowp = malloc(((size_t)ns + 1) * sizeof(int));
    s->lxp = malloc(((size_t)ns + 1) * sizeof(size_t));
    s->ap = malloc(((size_t)ns + 1) * sizeof(int));
    sparent = malloc((size_t)ns * sizeof(int));
    chead = malloc((size_t)ns * sizeof(int));
    cnext = malloc((size_t)ns * sizeof(int));
    if (!s->sfirst || !s->colsup || !s->rowp || !s->lxp || !s->ap || !sparent || !chead || !cnext) goto done;
    memcpy(s->sfirst, fs, ((size_t)ns + 1) * sizeof(int));
    for (int S = 0; S < ns; S++)
        for (int j = fs[S]; j < fs[S + 1]; j++) s->colsup[j] = S;
    for (int S = 0; S < ns; S++) chead[S] = -1;
    for (int S = ns - 1; S >= 0; S--) {
        int p = parent[fs[S + 1] - 1];
        sparent[S] = p < 0 ? -1 : s->colsup[p];
        if (p >= 0) {
            cnext[S] = chead[sparent[S]];
            chead[sparent[S]] = S;
        }
    }

    /* lower pattern of A by columns: column i holds rows k >= i (entry Tq in Ax) */
    for (int k = 0; k < m; k++)
        for (int p = s->Ap[k]; p < s->Ap[k + 1]; p++) Tp[s->Ai[p] + 1]++;
    for (int i = 0; i < m; i++) Tp[i + 1] += Tp[i];
    memcpy(flag, Tp, (size_t)m * sizeof(int));
    for (int k = 0; k < m; k++)
        for (int p = s->Ap[k]; p < s->Ap[k + 1]; p++) {
            int q = flag[s->Ai[p]]++;
            Tk[q] = k;
            Tq[q] = p;
        }

    /* row lists: own columns, then the sorted union of A's lower rows and the
     * children's rows below the supernode */
    size_t cap = (size_t)s->nnz_L + (size_t)m + 16, nrows = 0;
    s->rows = malloc(cap * sizeof(int));
    if (!s->rows) goto done;
    for (int j = 0; j < m; j++) flag[j] = -1;
    s->maxnr = 0;
    for (int S = 0; S < ns; S++) {
        int f = fs[S], l = fs[S + 1];
        size_t need = nrows + (size_t)(l - f);
        for (int j = f; j < l; j++) need += (size_t)(Tp[j + 1] - Tp[j]);
        for (int C = chead[S]; C >= 0; C = cnext[C]) need += (size_t)(s->rowp[C + 1] - s->rowp[C]);
        if (need > cap) {
            cap = 2 * need;
            int *r = realloc(s->rows, cap * sizeof(int));
            if (!r) goto done;
            s->rows = r;
        }
        s->rowp[S] = (int)nrows;
        for (int j = f; j < l; j++) s->rows[nrows++] = j;
        size_t below = nrows;
        for (int j = f; j < l; j++)
            for (int q = Tp[j]; q < Tp[j + 1]; q++) {
                int k = Tk[q];
                if (k >= l && flag[k] != S) {
                    flag[k] = S;
                    s->rows[nrows++] = k;
                }
            }
        for (int C = chead[S]; C >= 0; C = cnext[C])
            for (int q = s->rowp[C]; q < s->rowp[C + 1]; q++) {
                int k = s->rows[q];
                if (k >= l && flag[k] != S) {
                    flag[k] = S;
                    s->rows[nrows++] = k;
                }
            }
        qsort(s->rows + below, nrows - below, sizeof(int), ev_sparse_cmp_int);
        s->rowp[S + 1] = (int)nrows;
        if ((int)(nrows - (size_t)s->rowp[S]) > s->maxnr) s->maxnr = (int)(nrows - (size_t)s->rowp[S]);
    }
    s->rowp[ns] = (int)nrows;

    /* block offsets and the assembly map (A entry -> offset in its block) */
    s->lxp[0] = 0;
    for (int S = 0; S < ns; S++)
        s->lxp[S + 1] = s->lxp[S] + (size_t)(s->rowp[S + 1] - s->rowp[S]) * (size_t)(fs[S + 1] - fs[S]);
    s->asrc = malloc(((size_t)nnz + 1) * sizeof(int));
    s->adst = malloc(((size_t)nnz + 1) * sizeof(int));
    s->map = malloc((size_t)m * sizeof(int));
    if (!s->asrc || !s->adst || !s->map) goto done;
    int na = 0;
    for (int S = 0; S < ns; S++) {
        int f = fs[S], l = fs[S + 1], nr = s->rowp[S + 1] - s->rowp[S];
        for (int q = 0; q < nr; q++) s->map[s->rows[s->rowp[S] + q]] = q;
        s->ap[S] = na;
        for (int j = f; j < l; j++)
            for (int q = Tp[j]; q < Tp[j + 1]; q++) {
                s->asrc[na] = Tq[q];
                s->adst[na] = (j - f) * nr + s->map[Tk[q]];
                na++;
            }
    }
    s->ap[ns] = na;

    /* numeric storage and workspace */
    s->Lx = calloc(s->lxp[ns] + EV_SPARSE_LX_PAD, sizeof(double));
    s->head = malloc((size_t)ns * sizeof(int));
    s->next = malloc((size_t)ns * sizeof(int));
    s->pos = malloc((size_t)ns * sizeof(int));
    s->C = malloc(((size_t)s->maxnr + 8) * ((size_t)s->maxnr + 4) * sizeof(double));
    s->w = malloc((size_t)m * sizeof(double));
    s->rel = malloc(((size_t)s->maxnr + 1) * sizeof(int));
    if (!s->rel || !s->Lx || !s->head || !s->next || !s->pos || !s->C || !s->w) goto done;
    s->avx2 = ev_cpu_avx2();
    st = EV_OK;
done:
    if (st) ev_error_set(st, "out of memory analysing a sparse matrix of order %d", m);
    free(parent);
    free(cnt);
    free(flag);
    free(nchild);
    free(fs);
    free(cut);
    free(Tp);
    free(Tk);
    free(Tq);
    free(sparent);
    free(chead);
    free(cnext);
    return st;
}
