/* PNG writing and the frame-encoding thread pool. */
#include "pngout.h"

#include <errno.h>
#include <png.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

struct png_err_ctx {
    char *err;
    const char *path;
};

static void on_png_error(png_structp png, png_const_charp msg)
{
    struct png_err_ctx *c = png_get_error_ptr(png);
    snprintf(c->err, RL_ERR_LEN, "%s: libpng: %s", c->path, msg);
    png_longjmp(png, 1);
}

static void on_png_warning(png_structp png, png_const_charp msg)
{
    (void)png;
    (void)msg;
}

/* Maps each pixel to a palette index; returns the number of colours, or -1 when there are
 * more than 256.  The palette is in order of first appearance (bottom row first), so the
 * same pixels always give the same file. */
static int palettise(const uint8_t *rgba, size_t npix, uint8_t *idx, png_color pal[256])
{
    enum { HBITS = 12, HSIZE = 1 << HBITS };
    static _Thread_local uint32_t keys[HSIZE];
    static _Thread_local int16_t vals[HSIZE];
    memset(vals, 0xff, sizeof vals); /* -1: empty */
    int n = 0;
    uint32_t prev = 0xffffffffu;
    uint8_t pidx = 0;
    for (size_t i = 0; i < npix; i++) {
        const uint8_t *q = rgba + 4 * i;
        uint32_t c = (uint32_t)q[0] << 16 | (uint32_t)q[1] << 8 | q[2];
        if (c != prev) {
            uint32_t h = (c * 2654435761u) >> (32 - HBITS);
            while (vals[h] >= 0 && keys[h] != c)
                h = (h + 1) & (HSIZE - 1);
            if (vals[h] < 0) {
                if (n == 256)
                    return -1;
                keys[h] = c;
                vals[h] = (int16_t)n;
                pal[n].red = q[0], pal[n].green = q[1], pal[n].blue = q[2];
                n++;
            }
            pidx = (uint8_t)vals[h];
            prev = c;
        }
        idx[i] = pidx;
    }
    return n;
}

static const volatile sig_atomic_t *stop_flag;

void png_set_interrupt(const volatile sig_atomic_t *flag)
{
    stop_flag = flag;
}

/* The libpng part, apart so that nothing it uses changes between setjmp and longjmp. */
static int encode(FILE *f, const char *path, const uint8_t *rgba, const uint8_t *idx, const png_color *pal,
                  int ncolours, int width, int height, const png_params *p, char *err)
{
    struct png_err_ctx ec = {err, path};
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &ec, on_png_error, on_png_warning);
    png_infop info = png ? png_create_info_struct(png) : NULL;
    png_bytep *rows = malloc((size_t)height * sizeof *rows);
    if (!png || !info || !rows) {
        snprintf(err, RL_ERR_LEN, "%s: out of memory", path);
        png_destroy_write_struct(&png, &info);
        free(rows);
        return -1;
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        free(rows);
        return -1;
    }
    png_init_io(png, f);
    png_set_compression_level(png, p->level);
    png_set_compression_strategy(png, p->rle ? Z_RLE : Z_DEFAULT_STRATEGY);
    png_set_filter(png, PNG_FILTER_TYPE_BASE, p->filter);
    if (idx) {
        png_set_IHDR(png, info, (png_uint_32)width, (png_uint_32)height, 8, PNG_COLOR_TYPE_PALETTE,
                     PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_BASE, PNG_FILTER_TYPE_BASE);
        png_set_PLTE(png, info, pal, ncolours);
        png_write_info(png, info);
        for (int r = 0; r < height; r++)
            rows[r] = (png_bytep)(uintptr_t)(idx + (size_t)(height - 1 - r) * (size_t)width);
    } else {
        png_set_IHDR(png, info, (png_uint_32)width, (png_uint_32)height, 8, PNG_COLOR_TYPE_RGB,
                     PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_BASE, PNG_FILTER_TYPE_BASE);
        png_write_info(png, info);
        /* The buffer is RGBA; libpng drops the fourth byte of each pixel. */
        png_set_filler(png, 0, PNG_FILLER_AFTER);
        for (int r = 0; r < height; r++)
            rows[r] = (png_bytep)(uintptr_t)(rgba + (size_t)(height - 1 - r) * (size_t)width * 4);
    }
    /* In bands, so that a stop request ends a large image promptly. */
    for (int r = 0; r < height; r += 32) {
        if (stop_flag && *stop_flag) {
            snprintf(err, RL_ERR_LEN, "%s: interrupted", path);
            png_destroy_write_struct(&png, &info);
            free(rows);
            return -1;
        }
        png_write_rows(png, rows + r, (png_uint_32)(height - r < 32 ? height - r : 32));
    }
    png_write_end(png, NULL);
    png_destroy_write_struct(&png, &info);
    free(rows);
    return 0;
}

int png_write_rgba(const char *path, const uint8_t *rgba, int width, int height, const png_params *p,
                   char err[RL_ERR_LEN])
{
    png_color pal[256];
    int ncolours = -1;
    uint8_t *idx = NULL;
    if (p->palette) {
        idx = malloc((size_t)width * (size_t)height);
        if (idx)
            ncolours = palettise(rgba, (size_t)width * (size_t)height, idx, pal);
        if (ncolours < 0) {
            free(idx);
            idx = NULL;
        }
    }
    FILE *f = fopen(path, "wb");
    if (!f) {
        snprintf(err, RL_ERR_LEN, "%s: %s", path, strerror(errno));
        free(idx);
        return -1;
    }
    int rc = encode(f, path, rgba, idx, pal, ncolours, width, height, p, err);
    free(idx);
    if (fclose(f) != 0 && rc == 0) {
        snprintf(err, RL_ERR_LEN, "%s: %s", path, strerror(errno));
        rc = -1;
    }
    return rc;
}

/* ---- pool ---- */

#define POOL_MAX_THREADS 8

typedef struct {
    uint8_t *buf;
    char *path; /* set while queued */
} slot;

struct encpool {
    int threads, nslots, width, height;
    png_params p;
    slot *slots;
    int *freelist, nfree;   /* indices of free slots */
    int *queue, qhead, qlen;/* FIFO of queued slot indices */
    int stop, failed;
    char err[RL_ERR_LEN];
    pthread_mutex_t mu;
    pthread_cond_t cv_work, cv_free;
    pthread_t tid[POOL_MAX_THREADS];
};

static int slot_of(const encpool *e, const uint8_t *buf)
{
    for (int i = 0; i < e->nslots; i++)
        if (e->slots[i].buf == buf)
            return i;
    return -1;
}

static void *worker(void *arg)
{
    encpool *e = arg;
    char err[RL_ERR_LEN];
    pthread_mutex_lock(&e->mu);
    for (;;) {
        while (e->qlen == 0 && !e->stop)
            pthread_cond_wait(&e->cv_work, &e->mu);
        if (e->qlen == 0)
            break;
        int i = e->queue[e->qhead];
        e->qhead = (e->qhead + 1) % e->nslots;
        e->qlen--;
        pthread_mutex_unlock(&e->mu);
        int rc = e->failed ? 0 : png_write_rgba(e->slots[i].path, e->slots[i].buf, e->width, e->height, &e->p, err);
        pthread_mutex_lock(&e->mu);
        if (rc && !e->failed) {
            e->failed = 1;
            memcpy(e->err, err, sizeof err);
        }
        free(e->slots[i].path);
        e->slots[i].path = NULL;
        e->freelist[e->nfree++] = i;
        pthread_cond_signal(&e->cv_free);
    }
    pthread_mutex_unlock(&e->mu);
    return NULL;
}

encpool *encpool_create(int threads, int width, int height, const png_params *p)
{
    encpool *e = calloc(1, sizeof *e);
    if (threads > POOL_MAX_THREADS)
        threads = POOL_MAX_THREADS;
    if (threads < 0)
        threads = 0;
    e->threads = threads;
    /* One buffer being rendered, one per encoder, and one queued per encoder. */
    e->nslots = threads == 0 ? 1 : 1 + 2 * threads;
    e->width = width, e->height = height, e->p = *p;
    e->slots = calloc((size_t)e->nslots, sizeof *e->slots);
    e->freelist = malloc((size_t)e->nslots * sizeof *e->freelist);
    e->queue = malloc((size_t)e->nslots * sizeof *e->queue);
    for (int i = 0; i < e->nslots; i++) {
        e->slots[i].buf = malloc((size_t)width * (size_t)height * 4);
        e->freelist[e->nfree++] = i;
    }
    pthread_mutex_init(&e->mu, NULL);
    pthread_cond_init(&e->cv_work, NULL);
    pthread_cond_init(&e->cv_free, NULL);
    for (int i = 0; i < threads; i++)
        if (pthread_create(&e->tid[i], NULL, worker, e) != 0) {
            e->threads = i; /* run with the threads that did start */
            break;
        }
    return e;
}

uint8_t *encpool_acquire(encpool *e)
{
    pthread_mutex_lock(&e->mu);
    while (e->nfree == 0)
        pthread_cond_wait(&e->cv_free, &e->mu);
    int i = e->freelist[--e->nfree];
    pthread_mutex_unlock(&e->mu);
    return e->slots[i].buf;
}

int encpool_submit(encpool *e, uint8_t *buf, const char *path)
{
    int i = slot_of(e, buf);
    if (e->threads == 0) {
        int rc = e->failed ? -1 : png_write_rgba(path, buf, e->width, e->height, &e->p, e->err);
        if (rc)
            e->failed = 1;
        e->freelist[e->nfree++] = i;
        return e->failed ? -1 : 0;
    }
    pthread_mutex_lock(&e->mu);
    e->slots[i].path = strdup(path);
    e->queue[(e->qhead + e->qlen) % e->nslots] = i;
    e->qlen++;
    int failed = e->failed;
    pthread_cond_signal(&e->cv_work);
    pthread_mutex_unlock(&e->mu);
    return failed ? -1 : 0;
}

int encpool_finish(encpool *e, char err[RL_ERR_LEN])
{
    pthread_mutex_lock(&e->mu);
    e->stop = 1;
    pthread_cond_broadcast(&e->cv_work);
    pthread_mutex_unlock(&e->mu);
    for (int i = 0; i < e->threads; i++)
        pthread_join(e->tid[i], NULL);
    int rc = e->failed ? -1 : 0;
    if (rc)
        memcpy(err, e->err, RL_ERR_LEN);
    for (int i = 0; i < e->nslots; i++) {
        free(e->slots[i].buf);
        free(e->slots[i].path);
    }
    free(e->slots);
    free(e->freelist);
    free(e->queue);
    pthread_mutex_destroy(&e->mu);
    pthread_cond_destroy(&e->cv_work);
    pthread_cond_destroy(&e->cv_free);
    free(e);
    return rc;
}
