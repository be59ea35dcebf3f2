/* The ziggurat's layer tables (zig_impl.h), shared by the xoshiro256ss kind
 * (ou.c) and the xoshiro256ss-x8 kind (ou_x8.c). */
#include "zig_impl.h"

#include <math.h>

_Alignas(64) double ev_zig_x[ZIG_N + 1];
_Alignas(64) double ev_zig_x1[ZIG_N];
double ev_zig_f[ZIG_N + 1];
double ev_zig_t[ZIG_N + 1], ev_zig_s[ZIG_N];
static int zig_ready;

void ev_zig_init(void)
{
    if (zig_ready) return;
    ev_zig_x[0] = ZIG_V / exp(-0.5 * ZIG_R * ZIG_R);
    ev_zig_x[1] = ZIG_R;
    for (int i = 1; i < ZIG_N - 1; i++) {
        double y = exp(-0.5 * ev_zig_x[i] * ev_zig_x[i]) + ZIG_V / ev_zig_x[i];
        ev_zig_x[i + 1] = sqrt(-2.0 * log(y));
    }
    ev_zig_x[ZIG_N] = 0.0;
    for (int i = 0; i <= ZIG_N; i++) ev_zig_f[i] = exp(-0.5 * ev_zig_x[i] * ev_zig_x[i]);
    for (int i = 0; i < ZIG_N; i++) ev_zig_x1[i] = ev_zig_x[i + 1];
    for (int i = 0; i <= ZIG_N; i++) ev_zig_t[i] = 0.5 * ev_zig_x[i] * ev_zig_x[i];
    ev_zig_s[0] = 0.0; /* layer 0 has no wedge (tail) */
    for (int i = 1; i < ZIG_N; i++) ev_zig_s[i] = (ev_zig_f[i] - ev_zig_f[i + 1]) / (ev_zig_t[i] - ev_zig_t[i + 1]);
    zig_ready = 1;
}
