/* stability.c -- the stability matrix: runs the six experiments of
 * tools/stability/cases.h with every method, writes docs/stability.md (one
 * table per case, methods x conditions, failure counts) and small PNGs of
 * the failures into a picture directory.
 *   stability docs/stability.md docs/stability */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "whitted.h"
#include "whitted_tools.h"
#include "cases.h"
#include "mesh.h"

#define AW 96
#define AH 64
#define ZOOM 2

static const char *pic_dir = "docs/stability";

/* ---- pictures: a canvas of panels, linear RGB */
typedef struct { int w, h; float *px; } canvas;

static int canvas_new(canvas *c, int w, int h, float grey)
{
    int i;
    c->w = w; c->h = h;
    c->px = malloc((size_t)w * h * 3 * sizeof *c->px);
    if (!c->px) return -1;
    for (i = 0; i < w * h * 3; i++) c->px[i] = grey;
    return 0;
}

static void put(canvas *c, int x, int y, float r, float g, float b)
{
    float *p;
    if (x < 0 || y < 0 || x >= c->w || y >= c->h) return;
    p = c->px + 3 * ((size_t)y * c->w + x);
    p[0] = r; p[1] = g; p[2] = b;
}

static int canvas_write(canvas *c, const char *name)
{
    char path[512], err[256];
    rt_image img;
    img.width = c->w; img.height = c->h; img.pixels = c->px;
    snprintf(path, sizeof path, "%s/%s", pic_dir, name);
    if (wt_image_write(&img, path, err, sizeof err) != 0) { fprintf(stderr, "stability: %s\n", err); return -1; }
    return 0;
}

/* A render at (x0, y0), ZOOM times, failures tinted: acne red, leak cyan. */
static void blit(canvas *c, int x0, int y0, const float *rgb, const unsigned char *mask)
{
    int x, y, i, j;
    for (y = 0; y < AH; y++)
        for (x = 0; x < AW; x++) {
            const float *p = rgb + 3 * (y * AW + x);
            float r = p[0], g = p[1], b = p[2];
            if (mask && mask[y * AW + x] == 1) { r = 1; g = 0.02f; b = 0.02f; }
            if (mask && mask[y * AW + x] == 2) { r = 0.0f; g = 0.9f; b = 1; }
            if (mask && mask[y * AW + x] == 4) { r = 1; g = 0.85f; b = 0.0f; }
            for (j = 0; j < ZOOM; j++)
                for (i = 0; i < ZOOM; i++) put(c, x0 + ZOOM * x + i, y0 + ZOOM * y + j, r, g, b);
        }
}

/* ---- case 1 */
static const int eps_modes[3] = {RT_EPS_OFFSET, RT_EPS_FIXED, RT_EPS_RELATIVE};
static const char *eps_names[3] = {"ULP offset (default)", "fixed 1e-4", "relative 1e-4"};

static void cond_name(const stab_acne_cond *c, char *out, size_t n)
{
    if (c->shift != 0) snprintf(out, n, "scale %g, moved by %g", c->scale, c->shift);
    else if (c->zoom > 1) snprintf(out, n, "scale %g, eye %gx farther", c->scale, c->zoom);
    else snprintf(out, n, "scale %g", c->scale);
    if (c->tri_floor) snprintf(out + strlen(out), n - strlen(out), ", floor of 2 triangles");
}

static int case_acne(FILE *md, long *default_failures)
{
    stab_acne_cond conds[24], extra = {1, 1e5, 0, 0, 0};
    static float ref[AW * AH * 3], img[AW * AH * 3], keep[3][4][AW * AH * 3];
    static int32_t rid[AW * AH], id[AW * AH];
    static unsigned char mask[AW * AH], kmask[3][4][AW * AH];
    int n = stab_acne_conditions(conds, 23), i, m, strip[3], ns = 0;
    canvas cv;
    conds[n++] = extra;
    fprintf(md, "## 1. Self-intersection (acne) and light leaks across scales\n\n"
                "Two spheres (one a mirror), an icosphere of 320 triangles and a cube on a plane (or on a floor of "
                "two triangles 120 wide), one point light "
                "without falloff, %dx%d pixels, depth 3, rendered with every coordinate mapped to "
                "`scale * p + shift`.  Lighting does not depend on scale, so every render is compared with the "
                "scale-1 render (for a moved scene: the same float grid moved back to the origin, so float "
                "quantisation of the geometry itself is not counted).  Counted: pixels whose eye ray hit the same "
                "object but whose colour changed by more than %.2f - *darker* = acne (false self-shadowing, or a "
                "reflection ray hitting its own surface), *brighter* = a leak (a contact shadow or reflection "
                "skipped).  A changed pixel whose new colour a neighbouring reference pixel has is a shadow or "
                "reflection edge that moved by under a pixel, not acne or a leak; those are counted apart, in "
                "brackets.  Cells: darker / brighter (edge moved) pixels of %d.  The references themselves are checked against "
                "a fixed epsilon of 1e-4 x scale (the test does this).\n\n",
            AW, AH, (double)STAB_ACNE_TOL, AW * AH);
    fprintf(md, "| condition | %s | %s | %s |\n|---|---|---|---|\n", eps_names[0], eps_names[1], eps_names[2]);
    *default_failures = 0;
    for (i = 0; i < n; i++) {
        stab_acne_cond rc;
        char name[96];
        int pick = -1;
        stab_acne_reference(&conds[i], &rc);
        if (stab_acne_render(&rc, RT_EPS_OFFSET, 0, AW, AH, ref, rid) < 0) return -1;
        cond_name(&conds[i], name, sizeof name);
        fprintf(md, "| %s%s |", i == n - 1 ? "*" : "", name);
        if ((conds[i].scale == 1e-4 && !conds[i].tri_floor) || conds[i].scale == 1e6 || i == n - 1)
            pick = ns < 3 ? ns++ : -1;
        if (pick >= 0) { strip[pick] = i; memcpy(keep[pick][0], ref, sizeof ref); memset(kmask[pick][0], 0, sizeof mask); }
        for (m = 0; m < 3; m++) {
            stab_acne_result r;
            if (stab_acne_render(&conds[i], eps_modes[m], 1e-4f, AW, AH, img, id) < 0) return -1;
            stab_acne_compare(ref, rid, img, id, AW, AH, &r, mask);
            fprintf(md, " %s%ld / %ld%s (%ld)%s |", r.acne + r.leaks ? "**" : "", r.acne, r.leaks, r.acne + r.leaks ? "**" : "",
                    r.edge, r.nonfinite ? " NaN!" : "");
            if (m == 0 && i < n - 1) *default_failures += r.acne + r.leaks + r.nonfinite;
            if (pick >= 0) { memcpy(keep[pick][m + 1], img, sizeof img); memcpy(kmask[pick][m + 1], mask, sizeof mask); }
        }
        fprintf(md, "\n");
    }
    fprintf(md, "\nReading it: a fixed tMin of 1e-4 spans the whole 1e-4 scene (contact shadows and nearby "
                "reflections skipped) and is smaller than the float error of hit points from scale 1e4 on (acne).  "
                "The relative tMin, 1e-4 max(1, |p|), is floored at 1e-4 absolute and so leaks in the small scene "
                "like the fixed one; it holds where the scene is about as large as its coordinates.  The offset "
                "holds everywhere listed because it scales with the coordinates themselves and starts from a "
                "point on the surface.  The moved scenes (scale 100 and scale 1, moved by 1e5) are 4 or more "
                "extents from the origin, so `rt_scene_commit` re-centres them exactly (src/recentre.c, case 7): "
                "they are traced in coordinates as small as at the origin, and every method holds there.  Before "
                "that, the fixed tMin had acne on the scale-100 row (239 pixels) and every method failed on the "
                "scale-1 row (ULP offset 15 / 7, fixed 272 / 0, relative 67 / 206), where float spacing at 1e5 "
                "is 2^-7, 7 bits across the object; the scale-10000 scene moved by 1e5 is not 4 extents away "
                "and is not moved.\n");
    fprintf(md, "\n\\* Not a listed condition, shown to mark where float itself ended before re-centring: a "
                "scene 5 units wide moved 1e5 from the origin.\n\n");
    /* the strip: rows = conditions, columns = reference and the methods */
    if (canvas_new(&cv, 4 * (AW * ZOOM + 6) + 6, ns * (AH * ZOOM + 6) + 6, 0.02f) < 0) return -1;
    for (i = 0; i < ns; i++)
        for (m = 0; m < 4; m++)
            blit(&cv, 6 + m * (AW * ZOOM + 6), 6 + i * (AH * ZOOM + 6), keep[i][m], m ? kmask[i][m] : NULL);
    canvas_write(&cv, "acne.png");
    free(cv.px);
    fprintf(md, "![acne strip](stability/acne.png)\n\n"
                "Columns: reference, then %s, %s, %s.  Rows:", eps_names[0], eps_names[1], eps_names[2]);
    for (i = 0; i < ns; i++) {
        char name[96];
        cond_name(&conds[strip[i]], name, sizeof name);
        fprintf(md, " %s%s", name, i + 1 < ns ? ";" : ".");
    }
    fprintf(md, "  Red: darker than the reference (acne); cyan: brighter (leak); yellow: an edge moved by under a pixel.\n\n");
    return 0;
}

/* ---- case 2 */
static int case_sphere(FILE *md, long *default_failures)
{
    static const double ratios[6] = {1e2, 1e3, 1e4, 1e5, 1e6, 1e7};
    const char *names[2] = {"stable (Haines et al. 2019, default)", "naive quadratic"};
    int i, m, x, y;
    const int P = 64;
    canvas cv;
    fprintf(md, "## 2. Ray/sphere precision in float\n\n"
                "200000 rays per cell from random points of [-1, 1]^3 to a unit sphere D away in a random "
                "direction, aimed at random points of its disc (impact parameter up to 1.2 r); kernels called "
                "directly.  The reference is the impact parameter of the very same float ray, computed in double "
                "(|f x d| / |d|).  *Lost*: clear hits (< 0.999 r) the kernel missed; in brackets those inside the "
                "disc float can resolve at all, impact parameter < r (1 - %g (D/r) eps) - the rim outside it is "
                "as wide as the rounding of `o - c` itself, and at D/r = 1e7 it covers the whole sphere "
                "(ulp(1e7) = 1 = r).  *False*: clear misses (> 1.001 r) reported as hits.  *t err*: largest "
                "|t - t_ref| / r over kept hits.\n\n",
            STAB_SPHERE_RIM);
    fprintf(md, "| D / r | clear hits | %s lost (resolvable) / false / t err | %s lost (resolvable) / false / t err |\n"
                "|---|---|---|---|\n", names[0], names[1]);
    *default_failures = 0;
    for (i = 0; i < 6; i++) {
        stab_sphere_result r[2];
        for (m = 0; m < 2; m++) stab_sphere_precision(ratios[i], m, 200000, 7, &r[m]);
        fprintf(md, "| %g | %ld |", ratios[i], r[0].ref_hits);
        for (m = 0; m < 2; m++)
            fprintf(md, " %s%ld (%ld)%s / %ld / %.3g |", r[m].lost_inner ? "**" : "", r[m].lost, r[m].lost_inner,
                    r[m].lost_inner ? "**" : "", r[m].false_hits, r[m].max_terr);
        fprintf(md, "\n");
        *default_failures += r[0].lost_inner;
    }
    fprintf(md, "\nReading it: the naive form loses hits from D/r = 1e3 on and most of the disc by 1e4, "
                "and its t is then off by more than the radius; the stable form loses nothing inside the "
                "resolvable disc at any ratio - its only losses (from 1e5 on) lie in the rim band, where even the "
                "inputs do not decide the answer in float.\n");
    /* the picture: each panel is the disc seen along the ray, one ray per texel */
    if (canvas_new(&cv, 6 * (P * 2 + 6) + 6, 2 * (P * 2 + 6) + 6, 0.02f) < 0) return -1;
    for (m = 0; m < 2; m++)
        for (i = 0; i < 6; i++)
            for (y = 0; y < P; y++)
                for (x = 0; x < P; x++) {
                    int ref, got = stab_sphere_probe(ratios[i], m, 1.25 * (2.0 * (x + 0.5) / P - 1), 1.25 * (2.0 * (y + 0.5) / P - 1), &ref);
                    float r = 0.05f, g = 0.05f, b = 0.08f;
                    int j, k;
                    if (ref == 1 && got) r = g = b = 0.8f;
                    else if (ref == 1) { r = 1; g = 0.02f; b = 0.02f; }
                    else if (ref == 0 && got) { r = 1; g = 0.8f; b = 0; }
                    else if (ref == -1) r = g = b = 0.3f;
                    for (j = 0; j < 2; j++)
                        for (k = 0; k < 2; k++) put(&cv, 6 + i * (2 * P + 6) + 2 * x + k, 6 + m * (2 * P + 6) + 2 * y + j, r, g, b);
                }
    canvas_write(&cv, "sphere.png");
    free(cv.px);
    fprintf(md, "\n![sphere strip](stability/sphere.png)\n\n"
                "The disc of the sphere as %dx%d rays see it, D/r = 1e2 ... 1e7 left to right; top row the "
                "stable kernel, bottom row the naive one.  Grey: hit; red: hit lost; yellow: false hit; dark grey "
                "ring: within 0.001 r of the rim (not judged).\n\n", P, P);
    return 0;
}

/* ---- case 3 */

/* A perspective view from the icosphere's centre towards one of its
 * vertices: its edges in grey, aimed points that leaked in red, so the
 * leaks are seen to sit exactly on edges and vertices. */
static void crack_view(canvas *c, int x0, int y0, int size, const float *dirs, long nd)
{
    stab_mesh m;
    rt_vec3 zero = {0, 0, 0};
    double a[3], u[3], w[3], l, f = 0.5 * size / tan(14.0 * 3.14159265 / 180.0);
    long k;
    int e, x, y;
    for (y = 0; y < size; y++)
        for (x = 0; x < size; x++) put(c, x0 + x, y0 + y, 0.05f, 0.05f, 0.07f);
    if (stab_mesh_icosphere(&m, 3, zero, 1.0f) < 0) return;
    a[0] = m.v[7].x; a[1] = m.v[7].y; a[2] = m.v[7].z;
    l = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    a[0] /= l; a[1] /= l; a[2] /= l;
    u[0] = a[2]; u[1] = 0; u[2] = -a[0];
    l = sqrt(u[0] * u[0] + u[2] * u[2]);
    u[0] /= l; u[2] /= l;
    w[0] = a[1] * u[2] - a[2] * u[1]; w[1] = a[2] * u[0] - a[0] * u[2]; w[2] = a[0] * u[1] - a[1] * u[0];
#define PROJ(dx, dy, dz, px, py) do { double z_ = (dx) * a[0] + (dy) * a[1] + (dz) * a[2]; \
        px = z_ > 0.2 ? (int)(0.5 * size + f * ((dx) * u[0] + (dy) * u[1] + (dz) * u[2]) / z_) : -1; \
        py = z_ > 0.2 ? (int)(0.5 * size - f * ((dx) * w[0] + (dy) * w[1] + (dz) * w[2]) / z_) : -1; } while (0)
    for (e = 0; e < m.ne; e++) {
        rt_vec3 p = m.v[m.e[e][0]], q = m.v[m.e[e][1]];
        int t;
        for (t = 0; t <= 400; t++) {
            double s_ = t / 400.0;
            int px, py;
            PROJ(p.x + s_ * (q.x - p.x), p.y + s_ * (q.y - p.y), p.z + s_ * (q.z - p.z), px, py);
            if (px >= 0 && px < size && py >= 0 && py < size) put(c, x0 + px, y0 + py, 0.35f, 0.35f, 0.4f);
        }
    }
    for (k = 0; k < nd; k++) {
        int px, py, i, j;
        PROJ(dirs[3 * k], dirs[3 * k + 1], dirs[3 * k + 2], px, py);
        for (j = -1; j <= 1; j++)
            for (i = -1; i <= 1; i++)
                if (px >= 0 && px + i >= 0 && px + i < size && py + j >= 0 && py + j < size)
                    put(c, x0 + px + i, y0 + py + j, 1, 0.05f, 0.02f);
    }
#undef PROJ
    stab_mesh_free(&m);
}

static int case_cracks(FILE *md, long *default_failures)
{
    const long N = 1000000, MAXD = 200000;
    const char *names[2] = {"watertight (Woop et al. 2013, default)", "Moeller-Trumbore"};
    float *dirs = malloc((size_t)MAXD * 3 * sizeof *dirs);
    long nd[2] = {0, 0}, e, rays, leaks;
    int mesh, m;
    canvas cv;
    char path[1024];
    const char *sd = getenv("WHITTED_SCENES");
    if (!dirs) return -1;
    fprintf(md, "## 3. Cracks between triangles\n\n"
                "%ld rays per cell from inside a closed indexed mesh (a quarter from its centre, the rest from "
                "random points within half its radius), half aimed exactly at a vertex, half at a point of an "
                "edge (random, or its midpoint); kernels called directly on the triangles around the aimed "
                "vertex or edge.  A closed surface lets no ray out: a ray that hits none of them went through a "
                "crack.  Cells: leaks per million rays (vertex rays / edge rays).\n\n", N);
    fprintf(md, "| mesh | %s | %s |\n|---|---|---|\n", names[0], names[1]);
    *default_failures = 0;
    if (canvas_new(&cv, 2 * (360 + 6) + 6, 360 + 12, 0.02f) < 0) { free(dirs); return -1; }
    for (mesh = 0; mesh < STAB_MESH_COUNT; mesh++) {
        fprintf(md, "| %s |", stab_mesh_name(mesh));
        for (m = 0; m < 2; m++) {
            stab_crack_result r;
            long got = 0;
            float *dd = mesh == STAB_MESH_ICOSPHERE ? dirs : NULL;
            if (stab_cracks(mesh, m, N, 11, &r, dd, MAXD) < 0) { free(dirs); free(cv.px); return -1; }
            if (dd) {
                got = r.leaks < MAXD ? r.leaks : MAXD;
                nd[m] = got;
                crack_view(&cv, 6 + (1 - m) * (360 + 6), 6, 360, dirs, got);
            }
            fprintf(md, " %s%.0f%s (%.0f / %.0f) |", r.leaks ? "**" : "", 1e6 * r.leaks / (double)r.rays, r.leaks ? "**" : "",
                    1e6 * r.vertex_leaks / (double)r.vertex_rays, 1e6 * r.edge_leaks / (double)r.edge_rays);
            if (m == 0) *default_failures += r.leaks;
        }
        fprintf(md, "\n");
    }
    canvas_write(&cv, "cracks.png");
    free(cv.px);
    snprintf(path, sizeof path, "%s/spd/teapot.nff", sd ? sd : "scenes");
    fprintf(md, "\nThe SPD teapot (`teapot.nff`) is not closed (its patches meet the rim and the floor with gaps), "
                "so it is judged on its interior edges only: edges shared by exactly two triangles (vertices "
                "welded by exact bits) that are not silhouettes seen from the file's eye, and 7 rays from the eye "
                "to points strictly inside each; a leak is a ray that hits neither triangle.\n\n"
                "| teapot | edges | rays | %s | %s |\n|---|---|---|---|---|\n| interior edges |", names[0], names[1]);
    for (m = 0; m < 2; m++) {
        if (stab_teapot_cracks(path, m, &e, &rays, &leaks) < 0) { fprintf(md, " (teapot not found) |"); continue; }
        if (m == 0) fprintf(md, " %ld | %ld |", e, rays);
        fprintf(md, " %s%ld leaks (%.0f per million)%s |", leaks ? "**" : "", leaks, 1e6 * leaks / (double)rays, leaks ? "**" : "");
        if (m == 0) *default_failures += leaks;
    }
    fprintf(md, "\n\n![crack map](stability/cracks.png)\n\n"
                "The icosphere seen from its centre (a 28 degree view around one vertex; grey: its edges): left "
                "Moeller-Trumbore (%ld leaks over the whole sphere), right watertight (%ld).  Each red dot is an "
                "aimed vertex or edge point that let a ray out: the leaks sit exactly on the shared edges and "
                "vertices, the places where both neighbours round their barycentrics the wrong way.\n\n", nd[1], nd[0]);
    free(dirs);
    return 0;
}

/* ---- case 4 */
static int case_refraction(FILE *md)
{
    stab_row a[16], b[16];
    int n, i;
    fprintf(md, "## 4. Refraction edge cases\n\n"
                "`rti_optics_refract`, `rti_optics_schlick`, `rti_optics_fresnel_exact` at glass (1.5) / air.  A row is OK when "
                "no value is NaN/Inf, R is in [0, 1], refraction happens below the critical angle and not above "
                "it, R = 1 (so T = 1 - R = 0) whenever it does not, and the refracted direction is unit length and "
                "on the far side.  *err*: largest Snell residual |n1 sin i - n2 sin t| and, for the exact "
                "equations, |R - R_ref| against Fresnel's sine/tangent laws in double.\n\n"
                "| incidence | Schlick: ok / NaN / err | exact: ok / NaN / err |\n|---|---|---|\n");
    n = stab_refraction_rows(RT_FRESNEL_SCHLICK, a, 16);
    stab_refraction_rows(RT_FRESNEL_EXACT, b, 16);
    for (i = 0; i < n; i++)
        fprintf(md, "| %s | %s / %ld / %.2g | %s / %ld / %.2g |\n", a[i].name, a[i].ok ? "ok" : "**FAIL**", a[i].nonfinite,
                a[i].worst, b[i].ok ? "ok" : "**FAIL**", b[i].nonfinite, b[i].worst);
    fprintf(md, "\nWhite furnace: background 1, no lights, no ambient, lossless glass (kt 1, ior 1.5, Fresnel "
                "split), depth 16, cutoff 1e-4, 48x36 pixels.  Every pixel is the weight of the paths that escape, "
                "so it must not exceed 1 (R + T = 1 at each interface); it falls short by what the depth limit "
                "and cutoff drop.  Nested bodies are shaded without a medium stack: each interface uses the "
                "ior of the object hit against air (documented), which changes paths but not the energy balance.  "
                "Cells: created (max pixel - 1) / dropped (1 - min pixel) / NaN pixels / refraction rays.\n\n"
                "| scene | Schlick | exact |\n|---|---|---|\n");
    n = stab_furnace_rows(RT_FRESNEL_SCHLICK, a, 16);
    stab_furnace_rows(RT_FRESNEL_EXACT, b, 16);
    for (i = 0; i < n; i++)
        fprintf(md, "| %s | %s%.1e / %.1e / %ld / %llu | %s%.1e / %.1e / %ld / %llu |\n", a[i].name, a[i].ok ? "" : "**FAIL** ",
                a[i].worst > 0 ? a[i].worst : 0.0, a[i].loss, a[i].nonfinite, (unsigned long long)a[i].refracted,
                b[i].ok ? "" : "**FAIL** ", b[i].worst > 0 ? b[i].worst : 0.0, b[i].loss, b[i].nonfinite,
                (unsigned long long)b[i].refracted);
    fprintf(md, "\n");
    return 0;
}

/* ---- case 5 */
/* Resident set now, KiB (Linux /proc; -1 elsewhere). */
static long rss_kb(void)
{
    FILE *f = fopen("/proc/self/statm", "r");
    long size, res;
    if (!f) return -1;
    if (fscanf(f, "%ld %ld", &size, &res) != 2) res = -1;
    fclose(f);
    return res < 0 ? -1 : res * 4;
}

static int case_deep(FILE *md)
{
    static const char *names[3] = {"two mirrors", "two half mirrors", "built-in `mirrors`"};
    int d, k;
    long rss0 = 0, rss1;
    uint64_t prev[3] = {0, 0, 0};
    fprintf(md, "## 5. Deep ray trees\n\n"
                "32x24 pixels, cutoff 0 (every ray spawned), depth 1 ... %d.  *Two mirrors*: perfect facing "
                "mirrors, every eye ray meets one - one child per hit, theory 1 + D rays per pixel.  *Two half "
                "mirrors*: kr = kt = 0.5, ior 1 - two children per hit, one leaves at once, theory 1 + 2D rays "
                "per pixel and a stack of exactly D + 1 (one waiting sibling per level).  *Built-in mirrors*: "
                "facing mirrors with a glass sphere and a floor, no closed form.  Cells: secondary rays "
                "(theory) / max stack / NaN pixels; growth = secondary rays over those of the previous row.\n\n"
                "| depth | %s | %s | %s | growth (built-in) |\n|---|---|---|---|---|\n", RT_MAX_DEPTH, names[0], names[1], names[2]);
    for (d = 1; d <= RT_MAX_DEPTH; d *= 2) {
        fprintf(md, "| %d |", d);
        for (k = 0; k < 3; k++) {
            stab_deep_row r;
            uint64_t sec;
            if (stab_deep(k, d, 32, 24, &r) < 0) return -1;
            sec = r.st.reflection_rays + r.st.refraction_rays;
            if (k < 2) fprintf(md, " %llu (%llu) / %llu / %ld |", (unsigned long long)sec, (unsigned long long)r.predicted,
                               (unsigned long long)r.st.max_stack, r.nonfinite);
            else {
                fprintf(md, " %llu / %llu / %ld | %s%.2f |", (unsigned long long)sec, (unsigned long long)r.st.max_stack,
                        r.nonfinite, prev[k] ? "x" : "", prev[k] ? (double)sec / (double)prev[k] : 0.0);
            }
            prev[k] = sec;
            if (d == 1 && k == 2) rss0 = rss_kb();
        }
        fprintf(md, "\n");
    }
    rss1 = rss_kb();
    fprintf(md, "\nMemory: the shading stack is a fixed array of RT_MAX_DEPTH + 2 entries on the C stack and the "
                "scene block does not change with depth; the process's resident set was %ld KiB after the depth-1 "
                "renders and %ld KiB after the depth-%d ones.  The test checks the closed forms and the stack bound at every depth 1 ... %d.\n\n",
            rss0, rss1, RT_MAX_DEPTH, RT_MAX_DEPTH);
    return 0;
}

/* ---- case 6 */
static int case_degenerate(FILE *md, long *fails)
{
    stab_probe p[96];
    int n = stab_degenerate(p, 96), i;
    if (n < 0) return -1;
    fprintf(md, "## 6. Degenerate geometry and values\n\n"
                "Each input must give either a clear error at the add / load / render-check call or a defined "
                "result - never a crash, hang or NaN pixel.\n\n| input | documented result | got | |\n|---|---|---|---|\n");
    *fails = 0;
    for (i = 0; i < n; i++) {
        fprintf(md, "| %s | %s | %s | %s |\n", p[i].input, p[i].expect, p[i].got, p[i].ok ? "ok" : "**FAIL**");
        if (!p[i].ok) (*fails)++;
    }
    fprintf(md, "\n");
    return 0;
}

/* ---- case 7 */
static const char *far_scenes[7] = {"balls", "gears", "mount", "rings", "teapot", "tetra", "tree"};
static int case_far(FILE *md, long *fails)
{
    static const double moves[2] = {1e3, 1e4};
    const char *dir = getenv("WHITTED_SCENES");
    int k, m;
    fprintf(md, "## 7. Scenes far from the origin\n\n"
                "The seven standard SPD scenes, each scaled by a power of two to fit a box at most 1 wide "
                "(exact), then moved by (D, D, D): every point becomes float(p / 2^k + D), and the reference is "
                "the same floats moved back, q - D (exact in float), so the two scenes hold the same shape to the "
                "bit (tools/stability/far.c).  128x128 pixels, default settings, the file's camera and lights "
                "moved with it.  At D = 1e4 float spacing is 2^-10 of the unit scene: the loader skips the "
                "polygons it makes zero-area, and other primitives it makes degenerate (a load error: cones of "
                "zero length) are left out of both scenes, counted in brackets.  Cells: pixels "
                "changed by more than 1/255 in some channel / changed at all, of 16384, and the largest channel "
                "difference.\n\n"
                "`rt_scene_commit` re-centres a scene 4 or more extents from the origin, exactly "
                "(src/recentre.c), so each moved scene is traced in the coordinates of its reference and renders "
                "bit for bit as it.  Before that (measured at the commit that added it, with the shift disabled), "
                "the moved renders changed by more than 1/255: at D = 1e3 balls 5478, gears 4580, mount 5489, "
                "rings 6056, teapot 1945, tetra 590, tree 2314 pixels (3.6-37%%), at D = 1e4 10091, 7357, 6347, "
                "10834, 3314, 555, 3861 (3.4-66%%): hit points, offsets, sphere normals and light vectors computed "
                "in coordinates 1e3-1e4 large lose what the scene's own floats still hold.\n\n"
                "| scene | D = 1e3: > 1/255 / changed / largest | D = 1e4: > 1/255 / changed / largest |\n|---|---|---|\n");
    *fails = 0;
    for (k = 0; k < 7; k++) {
        char path[512];
        snprintf(path, sizeof path, "%s/spd/%s.nff", dir ? dir : "scenes", far_scenes[k]);
        fprintf(md, "| %s |", far_scenes[k]);
        for (m = 0; m < 2; m++) {
            stab_far_result r;
            if (stab_far(path, moves[m], 128, 128, &r) != 0) return -1;
            fprintf(md, " %s%ld%s / %ld / %.2g", r.visible ? "**" : "", r.visible, r.visible ? "**" : "", r.differ,
                    (double)r.worst);
            if (r.dropped) fprintf(md, " (%ld dropped)", r.dropped);
            fprintf(md, " |");
            *fails += r.visible + r.nonfinite;
        }
        fprintf(md, "\n");
    }
    fprintf(md, "\n");
    return 0;
}

int main(int argc, char **argv)
{
    const char *out = argc > 1 ? argv[1] : "docs/stability.md";
    FILE *md;
    long f1 = 0, f2 = 0, f3 = 0, f6 = 0, f7 = 0;
    char tmp[512];
    if (argc > 2) pic_dir = argv[2];
    snprintf(tmp, sizeof tmp, "%s.tmp", out);
    md = fopen(tmp, "w");
    if (!md) { perror(tmp); return 1; }
    fprintf(md, "# Stability: where methods fail\n\n"
                "Written by `make stability` (tools/stability/stability.c; the same experiments are asserted by "
                "tests/check_stability.c in `make test`).  whitted %s.  Failure counts are **bold**.\n\n",
            rt_version_string());
    fprintf(md, "**Findings.**  The default ray-origin offset, as first written (Waechter and Binder 2019: 256 "
                "ULPs of *each* coordinate, and a fixed 1/65536 for coordinates within 1/32 of 0), failed case 1 "
                "in three places (measured on the first version of this scene): a scene 1e-4 wide lost its "
                "contact shadows (80 darker / 93 brighter pixels: 1/65536 is 15%% of that scene); scenes 1e4 and "
                "1e6 wide had acne on the floor y = 0 (129 and 26 pixels: a hit point computed as o + t d has an "
                "error of a few ULPs of the *eye's* coordinates, ~1e-3 at 1e4, far more than 1/65536 along y); "
                "and a scene 100 wide moved 1e5 from the origin lost contact shadows (9 / 11: 256 ULPs of 1e5 is "
                "2 units).  Fixed in the core: `src/hit.c` now puts every sphere, plane, polygon and cone hit "
                "back onto its surface (triangles already used barycentrics), so the error of a hit point is a "
                "few ULPs of its own largest coordinate whatever the ray's length; `src/offset.c` then offsets "
                "along the geometric normal by 2^-19 of that largest coordinate (16 to 32 of its ULPs) on every "
                "axis, with no near-origin constant.  With that, cases 1-3 show no failure at any listed "
                "condition; the weaker methods fail where the literature says.\n\n");
    if (case_acne(md, &f1) < 0 || case_sphere(md, &f2) < 0 || case_cracks(md, &f3) < 0 || case_refraction(md) < 0 ||
        case_deep(md) < 0 || case_degenerate(md, &f6) < 0 || case_far(md, &f7) < 0) {
        fprintf(stderr, "stability: an experiment failed to run\n");
        fclose(md);
        return 1;
    }
    fprintf(md, "## Summary\n\nDefault configuration (ULP offset, stable sphere, watertight triangles): %ld failing "
                "pixels in case 1, %ld lost resolvable sphere hits in case 2, %ld leaks in case 3, %ld failed "
                "probes in case 6, %ld changed pixels in case 7.\n", f1, f2, f3, f6, f7);
    fclose(md);
    if (rename(tmp, out) != 0) { perror(out); return 1; }
    printf("stability: wrote %s (default failures: case 1 %ld, case 2 %ld, case 3 %ld, case 6 %ld, case 7 %ld)\n", out,
           f1, f2, f3, f6, f7);
    return f1 + f2 + f3 + f6 + f7 ? 2 : 0;
}
