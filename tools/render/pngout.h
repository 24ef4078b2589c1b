/* PNG files from rendered buffers (libpng), with fixed settings so the same pixels give the
 * same bytes, and a small pool of threads that encode video frames while the next renders. */
#ifndef SNAKE_RENDER_PNGOUT_H
#define SNAKE_RENDER_PNGOUT_H

#include <signal.h>
#include <stddef.h>
#include <stdint.h>

#include "runlog.h"

typedef struct {
    int level;    /* zlib level 0..9 */
    int filter;   /* libpng filter mask: PNG_FILTER_NONE, PNG_FILTER_UP, PNG_ALL_FILTERS, ... */
    int rle;      /* 1: zlib's Z_RLE strategy (fast on flat images) */
    int palette;  /* 1: write an 8-bit palette image when there are at most 256 colours */
} png_params;

/* Writes width x height RGBA pixels (bottom row first, as OpenGL reads them) as an RGB PNG
 * with no time stamp or text.  Returns 0, or -1 with a message in err. */
int png_write_rgba(const char *path, const uint8_t *rgba, int width, int height, const png_params *p,
                   char err[RL_ERR_LEN]);

/* A flag (set by a signal handler) that makes a write stop between bands of rows and fail
 * with "interrupted"; NULL: none. */
void png_set_interrupt(const volatile sig_atomic_t *flag);

typedef struct encpool encpool;

/* threads = 0 encodes in the caller's thread. */
encpool *encpool_create(int threads, int width, int height, const png_params *p);
/* A buffer of width*height*4 bytes to render into; waits for one to be free. */
uint8_t *encpool_acquire(encpool *e);
/* Queues the buffer for writing to path (copied).  Returns -1 once any write has failed. */
int encpool_submit(encpool *e, uint8_t *buf, const char *path);
/* Waits for all queued writes, stops the threads, frees the pool.  Returns 0, or -1 with the
 * first error in err. */
int encpool_finish(encpool *e, char err[RL_ERR_LEN]);

#endif
