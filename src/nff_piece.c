/* nff_piece.c -- a piece of NFF text read ahead into records, for a caller
 * that reads the pieces of one text on its threads (rt_nff_read_piece);
 * rt_load_nff_pieces (nff.c) then adds them in file order.  Only the
 * entity that makes up large files is read here: `p 3` with its nine
 * numbers, by the parser's own lexer (nff_lex.h), so to the same floats
 * and lines.  Everything else, and anything that is not read to the end
 * here (a bad number, a count other than 3), is a span the load reads as
 * text: so errors are the parser's own.  No scene, no state beyond the
 * arguments: reentrant. */
#include "nff_lex.h"

size_t rt_nff_piece_bytes(size_t length)
{
    /* The most records a byte of text can make: a triangle takes at
     * least 22 bytes ("p 3 0 0 0 0 0 0 0 0 0\n"), a span 2 ("s\n"); at
     * worst they alternate, one run and one span item per triangle. */
    size_t per = 2 * sizeof(nff_piece_item) + sizeof(nff_piece_tri);
    size_t n = length / 24 + 2;
    if (n > ((size_t)-1 - sizeof(nff_piece_head)) / per) return 0;
    return sizeof(nff_piece_head) + n * per;
}

/* A `p 3` and its nine numbers at ps->p, as parse_polygon reads them (the
 * word, vertex_count's count and size test, read_vertices's one
 * read_floats): 1 with ps past them, or 0 (ps anywhere). */
static int triangle_at(nff_parser *ps, float *v)
{
    float n;
    const char *q = ps->p + 1;
    if (*ps->p != 'p' || q >= ps->end || !(is_blank(*q) || *q == '\n' || *q == '#')) return 0;
    ps->p = q;
    if (q + 2 < ps->end && q[0] == ' ' && q[1] == '3' && ends_number(q[2]))
        ps->p = q + 2;   /* " 3" and a blank: what read_floats makes of it, without the number reader */
    else if (read_floats(ps, &n, 1) != 1 || n != 3.0f)
        return 0;
    if ((size_t)18 > (size_t)(ps->end - ps->p) + 1) return 0;
    return read_floats(ps, v, 9) == 9;
}

/* The next line after q that starts "p" and a blank, or limit; newlines
 * passed counted into *line. */
static const char *next_p_line(const char *q, const char *limit, const char *end, int *line)
{
    while (q < limit) {
        const char *nl = memchr(q, '\n', (size_t)(limit - q));
        if (!nl) return limit;
        (*line)++;
        q = nl + 1;
        if (q + 1 < end && q[0] == 'p' && (q[1] == ' ' || q[1] == '\t')) return q;
    }
    return limit;
}

static size_t newlines(const char *a, const char *b)
{
    size_t n = 0;
    while (a < b && (a = memchr(a, '\n', (size_t)(b - a)))) { n++; a++; }
    return n;
}

rt_status rt_nff_read_piece(const char *text, size_t length, size_t begin, size_t end, void *block, size_t bytes)
{
    nff_piece_head *h = block;
    unsigned char *base = (unsigned char *)block + sizeof *h;
    size_t used = 0, room;
    nff_piece_item *run = NULL;
    const char *span = NULL, *limit;
    nff_parser ps;
    if (!text || !block || ((uintptr_t)block & 7) || bytes < sizeof *h + sizeof(nff_piece_item) || begin > end ||
        end > length)
        return RT_ERR_INVALID_ARG;
    room = bytes - sizeof *h;
    memset(&ps, 0, sizeof ps);
    ps.p = ps.start = text + begin;
    ps.end = text + length;
    limit = text + end;
    for (;;) {
        const char *at;
        int at_line;
        float v[9];
        skip(&ps, 1);
        if (ps.p >= limit) break;
        at = ps.p;
        at_line = ps.line;
        if (triangle_at(&ps, v)) {
            nff_piece_tri *t;
            /* Room for its record and, should the next not fit, a span. */
            size_t need = sizeof *t + sizeof *run + (run ? 0 : sizeof *run) + (span ? sizeof *run : 0);
            if (used + need > room) {
                if (!span) span = at;
                break;
            }
            if (span) {
                nff_piece_item *it = (nff_piece_item *)(base + used);
                memset(it, 0, sizeof *it);
                it->at = (uint64_t)(span - text);
                it->to = (uint64_t)(at - text);
                used += sizeof *it;
                span = NULL;
            }
            if (!run) {
                run = (nff_piece_item *)(base + used);
                memset(run, 0, sizeof *run);
                run->at = (uint64_t)(at - text);
                run->line = at_line;
                used += sizeof *run;
            }
            t = (nff_piece_tri *)(base + used);
            t->line = at_line;
            memcpy(t->v, v, sizeof v);
            used += sizeof *t;
            run->count++;
            run->to = (uint64_t)(ps.p - text);
            run->end_line = ps.line;
        } else {
            /* Read as text, up to a line that looks like the next `p`. */
            run = NULL;
            if (!span) span = at;
            ps.p = at;
            ps.line = at_line;
            ps.p = next_p_line(at, limit, ps.end, &ps.line);
        }
    }
    if (span) {
        /* The span reaches the piece's end (and the room kept for it). */
        nff_piece_item *it = (nff_piece_item *)(base + used);
        memset(it, 0, sizeof *it);
        it->at = (uint64_t)(span - text);
        it->to = (uint64_t)end;
        used += sizeof *it;
        if (ps.p < limit) {
            ps.line += (int)newlines(ps.p, limit);
            ps.p = limit;
        }
    }
    memset(h, 0, sizeof *h);
    h->magic = NFF_PIECE_MAGIC;
    h->length = length;
    h->begin = begin;
    h->end = end;
    h->lines = (uint64_t)ps.line - newlines(limit, ps.p);
    h->used = used;
    h->room = room;
    return RT_OK;
}
