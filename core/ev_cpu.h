/* ev_cpu — what the processor can do, for kernels chosen at run time. */
#ifndef EV_CPU_H
#define EV_CPU_H

/* 1 when the processor executes AVX2 (checked once, then cached), else 0;
 * always 0 where the compiler cannot build or detect it (non-x86). */
int ev_cpu_avx2(void);
/* 1 when the processor executes AVX-512 F and DQ and the environment
 * variable EPIVAE_NO_AVX512 is unset, empty or "0" (checked once). */
int ev_cpu_avx512(void);

#endif
