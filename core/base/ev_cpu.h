/* ev_cpu — what the processor can do, for kernels chosen at run time. */
#ifndef EV_CPU_H
#define EV_CPU_H

/* 1 when the processor executes AVX2 (checked once, then cached) and the
 * environment variable EPIVAE_NO_AVX2 is unset, empty or "0", else 0;
 * always 0 where the compiler cannot build or detect it (non-x86). The
 * variables exist to test that every kernel path gives the same bits. */
int ev_cpu_avx2(void);
/* 1 when ev_cpu_avx2() is, the processor executes AVX-512 F and DQ (the
 * generator's tension update uses it) and
 * EPIVAE_NO_AVX512 is unset, empty or "0" (checked once). */
int ev_cpu_avx512(void);

#endif
