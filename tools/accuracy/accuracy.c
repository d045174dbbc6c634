/* accuracy.c -- the accuracy study's measuring tool: renders scenes whose
 * right answer is known in closed form (or by a far finer method) through
 * the static library and prints one CSV table per experiment.
 *   accuracy [--reps N] soft|profile|precision|aa|fresnel|fresnel-cost|depth|cutoff|lens|glossy|texfilter
 * Times are the median of N renders (default 3) on one thread. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "experiments.h"
#include "measure.h"

typedef struct { const char *name; void (*run)(void); } experiment;

static const experiment experiments[] = {
    {"soft", exp_soft}, {"profile", exp_profile}, {"precision", exp_precision}, {"aa", exp_aa}, {"fresnel", exp_fresnel},
    {"fresnel-cost", exp_fresnel_cost}, {"depth", exp_depth}, {"cutoff", exp_cutoff},
    {"lens", exp_lens}, {"glossy", exp_glossy}, {"texfilter", exp_texfilter},
};

int main(int argc, char **argv)
{
    size_t i;
    int a = 1;
    if (a + 1 < argc && !strcmp(argv[a], "--reps")) { acc_reps = atoi(argv[a + 1]); a += 2; }
    if (a >= argc) {
        fprintf(stderr, "usage: accuracy [--reps N] EXPERIMENT\nexperiments:");
        for (i = 0; i < sizeof experiments / sizeof experiments[0]; i++) fprintf(stderr, " %s", experiments[i].name);
        fprintf(stderr, "\n");
        return 2;
    }
    for (i = 0; i < sizeof experiments / sizeof experiments[0]; i++)
        if (!strcmp(argv[a], experiments[i].name)) { experiments[i].run(); return 0; }
    fprintf(stderr, "accuracy: unknown experiment '%s'\n", argv[a]);
    return 2;
}
