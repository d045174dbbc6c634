/* check_group.c -- rt_scene_add_group through the public API: a group of
 * meshes (a smooth textured bumpy sphere and NT small tetrahedra, enough
 * members that the group's tree has more than one level) placed by
 * instances under non-uniform scale, shear and mirroring, against the
 * same triangles baked into world space with the header's formula: hits
 * agree with the baked scene and with a brute-force double-precision
 * intersection of every baked triangle, renders agree, picking names the
 * instance, the member and the triangle; the bytes a group and its
 * instances cost; failed adds that change nothing; refit. */
#include "check_util.h"

static unsigned char block_a[16u << 20], block_b[32u << 20];

enum { GRID = 16, NT = 30 };

/* Member 0: a bumpy sphere with normals and uvs; members 1..NT: small
 * tetrahedra round it, flat, material 1 (every third 0). */
static uint32_t nv, nt;
static float pos[3 * (GRID + 1) * (GRID + 1)], nrm[3 * (GRID + 1) * (GRID + 1)], uvs[2 * (GRID + 1) * (GRID + 1)];
static uint32_t ix[6 * GRID * GRID];
static float tet[NT][12];
static const uint32_t TET_IX[12] = {0, 1, 2, 0, 3, 1, 1, 3, 2, 2, 3, 0};

static void make_meshes(void)
{
    int i, j;
    uint32_t g = 5u;
    test_bumpy_sphere(GRID, pos, nrm, uvs, ix, &nv, &nt);
    for (i = 0; i < NT; i++) {
        double a = 2 * PI * i / NT, h = 0.9 * sin(3.0 * a);
        float cx = (float)(1.6 * cos(a)), cy = (float)h, cz = (float)(1.6 * sin(a));
        for (j = 0; j < 4; j++) {
            rt_vec3 p = test_rand_point(&g, 0.25f);
            tet[i][3 * j] = cx + p.x; tet[i][3 * j + 1] = cy + p.y; tet[i][3 * j + 2] = cz + p.z;
        }
    }
}

/* The placements: rotation with non-uniform scale; a mirror (det < 0)
 * with a shear; a plain scaled translation; a mirror through a plane. */
#define NI 4
static const float XF[NI][12] = {
    {0.8f * 1.2f, -0.6f * 0.4f, 0, -2.0f, 0.6f * 1.2f, 0.8f * 0.4f, 0, 0.3f, 0, 0, 0.7f, -0.8f},
    {-0.8f, 0.25f, 0, 1.8f, 0, 0.55f, 0.15f, 0.1f, 0.1f, 0, 1.0f, 0.4f},
    {0.45f, 0, 0, 0.1f, 0, 0.45f, 0, 1.6f, 0, 0, 0.45f, -1.4f},
    {0.7f, 0, 0, 0.2f, 0, -0.4f, 0, -1.3f, 0, 0, 0.7f, 1.6f}};

static int32_t tet_material(int i) { return i % 3 ? 1 : 0; }

/* Object ids of scene a: plane 0, sphere 1, tetrahedra 2 .. NT + 1, the
 * group NT + 2, instance k NT + 3 + k (instance 1 in glass).  Scene b:
 * plane 0, then member j of placement k as mesh 1 + k (NT + 1) + j. */
#define GROUP_ID (NT + 2)
#define INST_ID(k) (NT + 3 + (k))
#define BAKED_ID(k, j) (1 + (k) * (NT + 1) + (j))

static void init_a(rt_scene **a, const float *sphere_pos, unsigned char *block, size_t bytes)
{
    rt_capacity c = {0};
    int32_t members[NT + 1];
    int k;
    memset(&c, 0, sizeof c);
    c.materials = 3; c.lights = 2; c.planes = 1; c.meshes = NT + 1; c.mesh_vertices = nv + 4 * NT;
    c.mesh_triangles = nt + 4 * NT; c.mesh_normals = nv; c.mesh_uvs = nv; c.instances = NI;
    c.groups = 1; c.group_members = NT + 1;
    ck_assert_int_eq(rt_scene_init(block, bytes, &c, a), RT_OK);
    test_add_stage(*a, -2.6f);
    ck_assert_int_eq(rt_scene_add_mesh(*a, sphere_pos, nv, nrm, uvs, ix, nt, 0, NULL, NULL), 1);
    members[0] = 1;
    for (k = 0; k < NT; k++) {
        ck_assert_int_eq(rt_scene_add_mesh(*a, tet[k], 4, NULL, NULL, TET_IX, 4, tet_material(k), NULL, NULL), 2 + k);
        members[k + 1] = 2 + k;
    }
    for (k = 0; k <= NT; k++) ck_assert_int_eq(rt_scene_set_mesh_visible(*a, 1 + k, 0), RT_OK);
    ck_assert_int_eq(rt_scene_add_group(*a, members, NT + 1), GROUP_ID);
    for (k = 0; k < NI; k++) ck_assert_int_eq(rt_scene_add_instance(*a, GROUP_ID, XF[k], k == 1 ? 2 : -1), INST_ID(k));
    ck_assert_int_eq(rt_scene_commit(*a), RT_OK);
}

/* Every baked triangle, for the brute-force reference. */
static rt_vec3 all_tri[NI * (6 * GRID * GRID + 4 * NT)][3];
static int all_obj[NI * (6 * GRID * GRID + 4 * NT)], all_prim[NI * (6 * GRID * GRID + 4 * NT)];
static int n_all;

static void bake_one(rt_scene *b, const float *p, uint32_t n, const float *normals, const float *uv,
                     const uint32_t *tri, uint32_t ntri, int32_t mat, int k, int32_t id)
{
    static float bp[3 * (GRID + 1) * (GRID + 1)], bn[3 * (GRID + 1) * (GRID + 1)];
    uint32_t i;
    for (i = 0; i < n; i++) {
        rt_vec3 q = test_xf_point(XF[k], V(p[3 * i], p[3 * i + 1], p[3 * i + 2]));
        bp[3 * i] = q.x; bp[3 * i + 1] = q.y; bp[3 * i + 2] = q.z;
        if (normals) {
            rt_vec3 m = test_xf_normal(XF[k], V(normals[3 * i], normals[3 * i + 1], normals[3 * i + 2]));
            bn[3 * i] = m.x; bn[3 * i + 1] = m.y; bn[3 * i + 2] = m.z;
        }
    }
    for (i = 0; i < ntri; i++, n_all++) {
        int c;
        for (c = 0; c < 3; c++) {
            uint32_t v = tri[3 * i + (uint32_t)c];
            all_tri[n_all][c] = V(bp[3 * v], bp[3 * v + 1], bp[3 * v + 2]);
        }
        all_obj[n_all] = id;
        all_prim[n_all] = (int)i;
    }
    ck_assert_int_eq(rt_scene_add_mesh(b, bp, n, normals ? bn : NULL, uv, tri, ntri, mat, NULL, NULL), id);
}

static void build(rt_scene **a, rt_scene **b)
{
    rt_capacity c = {0};
    int k, j;
    make_meshes();
    init_a(a, pos, block_a, sizeof block_a);
    memset(&c, 0, sizeof c);
    c.materials = 3; c.lights = 2; c.planes = 1; c.meshes = NI * (NT + 1);
    c.mesh_vertices = NI * (nv + 4 * NT); c.mesh_triangles = NI * (nt + 4 * NT); c.mesh_normals = NI * nv;
    c.mesh_uvs = NI * nv;
    ck_assert_int_eq(rt_scene_init(block_b, sizeof block_b, &c, b), RT_OK);
    test_add_stage(*b, -2.6f);
    n_all = 0;
    for (k = 0; k < NI; k++) {
        bake_one(*b, pos, nv, nrm, uvs, ix, nt, k == 1 ? 2 : 0, k, BAKED_ID(k, 0));
        for (j = 0; j < NT; j++)
            bake_one(*b, tet[j], 4, NULL, NULL, TET_IX, 4, k == 1 ? 2 : tet_material(j), k, BAKED_ID(k, j + 1));
    }
    ck_assert_int_eq(rt_scene_commit(*b), RT_OK);
}

static double dist3(rt_vec3 a, rt_vec3 b)
{
    return sqrt((double)(a.x - b.x) * (a.x - b.x) + (double)(a.y - b.y) * (a.y - b.y) + (double)(a.z - b.z) * (a.z - b.z));
}

/* Moeller-Trumbore in double over every baked triangle: nearest t > 0,
 * its index into all_tri, and the smallest barycentric of that hit. */
static int brute(rt_ray r, double *t_out, double *edge)
{
    int i, best = -1;
    double bt = INFINITY, be = 0;
    double o[3] = {r.origin.x, r.origin.y, r.origin.z}, d[3] = {r.dir.x, r.dir.y, r.dir.z};
    for (i = 0; i < n_all; i++) {
        double p0[3] = {all_tri[i][0].x, all_tri[i][0].y, all_tri[i][0].z};
        double e1[3] = {all_tri[i][1].x - p0[0], all_tri[i][1].y - p0[1], all_tri[i][1].z - p0[2]};
        double e2[3] = {all_tri[i][2].x - p0[0], all_tri[i][2].y - p0[1], all_tri[i][2].z - p0[2]};
        double pv[3] = {d[1] * e2[2] - d[2] * e2[1], d[2] * e2[0] - d[0] * e2[2], d[0] * e2[1] - d[1] * e2[0]};
        double det = e1[0] * pv[0] + e1[1] * pv[1] + e1[2] * pv[2], tv[3], qv[3], u, v, t;
        if (det == 0) continue;
        tv[0] = o[0] - p0[0]; tv[1] = o[1] - p0[1]; tv[2] = o[2] - p0[2];
        u = (tv[0] * pv[0] + tv[1] * pv[1] + tv[2] * pv[2]) / det;
        if (u < 0 || u > 1) continue;
        qv[0] = tv[1] * e1[2] - tv[2] * e1[1]; qv[1] = tv[2] * e1[0] - tv[0] * e1[2]; qv[2] = tv[0] * e1[1] - tv[1] * e1[0];
        v = (d[0] * qv[0] + d[1] * qv[1] + d[2] * qv[2]) / det;
        if (v < 0 || u + v > 1) continue;
        t = (e2[0] * qv[0] + e2[1] * qv[1] + e2[2] * qv[2]) / det;
        if (t > 0 && t < bt) { bt = t; best = i; be = fmin(fmin(u, v), 1 - u - v); }
    }
    *t_out = bt;
    *edge = be;
    return best;
}

/* Hits: the instance's ray goes into group space by the float inverse
 * (a few ULPs), so t, u, v differ from the baked mesh's in the last bits,
 * and the point is rebuilt from the world-space vertices the baked mesh
 * holds.  Agreement: the same instance / member / triangle except within
 * 1e-4 (barycentric) of an edge, t and the point to 1e-5 of the scene
 * size, normals to 1e-4; and the brute-force double-precision nearest
 * triangle is the one hit, its t within 1e-5 relative (one float
 * rounding of the inverse map is ~1e-7). */
START_TEST(group_instances_hit_like_baked_geometry)
{
    rt_scene *a, *b;
    uint32_t g = 3u;
    int i, hits = 0, edge = 0, members_hit = 0, brute_checked = 0;
    static int seen[NT + 1];
    rt_vec3 lo, hi, blo, bhi;
    build(&a, &b);
    ck_assert_int_eq(rt_scene_bounds(a, &lo, &hi), RT_OK);
    ck_assert_int_eq(rt_scene_bounds(b, &blo, &bhi), RT_OK);
    ck_assert(lo.x <= blo.x && lo.y <= blo.y && lo.z <= blo.z && hi.x >= bhi.x && hi.y >= bhi.y && hi.z >= bhi.z);
    ck_assert(hi.x - lo.x < 1.5 * (bhi.x - blo.x));
    for (i = 0; i < 20000; i++) {
        rt_ray r;
        rt_hit ha, hb;
        rt_vec3 p = test_rand_point(&g, 4.0f);
        rt_status sa, sb;
        int k, j;
        r.origin = test_rand_point(&g, 14.0f);
        r.dir = V(p.x - r.origin.x, p.y - r.origin.y, p.z - r.origin.z);
        sa = rt_intersect(a, &r, 0, INFINITY, &ha);
        sb = rt_intersect(b, &r, 0, INFINITY, &hb);
        ck_assert_int_eq(rt_occluded(a, &r, 1e-3f, 0.7f), rt_occluded(b, &r, 1e-3f, 0.7f));
        if (sb == RT_HIT && hb.kind == RT_KIND_MESH) {
            k = (hb.object - 1) / (NT + 1);
            j = (hb.object - 1) % (NT + 1);
        } else k = j = -1;
        if (sa != sb || (sa == RT_HIT && (ha.kind != hb.kind || ha.primitive != hb.primitive ||
                                          (k >= 0 && (ha.object != INST_ID(k) || ha.mesh != 1 + j))))) {
            ck_assert_msg(sb != RT_HIT || fmin(fmin(hb.u, hb.v), 1 - hb.u - hb.v) < 1e-4 ||
                              (sa == RT_HIT && fmin(fmin(ha.u, ha.v), 1 - ha.u - ha.v) < 1e-4),
                          "ray %d: %d/%d objects %d/%d meshes %d/%d prims %d/%d", i, sa, sb, ha.object, hb.object,
                          ha.mesh, hb.mesh, ha.primitive, hb.primitive);
            edge++;
            continue;
        }
        if (sa != RT_HIT || ha.kind == RT_KIND_PLANE) {
            if (sa == RT_HIT) ck_assert_int_eq(ha.mesh, -1);
            continue;
        }
        hits++;
        seen[j] = 1;
        ck_assert_int_eq(ha.kind, RT_KIND_MESH);
        ck_assert_int_eq(hb.mesh, hb.object);
        ck_assert_int_eq(ha.material, hb.material);
        ck_assert_int_eq(ha.inside, hb.inside);
        ck_assert_int_eq(ha.has_tex, hb.has_tex);
        ck_assert(fabs(ha.t - hb.t) <= 1e-5 * (hb.t + 1));
        ck_assert(dist3(ha.point, hb.point) <= 1e-5 * 4);
        ck_assert_msg(dist3(ha.geom_normal, hb.geom_normal) <= 1e-4, "geom normal off by %g",
                      dist3(ha.geom_normal, hb.geom_normal));
        ck_assert_msg(dist3(ha.normal, hb.normal) <= 1e-4, "normal off by %g", dist3(ha.normal, hb.normal));
        ck_assert(fabs(ha.tex_u - hb.tex_u) < 1e-4 && fabs(ha.tex_v - hb.tex_v) < 1e-4);
        if (i % 4 == 0) {   /* the brute force on a quarter of the rays (it walks every triangle) */
            double bt, be;
            int bi = brute(r, &bt, &be);
            ck_assert_int_ge(bi, 0);
            if (be > 1e-4) {
                ck_assert_int_eq(all_obj[bi], hb.object);
                ck_assert_int_eq(all_prim[bi], ha.primitive);
                ck_assert_msg(fabs(ha.t - bt) <= 1e-5 * bt, "t %.9g vs brute force %.9g", (double)ha.t, bt);
                brute_checked++;
            }
        }
    }
    for (i = 0; i <= NT; i++) members_hit += seen[i];
    fprintf(stderr, "group instances: %d hits, %d on an edge, %d against brute force, %d of %d members hit\n", hits,
            edge, brute_checked, members_hit, NT + 1);
    ck_assert_int_gt(hits, 3000);
    ck_assert_int_gt(brute_checked, 500);
    ck_assert_int_gt(members_hit, NT / 2);
    ck_assert_int_lt(edge, 30);
}
END_TEST

/* Renders, as check_instance.c's (same bound and why): shading, shadows,
 * the mirror floor and glass (instance 1) through the group's instances
 * against the baked meshes. */
START_TEST(group_instances_render_like_baked_geometry)
{
    rt_scene *a, *b;
    rt_camera cam = {0};
    test_render_diff d;
    build(&a, &b);
    memset(&cam, 0, sizeof cam);
    cam.from = V(0.5f, 1.5f, 8.0f); cam.at = V(0, 0, 0); cam.up = V(0, 1, 0); cam.fov = 45;
    d = test_render_compare(a, b, &cam, 160, 120, "group instances vs baked", "GROUP_PFM");
    ck_assert_int_eq(d.sa.eye_rays, d.sb.eye_rays);
    test_assert_renders_alike(&d);
}
END_TEST

/* Picking an instance of the group names the instance (object), the
 * member (mesh) and the triangle under the pixel. */
START_TEST(picking_a_group_instance)
{
    rt_scene *a, *b;
    rt_camera cam = {0};
    int x, y, agree = 0, tets = 0;
    build(&a, &b);
    memset(&cam, 0, sizeof cam);
    cam.from = V(0.5f, 1.5f, 8.0f); cam.at = V(0, 0, 0); cam.up = V(0, 1, 0); cam.fov = 45;
    for (y = 0; y < 90; y += 2)
        for (x = 0; x < 120; x += 2) {
            rt_hit ha, hb;
            rt_status s1 = rt_pick(a, &cam, 120, 90, x, y, &ha), s2 = rt_pick(b, &cam, 120, 90, x, y, &hb);
            if (s1 != RT_HIT || s2 != RT_HIT || hb.kind != RT_KIND_MESH) continue;
            if (fmin(fmin(hb.u, hb.v), 1 - hb.u - hb.v) < 1e-4) continue;
            ck_assert_int_eq(ha.object, INST_ID((hb.object - 1) / (NT + 1)));
            ck_assert_int_eq(ha.mesh, 1 + (hb.object - 1) % (NT + 1));
            ck_assert_int_eq(ha.primitive, hb.primitive);
            tets += ha.mesh > 1;
            agree++;
        }
    ck_assert_int_gt(agree, 200);
    ck_assert_int_gt(tets, 10);
}
END_TEST

/* 1000 instances of a group of two 50k-triangle meshes: the group costs
 * RT_GROUP_BYTES + 2 RT_GROUP_MEMBER_BYTES at most, each instance
 * RT_INSTANCE_BYTES at most, and a scene without groups not a byte of
 * them. */
START_TEST(group_bytes)
{
    rt_capacity c = {0};
    size_t meshes, group, one, many;
    memset(&c, 0, sizeof c);
    c.materials = 1; c.meshes = 2; c.mesh_vertices = 50000; c.mesh_triangles = 100000; c.instances = 1;
    meshes = rt_scene_bytes(&c);
    c.groups = 1; c.group_members = 2;
    group = one = rt_scene_bytes(&c);
    c.instances = 1000;
    many = rt_scene_bytes(&c);
    fprintf(stderr, "meshes + 1 instance %zu bytes; with the group %zu (+%zu); 1000 instances of it %zu (%.1f per instance)\n",
            meshes, group, group - meshes, many, (double)(many - one) / 999);
    ck_assert_uint_le(group - meshes, RT_GROUP_BYTES + 2 * (size_t)RT_GROUP_MEMBER_BYTES);
    ck_assert_uint_le(many - one, 999 * (size_t)RT_INSTANCE_BYTES);
    /* and a capacity of groups 0 has no group section: members alone add nothing */
    c.groups = 0; c.group_members = 0;
    ck_assert_uint_eq(rt_scene_bytes(&c) + (group - meshes), many);
}
END_TEST

START_TEST(bad_groups_change_nothing)
{
    static unsigned char before[1u << 20];
    float p3[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0}, xf[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0}, bad[12];
    uint32_t t3[3] = {0, 1, 2};
    int32_t ok[3] = {0, 0, 0}, with_sphere[2] = {0, 1}, unknown[1] = {9}, inst[1] = {2}, grp[1] = {3};
    rt_capacity c = {0};
    rt_scene *s;
    rt_material m = test_matte(0.5f);
    size_t bytes, off;
    memset(&c, 0, sizeof c);
    c.materials = 1; c.meshes = 1; c.mesh_vertices = 3; c.mesh_triangles = 1; c.instances = 3; c.spheres = 1;
    c.groups = 2; c.group_members = 3;
    bytes = rt_scene_bytes(&c);
    ck_assert_int_eq(rt_scene_init(block_a, bytes, &c, &s), RT_OK);
    ck_assert_int_eq(rt_scene_add_material(s, &m), 0);
    ck_assert_int_eq(rt_scene_add_mesh(s, p3, 3, NULL, NULL, t3, 1, 0, NULL, NULL), 0);
    ck_assert_int_eq(rt_scene_add_sphere(s, V(0, 0, 0), 1, 0, 0), 1);
    ck_assert_int_eq(rt_scene_add_instance(s, 0, xf, -1), 2);
    ck_assert_int_eq(rt_scene_add_group(s, ok, 1), 3);
    memcpy(before, block_a, bytes);
    ck_assert_int_eq(rt_scene_add_group(s, ok, 0), RT_ERR_INVALID_ARG);     /* empty */
    ck_assert_int_eq(rt_scene_add_group(s, NULL, 1), RT_ERR_INVALID_ARG);
    ck_assert_int_eq(rt_scene_add_group(s, with_sphere, 2), RT_ERR_BAD_ID);
    ck_assert(strstr(rt_scene_last_error(s), "member 1") != NULL);
    ck_assert_int_eq(rt_scene_add_group(s, unknown, 1), RT_ERR_BAD_ID);
    ck_assert_int_eq(rt_scene_add_group(s, inst, 1), RT_ERR_BAD_ID);       /* an instance */
    ck_assert_int_eq(rt_scene_add_group(s, grp, 1), RT_ERR_BAD_ID);        /* a group */
    ck_assert_int_eq(rt_scene_add_group(s, ok, 3), RT_ERR_NO_MEMORY);      /* 2 members left */
    memcpy(bad, xf, sizeof xf); bad[7] = NAN;
    ck_assert_int_eq(rt_scene_add_instance(s, 3, bad, -1), RT_ERR_INVALID_ARG);
    memcpy(bad, xf, sizeof xf); bad[0] = INFINITY;
    ck_assert_int_eq(rt_scene_add_instance(s, 3, bad, -1), RT_ERR_INVALID_ARG);
    memcpy(bad, xf, sizeof xf); bad[0] = bad[5] = 0;
    ck_assert_int_eq(rt_scene_add_instance(s, 3, bad, -1), RT_ERR_DEGENERATE);
    ck_assert_int_eq(rt_scene_add_instance(s, 2, xf, -1), RT_ERR_BAD_ID);   /* an instance of an instance */
    ck_assert(strstr(rt_scene_last_error(s), "instances cannot be instanced") != NULL);
    ck_assert_int_eq(rt_scene_add_instance(s, 3, xf, 1), RT_ERR_BAD_ID);    /* material */
    ck_assert_int_eq(rt_scene_set_mesh_visible(s, 3, 0), RT_ERR_BAD_ID);    /* a group is not a mesh */
    off = (size_t)((const unsigned char *)rt_scene_last_error(s) - block_a);
    ck_assert(memcmp(before, block_a, off) == 0);
    ck_assert(memcmp(before + off + 256, block_a + off + 256, bytes - off - 256) == 0);
    ck_assert_int_eq(rt_scene_add_instance(s, 3, xf, -1), 4);
    ck_assert_int_eq(rt_scene_add_group(s, ok, 2), 5);                     /* a mesh twice is allowed */
    ck_assert_int_eq(rt_scene_add_group(s, ok, 1), RT_ERR_NO_MEMORY);      /* groups full */
    ck_assert_int_eq(rt_scene_add_instance(s, 5, xf, -1), 6);
    ck_assert_int_eq(rt_scene_add_instance(s, 5, xf, -1), RT_ERR_NO_MEMORY);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
    ck_assert_int_eq(rt_scene_add_group(s, ok, 1), RT_ERR_COMMITTED);
}
END_TEST

/* Members full, with room for groups: RT_ERR_NO_MEMORY, nothing changed. */
START_TEST(group_members_capacity)
{
    float p3[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    uint32_t t3[3] = {0, 1, 2};
    int32_t ok[3] = {0, 0, 0};
    rt_capacity c = {0}, used;
    rt_scene *s;
    rt_material m = test_matte(0.5f);
    memset(&c, 0, sizeof c);
    c.materials = 1; c.meshes = 1; c.mesh_vertices = 3; c.mesh_triangles = 1; c.groups = 2; c.group_members = 2;
    ck_assert_int_eq(rt_scene_init(block_a, rt_scene_bytes(&c), &c, &s), RT_OK);
    ck_assert_int_eq(rt_scene_add_material(s, &m), 0);
    ck_assert_int_eq(rt_scene_add_mesh(s, p3, 3, NULL, NULL, t3, 1, 0, NULL, NULL), 0);
    ck_assert_int_eq(rt_scene_add_group(s, ok, 3), RT_ERR_NO_MEMORY);
    ck_assert(strstr(rt_scene_last_error(s), "group members") != NULL);
    ck_assert_int_eq(rt_scene_counts(s, &used, NULL), RT_OK);
    ck_assert_uint_eq(used.groups, 0);
    ck_assert_uint_eq(used.group_members, 0);
    ck_assert_int_eq(rt_scene_add_group(s, ok, 2), 1);
    ck_assert_int_eq(rt_scene_commit(s), RT_OK);
}
END_TEST

/* Moving a member's vertices and refitting moves it in every instance of
 * the group: the refit scene answers as one committed from scratch with
 * the moved vertices (the same triangles, so the same t bits). */
START_TEST(refit_moves_group_instances)
{
    rt_scene *a, *f;
    static float moved[3 * (GRID + 1) * (GRID + 1)];
    uint32_t i, g = 11u;
    int k, hits = 0;
    make_meshes();
    init_a(&a, pos, block_a, sizeof block_a);
    for (i = 0; i < 3 * nv; i++) moved[i] = pos[i] * (i % 3 == 1 ? 1.3f : 0.9f) + (i % 3 == 0 ? 0.35f : 0.0f);
    ck_assert_int_eq(rt_scene_update_mesh(a, 1, moved, nv), RT_OK);
    ck_assert_int_eq(rt_scene_refit(a), RT_OK);
    init_a(&f, moved, block_b, sizeof block_b);
    for (k = 0; k < 20000; k++) {
        rt_ray r;
        rt_hit ha, hf;
        rt_vec3 p = test_rand_point(&g, 4.0f);
        r.origin = test_rand_point(&g, 14.0f);
        r.dir = V(p.x - r.origin.x, p.y - r.origin.y, p.z - r.origin.z);
        ck_assert_int_eq(rt_intersect(a, &r, 0, INFINITY, &ha), rt_intersect(f, &r, 0, INFINITY, &hf));
        ck_assert_int_eq(rt_occluded(a, &r, 1e-3f, 0.7f), rt_occluded(f, &r, 1e-3f, 0.7f));
        if (ha.object < 0) continue;
        ck_assert(memcmp(&ha.t, &hf.t, sizeof ha.t) == 0);
        ck_assert_int_eq(ha.mesh, hf.mesh);
        ck_assert_int_eq(ha.primitive, hf.primitive);
        hits += ha.kind == RT_KIND_MESH;
    }
    ck_assert_int_gt(hits, 2000);
}
END_TEST

static Suite *group_suite(void)
{
    Suite *s = suite_create("group");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, group_instances_hit_like_baked_geometry);
    tcase_add_test(tc, group_instances_render_like_baked_geometry);
    tcase_add_test(tc, picking_a_group_instance);
    tcase_add_test(tc, group_bytes);
    tcase_add_test(tc, bad_groups_change_nothing);
    tcase_add_test(tc, group_members_capacity);
    tcase_add_test(tc, refit_moves_group_instances);
    suite_add_tcase(s, tc);
    return s;
}

RUN_SUITE(group_suite)
