/* mesh.h -- closed indexed triangle meshes for the crack experiment
 * (case 3) and the acne scene (case 1).  Vertices are shared by index, so
 * neighbouring triangles hold bit-identical copies of their common edge:
 * the precondition of a watertight test. */
#ifndef STAB_MESH_H
#define STAB_MESH_H

#include "whitted.h"

typedef struct {
    int nv, nf;
    rt_vec3 *v;          /* malloc'd */
    int (*f)[3];         /* malloc'd, counter-clockwise seen from outside */
    int *ring_start;     /* triangles around vertex i: ring[ring_start[i] .. ring_start[i+1]) */
    int *ring;
    int ne;
    int (*e)[2];         /* unique edges, a < b */
} stab_mesh;

/* Subdivided icosahedron projected onto the sphere (c, r); 20 * 4^subdiv
 * triangles.  0 or -1 (out of memory). */
int stab_mesh_icosphere(stab_mesh *m, int subdiv, rt_vec3 c, float r);
/* Latitude/longitude sphere: pole fans of valence `slices`. */
int stab_mesh_uvsphere(stab_mesh *m, int slices, int stacks, rt_vec3 c, float r);
/* Axis-aligned cube of half-size h, each face an n x n grid of quads split
 * in two: many coplanar neighbours. */
int stab_mesh_cube(stab_mesh *m, int n, rt_vec3 c, float h);
void stab_mesh_free(stab_mesh *m);

#endif
