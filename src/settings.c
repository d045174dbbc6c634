/* settings.c -- render settings: our defaults and their validation. */
#include <string.h>
#include "scene_layout.h"

/* Defaults come from the speed/accuracy curves in docs/accuracy.md: each
 * at the knee of its curve. */
void rt_settings_default(rt_settings *st)
{
    if (!st) return;
    memset(st, 0, sizeof *st);
    st->max_depth = 16;             /* with the cutoff, cheap and 10x closer to the limit */
    st->aa = RT_AA_CENTER;
    st->spp = 1;
    st->filter = RT_FILTER_BOX;
    st->light_samples = 8;          /* penumbra noise 5.5 -> 1.7 display steps */
    st->light_sampling = RT_SAMPLE_SOBOL; /* lowest typical and worst error at power-of-two N */
    st->fresnel = RT_FRESNEL_EXACT;  /* Schlick errs up to 0.076 (diamond); no measurable cost */
    st->epsilon_mode = RT_EPS_OFFSET;
    st->epsilon = 1e-4f;
    st->shadows = 1;
    st->debug = RT_DEBUG_NONE;
    st->cutoff = 1e-3f;             /* adds <= 6e-4 error, 85% fewer rays on mount at depth 12 */
}

rt_status settings_check(const rt_settings *st, char *msg, size_t n)
{
    if (!st) { msg_printf(msg, n, "settings: NULL"); return RT_ERR_INVALID_ARG; }
    if (st->max_depth < 0 || st->max_depth > RT_MAX_DEPTH) {
        msg_printf(msg, n, "settings: max_depth must be 0..%d, got %d", RT_MAX_DEPTH, (int)st->max_depth);
        return RT_ERR_RANGE;
    }
    if (st->spp < 1 || st->spp > RT_MAX_SPP) {
        msg_printf(msg, n, "settings: spp must be 1..%d, got %d", RT_MAX_SPP, (int)st->spp);
        return RT_ERR_RANGE;
    }
    if (st->light_samples < 1 || st->light_samples > RT_MAX_SPP) {
        msg_printf(msg, n, "settings: light_samples must be 1..%d, got %d", RT_MAX_SPP, (int)st->light_samples);
        return RT_ERR_RANGE;
    }
    if (st->aa < RT_AA_CENTER || st->aa > RT_AA_JITTER || st->filter < RT_FILTER_BOX ||
        st->filter > RT_FILTER_TENT || st->light_sampling < RT_SAMPLE_GRID ||
        st->light_sampling > RT_SAMPLE_SOBOL || st->fresnel < RT_FRESNEL_SCHLICK ||
        st->fresnel > RT_FRESNEL_EXACT || st->epsilon_mode < RT_EPS_OFFSET ||
        st->epsilon_mode > RT_EPS_RELATIVE || st->debug < RT_DEBUG_NONE || st->debug > RT_DEBUG_RAYDEPTH) {
        msg_printf(msg, n, "settings: unknown aa, filter, light_sampling, fresnel, epsilon_mode or debug value");
        return RT_ERR_RANGE;
    }
    if (!isfinite(st->epsilon) || st->epsilon < 0 || !isfinite(st->cutoff) || st->cutoff < 0) {
        msg_printf(msg, n, "settings: epsilon and cutoff must be finite and >= 0");
        return RT_ERR_RANGE;
    }
    return RT_OK;
}
