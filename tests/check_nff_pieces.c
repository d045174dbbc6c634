/* check_nff_pieces.c -- NFF read in pieces (rt_nff_read_piece,
 * rt_load_nff_pieces, and the tools' wt_nff_read_parallel on threads)
 * against the plain load (rt_load_nff_counted): random texts cut into
 * random pieces (at line starts, at `p` lines, anywhere: inside numbers,
 * words and comments) and blocks of any room give the same status, the
 * same message, info, camera, counts and pixels; broken texts the same
 * first error; an error in a late piece names its line (counted here, by
 * construction) and leaves the scene as it was; and the records are what
 * the load adds (read from one text, loaded with another of the same
 * length, the scene holds the first's triangles). */
#include "nff_random.h"
#include "whitted_tools.h"

#define MAXP 9
#define HALF_BLOCK (TEST_BLOCK_BYTES / 2)
#define RES_W 16
#define RES_H 12

typedef struct {
    unsigned char *block[MAXP];
    int32_t n, calls;
} pieces;

static const void *get_piece(void *ud, int32_t k)
{
    pieces *p = ud;
    /* in order, each once */
    ck_assert_int_eq(k, p->calls);
    ck_assert_int_lt(k, p->n);
    p->calls++;
    return p->block[k];
}

static void free_pieces(pieces *p)
{
    int32_t k;
    for (k = 0; k < p->n; k++) free(p->block[k]);
    p->n = 0;
}

/* The text cut at random places: line starts, `p` lines or anywhere;
 * blocks of full room, or some of little room (what does not fit is read
 * as text). */
static void cut_pieces(const char *text, size_t len, uint32_t *g, pieces *p)
{
    size_t at[MAXP + 1];
    int32_t k, mode = (int32_t)pick(g, 3);
    p->n = 1 + (int32_t)pick(g, MAXP);
    p->calls = 0;
    at[0] = 0;
    at[p->n] = len;
    for (k = 1; k < p->n; k++) {
        size_t q = (size_t)pick(g, (uint32_t)len + 1);
        if (mode < 2) {
            /* on to the next line start (mode 1: one that starts "p ") */
            while (q < len && q > 0 && (text[q - 1] != '\n' || (mode == 1 && text[q] != 'p'))) q++;
        }
        at[k] = q;
    }
    for (k = 1; k < p->n; k++)   /* sorted */
        if (at[k] < at[k - 1]) {
            size_t t = at[k];
            int32_t j = k;
            while (j > 0 && at[j - 1] > t) { at[j] = at[j - 1]; j--; }
            at[j] = t;
        }
    for (k = 0; k < p->n; k++) {
        size_t full = rt_nff_piece_bytes(at[k + 1] - at[k]);
        size_t bytes = pick(g, 4) ? full : 128 + (size_t)pick(g, 600);
        ck_assert_uint_gt(full, 0);
        p->block[k] = malloc(bytes);
        ck_assert_ptr_nonnull(p->block[k]);
        ck_assert_int_eq(rt_nff_read_piece(text, len, at[k], at[k + 1], p->block[k], bytes), RT_OK);
    }
}

/* Random text with runs of triangles in the usual layout between its
 * entities: "p 3" and a vertex a line, "%.6f". */
static void mixed_text(buf *o, uint32_t *g)
{
    static char part[1 << 14];
    buf q = {part, 0, sizeof part};
    int s, segments = 1 + (int)pick(g, 4);
    o->n = 0;
    o->b[0] = 0;
    for (s = 0; s < segments; s++) {
        int i, tris = (int)pick(g, 40);
        random_text(&q, g, (int)pick(g, 12));
        /* a byte-order mark only at the start of the file */
        put(o, s && !strncmp(q.b, "\xef\xbb\xbf", 3) ? q.b + 3 : q.b);
        put(o, "\n");
        for (i = 0; i < tris; i++) {
            char t[200];
            double x = test_urand(g), y = test_urand(g);
            snprintf(t, sizeof t, "p 3\n%.6f %.6f %.6f\n%.6f %.6f %.6f\n%.6f %.6f %.6f\n", x, y, test_urand(g), x + 0.01,
                     y, test_urand(g), x, y + 0.01 * (double)pick(g, 2), test_urand(g));
            put(o, t);
        }
    }
}

typedef struct {
    rt_status e;
    char msg[300];
    rt_nff_info info;
    rt_camera cam;
    rt_capacity counts;
    float px[RES_W * RES_H * 3];
} outcome;

/* The text loaded into a fresh scene sized by the bound, the plain way
 * (p NULL) or from the pieces; rendered if it loaded. */
static void load_one(const char *text, size_t len, pieces *p, unsigned char *mem, size_t bytes, outcome *r)
{
    rt_capacity b;
    rt_scene *s;
    rt_nff_image im[2];
    size_t used;
    images(im);
    memset(r, 0, sizeof *r);
    ck_assert_int_eq(rt_nff_capacity_bound(text, len, &b), RT_OK);
    ck_assert_uint_le(rt_scene_bytes(&b), bytes);
    ck_assert_int_eq(rt_scene_init(mem, bytes, &b, &s), RT_OK);
    r->e = p ? rt_load_nff_pieces(s, text, len, "r.nff", 1, &r->cam, &r->info, im, 2, &b, p->n, get_piece, p)
             : rt_load_nff_counted(s, text, len, "r.nff", 1, &r->cam, &r->info, im, 2, &b);
    snprintf(r->msg, sizeof r->msg, "%s", r->e ? rt_scene_last_error(s) : "");
    rt_scene_counts(s, &r->counts, &used);
    if (!r->e) {
        rt_settings st;
        rt_image img = {RES_W, RES_H, r->px};
        if (!r->info.has_view) {
            r->cam.from = V(0, -6, 1); r->cam.up = V(0, 0, 1); r->cam.fov = 45;
        }
        ck_assert_int_eq(rt_scene_commit(s), RT_OK);
        rt_settings_default(&st);
        st.spd = 1;
        ck_assert_int_eq(rt_render(s, &r->cam, &st, &img, NULL), RT_OK);
    }
}

static void assert_same(const outcome *a, const outcome *b, const char *text)
{
    ck_assert_msg(a->e == b->e, "status %d, plain %d: %s / %s\n%s", a->e, b->e, a->msg, b->msg, text);
    ck_assert_str_eq(a->msg, b->msg);
    ck_assert(memcmp(&a->info, &b->info, sizeof a->info) == 0);
    ck_assert(memcmp(&a->counts, &b->counts, sizeof a->counts) == 0);
    if (!a->e) {
        ck_assert(memcmp(&a->cam, &b->cam, sizeof a->cam) == 0);
        ck_assert(memcmp(a->px, b->px, sizeof a->px) == 0);
    }
}

static outcome out_a, out_b;

START_TEST(random_texts_in_pieces)
{
    static char text[1 << 17];
    buf o = {text, 0, sizeof text};
    uint32_t g = 23;
    int t, tris = 0;
    for (t = 0; t < 300; t++) {
        pieces p;
        mixed_text(&o, &g);
        cut_pieces(o.b, o.n, &g, &p);
        load_one(o.b, o.n, NULL, test_block, HALF_BLOCK, &out_b);
        load_one(o.b, o.n, &p, test_block + HALF_BLOCK, HALF_BLOCK, &out_a);
        ck_assert_msg(out_b.e == RT_OK, "%s", out_b.msg);
        assert_same(&out_a, &out_b, o.b);
        tris += (int)out_b.counts.triangles;
        free_pieces(&p);
    }
    ck_assert_int_gt(tris, 3000);
}
END_TEST

START_TEST(broken_texts_in_pieces)
{
    static char text[1 << 17];
    static const char bytes[] = "lspf3.-e#\n \t0pp";
    buf o = {text, 0, sizeof text};
    uint32_t g = 11;
    int t, failed = 0;
    for (t = 0; t < 600; t++) {
        pieces p;
        int k;
        mixed_text(&o, &g);
        if (pick(&g, 3) == 0) o.n = (size_t)pick(&g, (uint32_t)o.n + 1);   /* cut short */
        for (k = 0; k < 1 + (int)pick(&g, 3); k++)
            if (o.n) o.b[pick(&g, (uint32_t)o.n)] = bytes[pick(&g, sizeof bytes - 1)];
        cut_pieces(o.b, o.n, &g, &p);
        load_one(o.b, o.n, NULL, test_block, HALF_BLOCK, &out_b);
        load_one(o.b, o.n, &p, test_block + HALF_BLOCK, HALF_BLOCK, &out_a);
        assert_same(&out_a, &out_b, o.b);
        failed += out_b.e != RT_OK;
        free_pieces(&p);
    }
    ck_assert_int_gt(failed, 150);
}
END_TEST

/* A height field of n triangles, "p 3" and three vertex lines each, after
 * a 10-line header; triangle bad (0-based; -1: none) has a letter for its
 * last number.  Its `p` is on line 11 + 4 * bad. */
static char *terrain(int n, int bad, size_t *len)
{
    size_t cap = (size_t)n * 100 + 400, k;
    char *t = malloc(cap);
    int i;
    ck_assert_ptr_nonnull(t);
    k = (size_t)snprintf(t, cap, "b 0.3 0.4 0.6\nv\nfrom 0.5 -0.9 0.9\nat 0.5 0.45 0\nup 0 0 1\nangle 40\n"
                                  "hither 0.001\nresolution 16 12\nl 2 -2 4\nf 0.7 0.6 0.45 0.8 0.2 20 0 0\n");
    for (i = 0; i < n; i++) {
        double x = (double)(i % 97) / 97, y = (double)(i / 97) / 97;
        k += (size_t)snprintf(t + k, cap - k, "p 3\n%.6f %.6f %.6f\n%.6f %.6f %.6f\n%.6f %.6f %s\n", x, y,
                              0.1 * sin(9 * x), x + 0.01, y, 0.1 * cos(7 * y), x, y + 0.01,
                              i == bad ? "0.5x" : "0.05");
    }
    *len = k;
    return t;
}

/* A scene with a material and a sphere in it already: a failed load
 * leaves exactly those. */
static rt_scene *scene_with_sphere(unsigned char *mem, size_t bytes, const rt_capacity *b)
{
    rt_capacity c = *b;
    rt_scene *s;
    rt_material m;
    c.materials++;
    c.spheres++;
    ck_assert_uint_le(rt_scene_bytes(&c), bytes);
    ck_assert_int_eq(rt_scene_init(mem, bytes, &c, &s), RT_OK);
    rt_material_default(&m);
    ck_assert_int_ge(rt_scene_add_material(s, &m), 0);
    ck_assert_int_ge(rt_scene_add_sphere(s, V(0, 0, 0), 1, 0, 0), 0);
    return s;
}

START_TEST(error_in_a_late_piece)
{
    size_t len, bytes;
    char *text = terrain(3000, 2600, &len), want[200];
    int ways;
    unsigned char *mem;
    rt_capacity b;
    snprintf(want, sizeof want, "late.nff:%d: 'p' expects 3 vertices, got 2", 11 + 4 * 2600);
    ck_assert_int_eq(rt_nff_capacity_bound(text, len, &b), RT_OK);
    bytes = rt_scene_bytes(&b) + 4096;
    mem = malloc(bytes);
    ck_assert_ptr_nonnull(mem);
    for (ways = 0; ways < 3; ways++) {
        rt_scene *s = scene_with_sphere(mem, bytes, &b);
        rt_capacity before, after;
        rt_nff_info info;
        size_t u0, u1;
        pieces p;
        rt_status e;
        int32_t k;
        rt_scene_counts(s, &before, &u0);
        p.n = 8;
        p.calls = 0;
        for (k = 0; k < p.n; k++) {
            /* 8 pieces at line starts near equal cuts */
            size_t a = len * (size_t)k / 8, z = len * (size_t)(k + 1) / 8, n;
            while (a > 0 && text[a - 1] != '\n') a++;
            while (z < len && text[z - 1] != '\n') z++;
            n = rt_nff_piece_bytes(z - a);
            p.block[k] = malloc(n);
            ck_assert_int_eq(rt_nff_read_piece(text, len, a, z, p.block[k], n), RT_OK);
        }
        e = ways == 0 ? rt_load_nff_counted(s, text, len, "late.nff", 0, NULL, &info, NULL, 0, &b)
            : ways == 1 ? rt_load_nff_pieces(s, text, len, "late.nff", 0, NULL, &info, NULL, 0, &b, p.n, get_piece, &p)
                        : rt_load_nff(s, text, len, "late.nff", 0, NULL, &info);
        ck_assert_int_eq(e, RT_ERR_PARSE);
        ck_assert_str_eq(rt_scene_last_error(s), want);
        ck_assert_int_eq(info.line, 11 + 4 * 2600);
        rt_scene_counts(s, &after, &u1);
        ck_assert(memcmp(&before, &after, sizeof before) == 0);
        ck_assert_uint_eq(u0, u1);
        if (ways == 1) ck_assert_int_eq(p.calls, 7);   /* the error is in piece 6: piece 7 is not asked for */
        free_pieces(&p);
    }
    free(mem);
    free(text);
}
END_TEST

/* Pieces read from one text and loaded with another of the same length:
 * the triangles are the records' (the load does not read their text
 * again), the rest the text's. */
START_TEST(records_are_what_is_added)
{
    size_t len, len2, bytes;
    char *text = terrain(500, -1, &len), *other = terrain(500, -1, &len2);
    unsigned char *mem;
    rt_capacity b;
    rt_scene *s;
    pieces p;
    rt_hit h;
    rt_ray r;
    ck_assert_uint_eq(len, len2);
    /* every last number of the other text 0.05 -> 0.75: the same length */
    {
        char *q = other;
        while ((q = strstr(q, " 0.05\n"))) { q[3] = '7'; q[4] = '5'; q += 6; }
    }
    p.n = 1;
    p.calls = 0;
    p.block[0] = malloc(rt_nff_piece_bytes(len));
    ck_assert_int_eq(rt_nff_read_piece(text, len, 0, len, p.block[0], rt_nff_piece_bytes(len)), RT_OK);
    ck_assert_int_eq(rt_nff_capacity_bound(other, len, &b), RT_OK);
    bytes = rt_scene_bytes(&b);
    mem = malloc(bytes);
    ck_assert_int_eq(rt_scene_init(mem, bytes, &b, &s), RT_OK);
    ck_assert_int_eq(rt_load_nff_pieces(s, other, len, "o.nff", 0, NULL, NULL, NULL, 0, &b, 1, get_piece, &p), RT_OK);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    /* a ray down onto triangle 0's third vertex corner: z 0.05 (text), not 0.75 (other) */
    r.origin = V(0.001f, 0.008f, 5);
    r.dir = V(0, 0, -1);
    ck_assert_int_eq(rt_intersect(s, &r, 0, 100, &h), RT_HIT);
    ck_assert_float_lt(h.t, 5 - 0.005f);
    ck_assert_float_gt(h.t, 5 - 0.2f);
    free_pieces(&p);
    free(mem);
    free(text);
    free(other);
}
END_TEST

START_TEST(bad_arguments)
{
    static uint64_t blk[64];
    pieces p = {{NULL}, 1, 0};
    rt_capacity b = {0};
    rt_scene *s = test_scene(4);
    ck_assert_int_eq(rt_nff_read_piece(NULL, 0, 0, 0, blk, sizeof blk), RT_ERR_INVALID_ARG);
    ck_assert_int_eq(rt_nff_read_piece("s 0 0 0 1", 9, 0, 9, NULL, sizeof blk), RT_ERR_INVALID_ARG);
    ck_assert_int_eq(rt_nff_read_piece("s 0 0 0 1", 9, 0, 9, (char *)blk + 1, 200), RT_ERR_INVALID_ARG);
    ck_assert_int_eq(rt_nff_read_piece("s 0 0 0 1", 9, 0, 9, blk, 40), RT_ERR_INVALID_ARG);
    ck_assert_int_eq(rt_nff_read_piece("s 0 0 0 1", 9, 5, 4, blk, sizeof blk), RT_ERR_INVALID_ARG);
    ck_assert_int_eq(rt_nff_read_piece("s 0 0 0 1", 9, 0, 10, blk, sizeof blk), RT_ERR_INVALID_ARG);
    ck_assert_int_eq(rt_nff_read_piece("s 0 0 0 1", 9, 0, 9, blk, 128), RT_OK);
    ck_assert_int_eq(rt_load_nff_pieces(s, "s 0 0 0 1", 9, "a", 0, NULL, NULL, NULL, 0, NULL, 1, get_piece, &p),
                     RT_ERR_INVALID_ARG);
    ck_assert_int_eq(rt_load_nff_pieces(s, "s 0 0 0 1", 9, "a", 0, NULL, NULL, NULL, 0, &b, -1, get_piece, &p),
                     RT_ERR_INVALID_ARG);
    ck_assert_int_eq(rt_load_nff_pieces(s, "s 0 0 0 1", 9, "a", 0, NULL, NULL, NULL, 0, &b, 1, NULL, &p),
                     RT_ERR_INVALID_ARG);
    /* a NULL piece: the text is read as text */
    ck_assert_int_eq(rt_load_nff_pieces(s, "s 0 0 0 1", 9, "a", 0, NULL, NULL, NULL, 0, &b, 1, get_piece, &p), RT_OK);
}
END_TEST

/* What may follow a number: a blank, a newline, a '#' (the lexer tests
 * them in one step; no other byte up to '#' nor any after it ends one),
 * read the same by the plain load and from pieces; the text is long
 * enough (48 bytes after the number) for the short reader. */
START_TEST(what_ends_a_number)
{
    int c;
    for (c = 1; c < 256; c++) {
        char text[200];
        int k, ends = c == ' ' || c == '\t' || c == '\n' || c == '\v' || c == '\f' || c == '\r' || c == '#';
        size_t len;
        pieces p;
        uint32_t g = (uint32_t)c;
        if (c >= '0' && c <= '9') {
            /* the count 3 and a digit is another count: "p 37 ..." */
            char want[64];
            len = (size_t)snprintf(text, sizeof text, "p 3%c 0 0 0 1 0 0 0 1 0.5\n%s", c,
                                   "s 0 0 0 1\n                                                              \n");
            cut_pieces(text, len, &g, &p);
            load_one(text, len, NULL, test_block, HALF_BLOCK, &out_b);
            load_one(text, len, &p, test_block + HALF_BLOCK, HALF_BLOCK, &out_a);
            assert_same(&out_a, &out_b, text);
            snprintf(want, sizeof want, "r.nff:1: 'p' expects 3%c vertices", c);
            ck_assert_msg(strstr(out_b.msg, want) != NULL, "%s", out_b.msg);
            free_pieces(&p);
        }
        if ((c >= '0' && c <= '9') || c == '.' || c == 'e' || c == 'E') continue;   /* part of the number */
        for (k = 0; k < 2; k++) {
            /* after the vertex count, and after the last number */
            len = (size_t)snprintf(text, sizeof text, "p 3%c0 0 0 1 0 0 0 1 0.5%c\n%s", k ? ' ' : c, k ? c : ' ',
                                   "s 0 0 0 1\n                                                              \n");
            cut_pieces(text, len, &g, &p);
            load_one(text, len, NULL, test_block, HALF_BLOCK, &out_b);
            load_one(text, len, &p, test_block + HALF_BLOCK, HALF_BLOCK, &out_a);
            assert_same(&out_a, &out_b, text);
            /* a '#' after the count makes the vertices a comment */
            ck_assert_msg((out_b.e == RT_OK) == (ends && (k || c != '#')), "byte 0x%02x: %s", (unsigned)c, out_b.msg);
            if (!out_b.e) ck_assert_uint_eq(out_b.counts.triangles, 1);
            else ck_assert_msg(strstr(out_b.msg, "r.nff:1: 'p' expects") != NULL, "byte 0x%02x: %s", (unsigned)c, out_b.msg);
            free_pieces(&p);
        }
    }
}
END_TEST

/* ---- the tools: wt_nff_read_parallel on 1, 2 and 3 threads */

typedef struct {
    const char *text;
    size_t len;
    unsigned char *mem;
    size_t bytes;
    outcome *r;
    int32_t pieces_seen;
} tools_job;

static int tools_load(void *ctx, int32_t n, rt_nff_piece_fn get, void *ud)
{
    tools_job *j = ctx;
    rt_capacity b;
    rt_scene *s;
    size_t used;
    rt_nff_capacity_bound(j->text, j->len, &b);
    ck_assert_int_eq(rt_scene_init(j->mem, j->bytes, &b, &s), RT_OK);
    j->pieces_seen = n;
    j->r->e = rt_load_nff_pieces(s, j->text, j->len, "big.nff", 0, &j->r->cam, &j->r->info, NULL, 0, &b, n, get, ud);
    snprintf(j->r->msg, sizeof j->r->msg, "%s", j->r->e ? rt_scene_last_error(s) : "");
    rt_scene_counts(s, &j->r->counts, &used);
    if (!j->r->e) {
        rt_settings st;
        rt_image img = {RES_W, RES_H, j->r->px};
        ck_assert_int_eq(rt_scene_commit(s), RT_OK);
        rt_settings_default(&st);
        ck_assert_int_eq(rt_render(s, &j->r->cam, &st, &img, NULL), RT_OK);
    }
    return j->r->e ? -1 : 0;
}

START_TEST(threads_give_the_same_scene)
{
    static outcome r[3];
    int bad;
    for (bad = -1; bad <= 30000; bad += 30001) {
        size_t len;
        char *text = terrain(32000, bad, &len);   /* 2.7 MB: several pieces */
        rt_capacity b;
        tools_job j;
        int32_t t;
        ck_assert_uint_gt(len, (size_t)2 << 20);
        rt_nff_capacity_bound(text, len, &b);
        j.text = text;
        j.len = len;
        j.bytes = rt_scene_bytes(&b);
        j.mem = malloc(j.bytes);
        ck_assert_ptr_nonnull(j.mem);
        for (t = 1; t <= 3; t++) {
            j.r = &r[t - 1];
            ck_assert_int_eq(wt_nff_read_parallel(text, len, t, tools_load, &j), bad < 0 ? 0 : -1);
            if (t == 1) ck_assert_int_eq(j.pieces_seen, 0);
            else ck_assert_int_gt(j.pieces_seen, 3);
        }
        assert_same(&r[1], &r[0], "2 threads");
        assert_same(&r[2], &r[0], "3 threads");
        if (bad < 0) ck_assert_uint_eq(r[0].counts.triangles, 32000);
        else {
            char want[200];
            snprintf(want, sizeof want, "big.nff:%d: 'p' expects 3 vertices, got 2", 11 + 4 * bad);
            ck_assert_str_eq(r[0].msg, want);
        }
        free(j.mem);
        free(text);
    }
}
END_TEST

static Suite *nff_pieces_suite(void)
{
    Suite *s = suite_create("nff_pieces");
    TCase *t = tcase_create("nff_pieces");
    tcase_set_timeout(t, 120);
    tcase_add_test(t, random_texts_in_pieces);
    tcase_add_test(t, broken_texts_in_pieces);
    tcase_add_test(t, error_in_a_late_piece);
    tcase_add_test(t, records_are_what_is_added);
    tcase_add_test(t, bad_arguments);
    tcase_add_test(t, what_ends_a_number);
    tcase_add_test(t, threads_give_the_same_scene);
    suite_add_tcase(s, t);
    return s;
}

RUN_SUITE(nff_pieces_suite)
