/* settings.c -- render settings: our defaults and their validation. */
#include <string.h>
#include "scene_layout.h"

/* Defaults come from the speed/accuracy curves in docs/accuracy.md: each
 * at the knee of its curve. */
void rt_settings_default(rt_settings *set)
{
    if (!set) return;
    memset(set, 0, sizeof *set);
    set->max_depth = 16;             /* with the cutoff, cheap and 10x closer to the limit */
    set->aa = RT_AA_CENTER;
    set->spp = 1;
    set->filter = RT_FILTER_BOX;
    set->light_samples = 8;          /* penumbra noise 5.5 -> 1.7 display steps */
    set->light_sampling = RT_SAMPLE_SOBOL; /* lowest typical and worst error at power-of-two N */
    set->fresnel = RT_FRESNEL_EXACT;  /* Schlick errs up to 0.076 (diamond); no measurable cost */
    set->epsilon_mode = RT_EPS_OFFSET;
    set->epsilon = 1e-4f;
    set->shadows = 1;
    set->debug = RT_DEBUG_NONE;
    set->cutoff = 1e-3f;             /* adds <= 6e-4 error, 85% fewer rays on mount at depth 12 */
    set->lens_samples = 4;           /* docs/accuracy.md: lens chart */
    set->glossy_samples = 4;         /* docs/accuracy.md: glossy chart */
}

rt_status rti_settings_check(const rt_settings *set, char *msg, size_t n)
{
    if (!set) { rti_msg_printf(msg, n, "settings: NULL"); return RT_ERR_INVALID_ARG; }
    if (set->max_depth < 0 || set->max_depth > RT_MAX_DEPTH) {
        rti_msg_printf(msg, n, "settings: max_depth must be 0..%d, got %d", RT_MAX_DEPTH, (int)set->max_depth);
        return RT_ERR_RANGE;
    }
    if (set->spp < 1 || set->spp > RT_MAX_SPP) {
        rti_msg_printf(msg, n, "settings: spp must be 1..%d, got %d", RT_MAX_SPP, (int)set->spp);
        return RT_ERR_RANGE;
    }
    if (set->light_samples < 1 || set->light_samples > RT_MAX_SPP) {
        rti_msg_printf(msg, n, "settings: light_samples must be 1..%d, got %d", RT_MAX_SPP, (int)set->light_samples);
        return RT_ERR_RANGE;
    }
    if (set->lens_samples < 1 || set->lens_samples > RT_MAX_SPP) {
        rti_msg_printf(msg, n, "settings: lens_samples must be 1..%d, got %d", RT_MAX_SPP, (int)set->lens_samples);
        return RT_ERR_RANGE;
    }
    if (set->glossy_samples < 1 || set->glossy_samples > RT_MAX_GLOSSY) {
        rti_msg_printf(msg, n, "settings: glossy_samples must be 1..%d, got %d", RT_MAX_GLOSSY, (int)set->glossy_samples);
        return RT_ERR_RANGE;
    }
    if (set->aa < RT_AA_CENTER || set->aa > RT_AA_JITTER || set->filter < RT_FILTER_BOX ||
        set->filter > RT_FILTER_TENT || set->light_sampling < RT_SAMPLE_GRID ||
        set->light_sampling > RT_SAMPLE_SOBOL || set->fresnel < RT_FRESNEL_SCHLICK ||
        set->fresnel > RT_FRESNEL_EXACT || set->epsilon_mode < RT_EPS_OFFSET ||
        set->epsilon_mode > RT_EPS_RELATIVE || set->debug < RT_DEBUG_NONE || set->debug > RT_DEBUG_RAYDEPTH) {
        rti_msg_printf(msg, n, "settings: unknown aa, filter, light_sampling, fresnel, epsilon_mode or debug value");
        return RT_ERR_RANGE;
    }
    if (!isfinite(set->epsilon) || set->epsilon < 0 || !isfinite(set->cutoff) || set->cutoff < 0) {
        rti_msg_printf(msg, n, "settings: epsilon and cutoff must be finite and >= 0");
        return RT_ERR_RANGE;
    }
    return RT_OK;
}
