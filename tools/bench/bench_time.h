/* bench_time.h -- what the benchmark tools share: this thread's CPU time
 * (not wall time: on a shared machine a pass that loses the core would
 * otherwise count the other job's time) and the median of the passes.
 * Header-only (static). */
#ifndef WHITTED_BENCH_TIME_H
#define WHITTED_BENCH_TIME_H

#include <stdlib.h>
#include <time.h>
#include <sys/mman.h>   /* bench_huge_pages (Linux: compile with _DEFAULT_SOURCE) */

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

/* Asks the kernel to back [p, p + n) with 2 MB pages where it can
 * (transparent huge pages in "madvise" mode), as Embree 3 does for its
 * own memory (os_malloc: madvise MADV_HUGEPAGE): a million-primitive
 * scene spans 80 MB, which 4 KB pages cover with 20000 TLB entries.
 * Only a hint: no effect on any result. */
static inline void bench_huge_pages(void *p, size_t n)
{
#ifdef MADV_HUGEPAGE
    size_t page = 4096, a = ((size_t)p + page - 1) / page * page;
    if (n > 2u * page && (size_t)p + n > a) (void)madvise((void *)a, (size_t)p + n - a, MADV_HUGEPAGE);
#else
    (void)p; (void)n;
#endif
}

#endif
