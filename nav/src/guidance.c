/* guidance.c: the virtual target that leads the robot along the waypoints and around the
 * restricted areas of the PTEM (paper section IV.C; rules in docs/nav.md, "Guidance rules"). */
#include "snakenav/guidance.h"

#include <math.h>

#define PI 3.141592653589793238463

/* Directions tried around a blocked waypoint's proximity circle. */
#define END_SEARCH_DIRS 32
/* Halvings of the advance tried before the target waits for line of sight. */
#define ADVANCE_TRIES 4
/* Below this fraction of v_max the slowed target stops (else it creeps on for ever). */
#define STOP_FRAC 0.05
#define RESUME_FRAC 0.25

void sn_guide_cfg_default(sn_guide_cfg *cfg, double v_max)
{
    cfg->v_max = v_max;
    cfg->lead_time = 3.0;
    cfg->slack = 0.3;
    cfg->offset_step = 0.01;
    cfg->offset_max = 1.5;
    cfg->bend_extra = 0.05;
    cfg->los_step = 0.01;
    cfg->v_min_frac = 0.5;
    cfg->aim_min = 0.03;
    cfg->turn_slow = 0.6;
    cfg->v_turn_frac = 0.3;
    cfg->approach_in = 0.5;
    cfg->approach_angle = 80.0 * PI / 180.0;
    cfg->approach_out = 0.9;
    cfg->pass_lead = 0.45;
    cfg->ref_back = 0.0;
    cfg->aim_hold = 0.1;
    cfg->pass_tol = 0.05;
    cfg->pass_near = 0.15;
    cfg->los_near = 0.15;
    cfg->proximity = 0.1;
}

double sn_wrap(double a)
{
    a = fmod(a + PI, 2.0 * PI);
    if (a <= 0.0)
        a += 2.0 * PI;
    return a - PI;
}

void sn_guide_leg(sn_guide *g, const double a[2], const double b[2])
{
    g->a[0] = a[0];
    g->a[1] = a[1];
    g->b[0] = b[0];
    g->b[1] = b[1];
    g->s = 0.0;
    g->offset = 0.0;
    g->side = 0.0;
    g->target[0] = a[0];
    g->target[1] = a[1];
    g->flags = 0;
    g->waiting = 0;
    g->go_out = 0;
    g->has_c = 0;
    g->no_pass = 0;
}

static int is_free(const sn_gauss *gs, int n, double fr, double x, double y)
{
    return !sn_ptem_restricted(gs, n, fr, x, y);
}

int sn_guide_end_point(const sn_guide_cfg *cfg, const sn_gauss *gs, int n, double fr,
                       const double b[2], const double from[2], double out[2])
{
    if (is_free(gs, n, fr, b[0], b[1])) {
        out[0] = b[0];
        out[1] = b[1];
        return 0;
    }
    /* rings inside the proximity circle, nearest first; on a ring the point nearest `from` */
    static const double ring[3] = {0.3, 0.6, 0.9};
    for (int k = 0; k < 3; k++) {
        double rr = ring[k] * cfg->proximity, best = INFINITY;
        for (int j = 0; j < END_SEARCH_DIRS; j++) {
            double a = 2.0 * PI * j / END_SEARCH_DIRS;
            double x = b[0] + rr * cos(a), y = b[1] + rr * sin(a);
            if (!is_free(gs, n, fr, x, y))
                continue;
            double d = hypot(x - from[0], y - from[1]);
            if (d < best) {
                best = d;
                out[0] = x;
                out[1] = y;
            }
        }
        if (best < INFINITY)
            return 0;
    }
    return -1;
}

/* The Gaussian contributing most at (x, y). */
static int strongest(const sn_gauss *gs, int n, double x, double y)
{
    int best = -1;
    double fb = -1.0;
    for (int i = 0; i < n; i++) {
        double f = sn_ptem_density(gs[i].sigma, hypot(x - gs[i].x, y - gs[i].y));
        if (f > fb) {
            fb = f;
            best = i;
        }
    }
    return best;
}

/* Whether the target may stand at offset o (grid index i) of progress s: the point and the
 * points bend_extra to either side of it are outside A_r. */
static int offset_ok(const sn_guide_cfg *cfg, const sn_gauss *gs, int n, double fr,
                     const double base[2], const double nrm[2], int i)
{
    double o = i * cfg->offset_step;
    for (int k = -1; k <= 1; k++) {
        double oe = o + k * cfg->bend_extra;
        if (!is_free(gs, n, fr, base[0] + oe * nrm[0], base[1] + oe * nrm[1]))
            return 0;
    }
    return 1;
}

/* Free point for progress s, continuous in the current offset: within the free interval of
 * offsets that holds the current offset (or, when that is closed, the nearest free offset,
 * on the preferred side first), the one nearest the leg.  So the target slides along the
 * boundary of an area instead of jumping across it, and returns to the leg once past it.
 * Returns 0 with the point and offset, or -1 when no offset up to offset_max is free. */
static int leg_point_on(const sn_guide *g, const double la[2], const double lb[2],
                        const sn_guide_cfg *cfg, const sn_gauss *gs, int n, double fr, double s,
                        double *side, double p[2], double *offset)
{
    double dx = lb[0] - la[0], dy = lb[1] - la[1];
    double len = hypot(dx, dy);
    double ux = len > 0 ? dx / len : 1.0, uy = len > 0 ? dy / len : 0.0;
    const double nrm[2] = {-uy, ux}; /* left normal */
    const double base[2] = {la[0] + s * ux, la[1] + s * uy};
    int imax = (int)floor(cfg->offset_max / cfg->offset_step + 1e-9);
    int i0 = (int)lround(g->offset / cfg->offset_step);
    if (i0 > imax) i0 = imax;
    if (i0 < -imax) i0 = -imax;
    int i = i0, found = offset_ok(cfg, gs, n, fr, base, nrm, i0);
    if (!found) {
        double first = *side;
        if (i0 != 0)
            first = i0 > 0 ? 1.0 : -1.0;
        if (first == 0.0) {
            int k = strongest(gs, n, base[0], base[1]);
            double cr = ux * (gs[k].y - base[1]) - uy * (gs[k].x - base[0]); /* > 0: centre left */
            first = cr > 0.0 ? -1.0 : 1.0;
        }
        for (int j = 1; j <= 2 * imax && !found; j++) {
            for (int pass = 0; pass < 2 && !found; pass++) {
                int c = i0 + (pass == 0 ? 1 : -1) * (int)first * j;
                if (c < -imax || c > imax)
                    continue;
                if (offset_ok(cfg, gs, n, fr, base, nrm, c)) {
                    i = c;
                    found = 1;
                }
            }
        }
        if (!found)
            return -1;
    }
    /* slide toward the leg inside the free interval */
    while (i != 0 && offset_ok(cfg, gs, n, fr, base, nrm, i - (i > 0 ? 1 : -1)))
        i -= i > 0 ? 1 : -1;
    double o = i * cfg->offset_step;
    p[0] = base[0] + o * nrm[0];
    p[1] = base[1] + o * nrm[1];
    *offset = o;
    if (i != 0)
        *side = i > 0 ? 1.0 : -1.0;
    return 0;
}

/* The path's point at progress s: on the leg a -> b, or past b on the next leg b -> c. */
static int leg_point(const sn_guide *g, const sn_guide_cfg *cfg, const sn_gauss *gs, int n,
                     double fr, double s, double *side, double p[2], double *offset)
{
    double len = hypot(g->b[0] - g->a[0], g->b[1] - g->a[1]);
    if (s <= len || !g->has_c)
        return leg_point_on(g, g->a, g->b, cfg, gs, n, fr, s, side, p, offset);
    return leg_point_on(g, g->b, g->c, cfg, gs, n, fr, s - len, side, p, offset);
}

/* Whether the robot (steered pose p) is lined up to go through the intermediate waypoint b:
 * within pass_near of it, or b ahead with the heading line passing within pass_tol of it.
 * A snake's heading lags its command by seconds; a target that runs on along the next leg
 * while the robot is still turning in from the side pulls it across the corner, outside
 * the proximity circle (and the missed approach then loops it round). */
static int lined_up(const sn_guide *g, const sn_guide_cfg *cfg, const sn_pose *p)
{
    if (cfg->pass_tol <= 0.0)
        return 1;
    double wx = g->b[0] - p->x, wy = g->b[1] - p->y;
    if (hypot(wx, wy) <= cfg->pass_near)
        return 1;
    double ux = cos(p->heading), uy = sin(p->heading);
    double along = wx * ux + wy * uy, cross = fabs(-uy * wx + ux * wy);
    return along > 0.0 && cross <= cfg->pass_tol;
}

/* How far the target may go: to the waypoint, or pass_lead past it on the next leg. */
static double path_end(const sn_guide *g, const sn_guide_cfg *cfg)
{
    double len = hypot(g->b[0] - g->a[0], g->b[1] - g->a[1]);
    if (!g->has_c || g->no_pass)
        return len;
    double l2 = hypot(g->c[0] - g->b[0], g->c[1] - g->b[1]);
    return len + (cfg->pass_lead < l2 ? cfg->pass_lead : l2);
}

void sn_guide_set_next(sn_guide *g, const double c[2])
{
    if (c) {
        g->c[0] = c[0];
        g->c[1] = c[1];
        g->has_c = 1;
    } else {
        g->has_c = 0;
    }
}

void sn_guide_advance(sn_guide *g, const double c[2])
{
    double len = hypot(g->b[0] - g->a[0], g->b[1] - g->a[1]);
    g->a[0] = g->b[0];
    g->a[1] = g->b[1];
    g->b[0] = g->c[0];
    g->b[1] = g->c[1];
    (void)len;
    /* progress and offset of the target on the new leg, so that it moves on from where it
     * stands (not from the old leg's offset, which means another point on this one) */
    double dx = g->b[0] - g->a[0], dy = g->b[1] - g->a[1], l2 = hypot(dx, dy);
    double ux = l2 > 0 ? dx / l2 : 1.0, uy = l2 > 0 ? dy / l2 : 0.0;
    double wx = g->target[0] - g->a[0], wy = g->target[1] - g->a[1];
    double along = wx * ux + wy * uy;
    g->s = along > 0.0 ? along : 0.0;
    g->offset = -uy * wx + ux * wy;
    g->side = g->offset > 0.0 ? 1.0 : (g->offset < 0.0 ? -1.0 : 0.0);
    g->go_out = 0;
    g->no_pass = 0;
    sn_guide_set_next(g, c);
}

/* Passing waypoints: how far along the path the target may go this step (path_end), held at
 * the waypoint (or where it already is past it: it never moves back, a robot that was lined
 * up has turned toward it since) while the robot is not lined up with it. */
static double pass_limit(const sn_guide *g, const sn_guide_cfg *cfg, const sn_pose *p,
                         unsigned *flags)
{
    double len = path_end(g, cfg);
    double leg_len = hypot(g->b[0] - g->a[0], g->b[1] - g->a[1]);
    if (g->has_c && !g->no_pass && len > leg_len && !lined_up(g, cfg, p)) {
        len = g->s > leg_len ? g->s : leg_len;
        *flags |= SN_G_PASS_HELD;
    }
    return len;
}

/* Lead: how far the nominal point may advance this step; the robot's lag slows and stops
 * it.  A robot that has (nearly) stopped following is waited for; once waiting, the target
 * resumes only at RESUME_FRAC (hysteresis: the body's gait sways d back and forth). */
static double lead_advance(sn_guide *g, const sn_guide_cfg *cfg, const double robot[2],
                           double dt, unsigned *flags)
{
    double lead = cfg->v_max * cfg->lead_time;
    double d = hypot(g->target[0] - robot[0], g->target[1] - robot[1]);
    double ds = cfg->v_max * dt;
    if (d > lead) {
        double k = 1.0 - (d - lead) / cfg->slack;
        if (k < STOP_FRAC || (g->waiting && k < RESUME_FRAC)) {
            ds = 0.0;
            *flags |= SN_G_WAIT_LAG;
        } else {
            ds *= k;
            *flags |= SN_G_SLOWED;
        }
    }
    g->waiting = (*flags & SN_G_WAIT_LAG) != 0;
    return ds;
}

/* Missed approach (banner), decided on the last step's state before the target moves and
 * judged from the point the waypoint is judged at (ref_back behind the steered one).
 * Returns whether the robot goes (or keeps going) straight out; the target then waits. */
static int missed_approach(sn_guide *g, const sn_guide_cfg *cfg, const sn_pose *p,
                           const sn_gauss *gs, int n, double fr)
{
    const double robot[2] = {p->x, p->y};
    const double at[2] = {robot[0] - cfg->ref_back * cos(p->heading),
                          robot[1] - cfg->ref_back * sin(p->heading)};
    double db = hypot(g->b[0] - at[0], g->b[1] - at[1]);
    double e = sn_wrap(atan2(g->b[1] - at[1], g->b[0] - at[0]) - p->heading);
    if (g->go_out) {
        if (db > cfg->approach_out)
            g->go_out = 0;
    } else if ((g->flags & SN_G_AT_END) && db < cfg->approach_in && fabs(e) > cfg->approach_angle) {
        double ahead[2] = {robot[0] + (cfg->approach_out + db) * cos(p->heading),
                           robot[1] + (cfg->approach_out + db) * sin(p->heading)};
        g->go_out = sn_ptem_segment_clear(gs, n, fr, robot, ahead, cfg->los_step);
        if (g->go_out && g->has_c) {
            /* passed an intermediate waypoint: the target comes back to it and waits
             * there (no more passing) until the robot has reached it */
            g->no_pass = 1;
            double l1 = hypot(g->b[0] - g->a[0], g->b[1] - g->a[1]);
            if (g->s > l1)
                g->s = l1;
            g->offset = 0.0;
        }
    }
    return g->go_out;
}

/* End of the last leg: the target stands at the (free) end point, when there is one. */
static void hold_at_end(sn_guide *g, int end_ok, const double end[2], unsigned *flags)
{
    if (end_ok) {
        g->target[0] = end[0];
        g->target[1] = end[1];
    }
    g->offset = 0.0;
    *flags |= SN_G_AT_END;
}

/* Bending: the target stays where it is while that is free; when the map has grown over
 * it, it moves to the nearest free offset at its progress (the only jump it makes).
 * Returns 0, or -1 (SN_G_BLOCKED) when no offset is free. */
static int keep_free(sn_guide *g, const sn_guide_cfg *cfg, const sn_gauss *gs, int n,
                     double fr, unsigned *flags)
{
    if (is_free(gs, n, fr, g->target[0], g->target[1]))
        return 0;
    double side = g->side, cur[2], off;
    if (leg_point(g, cfg, gs, n, fr, g->s, &side, cur, &off) != 0) {
        *flags |= SN_G_BLOCKED;
        return -1;
    }
    g->target[0] = cur[0];
    g->target[1] = cur[1];
    g->offset = off;
    g->side = off != 0.0 ? side : 0.0;
    return 0;
}

/* Line of sight to pt from the robot; a robot that has come within los_near of a waiting
 * target sees on from the target's place (else a robot that has run up to or past it,
 * hugging the area, waits there for ever). */
static int seen(const sn_guide *g, const sn_guide_cfg *cfg, const sn_gauss *gs, int n,
                double fr, const double robot[2], const double pt[2])
{
    int ok = sn_ptem_segment_clear(gs, n, fr, robot, pt, cfg->los_step);
    if (!ok && hypot(g->target[0] - robot[0], g->target[1] - robot[1]) < cfg->los_near)
        ok = sn_ptem_segment_clear(gs, n, fr, g->target, pt, cfg->los_step);
    return ok;
}

/* The advance: the target moves ds along the path (at most to len; on the last leg to the
 * free end point), to a point it sees; halved up to ADVANCE_TRIES times, else it waits
 * (SN_G_WAIT_LOS, or SN_G_BLOCKED when no offset is free). */
static void advance(sn_guide *g, const sn_guide_cfg *cfg, const sn_gauss *gs, int n,
                    double fr, const double robot[2], double len, double ds, int end_ok,
                    const double end[2], unsigned *flags)
{
    double try_ds = ds, pt[2], off, side = g->side;
    int los_blocked = 0;
    for (int k = 0; k < ADVANCE_TRIES; k++, try_ds *= 0.5) {
        double s_new = g->s + try_ds;
        if (s_new >= len && !g->has_c) {
            /* the last leg's end: stop at the (free) end point */
            if (!end_ok)
                break;
            pt[0] = end[0];
            pt[1] = end[1];
            off = 0.0;
            s_new = len;
        } else {
            if (s_new > len)
                s_new = len;
            double sd = g->side;
            if (leg_point(g, cfg, gs, n, fr, s_new, &sd, pt, &off) != 0) {
                *flags |= SN_G_BLOCKED;
                break;
            }
            side = sd;
        }
        if (!seen(g, cfg, gs, n, fr, robot, pt)) {
            los_blocked = 1;
            continue;
        }
        g->s = s_new;
        g->target[0] = pt[0];
        g->target[1] = pt[1];
        g->offset = off;
        g->side = off != 0.0 ? side : 0.0;
        return;
    }
    if (los_blocked && !(*flags & SN_G_BLOCKED))
        *flags |= SN_G_WAIT_LOS;
}

/* Heading command toward the target at distance d, continuous with the heading.  A target
 * on the path within aim_hold is aimed at along the path's bearing there (atan2 of so
 * short a vector points anywhere, even backward, as at the start); a bent one within
 * aim_min keeps the last command; a missed approach goes straight out (SN_G_GO_OUT). */
static void heading_command(sn_guide *g, const sn_guide_cfg *cfg, const sn_pose *p, double d,
                            unsigned *flags)
{
    const double robot[2] = {p->x, p->y};
    if (d < cfg->aim_hold && g->offset == 0.0) {
        double leg_len = hypot(g->b[0] - g->a[0], g->b[1] - g->a[1]);
        const double *la = g->a, *lb = g->b;
        if (g->s > leg_len && g->has_c) {
            la = g->b;
            lb = g->c;
        }
        double psi = atan2(lb[1] - la[1], lb[0] - la[0]);
        if (lb[0] == la[0] && lb[1] == la[1])
            psi = g->have_heading ? g->heading_cmd : p->heading;
        g->heading_cmd = p->heading + sn_wrap(psi - p->heading);
        g->have_heading = 1;
    } else if (d >= cfg->aim_min || !g->have_heading) {
        double psi = d > 0.0 ? atan2(g->target[1] - robot[1], g->target[0] - robot[0]) : p->heading;
        g->heading_cmd = p->heading + sn_wrap(psi - p->heading);
        g->have_heading = 1;
    }
    if (g->go_out) {
        g->heading_cmd = p->heading; /* straight out */
        *flags |= SN_G_GO_OUT;
    }
}

/* Speed command as a fraction of v_max: clamp(d / lead, v_min_frac, 1), times
 * max(1 - |e| / turn_slow, v_turn_frac) with e the heading error (a snake turns by biasing
 * its gait, and a fast, strongly biased gait stalls rather than turns). */
static double speed_frac(const sn_guide *g, const sn_guide_cfg *cfg, const sn_pose *p, double d)
{
    double lead = cfg->v_max * cfg->lead_time;
    double frac = lead > 0 ? d / lead : 1.0;
    if (frac < cfg->v_min_frac)
        frac = cfg->v_min_frac;
    if (frac > 1.0)
        frac = 1.0;
    if (cfg->turn_slow > 0.0) {
        double e = fabs(g->heading_cmd - p->heading);
        double k = 1.0 - e / cfg->turn_slow;
        frac *= k > cfg->v_turn_frac ? k : cfg->v_turn_frac;
    }
    return frac;
}

unsigned sn_guide_step(sn_guide *g, const sn_guide_cfg *cfg, const sn_pose *p,
                       const sn_gauss *gs, int n, double fr, double dt,
                       double *heading_cmd, double *speed_cmd)
{
    unsigned flags = 0;
    const double robot[2] = {p->x, p->y};
    double len = pass_limit(g, cfg, p, &flags);
    double ds = lead_advance(g, cfg, robot, dt, &flags);
    if (cfg->approach_out > 0.0 && missed_approach(g, cfg, p, gs, n, fr))
        ds = 0.0; /* the target waits where it is while the robot goes out */

    double end[2];
    int end_ok = sn_guide_end_point(cfg, gs, n, fr, g->b, robot, end) == 0;
    if (!end_ok)
        flags |= SN_G_END_BLOCKED;

    /* the target's own point at the current progress (the map may have grown under it) */
    if (g->s >= len && !g->has_c) {
        hold_at_end(g, end_ok, end, &flags);
    } else {
        if (keep_free(g, cfg, gs, n, fr, &flags) == 0 && ds > 0.0)
            advance(g, cfg, gs, n, fr, robot, len, ds, end_ok, end, &flags);
        if (g->s >= len)
            flags |= SN_G_AT_END;
    }
    if (g->offset != 0.0)
        flags |= SN_G_BENT;

    double d = hypot(g->target[0] - robot[0], g->target[1] - robot[1]);
    heading_command(g, cfg, p, d, &flags);
    *heading_cmd = g->heading_cmd;
    *speed_cmd = cfg->v_max * speed_frac(g, cfg, p, d);
    g->flags = flags;
    return flags;
}
