/* experiments.h -- each experiment prints one CSV table on stdout. */
#ifndef ACC_EXPERIMENTS_H
#define ACC_EXPERIMENTS_H

void exp_soft(void);       /* area-light sampling: grid / jitter / halton / sobol vs N */
void exp_profile(void);    /* one row across the penumbra at 4 x 4 samples */
void exp_precision(void);  /* float vs double evaluation of the disk formula */
void exp_aa(void);         /* pixel sampling and filter vs exact coverage */
void exp_fresnel(void);    /* Schlick and the library's exact Fresnel vs reference, per angle */
void exp_fresnel_cost(void); /* per-call cost and render-level difference */
void exp_depth(void);      /* max_depth vs the closed-form mirror corridor, and on SPD scenes */
void exp_cutoff(void);     /* adaptive depth cut-off: time saved, error added */
void exp_lens(void);       /* lens samples per camera sample vs a converged depth-of-field image */
void exp_glossy(void);     /* glossy samples per lobe vs a converged glossy floor */
void exp_texfilter(void);  /* nearest vs bilinear texture lookups, with pixel supersampling */

#endif
