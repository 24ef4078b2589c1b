/* Synthetic runs: a travelling wave along the body, carried forward at constant speed. */
#include "synth.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>

/* The link angles of one row are held on the stack; a synthetic run has at most this many links. */
#define SYNTH_MAX_LINKS 64

void synth_defaults(synth_cfg *c)
{
    *c = (synth_cfg){.nlinks = 6, .link_length = 0.16, .link_width = 0.05, .duration = 60, .dt = 0.001,
                     .speed = 0.15, .amplitude = 0.5, .omega = 2 * 3.14159265358979323846, .beta = 1.2566,
                     .x0 = 0, .y0 = 0, .nav = 1, .obstacle = {2.5, 0.27, 0.075}, .target_dy = 0};
}

double synth_theta(const synth_cfg *c, int i, double t)
{
    return c->amplitude * sin(c->omega * t - i * c->beta);
}

/* Centre of mass relative to the tail tip for equal links (the mean of the link centres). */
static void com_offset(const synth_cfg *c, double t, double *dx, double *dy)
{
    double px = 0, py = 0, sx = 0, sy = 0;
    for (int i = 0; i < c->nlinks; i++) {
        double th = synth_theta(c, i, t);
        sx += px + 0.5 * c->link_length * cos(th);
        sy += py + 0.5 * c->link_length * sin(th);
        px += c->link_length * cos(th);
        py += c->link_length * sin(th);
    }
    *dx = sx / c->nlinks;
    *dy = sy / c->nlinks;
}

void synth_tail(const synth_cfg *c, double t, double *x, double *y)
{
    double dx, dy;
    com_offset(c, t, &dx, &dy);
    *x = c->x0 + c->speed * t - dx;
    *y = c->y0 - dy;
}

int synth_write(const synth_cfg *c, const char *dir)
{
    if (c->nlinks < 1 || c->nlinks > SYNTH_MAX_LINKS) {
        errno = EINVAL; /* refused before any file is written */
        return -1;
    }
    char path[4096];
    snprintf(path, sizeof path, "%s/log.csv", dir);
    FILE *f = fopen(path, "w");
    if (!f)
        return -1;
    int J = c->nlinks - 1;
    fprintf(f, "t,x,y");
    for (int i = 1; i <= c->nlinks; i++)
        fprintf(f, ",theta%d", i);
    fprintf(f, ",com_x,com_y,com_vx,com_vy,heading,heading_cmd,vt,vt_cmd,gamma_c,omega_c");
    for (int i = 1; i <= J; i++)
        fprintf(f, ",phi%d", i);
    for (int i = 1; i <= J; i++)
        fprintf(f, ",phi_ref%d", i);
    for (int i = 1; i <= J; i++)
        fprintf(f, ",tau%d", i);
    fprintf(f, ",mode");
    if (c->nav)
        fprintf(f, ",target_x,target_y,nav_state,waypoint");
    fprintf(f, "\n");
    long n = lround(c->duration / c->dt);
    double th[SYNTH_MAX_LINKS] = {0}; /* each row fills th[0 .. nlinks-1] before reading it */
    for (long k = 0; k <= n; k++) {
        double t = k * c->dt, x, y, mean = 0;
        synth_tail(c, t, &x, &y);
        fprintf(f, "%.9g,%.9g,%.9g", t, x, y);
        for (int i = 0; i < c->nlinks; i++) {
            th[i] = synth_theta(c, i, t);
            mean += th[i] / c->nlinks;
            fprintf(f, ",%.9g", th[i]);
        }
        double cx = c->x0 + c->speed * t, cy = c->y0;
        fprintf(f, ",%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g", cx, cy, c->speed, 0.0, mean, 0.0, c->speed,
                c->speed, 0.0, c->omega);
        for (int i = 0; i < J; i++)
            fprintf(f, ",%.9g", th[i] - th[i + 1]);
        for (int i = 0; i < J; i++)
            fprintf(f, ",%.9g", 1.05 * (th[i] - th[i + 1]));
        for (int i = 0; i < J; i++)
            fprintf(f, ",%.9g", 0.05 * sin(c->omega * t - i));
        fprintf(f, ",1");
        if (c->nav)
            fprintf(f, ",%.9g,%.9g,%d,%d", cx + 0.4, cy + c->target_dy + 0.05 * sin(0.3 * t), 1, (int)(t / 20));
        fprintf(f, "\n");
    }
    if (fclose(f) != 0)
        return -1;
    snprintf(path, sizeof path, "%s/summary.json", dir);
    f = fopen(path, "w");
    if (!f)
        return -1;
    fprintf(f, "{\n  \"scenario\": \"synthetic\",\n  \"settings\": {\"robot\": {\"links\": %d, \"link_length\": %.9g, "
               "\"link_width\": %.9g}},\n  \"metrics\": {\"duration\": %.9g}",
            c->nlinks, c->link_length, c->link_width, c->duration);
    if (c->nav) {
        const double *o = c->obstacle;
        double end = c->x0 + c->speed * c->duration;
        fprintf(f,
                ",\n  \"nav\": {\"waypoints\": [[%.9g, %.9g], [%.9g, %.9g]], \"proximity\": 0.1,\n"
                "    \"obstacles_true\": [[%.9g, %.9g, %.9g]],\n    \"obstacles_est\": [[%.9g, %.9g, %.9g]],\n"
                "    \"ptem\": {\"threshold\": 1.0, \"gaussians\": [[%.9g, %.9g, %.9g]]},\n"
                "    \"states\": [\"idle\", \"track\"], \"transitions\": []}",
                0.5 * end, c->y0, end, c->y0, o[0], o[1], o[2], o[0] + 0.05, o[1] - 0.03, o[2] * 1.8, o[0], o[1],
                o[2] * 0.8);
    }
    fprintf(f, "\n}\n");
    return fclose(f) == 0 ? 0 : -1;
}
