/* anim.h: frame states (sampled at the frame times) -> numbered PNG frames, stills, optional mp4.
 *
 * The caller samples the trajectory at anim_frame_time(o, i), i < n from
 * anim_frame_count (from CVODE's dense output, not by interpolating coarse
 * samples) and hands the cp_frame array over.  The frames are drawn on the
 * calling thread while worker threads anti-alias, overlay and PNG-encode the
 * previous ones (a bounded queue of frame buffers keeps memory fixed).
 * Files: <outdir>/frame_000001.png ..., each written under a temporary name
 * and renamed; on any failure every frame this run wrote is removed. */
#ifndef CP_ANIM_H
#define CP_ANIM_H

#include <stddef.h>

#include "case.h"
#include "render.h"

/* Frame file names: frame_000001.png ... (frame i, 0-based, is number i+1).
 * ANIM_FRAME_PATTERN is the same name as a printf/ffmpeg pattern of an int. */
#define ANIM_FRAME_PATTERN "frame_%06d.png"

/* Name (no directory) of frame i (0-based) into out[n].  Returns 0, or -1
 * when out is too small or i is negative. */
int anim_frame_name(char *out, size_t n, long i);

/* Largest frame count accepted at all (even with force): the case's limit. */
#define CP_ANIM_HARD_MAX CP_ANIM_FRAMES_HARD_MAX

/* What a run did; times in seconds, summed over threads where several. */
typedef struct {
  long frames;          /* frames written */
  int workers;          /* encoder threads */
  double wall_s;        /* whole run, wall clock */
  double fps;           /* frames / wall_s */
  double draw_s;        /* GL drawing (render thread) */
  double readback_s;    /* glReadPixels (render thread) */
  double post_s;        /* FXAA + overlay (workers) */
  double encode_s;      /* PNG encode + write + rename (workers) */
  double bytes;         /* PNG bytes written */
  char backend[16];     /* "osmesa" or "egl" */
} cp_anim_stats;

/* Number of frames at o->fps over [o->t_start, o->t_end] (both ends
 * included), after checking fps > 0, t_end >= t_start and that the window
 * lies inside the simulated range [t_min, t_max] (same unit as the window:
 * tau if o->time_in_tau, else seconds).  Returns the count (>= 1) or -1 + err. */
long anim_frame_count(const cp_anim_opts *o, double t_min, double t_max, char *err, size_t errsz);

/* Time of frame i (0-based), in the window's unit: t_start + i / fps. */
double anim_frame_time(const cp_anim_opts *o, long i);

/* Check a run of n frames before any work: picture size, fps, n against
 * o->max_frames (unless o->force) and the estimated PNG bytes against the
 * free space of outdir's file system (unless o->force).  0 or -1 + err. */
int anim_check(const cp_anim_opts *o, long n, const char *outdir, char *err, size_t errsz);

/* Render frames[0..n-1] to outdir/<anim_frame_name(i)>, creating
 * outdir.  Progress on stderr when it is a terminal, a summary line through
 * log_info at the end; stale frame files numbered past n are removed.
 * stats may be NULL.  Returns 0, or -1 + err with no frame of this run left. */
int anim_write_frames(const cp_anim_opts *o, const cp_scene *s, const cp_frame *frames, long n,
                      const char *outdir, cp_anim_stats *stats, char *err, size_t errsz);

/* Render one frame to the PNG file path (e.g. the paper's Fig. 1 as a still).
 * Returns 0 or -1 + err (path untouched on failure). */
int anim_write_still(const cp_anim_opts *o, const cp_scene *s, const cp_frame *f, const char *path, char *err,
                     size_t errsz);

/* The still as a figure, like the paper's Fig. 1: the frame with the model's
 * parts labelled (M, k, b₁, m and l, θ, b₂, F(t)), no running-number overlay.
 * Returns 0 or -1 + err (path untouched on failure). */
int anim_write_labelled_still(const cp_anim_opts *o, const cp_scene *s, const cp_frame *f, const char *path,
                              char *err, size_t errsz);

/* Encode outdir's frames into an H.264 mp4 at fps with ffmpeg, written under
 * a temporary name and renamed to path.  Returns 0 when made, 1 when ffmpeg
 * is not installed (nothing done, reason in err), -1 on failure (+ err). */
int anim_make_video(const char *outdir, double fps, const char *path, char *err, size_t errsz);

#endif
