/* texture_file.c -- image files for textures, on disk or in memory (a
 * model's embedded images): PNG through libpng's simplified API, JPEG
 * through libjpeg(-turbo) when it was found at build time (WT_HAVE_JPEG),
 * decoded to 8-bit grey, grey + alpha, RGB or RGBA
 * as the file holds, sRGB as both formats store colour.  The core only
 * ever sees the decoded pixels (rt_texture). */
#include <errno.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#ifdef WT_HAVE_PNG
#include <png.h>
#endif
#ifdef WT_HAVE_JPEG
#include <jpeglib.h>
#endif
#include "whitted_tools.h"

#ifdef WT_HAVE_PNG
/* From the file path, or from size bytes at mem (path then names it). */
static int read_png(const char *path, const void *mem, size_t size, rt_texture *t, char *err, size_t n)
{
    png_image img;
    unsigned char *px;
    memset(&img, 0, sizeof img);
    img.version = PNG_IMAGE_VERSION;
    if (mem ? !png_image_begin_read_from_memory(&img, mem, size) : !png_image_begin_read_from_file(&img, path)) {
        snprintf(err, n, "%s: %s", path, img.message);
        return -1;
    }
    /* Keep what the file has: grey or colour, with or without alpha. */
    img.format = (img.format & PNG_FORMAT_FLAG_COLOR ? PNG_FORMAT_FLAG_COLOR : 0) |
                 (img.format & PNG_FORMAT_FLAG_ALPHA ? PNG_FORMAT_FLAG_ALPHA : 0);
    if (img.width > 65536 || img.height > 65536) {
        snprintf(err, n, "%s: %ux%u texels, more than 65536 per side", path, (unsigned)img.width, (unsigned)img.height);
        png_image_free(&img);
        return -1;
    }
    px = malloc(PNG_IMAGE_SIZE(img));
    if (!px) { snprintf(err, n, "%s: out of memory", path); png_image_free(&img); return -1; }
    if (!png_image_finish_read(&img, NULL, px, 0, NULL)) {
        snprintf(err, n, "%s: %s", path, img.message);
        free(px);
        return -1;
    }
    t->width = (int32_t)img.width;
    t->height = (int32_t)img.height;
    t->channels = (int32_t)PNG_IMAGE_SAMPLE_CHANNELS(img.format);
    t->pixels = px;
    return 0;
}
#else
/* A PNG_FOUND=0 build (the portable Python wheel): no decoder. */
static int read_png(const char *path, const void *mem, size_t size, rt_texture *t, char *err, size_t n)
{
    (void)mem; (void)size; (void)t;
    snprintf(err, n, "%s: this build has no PNG decoder (install libpng-dev and rebuild)", path);
    return -1;
}
#endif

#ifdef WT_HAVE_JPEG
typedef struct { struct jpeg_error_mgr mgr; jmp_buf jump; char msg[JMSG_LENGTH_MAX]; } jpeg_err;

static void jpeg_fail(j_common_ptr c)
{
    jpeg_err *e = (jpeg_err *)(void *)c->err;
    (*c->err->format_message)(c, e->msg);
    longjmp(e->jump, 1);
}

static int read_jpeg(const char *path, const void *mem, size_t size, rt_texture *t, char *err, size_t n)
{
    struct jpeg_decompress_struct d;
    jpeg_err je;
    unsigned char *volatile px = NULL;
    FILE *f = mem ? NULL : fopen(path, "rb");
    size_t row;
    if (!mem && !f) { snprintf(err, n, "%s: %s", path, strerror(errno)); return -1; }
    d.err = jpeg_std_error(&je.mgr);
    je.mgr.error_exit = jpeg_fail;
    if (setjmp(je.jump)) {
        snprintf(err, n, "%s: %s", path, je.msg);
        jpeg_destroy_decompress(&d);
        if (f) fclose(f);
        free(px);
        return -1;
    }
    jpeg_create_decompress(&d);
    if (mem) jpeg_mem_src(&d, (const unsigned char *)mem, (unsigned long)size);
    else jpeg_stdio_src(&d, f);
    jpeg_read_header(&d, TRUE);
    /* Grey stays grey; everything else (YCbCr, CMYK) comes out RGB. */
    d.out_color_space = d.jpeg_color_space == JCS_GRAYSCALE ? JCS_GRAYSCALE : JCS_RGB;
    jpeg_start_decompress(&d);
    if (d.output_width > 65536 || d.output_height > 65536) {
        snprintf(err, n, "%s: %ux%u texels, more than 65536 per side", path, (unsigned)d.output_width,
                 (unsigned)d.output_height);
        jpeg_destroy_decompress(&d);
        if (f) fclose(f);
        return -1;
    }
    row = (size_t)d.output_width * (size_t)d.output_components;
    px = malloc(row * d.output_height);
    if (!px) { snprintf(err, n, "%s: out of memory", path); jpeg_destroy_decompress(&d); if (f) fclose(f); return -1; }
    while (d.output_scanline < d.output_height) {
        JSAMPROW r = px + row * d.output_scanline;
        jpeg_read_scanlines(&d, &r, 1);
    }
    jpeg_finish_decompress(&d);
    t->width = (int32_t)d.output_width;
    t->height = (int32_t)d.output_height;
    t->channels = d.output_components;
    t->pixels = px;
    jpeg_destroy_decompress(&d);
    if (f) fclose(f);
    return 0;
}
#endif

static int has_ext(const char *path, const char *ext)
{
    size_t lp = strlen(path), le = strlen(ext), i;
    if (lp < le) return 0;
    for (i = 0; i < le; i++) {
        char c = path[lp - le + i];
        if (c >= 'A' && c <= 'Z') c = (char)(c - 'A' + 'a');
        if (c != ext[i]) return 0;
    }
    return 1;
}

int wt_texture_read(const char *path, rt_texture *t, char *err, size_t n)
{
    rt_texture r;
    int e;
    memset(&r, 0, sizeof r);
    r.kind = RT_TEX_IMAGE;
    r.format = RT_TEXEL_U8_SRGB;
    if (has_ext(path, ".png")) e = read_png(path, NULL, 0, &r, err, n);
    else if (has_ext(path, ".jpg") || has_ext(path, ".jpeg")) {
#ifdef WT_HAVE_JPEG
        e = read_jpeg(path, NULL, 0, &r, err, n);
#else
        snprintf(err, n, "%s: this build has no JPEG decoder (install libjpeg-dev and rebuild)", path);
        e = -1;
#endif
    } else {
        snprintf(err, n, "%s: unknown texture format (expected .png, .jpg or .jpeg)", path);
        e = -1;
    }
    if (e) return -1;
    *t = r;
    return 0;
}

int wt_texture_decode(const void *bytes, size_t size, const char *name, rt_texture *t, char *err, size_t n)
{
    const unsigned char *b = (const unsigned char *)bytes;
    rt_texture r;
    int e;
    memset(&r, 0, sizeof r);
    r.kind = RT_TEX_IMAGE;
    r.format = RT_TEXEL_U8_SRGB;
    if (size >= 8 && !memcmp(b, "\x89PNG\r\n\x1a\n", 8)) e = read_png(name, bytes, size, &r, err, n);
    else if (size >= 3 && b[0] == 0xff && b[1] == 0xd8 && b[2] == 0xff) {
#ifdef WT_HAVE_JPEG
        e = read_jpeg(name, bytes, size, &r, err, n);
#else
        snprintf(err, n, "%s: a JPEG image, and this build has no JPEG decoder (install libjpeg-dev and rebuild)", name);
        e = -1;
#endif
    } else {
        snprintf(err, n, "%s: neither PNG nor JPEG (%zu bytes)", name, size);
        e = -1;
    }
    if (e) return -1;
    *t = r;
    return 0;
}
