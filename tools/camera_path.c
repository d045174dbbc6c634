/* camera_path.c -- camera path files for `--frames` (format in
 * docs/distributed.md): one camera per line, ten numbers
 *     from_x from_y from_z  at_x at_y at_z  up_x up_y up_z  fov
 * blank lines and lines starting with '#' ignored. */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "whitted_tools.h"

static const char *line_end(const char *p, const char *end)
{
    while (p < end && *p != '\n') p++;
    return p;
}

int wt_camera_path_parse(const char *text, size_t len, const char *name, const rt_camera *base, rt_camera **cams,
                         int32_t *count, char *err, size_t n)
{
    const char *p = text, *end = text + len;
    int32_t cap = 0, used = 0, line = 0;
    rt_camera *out = NULL;
    *cams = NULL;
    *count = 0;
    while (p < end) {
        const char *e = line_end(p, end), *q = p;
        char buf[512];
        float v[10];
        int k = 0;
        line++;
        while (q < e && isspace((unsigned char)*q)) q++;
        if (q == e || *q == '#') { p = e + 1; continue; }
        if ((size_t)(e - q) >= sizeof buf) {
            snprintf(err, n, "%s:%d: line too long for a camera (10 numbers)", name, (int)line);
            free(out);
            return -1;
        }
        memcpy(buf, q, (size_t)(e - q));
        buf[e - q] = 0;
        {
            char *s = buf, *stop;
            for (;;) {
                float f;
                while (isspace((unsigned char)*s)) s++;
                if (!*s) break;
                f = strtof(s, &stop);
                if (stop == s || !isfinite(f)) {
                    snprintf(err, n, "%s:%d: expected a number, got '%.20s'", name, (int)line, s);
                    free(out);
                    return -1;
                }
                if (k < 10) v[k] = f;
                k++;
                s = stop;
            }
        }
        if (k != 10) {
            snprintf(err, n, "%s:%d: expected 10 numbers (from x y z, at x y z, up x y z, fov), got %d", name,
                     (int)line, k);
            free(out);
            return -1;
        }
        if (used == cap) {
            rt_camera *nc = realloc(out, sizeof *out * (size_t)(cap ? cap * 2 : 64));
            if (!nc) { free(out); snprintf(err, n, "%s: out of memory", name); return -1; }
            out = nc;
            cap = cap ? cap * 2 : 64;
        }
        out[used] = *base;
        out[used].from.x = v[0]; out[used].from.y = v[1]; out[used].from.z = v[2];
        out[used].at.x = v[3]; out[used].at.y = v[4]; out[used].at.z = v[5];
        out[used].up.x = v[6]; out[used].up.y = v[7]; out[used].up.z = v[8];
        out[used].fov = v[9];
        used++;
        p = e + 1;
    }
    if (!used) { snprintf(err, n, "%s: no cameras (one per line: from x y z at x y z up x y z fov)", name); return -1; }
    *cams = out;
    *count = used;
    return 0;
}

/* The pattern's one printf conversion must be %d or %0Nd (N < 10). */
static const char *frame_conversion(const char *pattern)
{
    const char *c = strchr(pattern, '%'), *q;
    if (!c) return NULL;
    q = c + 1;
    if (*q == '0') q++;
    if (isdigit((unsigned char)*q)) q++;
    return *q == 'd' && !strchr(q, '%') ? c : NULL;
}

int wt_frame_name(const char *pattern, int32_t frame, char *out, size_t n, char *err, size_t err_n)
{
    const char *dot, *slash;
    if (strchr(pattern, '%')) {
        if (!frame_conversion(pattern)) {
            snprintf(err, err_n, "%s: an output pattern takes one %%d or %%04d, nothing else after '%%'", pattern);
            return -1;
        }
        snprintf(out, n, pattern, (int)frame);
        return 0;
    }
    /* name.png -> name0000.png */
    dot = strrchr(pattern, '.');
    slash = strrchr(pattern, '/');
    if (!dot || (slash && dot < slash)) dot = pattern + strlen(pattern);
    snprintf(out, n, "%.*s%04d%s", (int)(dot - pattern), pattern, (int)frame, dot);
    return 0;
}
