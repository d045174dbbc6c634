/* nff_lex.h -- the NFF reader's state and its words and numbers, shared
 * by the parser (nff.c) and the piece reader (nff_piece.c) so that both
 * read a text the same way, byte for byte; and the records a piece is
 * read into (rt_nff_read_piece, rt_load_nff_pieces). */
#ifndef WHITTED_NFF_LEX_H
#define WHITTED_NFF_LEX_H

#include "util.h"

typedef struct {
    const char *p, *end, *start;
    int line;
    int item_line;              /* where the entity (or `v` line) being read starts */
    const char *name;
    char *err;
    size_t errn;
    rt_scene *s;                /* NULL: counting pass */
    rt_capacity *cap;           /* counting pass output */
    int spd;
    int32_t material;           /* current `f`, -1 before the first */
    rt_material fill;           /* what it holds (load pass) */
    int lights, objects, skipped, skipped_p, skipped_line;
    int entities;               /* keywords read (an empty file has none) */
    int view_line;              /* line of the last `v` */
    rt_vec3 uncoloured;         /* intensity of an `l` without colour (needs the light count) */
    rt_camera *cam;
    rt_nff_info *info;
    const rt_nff_image *images; /* decoded by the caller, found by path */
    int32_t n_images;
} nff_parser;

static inline int is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

/* A blank, a newline or '#': one shift and test (bits 9-13, 32, 35). */
static inline int ends_number(char c)
{
    unsigned u = (unsigned char)c;
    return u <= '#' && (((uint64_t)0x900003e00u >> u) & 1u);
}

/* Skips blanks; with lines != 0 also newlines and # comments.  In locals:
 * the parser's fields would be stored back at every character (a char
 * read may alias them). */
static inline void skip(nff_parser *ps, int lines)
{
    const char *p = ps->p, *end = ps->end;
    int line = ps->line;
    while (p < end) {
        char c = *p;
        if (c == ' ') p++;                          /* the usual one first */
        else if (c == '\n' && lines) { p++; line++; }
        else if (is_blank(c)) p++;
        else if (c == '#') { while (p < end && *p != '\n') p++; }
        else break;
    }
    ps->p = p;
    ps->line = line;
}

/* Reads one blank-separated word into w (truncated to n-1). */
static inline int word(nff_parser *ps, char *w, size_t n)
{
    size_t k = 0;
    skip(ps, 1);
    if (ps->p >= ps->end) return 0;
    while (ps->p < ps->end && !is_blank(*ps->p) && *ps->p != '\n' && *ps->p != '#') {
        if (k + 1 < n) w[k++] = *ps->p;
        ps->p++;
    }
    w[k] = 0;
    return 1;
}

/* A decimal float, as (float)strtod reads it (decimal.c: the buffer need
 * not end in NUL and the locale must not matter), ending at a blank, a
 * newline, a comment or the end. */
static inline int number(nff_parser *ps, float *out)
{
    size_t k;
    const char *q;
    float v;
    skip(ps, 1);
    if (!(k = rti_decimal_float(ps->p, ps->end, &v))) return 0;
    q = ps->p + k;
    if (q < ps->end && *q != ' ' && *q != '\n' && !is_blank(*q) && *q != '#') return 0;
    ps->p = q;
    *out = v;
    return 1;
}

/* Up to n numbers into v, the fast way: the pointer and line in locals
 * (the parser's fields would be stored back at every character), blanks,
 * newlines and comments skipped inline, the short reader (util.h).  Stops
 * before the first token that is not a finite number ending at a blank, a
 * newline, a comment or the end, at its start: the caller reads it again
 * with number() for the error.  How many it read. */
static int read_floats(nff_parser *ps, float *v, int n)
{
    const char *p = ps->p, *end = ps->end;
    int line = ps->line, i;
    for (i = 0; i < n; i++) {
        size_t k;
        const char *q;
        for (;;) {
            char c;
            if (p >= end) goto out;
            c = *p;
            if ((unsigned char)c > '#') break;     /* every blank, newline and '#' is at most '#' */
            if (c == ' ') p++;
            else if (c == '\n') { p++; line++; }
            else if (is_blank(c)) p++;
            else if (c == '#') { while (p < end && *p != '\n') p++; }
            else break;
        }
        if (!(k = rti_decimal_float_short(p, end, &v[i]))) break;
        q = p + k;
        if ((q < end && !ends_number(*q)) || !isfinite(v[i])) break;
        p = q;
    }
out:
    ps->p = p;
    ps->line = line;
    return i;
}

/* ---- A piece's records (the caller's block, 8-byte aligned): a head, then
 * items, each a span (count 0: the entities that start in at..to are read
 * as text) or a run of count `p 3` triangles, the first at `at`, the last
 * ending at `to` (on line end_line), each followed by its record.  Lines
 * count from the piece's begin (0 = its line).  Offsets are the text's. */
#define NFF_PIECE_MAGIC 0x6e666670u
typedef struct {
    uint32_t magic, pad;
    uint64_t length, begin, end;   /* the text's length, the piece's range */
    uint64_t lines;                /* newlines in begin..end */
    uint64_t used, room;           /* bytes after the head */
} nff_piece_head;
typedef struct {
    uint32_t count;
    int32_t line, end_line, pad;
    uint64_t at, to;
} nff_piece_item;
typedef struct {
    int32_t line;                  /* of the `p` */
    float v[9];
} nff_piece_tri;

#endif
