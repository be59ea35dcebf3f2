/* Minimal test harness: CHECK records a failure and goes on; a test program
 * returns ev_test_finish() (0 when everything held). */
#ifndef EV_TEST_H
#define EV_TEST_H

#include <math.h>
#include <stdio.h>

static int ev_test_failures, ev_test_checks;

#define CHECK(cond, ...)                                                          \
    do {                                                                          \
        ev_test_checks++;                                                         \
        if (!(cond)) {                                                            \
            ev_test_failures++;                                                   \
            fprintf(stderr, "%s:%d: CHECK(%s) failed: ", __FILE__, __LINE__, #cond); \
            fprintf(stderr, __VA_ARGS__);                                         \
            fputc('\n', stderr);                                                  \
        }                                                                         \
    } while (0)

#define CHECK_CLOSE(a, b, tol, what)                                              \
    CHECK(fabs((double)(a) - (double)(b)) <= (tol), "%s: %.15g vs %.15g (tol %g)", what, \
          (double)(a), (double)(b), (double)(tol))

static inline int ev_test_finish(const char *name)
{
    fprintf(stderr, "%s: %d checks, %d failed\n", name, ev_test_checks, ev_test_failures);
    return ev_test_failures ? 1 : 0;
}

#endif
