/* group.c -- rt_scene_add_group: several meshes gathered into one
 * prototype that an instance places as a whole (instance.c).  Only the
 * member list is stored at add; the group's tree over its members' boxes
 * is built at commit (group_build.c) and walked from an instance's ray
 * in group space (group_traverse.c).  Without groups in the capacity the
 * sections are empty and no walk ever meets a group. */
#include "scene_layout.h"

/* Index of the mesh with object id `object`, or -1. */
static int32_t find_mesh(const rt_scene *s, int32_t object)
{
    uint32_t i;
    for (i = 0; i < s->used.meshes; i++)
        if (s->meshes[i].object == object) return (int32_t)i;
    return -1;
}

int32_t rt_scene_add_group(rt_scene *s, const int32_t *meshes, uint32_t count)
{
    prim_group *g;
    uint32_t i;
    rt_status e = rti_scene_can_add(s, "group");
    if (e) return e;
    if (!meshes || count == 0)
        return rti_scene_fail(s, RT_ERR_INVALID_ARG, "group: needs at least one mesh (got %u%s)", (unsigned)count,
                              meshes ? "" : ", NULL array");
    for (i = 0; i < count; i++)
        if (find_mesh(s, meshes[i]) < 0)
            return rti_scene_fail(s, RT_ERR_BAD_ID,
                                  "group: member %u: object %d is not a mesh (only meshes can be members of a group)",
                                  (unsigned)i, (int)meshes[i]);
    if (s->used.groups >= s->cap.groups) return rti_scene_full(s, "group", "groups", s->cap.groups);
    if (s->cap.group_members - s->used.group_members < count)
        return rti_scene_full(s, "group", "group members", s->cap.group_members);
    /* Everything checked: from here on nothing fails. */
    g = &s->groups[s->used.groups++];
    g->first = s->used.group_members;
    g->count = count;
    g->valid = 0;
    g->node_at = g->node_count = 0;
    g->box.lo[0] = g->box.lo[1] = g->box.lo[2] = INFINITY;
    g->box.hi[0] = g->box.hi[1] = g->box.hi[2] = -INFINITY;
    for (i = 0; i < count; i++) s->group_members[g->first + i] = (uint32_t)find_mesh(s, meshes[i]);
    s->used.group_members += count;
    g->object = s->objects;
    return s->objects++;
}

size_t rti_group_nodes_used(const rt_scene *s)
{
    size_t n = 0;
    uint32_t i;
    for (i = 0; i < s->used.groups; i++) n += s->groups[i].node_count;
    return n;
}

/* Index of the group with object id `object`, or -1 (instance.c). */
int32_t rti_find_group(const rt_scene *s, int32_t object)
{
    uint32_t i;
    for (i = 0; i < s->used.groups; i++)
        if (s->groups[i].object == object) return (int32_t)i;
    return -1;
}
