/* block_alloc.c -- the memory a scene block lives in.  A large block is
 * aligned to 2 MiB and, where the system has them (Linux transparent huge
 * pages, MADV_HUGEPAGE), asks for 2 MiB pages: the commit writes its tree
 * into pages never touched before, so with 4 KiB pages a 1e6-triangle
 * build takes about 23000 page faults (each a zeroed page) and the walks
 * later miss the TLB over 75 MB.  Embree's allocator asks the same for its
 * own build memory (madvise(MADV_HUGEPAGE) on its 2 MiB blocks; seen with
 * strace), so this is what makes the side-by-side benchmarks fair.  Small
 * blocks are plain malloc.  Either way the block is freed with free() and
 * may be realloc'd. */
#define _DEFAULT_SOURCE 1   /* madvise, MADV_HUGEPAGE */
#include <stdlib.h>
#include <sys/mman.h>
#include "whitted_tools.h"

#define HUGE_PAGE ((size_t)2 << 20)

void *wt_block_alloc(size_t bytes)
{
    void *p = NULL;
    if (bytes < 2 * HUGE_PAGE) return malloc(bytes);
    if (posix_memalign(&p, HUGE_PAGE, bytes)) return NULL;
#ifdef MADV_HUGEPAGE
    /* Advice only: where it is refused the block has 4 KiB pages. */
    (void)madvise(p, bytes & ~(HUGE_PAGE - 1), MADV_HUGEPAGE);
#endif
    return p;
}
