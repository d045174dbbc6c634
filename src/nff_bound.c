/* nff_bound.c -- a capacity that holds for an NFF text, found without
 * reading its numbers (rt_nff_capacity_bound), so that a loader can size
 * the scene and then read the text once.
 *
 * Why it can skip the numbers: every word the parser (nff.c) takes as a
 * keyword starts with a letter, and no number does (a number is digits,
 * a sign, a point, 'e'); the only other words that start with a letter
 * are the `v` block's (from, at, ...; no keyword among them) and `ft`'s
 * slot, kind, image path and wrap, which are skipped as nff.c reads them.
 * Every letter (0x41-0x7a) and no digit, blank, sign or point has bit
 * 0x40 set, so eight bytes at a time are tested for bit 0x40 or a '#'
 * (a comment, which may hold letters) and the rest is passed over.  At a
 * letter the scanner finds the word it is in, as nff.c splits words; a
 * `p` or `pp` also reads its vertex count (the same reader as nff.c).
 *
 * Light and material counts are exact for every text the loader accepts
 * (the light count sets the SPD intensities).  Triangles (`p 3`, `pp 3`)
 * are counted as if none were of zero area, without their numbers.  The
 * few larger polygons and patches are read as nff.c's counting pass reads
 * them (their shape decides how they are stored), so for files without
 * zero-area triangles -- all of the SPD's -- the bound is exactly
 * rt_nff_capacity's; polygons of more than 256 vertices get
 * rt_polygon_capacity's bound for their vertex count, as there too. */
#include <stdint.h>
#include <string.h>
#include "util.h"

#define MAX_VERTS (1 << 24)     /* as nff.c: larger counts are refused there */
#define PATCH_MAX 256           /* nff.c's POLY_LOCAL: polygons read on the stack (larger
                                   ones are bounded), larger patches refused */

#define ONES ((uint64_t)0x0101010101010101u)
#define HIGHS ((uint64_t)0x8080808080808080u)

static int is_sep(char c) { return c == ' ' || c == '\n' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }
static int is_letter(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }
static int stops(char c) { return (c & 0x40) || c == '#'; }

/* The first byte at or after p with bit 0x40 set or a '#', or end. */
static const char *next_stop(const char *p, const char *end)
{
    while (end - p >= 8) {
        uint64_t w, h;
        memcpy(&w, p, 8);
        h = w ^ (ONES * '#');
        /* (h - ONES) & ~h & HIGHS is non-zero iff some byte of h is 0;
         * at worst it also flags bytes after the first zero, which the
         * byte loop below never reaches. */
        if ((w & (ONES * 0x40)) | ((h - ONES) & ~h & HIGHS)) break;
        p += 8;
    }
    while (p < end && !stops(*p)) p++;
    return p;
}

/* The next word after p as nff.c's word() finds it: *t its start, the
 * return its end; across lines and comments when lines is 1, else only
 * on this line (nff.c's line_word).  NULL if there is none. */
static const char *next_word(const char *p, const char *end, int lines, const char **t)
{
    for (;;) {
        while (p < end && is_sep(*p) && (lines || *p != '\n')) p++;
        if (p < end && *p == '#' && lines) {
            const char *nl = memchr(p, '\n', (size_t)(end - p));
            p = nl ? nl : end;
            continue;
        }
        break;
    }
    if (p >= end || *p == '\n' || *p == '#') return NULL;
    *t = p;
    while (p < end && !is_sep(*p) && *p != '#') p++;
    return p;
}

static void add(uint32_t *field, uint64_t n)
{
    uint64_t s = (uint64_t)*field + n;
    *field = s > 0xffffffffu ? 0xffffffffu : (uint32_t)s;
}

static void add_polygon(rt_capacity *cap, const rt_capacity *c)
{
    add(&cap->triangles, c->triangles);
    add(&cap->polygons, c->polygons);
    add(&cap->polygon_vertices, c->polygon_vertices);
    add(&cap->normals, c->normals);
}

/* The capacity rt_polygon_capacity bounds for any polygon of n vertices. */
static void add_polygon_bound(rt_capacity *cap, int32_t n)
{
    rt_capacity c;
    memset(&c, 0, sizeof c);
    if (rt_polygon_capacity(NULL, n, &c) == RT_OK) add_polygon(cap, &c);
}

/* A vertex count as nff.c's vertex_count reads it, or 0 where it refuses
 * it (the load then fails there). */
static int32_t vertex_count(const char *t, const char *te, const char *end, int per)
{
    float f;
    size_t k = rti_decimal_float(t, end, &f), left = (size_t)(end - te);
    if (!k || t + k != te || f != floorf(f) || f < 3 || f > MAX_VERTS || (size_t)f * 2 * (size_t)per > left + 1)
        return 0;
    return (int32_t)f;
}

/* n vertices of per numbers each after p, as nff.c's read_vertices reads
 * them; the end of the last, or NULL where nff.c would refuse them. */
static const char *read_vertices(const char *p, const char *end, int32_t n, int per, rt_vec3 *v, rt_vec3 *nrm)
{
    int32_t i;
    for (i = 0; i < n; i++) {
        float f[6];
        int k;
        for (k = 0; k < per; k++) {
            const char *t, *te = next_word(p, end, 1, &t);
            if (!te || rti_decimal_float(t, end, &f[k]) != (size_t)(te - t) || !isfinite(f[k])) return NULL;
            p = te;
        }
        v[i] = v3(f[0], f[1], f[2]);
        if (nrm) nrm[i] = v3(f[3], f[4], f[5]);
    }
    return p;
}

static int word_is(const char *t, const char *te, const char *w)
{
    size_t n = strlen(w);
    return (size_t)(te - t) == n && !memcmp(t, w, n);
}

rt_status rt_nff_capacity_bound(const char *text, size_t length, rt_capacity *cap)
{
    const char *p = text, *end, *t = NULL, *te;
    int material = 0;           /* an `f` read, or the default made */
    rt_vec3 verts[PATCH_MAX], norms[PATCH_MAX];
    if (!text || !cap) return RT_ERR_INVALID_ARG;
    memset(cap, 0, sizeof *cap);
    end = text + length;
    if (length >= 3 && (unsigned char)p[0] == 0xef && (unsigned char)p[1] == 0xbb && (unsigned char)p[2] == 0xbf)
        p += 3;   /* a UTF-8 byte-order mark, as nff.c skips it */
    for (;;) {
        const char *from = p;   /* a word's end, a blank or the text's start */
        size_t n;
        if ((p = next_stop(p, end)) >= end) break;
        if (*p == '#') {
            const char *nl = memchr(p, '\n', (size_t)(end - p));
            p = nl ? nl : end;
            continue;
        }
        /* The word this letter is in: it starts at from or after. */
        for (t = p; t > from && !is_sep(t[-1]); t--) {}
        for (te = p; te < end && !is_sep(*te) && *te != '#'; te++) {}
        p = te;
        if (!is_letter(*t)) continue;   /* a number with an exponent */
        n = (size_t)(te - t);
        if (n == 1) {
            switch (*t) {
            case 'l': add(&cap->lights, 1); break;
            case 'f': add(&cap->materials, 1); material = 1; break;
            case 's': add(&cap->spheres, 1); goto object;
            case 'c': add(&cap->cones, 1); goto object;
            case 'p':
                /* "p 3" and a blank, as nearly every triangle is written */
                if (end - p >= 3 && p[0] == ' ' && p[1] == '3' && is_sep(p[2])) {
                    add(&cap->triangles, 1);
                    p += 2;
                } else if ((te = next_word(p, end, 1, &t))) {
                    int32_t v = vertex_count(t, te, end, 3);
                    p = te;
                    if (v == 3) add(&cap->triangles, 1);
                    else if (v > 3 && v <= PATCH_MAX && (te = read_vertices(p, end, v, 3, verts, NULL))) {
                        /* Exactly what the load stores: a polygon's shape
                         * decides (nff.c's counting pass does the same) */
                        rt_capacity c;
                        p = te;
                        memset(&c, 0, sizeof c);
                        if (rt_polygon_capacity(verts, v, &c) == RT_OK) add_polygon(cap, &c);
                    } else if (v) add_polygon_bound(cap, v);
                }
                goto object;
            default: break;
            }
            continue;
        }
        if (n != 2) continue;
        if (t[0] == 'l' && (t[1] == 'd' || t[1] == 'p' || t[1] == 'r' || t[1] == 'k')) { add(&cap->lights, 1); continue; }
        if (word_is(t, t + 2, "pp")) {
            if ((te = next_word(p, end, 1, &t))) {
                int32_t v = vertex_count(t, te, end, 6), i;
                p = te;
                if (v == 3) { add(&cap->triangles, 1); add(&cap->normals, 1); }
                else if (v > 3 && v <= PATCH_MAX && (te = read_vertices(p, end, v, 6, verts, norms))) {
                    /* the fan triangles nff.c's parse_patch keeps */
                    p = te;
                    for (i = 1; i + 1 < v; i++)
                        if (v_len(v_cross(v_sub(verts[i], verts[0]), v_sub(verts[i + 1], verts[0]))) != 0) {
                            add(&cap->triangles, 1);
                            add(&cap->normals, 1);
                        }
                }
            }
            goto object;
        }
        if (word_is(t, t + 2, "fg")) goto object;
        if (word_is(t, t + 2, "ft")) {
            /* ft SLOT KIND [PATH [WRAP]] on this line, as nff.c reads them */
            const char *k0 = NULL;
            add(&cap->textures, 1);
            if ((te = next_word(p, end, 0, &t))) {
                p = te;
                if ((te = next_word(p, end, 0, &k0))) {
                    p = te;
                    if (word_is(k0, te, "image") && (te = next_word(p, end, 0, &t))) {
                        p = te;
                        while (p < end && is_sep(*p) && *p != '\n') p++;
                        if (p < end && is_letter(*p) && (te = next_word(p, end, 0, &t))) p = te;
                    }
                }
            }
            goto object;
        }
        continue;
    object:
        /* nff.c's need_material: a default before the first `f` */
        if (!material) { add(&cap->materials, 1); material = 1; }
    }
    return RT_OK;
}
