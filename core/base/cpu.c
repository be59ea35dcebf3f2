/* ev_cpu — see ev_cpu.h. */
#include "ev_cpu.h"

#include <stdlib.h>
#include <string.h>

#if (defined(__GNUC__) || defined(__clang__)) && (defined(__x86_64__) || defined(__i386__))
/* 1 when the environment variable name is set, non-empty and not "0". */
static int env_disabled(const char *name)
{
    const char *e = getenv(name);
    return e && *e && strcmp(e, "0") != 0;
}
#endif

int ev_cpu_avx2(void)
{
#if (defined(__GNUC__) || defined(__clang__)) && (defined(__x86_64__) || defined(__i386__))
    static int flag = -1;
    if (flag < 0) {
        __builtin_cpu_init();
        flag = __builtin_cpu_supports("avx2") && !env_disabled("EPIVAE_NO_AVX2");
    }
    return flag;
#else
    return 0;
#endif
}

int ev_cpu_avx512(void)
{
#if (defined(__GNUC__) || defined(__clang__)) && defined(__x86_64__)
    static int flag = -1;
    if (flag < 0) {
        __builtin_cpu_init();
        flag = ev_cpu_avx2() && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
               !env_disabled("EPIVAE_NO_AVX512");
    }
    return flag;
#else
    return 0;
#endif
}
