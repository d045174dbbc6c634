/* far.c -- case 7: the standard SPD scenes made unit-sized and moved far
 * from the origin, against the very same float geometry at the origin.
 *
 * Each file is rewritten as NFF text: every point p (eye, look-at, lights,
 * sphere and cone centres, polygon and patch vertices) becomes
 * q = float(2^-k p + D) with 2^-k making the scene's bounding box at most
 * 1 wide (exact: a power of two), radii and hither 2^-k r; directions
 * (up, patch normals), angles and colours stay.  The reference is the
 * same floats moved back, q - D, exact in float (Sterbenz), so both
 * scenes hold the same shape to the bit and only their distance from the
 * origin differs.  Numbers are written with 9 significant digits, which
 * any correctly rounded reader maps back to the same float. */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "cases.h"

typedef struct { char *b; size_t n, cap; int bad; } sbuf;

static void sb_put(sbuf *s, const char *t)
{
    size_t k = strlen(t);
    if (s->bad) return;
    if (s->n + k + 1 > s->cap) {
        size_t c = (s->cap ? 2 * s->cap : 1 << 16) + k;
        char *nb = realloc(s->b, c);
        if (!nb) { s->bad = 1; return; }
        s->b = nb; s->cap = c;
    }
    memcpy(s->b + s->n, t, k + 1);
    s->n += k;
}

/* Number roles in an entity. */
enum { COPY, PX, PY, PZ, RAD, COUNT };

typedef struct {
    const char *p, *end;
} lexer;

/* Next blank-separated word on the current line (0 at a newline or end);
 * *nl set when a newline was crossed first. */
static int word(lexer *lx, char *out, size_t n, int *nl)
{
    size_t k = 0;
    *nl = 0;
    for (;;) {
        while (lx->p < lx->end && (*lx->p == ' ' || *lx->p == '\t' || *lx->p == '\r' || *lx->p == '\f' || *lx->p == '\v'))
            lx->p++;
        if (lx->p < lx->end && *lx->p == '#') { while (lx->p < lx->end && *lx->p != '\n') lx->p++; }
        if (lx->p < lx->end && *lx->p == '\n') { lx->p++; *nl = 1; continue; }
        break;
    }
    if (lx->p >= lx->end) return 0;
    while (lx->p < lx->end && !isspace((unsigned char)*lx->p) && k + 1 < n) out[k++] = *lx->p++;
    out[k] = 0;
    return 1;
}

/* The roles of the numbers that follow keyword w; *count_first: the
 * first number is a vertex count and the roles repeat per vertex. */
static int roles_of(const char *w, int *r, int *count_first, int *line_tail)
{
    static const int point[3] = {PX, PY, PZ};
    int n = 0, i;
    *count_first = 0;
    *line_tail = 0;
    if (!strcmp(w, "from") || !strcmp(w, "at")) { for (i = 0; i < 3; i++) r[n++] = point[i]; }
    else if (!strcmp(w, "up")) { for (i = 0; i < 3; i++) r[n++] = COPY; }
    else if (!strcmp(w, "angle")) r[n++] = COPY;
    else if (!strcmp(w, "hither")) r[n++] = RAD;
    else if (!strcmp(w, "resolution")) { r[n++] = COPY; r[n++] = COPY; }
    else if (!strcmp(w, "v")) n = 0;
    else if (!strcmp(w, "b")) { for (i = 0; i < 3; i++) r[n++] = COPY; }
    else if (!strcmp(w, "f")) { for (i = 0; i < 8; i++) r[n++] = COPY; }
    else if (!strcmp(w, "l")) { for (i = 0; i < 3; i++) r[n++] = point[i]; *line_tail = 1; }
    else if (!strcmp(w, "s")) { for (i = 0; i < 3; i++) r[n++] = point[i]; r[n++] = RAD; }
    else if (!strcmp(w, "c")) {
        for (i = 0; i < 3; i++) r[n++] = point[i];
        r[n++] = RAD;
        for (i = 0; i < 3; i++) r[n++] = point[i];
        r[n++] = RAD;
    } else if (!strcmp(w, "p")) { *count_first = 1; for (i = 0; i < 3; i++) r[n++] = point[i]; }
    else if (!strcmp(w, "pp")) {
        *count_first = 1;
        for (i = 0; i < 3; i++) r[n++] = point[i];
        for (i = 0; i < 3; i++) r[n++] = COPY;
    } else return -1;
    return n;
}

/* Walks the file; with out == NULL only grows the box of points (lo, hi)
 * and radii (rmax); else writes the transformed text. */
static int walk(const char *text, size_t len, double scale, const double move[3], int back, double lo[3],
                double hi[3], double *rmax, sbuf *out)
{
    lexer lx;
    char w[128];
    int nl;
    lx.p = text; lx.end = text + len;
    if (!word(&lx, w, sizeof w, &nl)) return 0;
    for (;;) {
        int roles[8], nr, count_first, line_tail, reps = 1, k, i, more;
        nr = roles_of(w, roles, &count_first, &line_tail);
        if (nr < 0) return -1;
        if (out) { sb_put(out, "\n"); sb_put(out, w); }
        if (count_first) {
            if (!word(&lx, w, sizeof w, &nl)) return -1;
            reps = atoi(w);
            if (out) { sb_put(out, " "); sb_put(out, w); }
        }
        for (k = 0; k < reps; k++)
            for (i = 0; i < nr; i++) {
                char num[160];
                double x;
                if (!word(&lx, w, sizeof w, &nl)) return -1;
                x = strtod(w, NULL);
                if (roles[i] >= PX && roles[i] <= PZ) {
                    int a = roles[i] - PX;
                    float f = (float)x;
                    if (!out) {
                        if (f < lo[a]) lo[a] = f;
                        if (f > hi[a]) hi[a] = f;
                        continue;
                    }
                    {
                        float q = (float)((double)f * scale + move[a]);
                        if (back) q = q - (float)move[a];
                        snprintf(num, sizeof num, " %.9g", (double)q);
                    }
                } else if (roles[i] == RAD) {
                    float f = (float)x;
                    if (!out) { if (fabs(f) > *rmax) *rmax = fabs(f); continue; }
                    snprintf(num, sizeof num, " %.9g", (double)(float)((double)f * scale));
                } else {
                    if (!out) continue;
                    snprintf(num, sizeof num, " %s", w);
                }
                sb_put(out, num);
            }
        /* A light's optional colour is the rest of its line. */
        more = word(&lx, w, sizeof w, &nl);
        while (more && line_tail && !nl) {
            if (out) { sb_put(out, " "); sb_put(out, w); }
            more = word(&lx, w, sizeof w, &nl);
        }
        if (!more) break;
    }
    if (out) sb_put(out, "\n");
    return 0;
}

char *stab_far_nff(const char *text, size_t len, double move, int back, size_t *out_len)
{
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY}, rmax = 0, e = 0,
           scale, mv[3];
    sbuf sb;
    int a;
    memset(&sb, 0, sizeof sb);
    if (walk(text, len, 1, NULL, 0, lo, hi, &rmax, NULL) < 0) return NULL;
    for (a = 0; a < 3; a++) if (hi[a] - lo[a] + 2 * rmax > e) e = hi[a] - lo[a] + 2 * rmax;
    if (!(e > 0)) return NULL;
    scale = ldexp(1.0, -(ilogb(e) + 1));      /* a power of two: e scale < 1 */
    mv[0] = move; mv[1] = move; mv[2] = move;
    if (walk(text, len, scale, mv, back, lo, hi, &rmax, &sb) < 0 || sb.bad) { free(sb.b); return NULL; }
    *out_len = sb.n;
    return sb.b;
}

/* Loads NFF text into a new scene and commits it: 0, or the line of a
 * load error (a primitive float made degenerate), or -1. */
static int load_text(const char *text, size_t len, stab_scene *ss, rt_camera *cam)
{
    rt_capacity cap;
    char err[256];
    const char *m, *colon;
    int line;
    if (rt_nff_capacity(text, len, &cap, err, sizeof err) != RT_OK) {
        colon = strstr(err, ">:");          /* "<nff>:LINE: ..." */
        line = colon ? atoi(colon + 2) : -1;
        return line > 0 ? line : -1;
    }
    if (stab_scene_new(ss, &cap) != 0) return -1;
    if (rt_load_nff(ss->s, text, len, "far.nff", 0, cam, NULL) == RT_OK && rt_scene_commit(ss->s) == RT_OK) return 0;
    m = rt_scene_last_error(ss->s);
    colon = m ? strstr(m, "far.nff:") : NULL;
    line = colon ? atoi(colon + 8) : -1;        /* before the block goes */
    stab_scene_free(ss);
    return line > 0 ? line : -1;
}

/* Blanks line `line` (1-based) of the text: the entity on it goes, the
 * line numbers of the others stay. */
static void drop_line(char *text, size_t len, int line)
{
    size_t a = 0;
    int l = 1;
    while (a < len && l < line) { if (text[a] == '\n') l++; a++; }
    while (a < len && text[a] != '\n') text[a++] = ' ';
}

/* Renders both texts (normal mode, the file's camera, default settings);
 * a primitive that float makes degenerate in either (too thin for the
 * spacing at D) is dropped from both, and counted. */
static int render_pair(char *a, size_t *la, char *b, size_t *lb, int w, int h, float *ra, float *rb, long *dropped)
{
    stab_scene sa, sb;
    rt_camera ca, cb;
    rt_settings st;
    rt_image img;
    int rc = -1, guard;
    /* First each primitive line alone through the counting pass (which
     * finds what float made degenerate), in both texts: line k of one is
     * the same entity as line k of the other. */
    {
        size_t pa = 0, pb = 0;
        while (pa < *la && pb < *lb) {
            size_t ea = pa, eb2 = pb;
            rt_capacity cap;
            char err[256];
            while (ea < *la && a[ea] != '\n') ea++;
            while (eb2 < *lb && b[eb2] != '\n') eb2++;
            if ((a[pa] == 'p' || a[pa] == 'c' || a[pa] == 's') &&
                (rt_nff_capacity(a + pa, ea - pa, &cap, err, sizeof err) != RT_OK ||
                 rt_nff_capacity(b + pb, eb2 - pb, &cap, err, sizeof err) != RT_OK)) {
                memset(a + pa, ' ', ea - pa);
                memset(b + pb, ' ', eb2 - pb);
                (*dropped)++;
            }
            pa = ea + 1; pb = eb2 + 1;
        }
    }
    for (guard = 0; guard < 100000; guard++) {
        int ea = load_text(a, *la, &sa, &ca), eb;
        if (ea > 0) { drop_line(a, *la, ea); drop_line(b, *lb, ea); (*dropped)++; continue; }
        if (ea < 0) return -1;
        eb = load_text(b, *lb, &sb, &cb);
        if (eb > 0) { stab_scene_free(&sa); drop_line(a, *la, eb); drop_line(b, *lb, eb); (*dropped)++; continue; }
        if (eb < 0) { stab_scene_free(&sa); return -1; }
        rt_settings_default(&st);
        img.width = w; img.height = h;
        img.pixels = ra;
        if (rt_render(sa.s, &ca, &st, &img, NULL) == RT_OK) {
            img.pixels = rb;
            if (rt_render(sb.s, &cb, &st, &img, NULL) == RT_OK) rc = 0;
        }
        stab_scene_free(&sa);
        stab_scene_free(&sb);
        return rc;
    }
    return -1;
}

int stab_far(const char *path, double move, int w, int h, stab_far_result *r)
{
    FILE *f = fopen(path, "rb");
    char *text, *moved = NULL, *ref = NULL;
    long n;
    size_t lm = 0, lr = 0;
    float *a = NULL, *b = NULL;
    long i;
    int rc = -1;
    memset(r, 0, sizeof *r);
    if (!f) return -1;
    fseek(f, 0, SEEK_END);
    n = ftell(f);
    fseek(f, 0, SEEK_SET);
    text = malloc((size_t)n + 1);
    if (text && fread(text, 1, (size_t)n, f) == (size_t)n) {
        moved = stab_far_nff(text, (size_t)n, move, 0, &lm);
        ref = stab_far_nff(text, (size_t)n, move, 1, &lr);
    }
    fclose(f);
    a = malloc((size_t)w * (size_t)h * 3 * sizeof *a);
    b = malloc((size_t)w * (size_t)h * 3 * sizeof *b);
    if (moved && ref && a && b && render_pair(ref, &lr, moved, &lm, w, h, a, b, &r->dropped) == 0) {
        r->pixels = (long)w * h;
        for (i = 0; i < r->pixels; i++) {
            float d = 0;
            int c;
            for (c = 0; c < 3; c++) {
                float e = fabsf(a[3 * i + c] - b[3 * i + c]);
                if (e > d) d = e;
            }
            if (d > 0) r->differ++;
            if (d > 1.0f / 255.0f) r->visible++;
            if (d > r->worst) r->worst = d;
        }
        r->nonfinite = stab_nonfinite(b, r->pixels);
        rc = 0;
    }
    free(text); free(moved); free(ref); free(a); free(b);
    return rc;
}
