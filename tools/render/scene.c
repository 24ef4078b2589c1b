/* OpenGL (compatibility profile, immediate mode) drawing of a run into an OSMesa buffer.
 * Everything is drawn in pixel coordinates; world points are mapped on the CPU with one
 * scale for x and y, so a metre is the same length in both directions. */
#define GL_GLEXT_PROTOTYPES 1
#include "scene.h"

#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "font5x7.h"
#include "snakenav/ptem.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* A dashed path drawn up to a time: GL_LINES vertex pairs with the time of each dash's end. */
typedef struct {
    float *v;  /* x, y pixel pairs, 4 floats per dash */
    double *t; /* time of each dash's end */
    size_t n;  /* dashes */
} dash_path;

/* A solid path: line-strip vertices and their times. */
typedef struct {
    float *v;
    double *t;
    size_t n;
} strip_path;

struct sr_scene {
    const rl_run *run;
    sr_opts o;
    OSMesaContext ctx;
    uint8_t *fb;             /* the OSMesa colour buffer, width*height RGBA */
    GLuint msfbo, msrb;      /* multisampled framebuffer, when samples > 1 */
    GLuint font_tex;
    GLuint heat_tex;
    int have_heat;
    double heat_box[4];      /* world box the heat texture covers */
    int heat_idx;            /* rl_run_map_index of the map the texture shows */
    int heat_built;          /* heat_idx is valid */
    int legend_heat;         /* the final map's heat is in view: legend entry */
    rl_map map;              /* the map drawn now (as of the frame's time) */
    double scale;            /* pixels per metre */
    double ox, oy;           /* pixel of the world origin (GL: y up) */
    int px0, py0, px1, py1;  /* plot area, GL pixel coordinates */
    double view[4];          /* world box shown by the plot area */
    float u;                 /* line unit: 1 at 720 rows */
    int fs;                  /* font scale (integer, glyphs stay crisp) */
    double grid_step;        /* m */
    int legend_corner;       /* chosen on first use, -1 before */
    dash_path com;
    strip_path target;
    double clip[4];          /* geometry is clipped to this pixel box, the image and a margin */
};

/* The margin of the clip box around the image, px: wider than any line drawn. */
#define CLIP_MARGIN 128.0
/* The most dashes a path is drawn with (about 100 MB); a path beyond is cut there. */
#define MAX_DASHES 4000000

static const volatile sig_atomic_t *stop_flag;

void sr_set_interrupt(const volatile sig_atomic_t *flag)
{
    stop_flag = flag;
}

/* Whether the program was asked to stop: long loops end early, the caller discards. */
static int stopped(void)
{
    return stop_flag && *stop_flag;
}

/* ---- small helpers ---- */

static void color(unsigned rgb)
{
    glColor3ub((GLubyte)(rgb >> 16), (GLubyte)(rgb >> 8), (GLubyte)rgb);
}

static void color_a(unsigned rgb, double a)
{
    glColor4ub((GLubyte)(rgb >> 16), (GLubyte)(rgb >> 8), (GLubyte)rgb, (GLubyte)lround(a * 255));
}

static void w2p(const sr_scene *s, double wx, double wy, float *px, float *py)
{
    *px = (float)(s->ox + s->scale * wx);
    *py = (float)(s->oy + s->scale * wy);
}

void sr_world_to_pixel(const sr_scene *s, double wx, double wy, double *col, double *row)
{
    *col = s->ox + s->scale * wx;
    *row = s->o.height - (s->oy + s->scale * wy);
}

double sr_ptem_value(const rl_run *run, double x, double y)
{
    /* Eq. 10 in navigation's own form (snakenav/ptem.h), so the picture is the map it used. */
    double f = 0;
    for (int i = 0; i < run->ngauss; i++)
        f += sn_ptem_density(run->gauss[i][2], hypot(x - run->gauss[i][0], y - run->gauss[i][1]));
    return f;
}

/* The same for one state of the map. */
static double ptem_map_value(const rl_map *m, double x, double y)
{
    double f = 0;
    for (int i = 0; i < m->ngauss; i++)
        f += sn_ptem_density(m->gauss[i][2], hypot(x - m->gauss[i][0], y - m->gauss[i][1]));
    return f;
}

static int circle_segments(double r_px)
{
    double n = r_px * 0.8;
    return n < 24 ? 24 : n > 256 ? 256 : (int)n;
}

/* Whether the box [x0, x1] x [y0, y1] lies inside / misses the clip box. */
static int box_inside(const sr_scene *s, double x0, double y0, double x1, double y1)
{
    return x0 >= s->clip[0] && y0 >= s->clip[1] && x1 <= s->clip[2] && y1 <= s->clip[3];
}

static int box_misses(const sr_scene *s, double x0, double y0, double x1, double y1)
{
    return !(x1 >= s->clip[0] && y1 >= s->clip[1] && x0 <= s->clip[2] && y0 <= s->clip[3]);
}

/* A convex polygon (n <= 260 vertices, x y pairs) clipped to the clip box (Sutherland-Hodgman)
 * and filled as a triangle fan, or outlined when outline. */
static void poly_clipped(const sr_scene *s, const double *in, int n, int outline)
{
    double a[2 * 272], b[2 * 272];
    memcpy(a, in, 2 * (size_t)n * sizeof *a);
    for (int e = 0; e < 4 && n > 0; e++) {
        int axis = e & 1, upper = e >= 2, m = 0;
        double lim = s->clip[e];
        for (int i = 0; i < n; i++) {
            const double *p = a + 2 * i, *q = a + 2 * ((i + 1) % n);
            int pin = upper ? p[axis] <= lim : p[axis] >= lim, qin = upper ? q[axis] <= lim : q[axis] >= lim;
            if (pin)
                b[2 * m] = p[0], b[2 * m + 1] = p[1], m++;
            if (pin != qin) {
                double t = (lim - p[axis]) / (q[axis] - p[axis]);
                b[2 * m] = p[0] + t * (q[0] - p[0]), b[2 * m + 1] = p[1] + t * (q[1] - p[1]);
                m++;
            }
        }
        memcpy(a, b, 2 * (size_t)m * sizeof *a);
        n = m;
    }
    if (n < 3)
        return;
    glBegin(outline ? GL_LINE_LOOP : GL_TRIANGLE_FAN);
    for (int i = 0; i < n; i++)
        glVertex2f((float)a[2 * i], (float)a[2 * i + 1]);
    glEnd();
}

static void circle_fill(const sr_scene *s, float cx, float cy, double r)
{
    if (box_misses(s, cx - r, cy - r, cx + r, cy + r))
        return;
    int n = circle_segments(r);
    if (!box_inside(s, cx - r, cy - r, cx + r, cy + r)) {
        double v[2 * 257];
        for (int i = 0; i < n; i++) {
            double a = 2 * M_PI * i / n;
            v[2 * i] = cx + r * cos(a), v[2 * i + 1] = cy + r * sin(a);
        }
        poly_clipped(s, v, n, 0);
        return;
    }
    glBegin(GL_TRIANGLE_FAN);
    glVertex2f(cx, cy);
    for (int i = 0; i <= n; i++) {
        double a = 2 * M_PI * i / n;
        glVertex2f((float)(cx + r * cos(a)), (float)(cy + r * sin(a)));
    }
    glEnd();
}

/* A ring of the given line width (a triangle strip, so wide circles have no gaps). */
static void circle_line(const sr_scene *s, float cx, float cy, double r, double width)
{
    int n = circle_segments(r);
    double ri = r - width / 2, ro = r + width / 2;
    if (ri < 0)
        ri = 0;
    if (box_misses(s, cx - ro, cy - ro, cx + ro, cy + ro))
        return;
    if (!box_inside(s, cx - ro, cy - ro, cx + ro, cy + ro)) {
        /* a huge ring through the image: each of its quads clipped on its own */
        for (int i = 0; i < n; i++) {
            double a0 = 2 * M_PI * i / n, a1 = 2 * M_PI * (i + 1) / n, q[8];
            q[0] = cx + ro * cos(a0), q[1] = cy + ro * sin(a0);
            q[2] = cx + ro * cos(a1), q[3] = cy + ro * sin(a1);
            q[4] = cx + ri * cos(a1), q[5] = cy + ri * sin(a1);
            q[6] = cx + ri * cos(a0), q[7] = cy + ri * sin(a0);
            double x0 = fmin(fmin(q[0], q[2]), fmin(q[4], q[6])), x1 = fmax(fmax(q[0], q[2]), fmax(q[4], q[6]));
            double y0 = fmin(fmin(q[1], q[3]), fmin(q[5], q[7])), y1 = fmax(fmax(q[1], q[3]), fmax(q[5], q[7]));
            if (!box_misses(s, x0, y0, x1, y1))
                poly_clipped(s, q, 4, 0);
        }
        return;
    }
    glBegin(GL_TRIANGLE_STRIP);
    for (int i = 0; i <= n; i++) {
        double a = 2 * M_PI * i / n, c = cos(a), sn = sin(a);
        glVertex2f((float)(cx + ro * c), (float)(cy + ro * sn));
        glVertex2f((float)(cx + ri * c), (float)(cy + ri * sn));
    }
    glEnd();
}

static void rect_fill(float x0, float y0, float x1, float y1)
{
    glBegin(GL_QUADS);
    glVertex2f(x0, y0);
    glVertex2f(x1, y0);
    glVertex2f(x1, y1);
    glVertex2f(x0, y1);
    glEnd();
}

static void rect_line(float x0, float y0, float x1, float y1)
{
    glBegin(GL_LINE_LOOP);
    glVertex2f(x0 + 0.5f, y0 + 0.5f);
    glVertex2f(x1 - 0.5f, y0 + 0.5f);
    glVertex2f(x1 - 0.5f, y1 - 0.5f);
    glVertex2f(x0 + 0.5f, y1 - 0.5f);
    glEnd();
}

/* ---- text ---- */

static int text_width(const sr_scene *s, const char *str)
{
    return font_text_width(str) * s->fs;
}

static int text_height(const sr_scene *s)
{
    return FONT_H * s->fs;
}

/* Text with its lower-left corner at (x, y); rotated by 90 degrees (reading upwards) when rot. */
static void text(const sr_scene *s, int x, int y, const char *str, unsigned rgb, int rot)
{
    int ng = font_glyph_count();
    float cw = 1.0f / (float)ng;
    glEnable(GL_TEXTURE_2D);
    glBindTexture(GL_TEXTURE_2D, s->font_tex);
    color(rgb);
    glPushMatrix();
    glTranslatef((float)x, (float)y, 0);
    if (rot)
        glRotatef(90, 0, 0, 1);
    glBegin(GL_QUADS);
    int cx = 0;
    const float gw = (float)(FONT_W * s->fs), gh = (float)(FONT_H * s->fs);
    for (int code; (code = font_next_code(&str)); cx += FONT_ADVANCE * s->fs) {
        int g = font_glyph_index(code);
        if (g < 0 || code == ' ')
            continue;
        /* Atlas cell g spans FONT_W + 1 texels; the glyph is the first FONT_W of them. */
        float u0 = (float)g * cw, u1 = u0 + cw * (float)FONT_W / (float)(FONT_W + 1);
        glTexCoord2f(u0, 1);
        glVertex2f((float)cx, 0);
        glTexCoord2f(u1, 1);
        glVertex2f((float)cx + gw, 0);
        glTexCoord2f(u1, 0);
        glVertex2f((float)cx + gw, gh);
        glTexCoord2f(u0, 0);
        glVertex2f((float)cx, gh);
    }
    glEnd();
    glPopMatrix();
    glDisable(GL_TEXTURE_2D);
}

static void make_font_texture(sr_scene *s)
{
    int ng = font_glyph_count(), tw = ng * (FONT_W + 1), th = FONT_H;
    uint8_t *img = calloc((size_t)tw * (size_t)th, 1);
    for (int g = 0; g < ng; g++)
        for (int r = 0; r < FONT_H; r++)
            for (int c = 0; c < FONT_W; c++)
                img[r * tw + g * (FONT_W + 1) + c] = font_pixel(g, c, r) ? 255 : 0;
    glGenTextures(1, &s->font_tex);
    glBindTexture(GL_TEXTURE_2D, s->font_tex);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_ALPHA, tw, th, 0, GL_ALPHA, GL_UNSIGNED_BYTE, img);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);
    free(img);
}

/* ---- layout ---- */

static void grow(double b[4], double x, double y, double r)
{
    if (x - r < b[0]) b[0] = x - r;
    if (y - r < b[1]) b[1] = y - r;
    if (x + r > b[2]) b[2] = x + r;
    if (y + r > b[3]) b[3] = y + r;
}

static void fit_view(const rl_run *run, const sr_opts *o, double v[4])
{
    v[0] = v[1] = INFINITY;
    v[2] = v[3] = -INFINITY;
    size_t k0 = rl_run_index_at(run, o->t0), k1 = rl_run_index_at(run, o->t1);
    double w = 0.5 * run->link_width;
    double *cx = malloc(2 * (size_t)run->nlinks * sizeof *cx), *cy = cx + run->nlinks;
    for (size_t k = k0; k <= k1 && cx; k++) {
        if ((k & 1023) == 0 && stopped())
            break;
        rl_run_link_centres(run, k, cx, cy);
        for (int i = 0; i < run->nlinks; i++)
            grow(v, cx[i], cy[i], 0.5 * run->link_length + w);
        if (run->target_x && (o->layers & SR_TARGET))
            grow(v, run->target_x[k], run->target_y[k], 0);
    }
    free(cx);
    if (o->layers & SR_WAYPOINTS)
        for (int i = 0; i < run->nwaypoints; i++)
            grow(v, run->waypoints[i][0], run->waypoints[i][1], run->proximity);
    if (o->layers & SR_OBSTACLES)
        for (int i = 0; i < run->nobs_true; i++)
            grow(v, run->obs_true[i].x, run->obs_true[i].y, run->obs_true[i].r);
    if (o->layers & SR_ESTIMATES)
        for (int i = 0; i < run->nobs_est; i++)
            grow(v, run->obs_est[i].x, run->obs_est[i].y, run->obs_est[i].r);
    /* A margin of a link length or a tenth of the extent, whichever is larger. */
    double ex = v[2] - v[0], ey = v[3] - v[1], ext = ex > ey ? ex : ey;
    double pad = fmax(0.1 * ext, run->link_length);
    v[0] -= pad, v[1] -= pad, v[2] += pad, v[3] += pad;
    /* at least SR_MIN_VIEW across, as a --view must be */
    for (int a = 0; a < 2; a++)
        if (!(v[a + 2] - v[a] >= SR_MIN_VIEW)) {
            double c = isfinite(v[a] + v[a + 2]) ? 0.5 * (v[a] + v[a + 2]) : 0;
            v[a] = c - SR_MIN_VIEW / 2, v[a + 2] = c + SR_MIN_VIEW / 2;
        }
}

/* The smallest of 1, 2, 5 x 10^k that is >= x. */
static double nice_at_least(double x)
{
    double p = pow(10, floor(log10(x)));
    for (int i = 0; i < 3; i++) {
        static const double m[3] = {1, 2, 5};
        if (m[i] * p >= x * (1 - 1e-9))
            return m[i] * p;
    }
    return 10 * p;
}

/* The largest of 1, 2, 5 x 10^k that is <= x. */
static double nice_at_most(double x)
{
    double p = pow(10, floor(log10(x)));
    static const double m[3] = {5, 2, 1};
    for (int i = 0; i < 3; i++)
        if (m[i] * p <= x * (1 + 1e-9))
            return m[i] * p;
    return p;
}

static void fmt_tick(char *buf, size_t n, double v, double step);

/* Characters of the widest y tick label for the current layout. */
static int widest_y_label(const sr_scene *s)
{
    const double st = s->grid_step;
    int w = 1;
    char buf[32];
    for (double gy = ceil(s->view[1] / st - 1e-9) * st; gy <= s->view[3] + 1e-9; gy += st) {
        fmt_tick(buf, sizeof buf, gy, st);
        int n = (int)strlen(buf);
        if (n > w)
            w = n;
    }
    return w;
}

static void layout_pass(sr_scene *s, int label_chars);

/* The left margin holds the y tick labels: lay out with room for 7 characters, then again
 * with room for the widest label that layout gives (if it still fits). */
static void layout(sr_scene *s)
{
    double v0[4];
    memcpy(v0, s->view, sizeof v0);
    layout_pass(s, 7);
    int need = widest_y_label(s);
    if (need < 7) {
        memcpy(s->view, v0, sizeof v0);
        layout_pass(s, need);
        if (widest_y_label(s) > need) {
            memcpy(s->view, v0, sizeof v0);
            layout_pass(s, 7);
        }
    }
}

static void layout_pass(sr_scene *s, int label_chars)
{
    const sr_opts *o = &s->o;
    s->u = (float)o->height / 720.0f;
    if (s->u < 0.5f)
        s->u = 0.5f;
    /* Text grows with the image (2 at 1280x720, 3 at 1600x900 and 1920x1080). */
    s->fs = (int)lround(sqrt((double)o->width * o->height) / 460.0);
    if (s->fs < 1)
        s->fs = 1;
    int th = text_height(s), cw = FONT_ADVANCE * s->fs;
    int left = (o->layers & SR_GRID) ? label_chars * cw + th + (int)(22 * s->u) : (int)(8 * s->u);
    int bottom = (o->layers & SR_GRID) ? 2 * th + (int)(20 * s->u) : (int)(8 * s->u);
    int pad = (int)(10 * s->u);
    s->px0 = left;
    s->py0 = bottom;
    s->px1 = o->width - pad;
    s->py1 = o->height - pad;
    if (s->px1 - s->px0 < 16) s->px0 = 0, s->px1 = o->width;
    if (s->py1 - s->py0 < 16) s->py0 = 0, s->py1 = o->height;
    double pw = s->px1 - s->px0, ph = s->py1 - s->py0;
    double *v = s->view;
    double wx = v[2] - v[0], wy = v[3] - v[1];
    s->scale = fmin(pw / wx, ph / wy);
    /* Grow the smaller dimension so the plot area is filled at one scale. */
    double cx = 0.5 * (v[0] + v[2]), cy = 0.5 * (v[1] + v[3]);
    wx = pw / s->scale, wy = ph / s->scale;
    v[0] = cx - wx / 2, v[2] = cx + wx / 2, v[1] = cy - wy / 2, v[3] = cy + wy / 2;
    s->ox = s->px0 - s->scale * v[0];
    s->oy = s->py0 - s->scale * v[1];
    /* About ten grid lines along the longer side (8 to 20), and at least ~40 pixels apart. */
    double raw = fmax(wx, wy) / 10, p10 = pow(10, floor(log10(raw))), m = raw / p10;
    double step = (m < 1.414 ? 1 : m < 3.162 ? 2 : m < 7.071 ? 5 : 10) * p10;
    while (step * s->scale < 40 * s->u)
        step = nice_at_least(step * 1.5);
    s->grid_step = step;
}

int sr_fit_height(const rl_run *run, const sr_opts *o, int min_h, int max_h)
{
    sr_scene tmp;
    memset(&tmp, 0, sizeof tmp);
    tmp.run = run;
    tmp.o = *o;
    double v[4];
    if (o->have_view)
        memcpy(v, o->view, sizeof v);
    else
        fit_view(run, o, v);
    int h = max_h;
    /* The margins depend on the height (text scale), so settle it in a few rounds. */
    for (int it = 0; it < 4; it++) {
        tmp.o.height = h;
        memcpy(tmp.view, v, sizeof v);
        layout(&tmp);
        double pw = tmp.px1 - tmp.px0;
        double hd = ceil(pw * (v[3] - v[1]) / (v[2] - v[0])) + tmp.py0 + (h - tmp.py1);
        int hn = !(hd >= min_h) ? min_h : hd > max_h ? max_h : (int)hd;
        h = hn < min_h ? min_h : hn > max_h ? max_h : hn;
    }
    return h;
}

/* ---- precomputed paths ---- */

/* A world point in pixels: through float (as the GL vertices) when it is inside the clip
 * box, in double outside it, where only the clipping uses it. */
static void pt(const sr_scene *s, double wx, double wy, double *px, double *py)
{
    *px = s->ox + s->scale * wx;
    *py = s->oy + s->scale * wy;
    if (box_inside(s, *px, *py, *px, *py)) {
        *px = (float)*px;
        *py = (float)*py;
    }
}

/* The part [*a, *b] of the segment p + t (q - p), t in [0, 1], inside the clip box
 * (Liang-Barsky); 0 when none is. */
static int clip_segment(const sr_scene *s, double px, double py, double qx, double qy, double *a, double *b)
{
    double dx = qx - px, dy = qy - py, lo = 0, hi = 1;
    const double pp[4] = {-dx, dx, -dy, dy};
    const double qq[4] = {px - s->clip[0], s->clip[2] - px, py - s->clip[1], s->clip[3] - py};
    for (int i = 0; i < 4; i++) {
        if (pp[i] == 0) {
            if (qq[i] < 0)
                return 0;
            continue;
        }
        double r = qq[i] / pp[i];
        if (pp[i] < 0) {
            if (r > hi)
                return 0;
            if (r > lo)
                lo = r;
        } else {
            if (r < lo)
                return 0;
            if (r < hi)
                hi = r;
        }
    }
    *a = lo, *b = hi;
    return 1;
}

/* Appends a dash; 0, or -1 when the path has MAX_DASHES or memory ran out. */
static int add_dash(dash_path *d, size_t *cap, double sx, double sy, double ex, double ey, double t)
{
    if (d->n == *cap) {
        if (*cap >= MAX_DASHES)
            return -1;
        size_t nc = 2 * *cap;
        float *v = realloc(d->v, nc * 4 * sizeof *v);
        if (!v)
            return -1;
        d->v = v;
        double *tt = realloc(d->t, nc * sizeof *tt);
        if (!tt)
            return -1;
        d->t = tt;
        *cap = nc;
    }
    float *vv = d->v + 4 * d->n;
    vv[0] = (float)sx, vv[1] = (float)sy, vv[2] = (float)ex, vv[3] = (float)ey;
    d->t[d->n++] = t;
    return 0;
}

/* Moves the dash pattern on by dist pixels without drawing. */
static void dash_skip(double dist, double on, double off, int *drawing, double *phase)
{
    double p = fmod((*drawing ? 0 : on) + *phase + dist, on + off);
    *drawing = p < on;
    *phase = *drawing ? p : p - on;
}

/* Dashes along a polyline in pixel space: `on` pixels drawn, `off` skipped.  Only the parts
 * inside the clip box make dashes (the pattern runs on outside it), so a point far out of
 * view costs nothing. */
static void make_dashes(sr_scene *s, dash_path *d, const double *xs, const double *ys, const double *ts, size_t n,
                        double on, double off)
{
    size_t cap = 1024;
    d->v = malloc(cap * 4 * sizeof *d->v);
    d->t = malloc(cap * sizeof *d->t);
    d->n = 0;
    if (n == 0 || !d->v || !d->t)
        return;
    double px, py;
    pt(s, xs[0], ys[0], &px, &py);
    double phase = 0; /* distance into the current on/off period */
    double sx = px, sy = py;
    int drawing = 1;
    for (size_t k = 1; k < n; k++) {
        if ((k & 1023) == 0 && stopped())
            return;
        double qx, qy;
        pt(s, xs[k], ys[k], &qx, &qy);
        double dx = qx - px, dy = qy - py, len = sqrt(dx * dx + dy * dy), a = 0, b = 1;
        if (len > 0 && !(box_inside(s, px, py, px, py) && box_inside(s, qx, qy, qx, qy)) &&
            !clip_segment(s, px, py, qx, qy, &a, &b))
            a = b = 1;
        if (len > 0 && a > 0) {
            dash_skip(a * len, on, off, &drawing, &phase);
            sx = px + dx * a, sy = py + dy * a;
        }
        double pos = a * len, end = b * len;
        while (len > 0 && pos < end) {
            double left = (drawing ? on : off) - phase, step = fmin(left, end - pos);
            pos += step;
            phase += step;
            double ex = px + dx * pos / len, ey = py + dy * pos / len;
            if (phase >= (drawing ? on : off)) {
                if (drawing && add_dash(d, &cap, sx, sy, ex, ey, ts[k]))
                    return;
                drawing = !drawing;
                phase = 0;
                sx = ex, sy = ey;
            }
        }
        if (len > 0 && b < 1) { /* leaving the clip box: end the dash there */
            if (drawing && phase > 0 && add_dash(d, &cap, sx, sy, px + dx * b, py + dy * b, ts[k]))
                return;
            dash_skip((1 - b) * len, on, off, &drawing, &phase);
        }
        px = qx, py = qy;
    }
}

/* A path as line segments between points at least half a pixel apart, clipped to the clip
 * box; each segment carries the time of its end point. */
static void make_strip(sr_scene *s, strip_path *p, const double *xs, const double *ys, const double *ts, size_t n)
{
    p->v = malloc((n ? n : 1) * 4 * sizeof *p->v);
    p->t = malloc((n ? n : 1) * sizeof *p->t);
    p->n = 0;
    if (!p->v || !p->t)
        return;
    double lx = 0, ly = 0; /* the last point kept */
    for (size_t k = 0; k < n; k++) {
        if ((k & 1023) == 0 && stopped())
            return;
        double x, y;
        pt(s, xs[k], ys[k], &x, &y);
        if (k > 0 && k + 1 < n) {
            double dx = x - lx, dy = y - ly;
            if (dx * dx + dy * dy < 0.25)
                continue;
        }
        if (k > 0) {
            double a = 0, b = 1, dx = x - lx, dy = y - ly;
            int in = box_inside(s, lx, ly, lx, ly) && box_inside(s, x, y, x, y);
            if (in || clip_segment(s, lx, ly, x, y, &a, &b)) {
                float *v = p->v + 4 * p->n;
                v[0] = (float)(lx + a * dx), v[1] = (float)(ly + a * dy);
                v[2] = (float)(lx + b * dx), v[3] = (float)(ly + b * dy);
                p->t[p->n++] = ts[k];
            }
        }
        lx = x, ly = y;
    }
}

/* Number of entries with time <= t. */
static size_t count_upto(const double *ts, size_t n, double t)
{
    size_t lo = 0, hi = n;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (ts[mid] <= t)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo;
}

/* The PTEM heat map as a texture over the part of the view where it is visible: the boxes
 * of +-4 sigma around the Gaussians (beyond, a term is below e^-8 of its peak).  Drawing only
 * that box keeps the per-frame cost of the map small. */
static void make_heat(sr_scene *s, const rl_map *r)
{
    if (s->heat_tex) {
        glDeleteTextures(1, &s->heat_tex);
        s->heat_tex = 0;
    }
    s->have_heat = 0;
    if (r->ngauss == 0)
        return;
    double b[4] = {INFINITY, INFINITY, -INFINITY, -INFINITY};
    for (int i = 0; i < r->ngauss; i++)
        grow(b, r->gauss[i][0], r->gauss[i][1], 4 * r->gauss[i][2]);
    b[0] = fmax(b[0], s->view[0]), b[1] = fmax(b[1], s->view[1]);
    b[2] = fmin(b[2], s->view[2]), b[3] = fmin(b[3], s->view[3]);
    if (!(b[2] > b[0] && b[3] > b[1]))
        return;
    memcpy(s->heat_box, b, sizeof b);
    /* About one texel per two pixels, linear filtering does the rest. */
    int tw = (int)ceil((b[2] - b[0]) * s->scale / 2), th = (int)ceil((b[3] - b[1]) * s->scale / 2);
    if (tw > 640) tw = 640;
    if (th > 640) th = 640;
    if (tw < 2) tw = 2;
    if (th < 2) th = 2;
    double *f = malloc((size_t)tw * (size_t)th * sizeof *f), fmaxv = 0;
    if (!f)
        return;
    for (int j = 0; j < th && !stopped(); j++)
        for (int i = 0; i < tw; i++) {
            double wx = b[0] + (i + 0.5) / tw * (b[2] - b[0]);
            double wy = b[1] + (j + 0.5) / th * (b[3] - b[1]);
            double v = ptem_map_value(r, wx, wy);
            f[j * tw + i] = v;
            if (v > fmaxv)
                fmaxv = v;
        }
    /* Colour ramps from transparent through yellow to red at the map's peak in view, so
     * the shape shows whatever the normalisation; the threshold is shown by the outlines. */
    uint8_t *img = malloc((size_t)tw * (size_t)th * 4);
    if (!img) {
        free(f);
        return;
    }
    for (int k = 0; k < tw * th; k++) {
        double v = fmaxv > 0 && isfinite(fmaxv) ? f[k] / fmaxv : 0;
        v = v >= 0 && v <= 1 ? v : 0; /* NaN from an overflowing peak: nothing */
        img[4 * k + 0] = (uint8_t)lround(255 - 25 * v);
        img[4 * k + 1] = (uint8_t)lround(230 - 190 * v);
        img[4 * k + 2] = (uint8_t)lround(80 - 60 * v);
        img[4 * k + 3] = (uint8_t)lround(200 * sqrt(v));
    }
    glGenTextures(1, &s->heat_tex);
    glBindTexture(GL_TEXTURE_2D, s->heat_tex);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, tw, th, 0, GL_RGBA, GL_UNSIGNED_BYTE, img);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    s->have_heat = 1;
    free(img);
    free(f);
}

/* The map as of time t (nav.map_history, or the final map without one); the heat texture
 * is rebuilt only when the state changes, so a video rebuilds it once per history entry. */
static void select_map(sr_scene *s, double t)
{
    int k = rl_run_map_index(s->run, t);
    rl_run_map_at(s->run, t, &s->map);
    if ((s->o.layers & SR_PTEM) && (!s->heat_built || k != s->heat_idx)) {
        make_heat(s, &s->map);
        s->heat_idx = k;
        s->heat_built = 1;
    }
}

int sr_check_view(const double v[4], char err[RL_ERR_LEN])
{
    for (int i = 0; i < 4; i++)
        if (!(fabs(v[i]) <= RL_MAX_COORD)) {
            snprintf(err, RL_ERR_LEN, "--view: %g is beyond +-%g m", v[i], RL_MAX_COORD);
            return -1;
        }
    if (!(v[2] - v[0] >= SR_MIN_VIEW && v[3] - v[1] >= SR_MIN_VIEW)) {
        snprintf(err, RL_ERR_LEN, "--view: X1 - X0 and Y1 - Y0 must be at least %g m", SR_MIN_VIEW);
        return -1;
    }
    return 0;
}

sr_scene *sr_create(const rl_run *run, const sr_opts *o, char err[RL_ERR_LEN])
{
    if (o->width < 64 || o->height < 64 || o->width > 8192 || o->height > 8192) {
        snprintf(err, RL_ERR_LEN, "image size %dx%d out of range (64..8192)", o->width, o->height);
        return NULL;
    }
    sr_scene *s = calloc(1, sizeof *s);
    s->run = run;
    s->o = *o;
    s->legend_corner = -1;
    const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 0, OSMESA_STENCIL_BITS, 0,
                           OSMESA_PROFILE, OSMESA_COMPAT_PROFILE, 0};
    s->ctx = OSMesaCreateContextAttribs(attribs, NULL);
    if (!s->ctx) {
        snprintf(err, RL_ERR_LEN, "OSMesaCreateContextAttribs failed (is libosmesa6 installed?)");
        free(s);
        return NULL;
    }
    s->fb = malloc((size_t)o->width * (size_t)o->height * 4);
    if (!s->fb || !OSMesaMakeCurrent(s->ctx, s->fb, GL_UNSIGNED_BYTE, o->width, o->height)) {
        snprintf(err, RL_ERR_LEN, "OSMesaMakeCurrent failed for %dx%d", o->width, o->height);
        OSMesaDestroyContext(s->ctx);
        free(s->fb);
        free(s);
        return NULL;
    }
    if (o->samples > 1) {
        GLint maxs = 0;
        glGetIntegerv(GL_MAX_SAMPLES, &maxs);
        s->o.samples = o->samples > maxs ? maxs : o->samples;
    }
    if (s->o.samples > 1) {
        glGenFramebuffers(1, &s->msfbo);
        glGenRenderbuffers(1, &s->msrb);
        glBindRenderbuffer(GL_RENDERBUFFER, s->msrb);
        glRenderbufferStorageMultisample(GL_RENDERBUFFER, s->o.samples, GL_RGBA8, o->width, o->height);
        glBindFramebuffer(GL_FRAMEBUFFER, s->msfbo);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, s->msrb);
        if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
            glBindFramebuffer(GL_FRAMEBUFFER, 0);
            glDeleteFramebuffers(1, &s->msfbo);
            glDeleteRenderbuffers(1, &s->msrb);
            s->msfbo = 0;
            s->o.samples = 0;
        }
    }
    if (o->have_view) {
        memcpy(s->view, o->view, sizeof s->view);
        if (sr_check_view(s->view, err)) {
            sr_destroy(s);
            return NULL;
        }
    } else {
        fit_view(run, &s->o, s->view);
    }
    layout(s);
    s->clip[0] = -CLIP_MARGIN, s->clip[1] = -CLIP_MARGIN;
    s->clip[2] = o->width + CLIP_MARGIN, s->clip[3] = o->height + CLIP_MARGIN;
    make_font_texture(s);
    /* the final map first: whether its heat shows decides the legend, the same in every
     * frame (the legend lists what the run draws, not what is known yet) */
    select_map(s, INFINITY);
    s->legend_heat = s->have_heat;
    make_dashes(s, &s->com, run->com_x, run->com_y, run->t, run->n, 7 * s->u, 5 * s->u);
    if (run->target_x)
        make_strip(s, &s->target, run->target_x, run->target_y, run->t, run->n);
    glViewport(0, 0, o->width, o->height);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glOrtho(0, o->width, 0, o->height, -1, 1);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glDisable(GL_DEPTH_TEST);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    return s;
}

void sr_destroy(sr_scene *s)
{
    if (!s)
        return;
    if (s->msfbo) {
        glDeleteFramebuffers(1, &s->msfbo);
        glDeleteRenderbuffers(1, &s->msrb);
    }
    if (s->font_tex)
        glDeleteTextures(1, &s->font_tex);
    if (s->heat_tex)
        glDeleteTextures(1, &s->heat_tex);
    OSMesaDestroyContext(s->ctx);
    free(s->fb);
    free(s->com.v);
    free(s->com.t);
    free(s->target.v);
    free(s->target.t);
    free(s);
}

/* ---- layers ---- */

static void fmt_tick(char *buf, size_t n, double v, double step)
{
    int dec = step >= 1 ? 0 : (int)ceil(-log10(step) - 1e-9);
    if (fabs(v) < step * 1e-6)
        v = 0; /* no "-0.0" */
    snprintf(buf, n, "%.*f", dec, v);
}

static void draw_grid(const sr_scene *s)
{
    const double st = s->grid_step;
    double gx0 = ceil(s->view[0] / st - 1e-9) * st, gy0 = ceil(s->view[1] / st - 1e-9) * st;
    glLineWidth(1);
    color(SR_RGB_GRID);
    glBegin(GL_LINES);
    for (double gx = gx0; gx <= s->view[2] + 1e-9; gx += st) {
        float px = (float)floor(s->ox + s->scale * gx) + 0.5f;
        glVertex2f(px, (float)s->py0);
        glVertex2f(px, (float)s->py1);
    }
    for (double gy = gy0; gy <= s->view[3] + 1e-9; gy += st) {
        float py = (float)floor(s->oy + s->scale * gy) + 0.5f;
        glVertex2f((float)s->px0, py);
        glVertex2f((float)s->px1, py);
    }
    glEnd();
}

static void draw_axes(const sr_scene *s)
{
    const double st = s->grid_step;
    int th = text_height(s), tick = (int)(5 * s->u), gap = (int)(4 * s->u);
    char buf[32];
    color(SR_RGB_AXES);
    glLineWidth(1);
    rect_line((float)s->px0, (float)s->py0, (float)s->px1, (float)s->py1);
    glBegin(GL_LINES);
    for (double gx = ceil(s->view[0] / st - 1e-9) * st; gx <= s->view[2] + 1e-9; gx += st) {
        float px = (float)floor(s->ox + s->scale * gx) + 0.5f;
        glVertex2f(px, (float)s->py0);
        glVertex2f(px, (float)(s->py0 - tick));
    }
    for (double gy = ceil(s->view[1] / st - 1e-9) * st; gy <= s->view[3] + 1e-9; gy += st) {
        float py = (float)floor(s->oy + s->scale * gy) + 0.5f;
        glVertex2f((float)s->px0, py);
        glVertex2f((float)(s->px0 - tick), py);
    }
    glEnd();
    /* Label every tick, or every 2nd, 5th, ... when the labels would touch; the labelled
     * ticks are multiples of the label step, so 0 keeps its label. */
    int widest = 0;
    for (double gx = ceil(s->view[0] / st - 1e-9) * st; gx <= s->view[2] + 1e-9; gx += st) {
        fmt_tick(buf, sizeof buf, gx, st);
        int w = text_width(s, buf);
        if (w > widest)
            widest = w;
    }
    int every = 1;
    double tick_px = st * s->scale;
    while (every * tick_px < widest + 2 * FONT_ADVANCE * s->fs)
        every = every == 1 ? 2 : every == 2 ? 5 : 2 * every;
    for (double gx = ceil(s->view[0] / st - 1e-9) * st; gx <= s->view[2] + 1e-9; gx += st) {
        if (lround(gx / st) % every != 0)
            continue;
        fmt_tick(buf, sizeof buf, gx, st);
        int w = text_width(s, buf), px = (int)floor(s->ox + s->scale * gx) - w / 2;
        if (px + w > s->o.width - 1 || px < 0)
            continue; /* would be cut by the image's edge */
        text(s, px, s->py0 - tick - gap - th, buf, SR_RGB_TEXT, 0);
    }
    int yevery = 1;
    while (yevery * tick_px < 2 * th)
        yevery = yevery == 1 ? 2 : yevery == 2 ? 5 : 2 * yevery;
    for (double gy = ceil(s->view[1] / st - 1e-9) * st; gy <= s->view[3] + 1e-9; gy += st) {
        if (lround(gy / st) % yevery != 0)
            continue;
        fmt_tick(buf, sizeof buf, gy, st);
        int py = (int)floor(s->oy + s->scale * gy) - th / 2;
        if (py < 0 || py + th > s->o.height - 1)
            continue;
        text(s, s->px0 - tick - gap - text_width(s, buf), py, buf, SR_RGB_TEXT, 0);
    }
    const char *xl = "x [m]", *yl = "y [m]";
    text(s, (s->px0 + s->px1 - text_width(s, xl)) / 2, s->py0 - tick - 2 * gap - 2 * th - gap, xl, SR_RGB_TEXT, 0);
    text(s, gap + th, (s->py0 + s->py1 - text_width(s, yl)) / 2, yl, SR_RGB_TEXT, 1);
}

static void draw_heat(const sr_scene *s)
{
    if (!s->have_heat)
        return;
    float x0, y0, x1, y1;
    w2p(s, s->heat_box[0], s->heat_box[1], &x0, &y0);
    w2p(s, s->heat_box[2], s->heat_box[3], &x1, &y1);
    glEnable(GL_TEXTURE_2D);
    glBindTexture(GL_TEXTURE_2D, s->heat_tex);
    glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_REPLACE);
    glBegin(GL_QUADS);
    glTexCoord2f(0, 0);
    glVertex2f(x0, y0);
    glTexCoord2f(1, 0);
    glVertex2f(x1, y0);
    glTexCoord2f(1, 1);
    glVertex2f(x1, y1);
    glTexCoord2f(0, 1);
    glVertex2f(x0, y1);
    glEnd();
    glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);
    glDisable(GL_TEXTURE_2D);
}

static void draw_obstacles(const sr_scene *s)
{
    const rl_run *r = s->run;
    float x, y;
    for (int i = 0; i < r->nobs_true; i++) {
        w2p(s, r->obs_true[i].x, r->obs_true[i].y, &x, &y);
        color(SR_RGB_OBSTACLE);
        circle_fill(s, x, y, r->obs_true[i].r * s->scale);
        color(SR_RGB_OBSTACLE_EDGE);
        circle_line(s, x, y, r->obs_true[i].r * s->scale, 1.5 * s->u);
    }
}

static void draw_estimates(const sr_scene *s)
{
    const rl_map *r = &s->map;
    float x, y;
    color(SR_RGB_ESTIMATE);
    for (int i = 0; i < r->nest; i++) {
        w2p(s, r->est[i].x, r->est[i].y, &x, &y);
        circle_line(s, x, y, r->est[i].r * s->scale, 2.5 * s->u);
        /* A small cross at the identified centre. */
        float c = 4 * s->u;
        if (box_misses(s, x, y, x, y))
            continue;
        glLineWidth(1.5f * s->u);
        glBegin(GL_LINES);
        glVertex2f(x - c, y - c);
        glVertex2f(x + c, y + c);
        glVertex2f(x - c, y + c);
        glVertex2f(x + c, y - c);
        glEnd();
    }
}

static void waypoint_marker(const sr_scene *s, float x, float y)
{
    float m = 5 * s->u;
    if (box_misses(s, x, y, x, y))
        return;
    color(SR_RGB_WAYPOINT);
    glBegin(GL_QUADS);
    glVertex2f(x, y - m);
    glVertex2f(x + m, y);
    glVertex2f(x, y + m);
    glVertex2f(x - m, y);
    glEnd();
}

static void draw_waypoints(const sr_scene *s)
{
    const rl_run *r = s->run;
    float x, y;
    for (int i = 0; i < r->nwaypoints; i++) {
        w2p(s, r->waypoints[i][0], r->waypoints[i][1], &x, &y);
        if (r->proximity > 0) {
            color(SR_RGB_PROXIMITY);
            circle_line(s, x, y, r->proximity * s->scale, 2 * s->u);
        }
        waypoint_marker(s, x, y);
    }
}

static void draw_com(const sr_scene *s, double t)
{
    size_t k0 = count_upto(s->com.t, s->com.n, s->o.t0), n = count_upto(s->com.t, s->com.n, t);
    if (n <= k0)
        return;
    color(SR_RGB_COM);
    glLineWidth(2.5f * s->u);
    glEnableClientState(GL_VERTEX_ARRAY);
    glVertexPointer(2, GL_FLOAT, 0, s->com.v);
    glDrawArrays(GL_LINES, (GLint)(2 * k0), (GLsizei)(2 * (n - k0)));
    glDisableClientState(GL_VERTEX_ARRAY);
}

static void draw_target(const sr_scene *s, double t, int dot)
{
    /* the segments that end after t0 (the first starts at the last point at or before t0)
     * and by t */
    size_t k0 = count_upto(s->target.t, s->target.n, s->o.t0), n = count_upto(s->target.t, s->target.n, t);
    if (n > k0) {
        color(SR_RGB_TARGET);
        glLineWidth(2 * s->u);
        glEnableClientState(GL_VERTEX_ARRAY);
        glVertexPointer(2, GL_FLOAT, 0, s->target.v);
        glDrawArrays(GL_LINES, (GLint)(2 * k0), (GLsizei)(2 * (n - k0)));
        glDisableClientState(GL_VERTEX_ARRAY);
    }
    if (dot && t >= s->run->t[0]) {
        size_t k = rl_run_index_at(s->run, t);
        float x, y;
        color(SR_RGB_TARGET);
        w2p(s, s->run->target_x[k], s->run->target_y[k], &x, &y);
        circle_fill(s, x, y, 4.5 * s->u);
    }
}

static void draw_robot(const sr_scene *s, size_t k)
{
    const rl_run *r = s->run;
    double l = 0.5 * r->link_length * s->scale, w = 0.5 * r->link_width * s->scale;
    float q[4][2];
    glLineWidth(fmaxf(1, 1.2f * s->u));
    double *cx = malloc(2 * (size_t)r->nlinks * sizeof *cx), *cy = cx + r->nlinks;
    rl_run_link_centres(r, k, cx, cy);
    for (int i = 0; i < r->nlinks; i++) {
        double a = r->theta[k * (size_t)r->nlinks + (size_t)i];
        float x, y;
        w2p(s, cx[i], cy[i], &x, &y);
        double c = cos(a), sn = sin(a);
        const int sx[4] = {-1, 1, 1, -1}, sy[4] = {-1, -1, 1, 1};
        double qd[8], x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
        for (int j = 0; j < 4; j++) {
            qd[2 * j] = x + sx[j] * l * c - sy[j] * w * sn;
            qd[2 * j + 1] = y + sx[j] * l * sn + sy[j] * w * c;
            x0 = fmin(x0, qd[2 * j]), x1 = fmax(x1, qd[2 * j]);
            y0 = fmin(y0, qd[2 * j + 1]), y1 = fmax(y1, qd[2 * j + 1]);
            q[j][0] = (float)qd[2 * j];
            q[j][1] = (float)qd[2 * j + 1];
        }
        color(i == r->nlinks - 1 ? SR_RGB_HEAD : SR_RGB_LINK);
        if (box_misses(s, x0, y0, x1, y1))
            continue;
        if (!box_inside(s, x0, y0, x1, y1)) { /* a link reaching far out of the image */
            poly_clipped(s, qd, 4, 0);
            color(SR_RGB_LINK_EDGE);
            poly_clipped(s, qd, 4, 1);
            continue;
        }
        glBegin(GL_QUADS);
        for (int j = 0; j < 4; j++)
            glVertex2fv(q[j]);
        glEnd();
        color(SR_RGB_LINK_EDGE);
        glBegin(GL_LINE_LOOP);
        for (int j = 0; j < 4; j++)
            glVertex2fv(q[j]);
        glEnd();
    }
    free(cx);
}

static void draw_scale(const sr_scene *s)
{
    double len = nice_at_most((s->view[2] - s->view[0]) / 6);
    float L = (float)(len * s->scale), h = 4 * s->u, m = 14 * s->u;
    float x1 = (float)s->px1 - m, x0 = x1 - L, y0 = (float)s->py0 + m + (float)text_height(s) + 4 * s->u;
    color(SR_RGB_AXES);
    rect_fill(x0, y0, x1, y0 + h);
    rect_fill(x0, y0 - h, x0 + 1.5f * s->u, y0 + 2 * h);
    rect_fill(x1 - 1.5f * s->u, y0 - h, x1, y0 + 2 * h);
    char buf[32];
    if (len >= 1)
        snprintf(buf, sizeof buf, "%g m", len);
    else
        snprintf(buf, sizeof buf, "%g cm", len * 100);
    text(s, (int)((x0 + x1) / 2) - text_width(s, buf) / 2, (int)(y0 - h - 3 * s->u) - text_height(s), buf,
         SR_RGB_TEXT, 0);
}

enum { SW_RECT, SW_DASH, SW_LINE, SW_DIAMOND_RING, SW_DISC, SW_RING };

static void swatch(const sr_scene *s, int kind, unsigned rgb, float x, float y, float w, float h)
{
    float cy = y + h / 2;
    switch (kind) {
    case SW_RECT:
        color(SR_RGB_LINK);
        rect_fill(x, cy - h * 0.3f, x + w * 0.8f, cy + h * 0.3f);
        color(SR_RGB_HEAD);
        rect_fill(x + w * 0.8f, cy - h * 0.3f, x + w, cy + h * 0.3f);
        break;
    case SW_DASH:
        color(rgb);
        glLineWidth(2.5f * s->u);
        glBegin(GL_LINES);
        glVertex2f(x, cy);
        glVertex2f(x + w * 0.4f, cy);
        glVertex2f(x + w * 0.6f, cy);
        glVertex2f(x + w, cy);
        glEnd();
        break;
    case SW_LINE:
        color(rgb);
        glLineWidth(2 * s->u);
        glBegin(GL_LINES);
        glVertex2f(x, cy);
        glVertex2f(x + w, cy);
        glEnd();
        break;
    case SW_DIAMOND_RING:
        color(SR_RGB_PROXIMITY);
        circle_line(s, x + w / 2, cy, h * 0.45, 1.5 * s->u);
        waypoint_marker(s, x + w / 2, cy);
        break;
    case SW_DISC:
        color(rgb);
        circle_fill(s, x + w / 2, cy, h * 0.45);
        break;
    case SW_RING:
        color(rgb);
        circle_line(s, x + w / 2, cy, h * 0.4, 2 * s->u);
        break;
    }
}

/* Lower-left corner of the legend box in corner c: 0 top right, 1 top left (below the time
 * label), 2 bottom left, 3 bottom right (above the scale bar). */
static void legend_rect(const sr_scene *s, int c, int bw, int bh, int *x0, int *y0)
{
    int m = (int)(10 * s->u), th = text_height(s);
    switch (c) {
    case 1: *x0 = s->px0 + m, *y0 = s->py1 - m - bh - ((s->o.layers & SR_TIME) ? th + m : 0); break;
    case 2: *x0 = s->px0 + m, *y0 = s->py0 + m; break;
    case 3: *x0 = s->px1 - m - bw, *y0 = s->py0 + m + ((s->o.layers & SR_SCALE) ? 2 * th + (int)(30 * s->u) : 0); break;
    default: *x0 = s->px1 - m - bw, *y0 = s->py1 - m - bh; break;
    }
}

/* The corner whose box covers the fewest drawn points (paths, links over the whole run,
 * waypoints, obstacles); ties go to the earlier corner in the order above. */
static int legend_corner(const sr_scene *s, int bw, int bh)
{
    const rl_run *r = s->run;
    long best = -1;
    int bestc = 0;
    for (int c = 0; c < 4; c++) {
        int x0, y0;
        legend_rect(s, c, bw, bh, &x0, &y0);
        float fx0 = (float)x0, fy0 = (float)y0, fx1 = (float)(x0 + bw), fy1 = (float)(y0 + bh);
#define IN(px, py) ((px) >= fx0 && (px) <= fx1 && (py) >= fy0 && (py) <= fy1)
        long cnt = 0;
        for (size_t k = 0; k < s->com.n; k++)
            cnt += IN(s->com.v[4 * k], s->com.v[4 * k + 1]);
        for (size_t k = 0; k < s->target.n; k++)
            cnt += IN(s->target.v[4 * k + 2], s->target.v[4 * k + 3]);
        /* A link whose centre is within half a link length of the box may reach into it. */
        float ml = (float)(0.5 * (r->link_length + r->link_width) * s->scale);
        size_t step = r->n / 2000 + 1;
        double *cx = malloc(2 * (size_t)r->nlinks * sizeof *cx), *cy = cx + r->nlinks;
        for (size_t k = 0; cx && !stopped();) {
            rl_run_link_centres(r, k, cx, cy);
            for (int i = 0; i < r->nlinks; i++) {
                float px, py;
                w2p(s, cx[i], cy[i], &px, &py);
                cnt += 10 * (px >= fx0 - ml && px <= fx1 + ml && py >= fy0 - ml && py <= fy1 + ml);
            }
            if (k + 1 >= r->n)
                break;
            k = k + step < r->n - 1 ? k + step : r->n - 1; /* every step-th pose and the last */
        }
        free(cx);
        float px, py;
        for (int i = 0; i < r->nwaypoints; i++) {
            w2p(s, r->waypoints[i][0], r->waypoints[i][1], &px, &py);
            cnt += 1000 * IN(px, py);
        }
        for (int i = 0; i < r->nobs_true; i++) {
            w2p(s, r->obs_true[i].x, r->obs_true[i].y, &px, &py);
            cnt += 1000 * IN(px, py);
        }
#undef IN
        if (best < 0 || cnt < best)
            best = cnt, bestc = c;
    }
    return bestc;
}

static void draw_legend(sr_scene *s, double every)
{
    const rl_run *r = s->run;
    unsigned L = s->o.layers;
    struct {
        int kind;
        unsigned rgb;
        char label[48];
    } e[8];
    int n = 0;
    if (L & SR_LINKS) {
        e[n].kind = SW_RECT, e[n].rgb = SR_RGB_LINK;
        if (every > 0)
            snprintf(e[n].label, sizeof e[n].label, "links, every %g s", every);
        else
            snprintf(e[n].label, sizeof e[n].label, "links (head dark)");
        n++;
    }
    if (L & SR_COM) {
        e[n].kind = SW_DASH, e[n].rgb = SR_RGB_COM;
        snprintf(e[n++].label, sizeof e[0].label, "centre of mass");
    }
    if ((L & SR_TARGET) && r->target_x) {
        e[n].kind = SW_LINE, e[n].rgb = SR_RGB_TARGET;
        snprintf(e[n++].label, sizeof e[0].label, "virtual target");
    }
    if ((L & SR_WAYPOINTS) && r->nwaypoints) {
        e[n].kind = SW_DIAMOND_RING, e[n].rgb = SR_RGB_WAYPOINT;
        snprintf(e[n++].label, sizeof e[0].label, "waypoint, proximity");
    }
    if ((L & SR_OBSTACLES) && r->nobs_true) {
        e[n].kind = SW_DISC, e[n].rgb = SR_RGB_OBSTACLE;
        snprintf(e[n++].label, sizeof e[0].label, "obstacle");
    }
    if ((L & SR_ESTIMATES) && (r->nobs_est || (r->nmaps && r->maps[r->nmaps - 1].nest))) {
        e[n].kind = SW_RING, e[n].rgb = SR_RGB_ESTIMATE;
        snprintf(e[n++].label, sizeof e[0].label, "PTEM estimate");
    }
    if ((L & SR_PTEM) && s->legend_heat) {
        e[n].kind = SW_DISC, e[n].rgb = 0xF07830;
        snprintf(e[n++].label, sizeof e[0].label, "PTEM f(r)");
    }
    if (n == 0)
        return;
    /* Legend geometry follows the text size, so swatches and labels keep their proportions. */
    int th = text_height(s), cw = FONT_ADVANCE * s->fs, row = th + th / 2 + 2, sw = 4 * cw, pad = cw;
    int tw = 0;
    for (int i = 0; i < n; i++) {
        int w = text_width(s, e[i].label);
        if (w > tw)
            tw = w;
    }
    int bw = pad * 3 + sw + tw, bh = pad * 2 + n * row - (row - th);
    if (s->legend_corner < 0)
        s->legend_corner = legend_corner(s, bw, bh);
    int x0, y0, y1;
    legend_rect(s, s->legend_corner, bw, bh, &x0, &y0);
    y1 = y0 + bh;
    color_a(0xFFFFFF, 0.88);
    rect_fill((float)x0, (float)y0, (float)(x0 + bw), (float)y1);
    color(0x808080);
    glLineWidth(1);
    rect_line((float)x0, (float)y0, (float)(x0 + bw), (float)y1);
    for (int i = 0; i < n; i++) {
        int y = y1 - pad - th - i * row;
        swatch(s, e[i].kind, e[i].rgb, (float)(x0 + pad), (float)y, (float)sw, (float)th);
        text(s, x0 + 2 * pad + sw, y, e[i].label, SR_RGB_TEXT, 0);
    }
}

static void draw_time(const sr_scene *s, double t)
{
    char buf[32];
    snprintf(buf, sizeof buf, "t = %.2f s", t);
    int pad = (int)(10 * s->u);
    text(s, s->px0 + pad, s->py1 - pad - text_height(s), buf, SR_RGB_TEXT, 0);
}

/* ---- frame assembly ---- */

static void begin(sr_scene *s)
{
    glBindFramebuffer(GL_FRAMEBUFFER, s->msfbo); /* 0 when not multisampling */
    glClearColor(1, 1, 1, 1);
    glClear(GL_COLOR_BUFFER_BIT);
}

static void world(sr_scene *s, double t_paths, int target_dot)
{
    unsigned L = s->o.layers;
    glEnable(GL_SCISSOR_TEST);
    glScissor(s->px0, s->py0, s->px1 - s->px0, s->py1 - s->py0);
    if (L & SR_GRID)
        draw_grid(s);
    if (L & SR_PTEM)
        draw_heat(s);
    if (L & SR_OBSTACLES)
        draw_obstacles(s);
    if (L & SR_WAYPOINTS)
        draw_waypoints(s);
    if ((L & SR_TARGET) && s->run->target_x)
        draw_target(s, t_paths, target_dot);
}

static void finish(sr_scene *s, uint8_t *rgba)
{
    glDisable(GL_SCISSOR_TEST);
    if (s->msfbo) {
        glBindFramebuffer(GL_READ_FRAMEBUFFER, s->msfbo);
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
        glBlitFramebuffer(0, 0, s->o.width, s->o.height, 0, 0, s->o.width, s->o.height, GL_COLOR_BUFFER_BIT,
                          GL_NEAREST);
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
    }
    glFinish();
    memcpy(rgba, s->fb, (size_t)s->o.width * (size_t)s->o.height * 4);
}

void sr_draw_snapshot(sr_scene *s, const double *times, int n, double every, uint8_t *rgba)
{
    unsigned L = s->o.layers;
    begin(s);
    /* to the log's end: the final map (its last change may come with the very last scan,
     * after the last logged sample); a shorter range: the map as of its end */
    select_map(s, s->run->n && s->o.t1 >= s->run->t[s->run->n - 1] ? INFINITY : s->o.t1);
    world(s, s->o.t1, 0);
    if (L & SR_LINKS)
        for (int i = 0; i < n; i++)
            draw_robot(s, rl_run_index_at(s->run, times[i]));
    /* The path goes over the links so that it stays visible where drawings overlap. */
    if (L & SR_COM)
        draw_com(s, s->o.t1);
    if (L & SR_ESTIMATES)
        draw_estimates(s);
    if (L & SR_SCALE)
        draw_scale(s);
    if (L & SR_LEGEND)
        draw_legend(s, every);
    glDisable(GL_SCISSOR_TEST);
    if (L & SR_GRID)
        draw_axes(s);
    finish(s, rgba);
}

void sr_draw_frame(sr_scene *s, double t, uint8_t *rgba)
{
    unsigned L = s->o.layers;
    begin(s);
    select_map(s, t);
    world(s, t, 1);
    if (L & SR_LINKS)
        draw_robot(s, rl_run_index_at(s->run, t));
    if (L & SR_COM)
        draw_com(s, t);
    if (L & SR_ESTIMATES)
        draw_estimates(s);
    if (L & SR_SCALE)
        draw_scale(s);
    if (L & SR_LEGEND)
        draw_legend(s, 0);
    if (L & SR_TIME)
        draw_time(s, t);
    glDisable(GL_SCISSOR_TEST);
    if (L & SR_GRID)
        draw_axes(s);
    finish(s, rgba);
}
