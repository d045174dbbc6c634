/* cases.h -- the six stability experiments of docs/stability.md, shared by
 * the matrix tool (tools/stability/stability.c, which prints the tables)
 * and the unit test (tests/check_stability.c, which asserts them).  Each
 * experiment returns failure counts; the expectation each count is judged
 * against comes from an independent reference (a scale-1 render, a
 * double-precision root, the topology of a closed mesh, a formula). */
#ifndef STAB_CASES_H
#define STAB_CASES_H

#include <stddef.h>
#include <stdint.h>
#include "whitted.h"

/* A scene in a malloc'd block (the tools layer may allocate). */
typedef struct { void *mem; rt_scene *s; } stab_scene;
int stab_scene_new(stab_scene *ss, const rt_capacity *cap);
void stab_scene_free(stab_scene *ss);
/* Pixels with a NaN or infinite channel. */
long stab_nonfinite(const float *rgb, long pixels);

/* ---- case 1: self-intersection (acne) and light leaks across scales */
typedef struct {
    double scale, shift;
    double zoom;         /* eye this many times farther, same framing (0 or 1: none) */
    int quantize;        /* the reference for a moved scene: its float grid, moved back */
    int tri_floor;       /* the floor as two triangles 120 wide instead of a plane: hit points
                            far from every vertex (barycentric error of the vertices, not of p) */
} stab_acne_cond;
typedef struct {
    long compared;       /* pixels whose eye ray hit the same object as at scale 1 */
    long silhouette;     /* pixels that hit another object (float quantisation of edges) */
    long acne;           /* darker than the scale-1 image: false self-shadowing */
    long leaks;          /* brighter: a shadow or reflection lost */
    long edge;           /* changed, but to a colour a neighbouring reference pixel has:
                            a shadow or reflection edge moved by under a pixel */
    long nonfinite;
} stab_acne_result;
#define STAB_ACNE_TOL 0.04f  /* linear-radiance difference that counts as a changed pixel */
/* Spheres, an icosphere and a cube on a plane, a point light, all
 * coordinates p -> scale * p + shift; renders w x h into rgb (w*h*3) and
 * the object id under each pixel into ids (w*h).  mode is RT_EPS_*. */
int stab_acne_render(const stab_acne_cond *c, int mode, float eps, int w, int h, float *rgb, int32_t *ids);
/* The listed conditions (the tool's rows, the test's loop); at most max. */
int stab_acne_conditions(stab_acne_cond *c, int max);
/* The condition a render at c is compared with: the scale-1 scene seen
 * the same way, or for a moved scene its own float grid moved back. */
void stab_acne_reference(const stab_acne_cond *c, stab_acne_cond *ref);
/* Compares w x h img to the reference; mask (may be NULL, w*h bytes) gets
 * 0 same, 1 acne, 2 leak, 3 silhouette, 4 edge moved. */
void stab_acne_compare(const float *ref, const int32_t *ref_ids, const float *img, const int32_t *ids,
                       int w, int h, stab_acne_result *r, unsigned char *mask);

/* ---- case 2: ray/sphere precision in float */
#define STAB_SPHERE_STABLE 0
#define STAB_SPHERE_NAIVE 1
/* Width of the rim, in units of D eps, that no float method can judge:
 * o - c alone is rounded to half an ULP of D. */
#define STAB_SPHERE_RIM 2.0
typedef struct {
    long rays;
    long ref_hits;       /* rays that clearly hit (impact parameter < 0.999 r) */
    long lost;           /* ...that the kernel missed */
    long lost_inner;     /* ...of those, inside the disc float can resolve:
                            impact parameter < r (1 - STAB_SPHERE_RIM (D / r) eps) */
    long false_hits;     /* clear misses (> 1.001 r) the kernel hit */
    double max_terr;     /* largest |t - t_ref| / r over kept hits */
} stab_sphere_result;
/* n rays from points near the origin to unit spheres at distance
 * ratio * r in random directions, aimed at random points of the disc. */
void stab_sphere_precision(double ratio, int method, long n, uint32_t seed, stab_sphere_result *out);
/* One ray of that experiment aimed at disc point (ax, ay) in units of r:
 * 1 hit, 0 miss for the kernel; *ref the double-precision answer
 * (1 hit, 0 miss, -1 grazing). */
int stab_sphere_probe(double ratio, int method, double ax, double ay, int *ref);

/* ---- case 3: cracks between triangles */
#define STAB_TRI_WATERTIGHT 0
#define STAB_TRI_MT 1
#define STAB_MESH_ICOSPHERE 0
#define STAB_MESH_UVSPHERE 1
#define STAB_MESH_CUBE 2
#define STAB_MESH_FAR_ICOSPHERE 3  /* the icosphere centred at (1e3, 1e3, 1e3) */
#define STAB_MESH_COUNT 4
const char *stab_mesh_name(int mesh);
typedef struct {
    long rays, leaks;    /* leak: a ray from inside the closed mesh hit no triangle */
    long vertex_rays, vertex_leaks, edge_rays, edge_leaks;
} stab_crack_result;
/* leak_dirs (may be NULL) receives up to max_dirs unit directions (from the
 * centre to the aimed point) of leaked rays, 3 floats each. */
int stab_cracks(int mesh, int method, long n, uint32_t seed, stab_crack_result *out, float *leak_dirs,
                long max_dirs);
/* The SPD teapot (not closed): rays from its eye at points of interior
 * (two-triangle) edges that are not silhouettes seen from there; a leak
 * is neither triangle hit.  -1 if the file cannot be read. */
int stab_teapot_cracks(const char *path, int method, long *edges, long *rays, long *leaks);

/* ---- case 4: refraction edge cases */
typedef struct {
    const char *name;
    long nonfinite;      /* NaN/Inf in R, T or the refracted direction (or pixels) */
    double worst;        /* the condition's error measure; furnace: brightest pixel - 1 */
    double loss;         /* furnace: 1 - darkest pixel (weight dropped by depth and cutoff) */
    uint64_t refracted;  /* furnace: refraction rays traced (the glass was really crossed) */
    int ok;              /* meets the documented expectation */
} stab_row;
/* Fresnel and Snell at angles around the critical angle and at grazing
 * incidence; rows[] filled, count returned (at most max). */
int stab_refraction_rows(int fresnel, stab_row *rows, int max);
/* White-furnace renders (background 1, no lights, lossless glass):
 * every pixel must come back <= 1 and close to 1. */
int stab_furnace_rows(int fresnel, stab_row *rows, int max);

/* ---- case 5: deep ray trees */
#define STAB_DEEP_MIRRORS 0      /* two perfect facing mirrors: one child per hit */
#define STAB_DEEP_SPLITTERS 1    /* two facing half mirrors (kr = kt = 0.5, ior 1): two children */
#define STAB_DEEP_BUILTIN 2      /* rt_load_builtin("mirrors"): mirrors plus a glass sphere */
typedef struct {
    int depth;
    rt_stats st;
    long nonfinite;
    uint64_t predicted;  /* predicted reflection + refraction rays, 0 if no closed form */
    size_t bytes_used;   /* rt_scene_counts: the scene does not grow with depth */
} stab_deep_row;
int stab_deep(int scene, int depth, int w, int h, stab_deep_row *row);

/* ---- case 6: degenerate geometry and values */
typedef struct {
    const char *input;   /* what was given */
    const char *expect;  /* the documented result */
    char got[96];        /* what happened */
    int ok;
} stab_probe;
/* Runs every probe; fills at most max, returns how many. */
int stab_degenerate(stab_probe *p, int max);

/* ---- case 7: scenes far from the origin */
typedef struct {
    long pixels;
    long differ;         /* pixels with any channel different from the reference */
    long visible;        /* ...by more than 1/255 */
    long nonfinite;
    float worst;         /* largest channel difference */
    long dropped;        /* primitives float made degenerate at D (in either scene), left out of both */
} stab_far_result;
/* The SPD file at path made unit-sized and moved by (move, move, move),
 * as NFF text (malloc'd; back = 1: the same floats moved back to the
 * origin, the reference); NULL if it cannot be read. */
char *stab_far_nff(const char *text, size_t len, double move, int back, size_t *out_len);
/* Renders both (w x h, default settings, the file's camera) and compares. */
int stab_far(const char *path, double move, int w, int h, stab_far_result *r);

#endif
