/* image_io.c -- PNG (libpng, 8 or 16 bits), PPM and PFM output, and
 * OpenEXR through image_exr.c, written atomically: a temporary file in
 * the target directory, renamed on success.  The integer formats encode
 * the linear floats by the caller's transfer choice (sRGB, or the values
 * as they are); the float formats store them untouched. */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <sys/stat.h>
#ifdef WT_HAVE_PNG
#include <png.h>
#endif
#include "whitted_tools.h"

float wt_srgb_encode(float x)
{
    if (!(x > 0)) return 0;
    if (x >= 1) return 1;
    return x <= 0.0031308f ? 12.92f * x : 1.055f * powf(x, 1.0f / 2.4f) - 0.055f;
}

static int srgb8_code(float x) { return (int)(wt_srgb_encode(x) * 255.0f + 0.5f); }

static float float_of_bits(uint32_t b)
{
    float f;
    memcpy(&f, &b, sizeof f);
    return f;
}

#define SRGB8_SHIFT 16                              /* 7 mantissa bits per bucket */
#define SRGB8_BUCKETS (0x3f800000u >> SRGB8_SHIFT)  /* the floats in [0, 1) */

/* Exactly (unsigned char)(wt_srgb_encode(x) * 255 + 0.5), without a powf
 * per value.  Code k covers the linear values from edge[k], the smallest
 * float whose code is k or more, found by bisecting the bit patterns
 * (positive floats order as their bits do) of that same expression, so the
 * result equals it wherever the expression does not decrease with x.
 * (tests/check_image_io.c checks that; every float in [0, 1] was checked
 * once.)  Then a table on the top bits of x (exponent and 7 mantissa bits)
 * gives the code at the start of x's bucket.  A bucket is at most 2^-7 of
 * x wide and d code / d ln x is at most 112 (at x = 1), so a bucket spans
 * under 0.9 of a code, holds at most one edge, and one or two comparisons
 * finish it. */
void wt_image_to_srgb8(const rt_image *img, unsigned char *out)
{
    float edge[257];
    unsigned char start[SRGB8_BUCKETS];
    size_t i, n = (size_t)img->width * (size_t)img->height * 3;
    uint32_t b;
    int k;
    edge[0] = 0.0f;
    for (k = 1; k < 256; k++) {
        uint32_t lo = 0, hi = 0x3f800000u;          /* code(lo) < k <= code(hi): codes 0 and 255 */
        while (hi - lo > 1) {
            uint32_t mid = lo + (hi - lo) / 2;
            if (srgb8_code(float_of_bits(mid)) >= k) hi = mid;
            else lo = mid;
        }
        edge[k] = float_of_bits(hi);
    }
    edge[256] = INFINITY;                           /* a sentinel: no x in [0, 1) reaches it */
    for (b = 0, k = 0; b < SRGB8_BUCKETS; b++) {
        float x = float_of_bits(b << SRGB8_SHIFT);
        while (x >= edge[k + 1]) k++;
        start[b] = (unsigned char)k;
    }
    for (i = 0; i < n; i++) {
        float x = img->pixels[i];
        uint32_t xb;
        int c;
        memcpy(&xb, &x, sizeof xb);
        if (xb >= 0x3f800000u) {
            /* 1 and above (+inf too) are white; NaN and every negative
             * (sign bit set), black, as the encoder does. */
            out[i] = xb <= 0x7f800000u ? 255 : 0;
            continue;
        }
        c = start[xb >> SRGB8_SHIFT];
        while (x >= edge[c + 1]) c++;
        out[i] = (unsigned char)c;
    }
}

static int clamp_code(float x, float scale)
{
    if (!(x > 0)) return 0;         /* NaN too */
    if (x >= 1) return (int)scale;
    return (int)(x * scale + 0.5f);
}

void wt_image_to_8bit(const rt_image *img, int32_t encoding, unsigned char *out)
{
    size_t i, n = (size_t)img->width * (size_t)img->height * 3;
    if (encoding != WT_ENCODING_LINEAR) { wt_image_to_srgb8(img, out); return; }
    for (i = 0; i < n; i++) out[i] = (unsigned char)clamp_code(img->pixels[i], 255.0f);
}

/* 16-bit codes, big-endian as PNG and PPM store them. */
void wt_image_to_16bit(const rt_image *img, int32_t encoding, unsigned char *out)
{
    size_t i, n = (size_t)img->width * (size_t)img->height * 3;
    for (i = 0; i < n; i++) {
        float x = img->pixels[i];
        int c = clamp_code(encoding == WT_ENCODING_LINEAR ? x : wt_srgb_encode(x), 65535.0f);
        out[2 * i] = (unsigned char)(c >> 8);
        out[2 * i + 1] = (unsigned char)(c & 255);
    }
}

void wt_write_options_default(wt_write_options *o)
{
    memset(o, 0, sizeof *o);
    o->encoding = WT_ENCODING_SRGB;
    o->bits = 8;
}

const char *wt_encoding_name(int32_t encoding) { return encoding == WT_ENCODING_LINEAR ? "linear" : "srgb"; }

static const char *ext_of(const char *path)
{
    const char *dot = strrchr(path, '.'), *slash = strrchr(path, '/');
    return dot && !(slash && slash > dot) ? dot + 1 : "";
}

int wt_png_available(void)
{
#ifdef WT_HAVE_PNG
    return 1;
#else
    return 0;
#endif
}

#ifdef WT_HAVE_PNG
static int write_png(FILE *f, const rt_image *img, unsigned char *rgb, int bits, int32_t encoding)
{
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    png_infop info;
    int y;
    if (!png) return -1;
    info = png_create_info_struct(png);
    if (!info || setjmp(png_jmpbuf(png))) { png_destroy_write_struct(&png, info ? &info : NULL); return -1; }
    png_init_io(png, f);
    png_set_IHDR(png, info, (png_uint_32)img->width, (png_uint_32)img->height, bits, PNG_COLOR_TYPE_RGB,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    /* sRGB-encoded files say so; values written as they are carry no
     * colour chunk, so viewers put the codes on the screen unchanged, as
     * the NFF renderers the files were written for did. */
    if (encoding != WT_ENCODING_LINEAR) png_set_sRGB_gAMA_and_cHRM(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
    /* Rendered images compress well with one filter at a fast level; the
     * defaults (adaptive filters, zlib level 6) cost a sixth of a small
     * SPD render's whole run for a few percent of file size.  Sub rather
     * than Paeth: a third fewer instructions in libpng and zlib (19M less
     * on every 512 x 512 SPD image: 74M -> 55M on balls), and of the 11
     * renders measured (7 SPD scenes, the 3 built-ins, teapot --spp 3) 8
     * come out smaller, 3 up to 8% larger (gears, rings, mirrors). */
    png_set_filter(png, 0, PNG_FILTER_SUB);
    png_set_compression_level(png, 3);
    png_write_info(png, info);
    for (y = 0; y < img->height; y++) png_write_row(png, rgb + (size_t)y * (size_t)img->width * 3 * (size_t)(bits / 8));
    png_write_end(png, NULL);
    png_destroy_write_struct(&png, &info);
    return 0;
}
#else
/* Not reached: check_options refuses .png first. */
static int write_png(FILE *f, const rt_image *img, unsigned char *rgb, int bits, int32_t encoding)
{
    (void)f; (void)img; (void)rgb; (void)bits; (void)encoding;
    return -1;
}
#endif

/* The format of path's extension, or -1. */
static int kind_of(const char *path)
{
    const char *ext = ext_of(path);
    if (!strcmp(ext, "png")) return 0;
    if (!strcmp(ext, "ppm")) return 1;
    if (!strcmp(ext, "pfm")) return 2;
    if (!strcmp(ext, "exr")) return 3;
    return -1;
}

#define FORMATS_HINT "use .png, .ppm, .pfm or .exr"

/* Options a format cannot honour are errors, not silently dropped. */
static int check_options(const char *path, int kind, const wt_write_options *o, char *err, size_t n)
{
    if (o->encoding != WT_ENCODING_SRGB && o->encoding != WT_ENCODING_LINEAR) {
        snprintf(err, n, "unknown encoding %d (WT_ENCODING_SRGB or WT_ENCODING_LINEAR)", (int)o->encoding);
        return -1;
    }
    if (o->bits != 0 && o->bits != 8 && o->bits != 16) {
        snprintf(err, n, "%s: bits must be 8 or 16, got %d", path, (int)o->bits);
        return -1;
    }
    if (o->bits == 16 && kind >= 2) {
        snprintf(err, n, "%s: 16 bits is for .png and .ppm; .%s stores 32-bit floats", path, kind == 2 ? "pfm" : "exr");
        return -1;
    }
    if ((o->depth || o->normal || o->object) && kind != 3) {
        snprintf(err, n, "%s: depth, normal and object layers need an .exr file", path);
        return -1;
    }
    if (kind == 0 && !wt_png_available()) {
        snprintf(err, n, "%s: this build has no PNG encoder (install libpng-dev and rebuild)", path);
        return -1;
    }
    if (kind == 3 && !wt_exr_available()) {
        snprintf(err, n, "%s: this build has no OpenEXR support (install libopenexr-dev and rebuild)", path);
        return -1;
    }
    return 0;
}

int wt_image_check_path(const char *path, char *err, size_t n)
{
    wt_write_options o;
    wt_write_options_default(&o);
    return wt_image_check_path_with(path, &o, err, n);
}

/* access() answers for permissions only: a read-only mount or a virtual
 * file system (/proc, /sys) passes it, and root passes it everywhere, yet
 * the image's temporary file could not be made there after the render.
 * So make and remove a file where that temporary will go.  0 or -1 with
 * errno set. */
static int probe_dir(const char *dir)
{
    size_t len = (dir ? strlen(dir) : 0) + sizeof ".whitted-probe-XXXXXX";
    char *name = malloc(len);
    int fd, saved;
    if (!name) { errno = ENOMEM; return -1; }
    snprintf(name, len, "%s.whitted-probe-XXXXXX", dir ? dir : "");
    fd = mkstemp(name);
    if (fd < 0) { saved = errno; free(name); errno = saved; return -1; }
    close(fd);
    unlink(name);
    free(name);
    return 0;
}

int wt_image_check_path_with(const char *path, const wt_write_options *o, char *err, size_t n)
{
    struct stat sb;
    char *dir;
    const char *slash;
    if (!path || !*path) { snprintf(err, n, "no output file name"); return -1; }
    if (stat(path, &sb) == 0 && S_ISDIR(sb.st_mode)) { snprintf(err, n, "%s: is a directory", path); return -1; }
    if (kind_of(path) < 0) {
        if (!*ext_of(path)) snprintf(err, n, "%s: no file extension to choose the image format by (" FORMATS_HINT ")", path);
        else snprintf(err, n, "%s: unknown image format '.%s' (" FORMATS_HINT ")", path, ext_of(path));
        return -1;
    }
    if (check_options(path, kind_of(path), o, err, n)) return -1;
    slash = strrchr(path, '/');
    dir = slash ? malloc((size_t)(slash - path) + 2) : NULL;
    if (slash && !dir) { snprintf(err, n, "out of memory"); return -1; }
    if (dir) {
        memcpy(dir, path, (size_t)(slash - path) + 1);   /* keeps the '/': "/" stays the root */
        dir[slash - path + 1] = 0;
    }
    /* The image is written to a temporary file in the same directory,
     * then renamed: that directory must exist and take new files. */
    if (stat(dir ? dir : ".", &sb) != 0 || !S_ISDIR(sb.st_mode)) {
        snprintf(err, n, "%s: directory %s does not exist", path, dir ? dir : ".");
        free(dir);
        return -1;
    }
    if (access(dir ? dir : ".", W_OK) != 0 || probe_dir(dir) != 0) {
        snprintf(err, n, "%s: cannot write in directory %s (%s)", path, dir ? dir : ".", strerror(errno));
        free(dir);
        return -1;
    }
    free(dir);
    return 0;
}

int wt_image_write(const rt_image *img, const char *path, char *err, size_t n)
{
    wt_write_options o;
    wt_write_options_default(&o);
    return wt_image_write_with(img, path, &o, err, n);
}

int wt_image_write_with(const rt_image *img, const char *path, const wt_write_options *o, char *err, size_t n)
{
    const char *ext;
    char *tmp;
    FILE *f;
    int rc = 0, y, kind, bits;
    size_t plen;
    if (!img || !img->pixels || img->width <= 0 || img->height <= 0 || !path || !o) {
        snprintf(err, n, "wt_image_write: no image, path or options");
        return -1;
    }
    ext = ext_of(path);
    kind = kind_of(path);
    plen = strlen(path);
    bits = o->bits == 16 ? 16 : 8;
    if (kind < 0) { snprintf(err, n, "%s: unknown image format '.%s' (" FORMATS_HINT ")", path, ext); return -1; }
    if (check_options(path, kind, o, err, n)) return -1;
    tmp = malloc(plen + 32);
    if (!tmp) { snprintf(err, n, "out of memory"); return -1; }
    snprintf(tmp, plen + 32, "%s.tmp%ld", path, (long)getpid());
    if (kind == 3) {
        /* OpenEXR writes its own file: to the temporary name, then renamed. */
        errno = 0;
        rc = wt_exr_write(img, tmp, o, err, n);
        if (rc == 0 && rename(tmp, path) != 0) {
            snprintf(err, n, "%s: could not write image (%s)", path, strerror(errno));
            rc = -1;
        }
        if (rc != 0) remove(tmp);
        free(tmp);
        return rc;
    }
    f = fopen(tmp, "wb");
    if (!f) { snprintf(err, n, "%s: %s", tmp, strerror(errno)); free(tmp); return -1; }
    if (kind == 2) {
        /* PFM: little-endian scale (negative), rows bottom to top. */
        fprintf(f, "PF\n%d %d\n-1.0\n", img->width, img->height);
        for (y = img->height - 1; y >= 0 && rc == 0; y--)
            if (fwrite(img->pixels + (size_t)y * (size_t)img->width * 3, sizeof(float), (size_t)img->width * 3, f) !=
                (size_t)img->width * 3)
                rc = -1;
    } else {
        size_t bytes = (size_t)img->width * (size_t)img->height * 3 * (size_t)(bits / 8);
        unsigned char *rgb = malloc(bytes);
        if (!rgb) rc = -1;
        else {
            if (bits == 16) wt_image_to_16bit(img, o->encoding, rgb);
            else wt_image_to_8bit(img, o->encoding, rgb);
            if (kind == 0) rc = write_png(f, img, rgb, bits, o->encoding);
            else {
                fprintf(f, "P6\n%d %d\n%d\n", img->width, img->height, bits == 16 ? 65535 : 255);
                if (fwrite(rgb, 1, bytes, f) != bytes) rc = -1;
            }
            free(rgb);
        }
    }
    if (fclose(f) != 0) rc = -1;
    if (rc == 0 && rename(tmp, path) != 0) rc = -1;
    if (rc != 0) {
        snprintf(err, n, "%s: could not write image (%s)", path, errno ? strerror(errno) : "encoder failed");
        remove(tmp);
    }
    free(tmp);
    return rc;
}

int wt_pfm_read(const char *path, rt_image *img, char *err, size_t n)
{
    FILE *f = fopen(path, "rb");
    int w, h, y;
    float scale;
    char magic[3] = {0, 0, 0};
    if (!f) { snprintf(err, n, "%s: %s", path, strerror(errno)); return -1; }
    /* Sizes as rt_render accepts them, so w * h * 3 floats cannot wrap. */
    if (fscanf(f, "%2s %d %d %f", magic, &w, &h, &scale) != 4 || strcmp(magic, "PF") || w <= 0 || h <= 0 ||
        w > 65536 || h > 65536 || (uint64_t)w * (uint64_t)h > (1u << 28) || fgetc(f) == EOF) {
        snprintf(err, n, "%s: not a PFM file", path);
        fclose(f);
        return -1;
    }
    img->width = w; img->height = h;
    img->pixels = malloc((size_t)w * (size_t)h * 3 * sizeof(float));
    if (!img->pixels) { fclose(f); snprintf(err, n, "out of memory"); return -1; }
    for (y = h - 1; y >= 0; y--)
        if (fread(img->pixels + (size_t)y * (size_t)w * 3, sizeof(float), (size_t)w * 3, f) != (size_t)w * 3) {
            snprintf(err, n, "%s: truncated", path);
            free(img->pixels); img->pixels = NULL;
            fclose(f);
            return -1;
        }
    fclose(f);
    return 0;
}
