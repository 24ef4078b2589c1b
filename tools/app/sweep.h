/* sweep.h: `snake-run --sweep SCENARIO --seeds K [--jobs J] [--out DIR]`: K cluttered
 * fields (the scenario's obstacles.random with seeds base .. base+K-1, the sensor's noise
 * seed moved along) run on all cores, one forked worker per core, each field a whole
 * navigation run; reports success rate, collisions, timeouts and time to goal, with a
 * progress line on stderr.  docs/nav.md, "Sweeps". */
#ifndef SNAKE_TOOLS_NAV_SWEEP_H
#define SNAKE_TOOLS_NAV_SWEEP_H

/* seeds_arg: K as given on the command line; jobs 0: one per online core; out may be NULL
 * (no files).  Returns the exit status (0 done, 1 a worker failed, 2 bad input). */
int app_sweep(const char *scenario, const char *seeds_arg, int jobs, const char *out, int quiet);

#endif
