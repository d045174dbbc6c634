/* bench_time.h -- what the benchmark tools share: this thread's CPU time
 * (not wall time: on a shared machine a pass that loses the core would
 * otherwise count the other job's time) and the median of the passes.
 * Header-only (static). */
#ifndef WHITTED_BENCH_TIME_H
#define WHITTED_BENCH_TIME_H

#include <stdlib.h>
#include <time.h>

#define MAX_PASSES 31

static double cpu_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* Sorts v. */
static double median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

#endif
