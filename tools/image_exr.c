/* image_exr.c -- OpenEXR files through OpenEXRCore, the C API of
 * OpenEXR 3 (Debian libopenexr-dev): a C99 tool needs no C++ for it, it
 * is the reference implementation of the format, and it reads back what
 * it wrote, which the tests use.  Scanline storage, ZIP compression
 * (lossless), 32-bit float channels: R G B, and the optional layers Z
 * (depth: distance from the eye along the ray, +inf for the background),
 * N.X N.Y N.Z (shading normal) and id (object id, -1 for the
 * background).  Built only when the Makefile finds OpenEXR
 * (WHITTED_HAVE_EXR); otherwise every call says so. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "whitted_tools.h"

#ifndef WHITTED_HAVE_EXR

int wt_exr_available(void) { return 0; }

int wt_exr_write(const rt_image *img, const char *path, const wt_write_options *o, char *err, size_t n)
{
    (void)img; (void)o;
    snprintf(err, n, "%s: this build has no OpenEXR support (install libopenexr-dev and rebuild)", path);
    return -1;
}

int wt_exr_read_channel(const char *path, const char *channel, int32_t *width, int32_t *height, float **out,
                        char *err, size_t n)
{
    (void)channel; (void)width; (void)height; (void)out;
    snprintf(err, n, "%s: this build has no OpenEXR support (install libopenexr-dev and rebuild)", path);
    return -1;
}

#else

#include <openexr.h>

int wt_exr_available(void) { return 1; }

/* OpenEXRCore reports through a callback; it keeps the first message for
 * our one-line error instead of printing it. */
typedef struct { char msg[256]; } exr_log;

static void on_exr_error(exr_const_context_t ctxt, exr_result_t code, const char *msg)
{
    void *ud = NULL;
    exr_log *log;
    if (exr_get_user_data(ctxt, &ud) != EXR_ERR_SUCCESS || !ud) return;
    log = ud;
    if (!log->msg[0]) snprintf(log->msg, sizeof log->msg, "%s (%s)", msg ? msg : "", exr_get_error_code_as_string(code));
}

static int fail(const char *path, exr_log *log, exr_result_t r, const char *what, char *err, size_t n)
{
    snprintf(err, n, "%s: OpenEXR %s failed: %s", path, what, log->msg[0] ? log->msg : exr_get_error_code_as_string(r));
    return -1;
}

/* A channel to write: its name, first value and step between pixels. */
typedef struct { const char *name; const float *base; int stride; } out_channel;

int wt_exr_write(const rt_image *img, const char *path, const wt_write_options *o, char *err, size_t n)
{
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    exr_context_t ctx = NULL;
    exr_log log;
    exr_result_t r;
    out_channel ch[8];
    int nch = 0, part = 0, lines = 1, y, c, k;
    int32_t w = img->width, h = img->height;
    exr_encode_pipeline_t enc;
    int enc_ready = 0;
    memset(&log, 0, sizeof log);
    init.error_handler_fn = on_exr_error;
    init.user_data = &log;
    ch[nch].name = "R"; ch[nch].base = img->pixels; ch[nch++].stride = 3;
    ch[nch].name = "G"; ch[nch].base = img->pixels + 1; ch[nch++].stride = 3;
    ch[nch].name = "B"; ch[nch].base = img->pixels + 2; ch[nch++].stride = 3;
    if (o && o->depth) { ch[nch].name = "Z"; ch[nch].base = o->depth; ch[nch++].stride = 1; }
    if (o && o->normal) {
        ch[nch].name = "N.X"; ch[nch].base = o->normal; ch[nch++].stride = 3;
        ch[nch].name = "N.Y"; ch[nch].base = o->normal + 1; ch[nch++].stride = 3;
        ch[nch].name = "N.Z"; ch[nch].base = o->normal + 2; ch[nch++].stride = 3;
    }
    if (o && o->object) { ch[nch].name = "id"; ch[nch].base = o->object; ch[nch++].stride = 1; }
    /* Written directly: wt_image_write_with gives a temporary name and
     * renames it on success. */
    r = exr_start_write(&ctx, path, EXR_WRITE_FILE_DIRECTLY, &init);
    if (r != EXR_ERR_SUCCESS) return fail(path, &log, r, "open", err, n);
    r = exr_add_part(ctx, "rgb", EXR_STORAGE_SCANLINE, &part);
    if (r == EXR_ERR_SUCCESS) r = exr_initialize_required_attr_simple(ctx, part, w, h, EXR_COMPRESSION_ZIP);
    for (c = 0; c < nch && r == EXR_ERR_SUCCESS; c++)
        r = exr_add_channel(ctx, part, ch[c].name, EXR_PIXEL_FLOAT,
                            c < 3 ? EXR_PERCEPTUALLY_LOGARITHMIC : EXR_PERCEPTUALLY_LINEAR, 1, 1);
    if (r == EXR_ERR_SUCCESS) r = exr_write_header(ctx);
    if (r == EXR_ERR_SUCCESS) r = exr_get_scanlines_per_chunk(ctx, part, &lines);
    memset(&enc, 0, sizeof enc);
    for (y = 0; y < h && r == EXR_ERR_SUCCESS; y += lines) {
        exr_chunk_info_t ci;
        r = exr_write_scanline_chunk_info(ctx, part, y, &ci);
        if (r != EXR_ERR_SUCCESS) break;
        r = enc_ready ? exr_encoding_update(ctx, part, &ci, &enc) : exr_encoding_initialize(ctx, part, &ci, &enc);
        if (r != EXR_ERR_SUCCESS) break;
        /* The library sorts its channel list by name: match ours to it. */
        for (c = 0; c < enc.channel_count; c++) {
            exr_coding_channel_info_t *e = &enc.channels[c];
            for (k = 0; k < nch && strcmp(ch[k].name, e->channel_name); k++) continue;
            if (k == nch) { r = EXR_ERR_INVALID_ARGUMENT; break; }
            e->user_pixel_stride = (int32_t)(ch[k].stride * sizeof(float));
            e->user_line_stride = (int32_t)((size_t)w * (size_t)ch[k].stride * sizeof(float));
            e->user_data_type = EXR_PIXEL_FLOAT;
            e->user_bytes_per_element = 4;
            e->encode_from_ptr = (const uint8_t *)(ch[k].base + (size_t)y * (size_t)w * (size_t)ch[k].stride);
        }
        if (r == EXR_ERR_SUCCESS && !enc_ready) r = exr_encoding_choose_default_routines(ctx, part, &enc);
        enc_ready = 1;
        if (r == EXR_ERR_SUCCESS) r = exr_encoding_run(ctx, part, &enc);
    }
    if (enc_ready) exr_encoding_destroy(ctx, &enc);
    if (r != EXR_ERR_SUCCESS) {
        exr_finish(&ctx);
        return fail(path, &log, r, "write", err, n);
    }
    r = exr_finish(&ctx);
    if (r != EXR_ERR_SUCCESS) return fail(path, &log, r, "finish", err, n);
    return 0;
}

int wt_exr_read_channel(const char *path, const char *channel, int32_t *width, int32_t *height, float **out,
                        char *err, size_t n)
{
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    exr_context_t ctx = NULL;
    exr_log log;
    exr_result_t r;
    exr_attr_box2i_t dw;
    exr_decode_pipeline_t dec;
    const exr_attr_chlist_t *chl = NULL;
    int lines = 1, y, c, found = 0, dec_ready = 0;
    int32_t w, h;
    float *px = NULL;
    memset(&log, 0, sizeof log);
    init.error_handler_fn = on_exr_error;
    init.user_data = &log;
    r = exr_start_read(&ctx, path, &init);
    if (r != EXR_ERR_SUCCESS) return fail(path, &log, r, "open", err, n);
    r = exr_get_data_window(ctx, 0, &dw);
    if (r == EXR_ERR_SUCCESS) r = exr_get_channels(ctx, 0, &chl);
    if (r == EXR_ERR_SUCCESS) r = exr_get_scanlines_per_chunk(ctx, 0, &lines);
    if (r != EXR_ERR_SUCCESS) { exr_finish(&ctx); return fail(path, &log, r, "read header", err, n); }
    for (c = 0; c < chl->num_channels; c++)
        if (!strcmp(chl->entries[c].name.str, channel)) found = 1;
    w = dw.max.x - dw.min.x + 1;
    h = dw.max.y - dw.min.y + 1;
    if (!found || w <= 0 || h <= 0 || (int64_t)w * h > (1 << 28)) {
        snprintf(err, n, "%s: %s", path, found ? "image size out of range" : "no such channel");
        exr_finish(&ctx);
        return -1;
    }
    px = malloc((size_t)w * (size_t)h * sizeof(float));
    if (!px) { exr_finish(&ctx); snprintf(err, n, "out of memory"); return -1; }
    memset(&dec, 0, sizeof dec);
    for (y = dw.min.y; y <= dw.max.y && r == EXR_ERR_SUCCESS; y += lines) {
        exr_chunk_info_t ci;
        r = exr_read_scanline_chunk_info(ctx, 0, y, &ci);
        if (r != EXR_ERR_SUCCESS) break;
        r = dec_ready ? exr_decoding_update(ctx, 0, &ci, &dec) : exr_decoding_initialize(ctx, 0, &ci, &dec);
        if (r != EXR_ERR_SUCCESS) break;
        for (c = 0; c < dec.channel_count; c++) {
            exr_coding_channel_info_t *d = &dec.channels[c];
            if (strcmp(d->channel_name, channel)) { d->decode_to_ptr = NULL; continue; }
            d->user_pixel_stride = 4;
            d->user_line_stride = (int32_t)((size_t)w * 4);
            d->user_data_type = EXR_PIXEL_FLOAT;
            d->user_bytes_per_element = 4;
            d->decode_to_ptr = (uint8_t *)(px + (size_t)(ci.start_y - dw.min.y) * (size_t)w);
        }
        if (!dec_ready) r = exr_decoding_choose_default_routines(ctx, 0, &dec);
        dec_ready = 1;
        if (r == EXR_ERR_SUCCESS) r = exr_decoding_run(ctx, 0, &dec);
    }
    if (dec_ready) exr_decoding_destroy(ctx, &dec);
    exr_finish(&ctx);
    if (r != EXR_ERR_SUCCESS) { free(px); return fail(path, &log, r, "read", err, n); }
    *width = w;
    *height = h;
    *out = px;
    return 0;
}

#endif
