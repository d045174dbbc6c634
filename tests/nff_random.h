/* nff_random.h -- random NFF text for the loader suites (check_nff_bound,
 * check_nff_pieces): every entity, in the spellings nff.c accepts, and two
 * decoded images named as keywords.  Header-only (static). */
#ifndef NFF_RANDOM_H
#define NFF_RANDOM_H

#include "check_util.h"

/* ---- random NFF text: every entity, in the spellings nff.c accepts */

typedef struct { char *b; size_t n, cap; } buf;

static void put(buf *o, const char *s)
{
    size_t k = strlen(s);
    if (o->n + k + 1 > o->cap) return;
    memcpy(o->b + o->n, s, k + 1);
    o->n += k;
}

static uint32_t pick(uint32_t *g, uint32_t n) { return (uint32_t)(test_urand(g) * n); }

/* A separator: mostly a blank, sometimes a line break, a tab, CR LF or a
 * comment that holds keywords. */
static void sep(buf *o, uint32_t *g)
{
    static const char *seps[] = {" ", " ", " ", "\n", "\t", "\r\n", "  # l s p 3 pp 4 f ft lr\n", "\n#l\n"};
    put(o, seps[pick(g, 8)]);
}

static void num(buf *o, uint32_t *g, double lo, double hi)
{
    char t[64];
    double v = lo + (hi - lo) * test_urand(g);
    switch (pick(g, 5)) {
    case 0: snprintf(t, sizeof t, "%.6f", v); break;
    case 1: snprintf(t, sizeof t, "%g", v); break;
    case 2: snprintf(t, sizeof t, "%.3e", v); break;   /* an 'e': a letter in a number */
    case 3: snprintf(t, sizeof t, "%+.2E", v); break;
    default: snprintf(t, sizeof t, "%.1f", v); break;
    }
    put(o, t);
}

static void nums(buf *o, uint32_t *g, int n, double lo, double hi)
{
    int i;
    for (i = 0; i < n; i++) { sep(o, g); num(o, g, lo, hi); }
}

/* Vertices of a polygon: on a circle (convex), a few of them repeated or
 * all on a line (zero area), or jittered (maybe not convex). */
static void polygon(buf *o, uint32_t *g, int n, int normals)
{
    int i, kind = (int)pick(g, 4);
    double cx = test_urand(g) * 4 - 2, cy = test_urand(g) * 4 - 2, cz = test_urand(g) * 4 - 2;
    for (i = 0; i < n; i++) {
        char t[160];
        double a = 6.2831853 * i / n, r = kind == 2 ? 0.5 + test_urand(g) : 1;
        double x = cx + r * cos(a), y = cy + r * sin(a), z = cz;
        if (kind == 3) { x = cx + i; y = cy + 2 * i; z = cz - i; }          /* on a line */
        if (kind == 1 && i == 1) { x = cx + 1; y = cy; }                    /* = vertex 0 */
        snprintf(t, sizeof t, "%.5f %.5f %.5f", x, y, z);
        sep(o, g);
        put(o, t);
        if (normals) put(o, kind == 2 ? " 0 0 1" : " 0.3 -0.2 1");
    }
}

static void random_text(buf *o, uint32_t *g, int entities)
{
    int i;
    o->n = 0;
    o->b[0] = 0;
    if (pick(g, 4) == 0) put(o, "\xef\xbb\xbf");
    if (pick(g, 2)) put(o, "v\nfrom 0 -6 1\nat 0 0 0\nup 0 0 1\nangle 45\nhither 0.01\nresolution 16 12\n");
    for (i = 0; i < entities; i++) {
        char t[64];
        int n;
        switch (pick(g, 17)) {
        case 0:
            put(o, "l");
            nums(o, g, 3, -5, 5);
            if (pick(g, 2)) { put(o, " 0.2 "); num(o, g, 0, 1); put(o, " 1"); }   /* colour: on its line */
            break;
        case 1: put(o, "ld"); nums(o, g, 3, -1, 1); nums(o, g, 3, 0, 1); break;
        case 2: put(o, "lp"); nums(o, g, 6, 0, 2); put(o, " 2"); break;
        case 3: put(o, "lr -1 2 -1 1 0 0 0 0 1 1 1 1"); if (pick(g, 2)) put(o, " 2"); break;
        case 4: put(o, "lk 0 3 0 0 -1 0 0.5 1 1 1"); break;
        case 5: put(o, "f"); nums(o, g, 6, 0, 1); put(o, pick(g, 2) ? " 0 1.5" : " 0.2 1.3"); break;
        case 6: put(o, "fg 10 0"); break;
        case 7: put(o, "ft color checker 1 0 0 0 1 0 4 4"); break;
        case 8:
            /* images whose names are keywords: skipped as nff.c skips them
             * (a word after the name on its line would be the wrap) */
            put(o, pick(g, 2) ? "ft diffuse image l\n" : "ft color image s clamp 0.5\n");
            break;
        case 9: put(o, "s"); nums(o, g, 3, -3, 3); sep(o, g); num(o, g, 0.1, 1); break;
        case 10: put(o, "c 0 0 0 0.5 0 1 0 0.2"); break;
        case 11: case 12: case 13:
            n = pick(g, 3) ? 3 : 4 + (int)pick(g, 5);
            snprintf(t, sizeof t, "p%s%d", pick(g, 6) ? " " : "\n# count below\n", n);
            put(o, t);
            polygon(o, g, n, 0);
            break;
        case 14:
            n = pick(g, 2) ? 3 : 4 + (int)pick(g, 3);
            snprintf(t, sizeof t, "pp %d", n);
            put(o, t);
            polygon(o, g, n, 1);
            break;
        case 15: put(o, "b 0.1 0.2 0.3"); break;
        default: put(o, "vl 0 0"); break;
        }
        sep(o, g);   /* entities on one line too */
    }
}

static const float texel[4] = {0.5f, 0.25f, 1.0f, 1.0f};

static void images(rt_nff_image im[2])
{
    int k;
    memset(im, 0, 2 * sizeof *im);
    for (k = 0; k < 2; k++) {
        im[k].path = k ? "s" : "l";
        im[k].texture.kind = RT_TEX_IMAGE;
        im[k].texture.format = RT_TEXEL_F32;
        im[k].texture.channels = 4;
        im[k].texture.width = im[k].texture.height = 1;
        im[k].texture.pixels = texel;
    }
}

#endif
