/* bench_render.c: frames per second of the animation path at 1280x720 ->
 * a table on stdout: render-only (draw, read-back), CPU post-processing
 * (FXAA + overlay), PNG encode-only and end-to-end (render -> read-back ->
 * post -> encode -> write, with the encoder threads) in one run, each as
 * wall time and as CPU time.  On a shared machine the wall figures move with
 * the load; the CPU figures and the 2-core bound (the frames/s two free
 * cores would give at that CPU cost per frame) do not.
 *
 * Usage: bench_render [-n frames] [-w width] [-h height] [-a msaa]
 *                     [-b osmesa|egl] [-l png_level] [-f png_filter]
 * The frame states follow a damped swing with a sign-changing force, like a
 * trajectory sampled from the solver (sampling CVODE's dense output costs
 * microseconds per frame and is left out). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "anim.h"
#include "fs.h"
#include "log.h"
#include "pngio.h"
#include "render.h"

/* CPU time of the whole process (all threads), s: the 2-core budget */
static double cpu_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void fill_frames(cp_frame *f, long n, double fps, double l) {
  for (long i = 0; i < n; i++) {
    double t = (double)i / fps, w = 2.5;
    f[i].t_s = t;
    f[i].tau = w * t;
    f[i].X_m = 0.15 * l * exp(-0.05 * t) * sin(w * t);
    f[i].xi = f[i].X_m / l;
    f[i].theta = 1.2 * exp(-0.03 * t) * sin(2.1 * t + 0.4);
    f[i].force_N = 2.0 * cos(2.6 * t);
    f[i].force_max_N = 2.0;
    f[i].label = "bench";
  }
}

int main(int argc, char **argv) {
  cp_anim_opts o;
  cp_scene s;
  cp_anim_stats st;
  cp_frame *frames;
  cp_render *r;
  cp_post *post;
  cp_raw raw = {0};
  uint8_t *out;
  char err[2048], dir[] = "/tmp/cartpend-bench-XXXXXX", path[1200];
  long n = 300;
  double draw = 0, read = 0, area = 0, t0, post_s, enc_s, nd, c0, cpu_render, cpu_post, cpu_enc, cpu_e2e;
  int c;
  cp_png_opts po;
  cp_png_enc *enc;
  render_opts_defaults(&o);
  while ((c = getopt(argc, argv, "n:w:h:a:b:l:f:")) != -1) {
    switch (c) {
      case 'n': n = strtol(optarg, NULL, 10); break;
      case 'w': o.width = atoi(optarg); break;
      case 'h': o.height = atoi(optarg); break;
      case 'a': o.msaa = atoi(optarg); break;
      case 'b': snprintf(o.backend, sizeof o.backend, "%s", optarg); break;
      case 'l': o.png_level = atoi(optarg); break;
      case 'f': o.png_filter = atoi(optarg); break;
      default:
        fprintf(stderr, "usage: %s [-n frames] [-w width] [-h height] [-a msaa] [-b osmesa|egl] [-l level] [-f filter]\n",
                argv[0]);
        return 2;
    }
  }
  if (n < 10) n = 10;
  o.max_frames = n;
  o.fps = 30;
  render_scene_defaults(&s, 0.5);
  s.x_scale = 2.0;
  frames = calloc((size_t)n, sizeof *frames);
  raw.rgba = malloc((size_t)o.width * (size_t)o.height * CP_RAW_BPP);
  out = malloc((size_t)o.width * (size_t)o.height * 3);
  if (!frames || !raw.rgba || !out) {
    fprintf(stderr, "bench_render: out of memory\n");
    return 1;
  }
  fill_frames(frames, n, o.fps, s.l_m);
  if (!(r = render_create(NULL, &o, &s, err, sizeof err))) {
    fprintf(stderr, "bench_render: %s\n", err);
    return 1;
  }
  printf("bench_render: %dx%d, msaa %d (%s), png level %d filter %d, %ld frames, %s: %s\n", o.width, o.height,
         o.msaa, o.msaa >= 2 ? "multisample" : o.msaa == 1 ? "CPU FXAA" : "none", o.png_level, o.png_filter, n,
         render_backend(r), render_gl_renderer(r));
  /* warm-up: llvmpipe compiles its shader variants on first use */
  for (int i = 0; i < 3; i++)
    if (render_frame_raw(r, &frames[i], &raw, err, sizeof err) != 0) {
      fprintf(stderr, "bench_render: %s\n", err);
      return 1;
    }
  /* 1: render only */
  c0 = cpu_now();
  for (long i = 0; i < n; i++) {
    cp_render_times t;
    if (render_frame_raw(r, &frames[i], &raw, err, sizeof err) != 0) {
      fprintf(stderr, "bench_render: %s\n", err);
      return 1;
    }
    t = render_last_times(r);
    area += (double)raw.box[2] * (double)raw.box[3];
    draw += t.draw_s;
    read += t.readback_s;
  }
  cpu_render = cpu_now() - c0;
  render_destroy(r);
  /* 2: CPU post-processing of the last frame, one thread */
  if (!(post = render_post_create(&o, err, sizeof err))) {
    fprintf(stderr, "bench_render: %s\n", err);
    return 1;
  }
  t0 = cp_now();
  c0 = cpu_now();
  for (long i = 0; i < n; i++)
    if (render_post_apply(post, &frames[n - 1], &raw, out, 0, err, sizeof err) != 0) {
      fprintf(stderr, "bench_render: %s\n", err);
      return 1;
    }
  post_s = cp_now() - t0;
  cpu_post = cpu_now() - c0;
  render_post_destroy(post);
  /* 3: PNG encode + write of that frame, one thread */
  if (!mkdtemp(dir)) {
    perror("mkdtemp");
    return 1;
  }
  po.level = o.png_level;
  po.filter = o.png_filter;
  snprintf(path, sizeof path, "%s/encode.png", dir);
  if (!(enc = cp_png_enc_create(&po, err, sizeof err))) {
    fprintf(stderr, "bench_render: %s\n", err);
    return 1;
  }
  t0 = cp_now();
  c0 = cpu_now();
  for (long i = 0; i < n; i++)
    if (cp_png_enc_write(enc, path, out, o.width, o.height, err, sizeof err) != 0) {
      fprintf(stderr, "bench_render: %s\n", err);
      return 1;
    }
  enc_s = cp_now() - t0;
  cpu_enc = cpu_now() - c0;
  cp_png_enc_destroy(enc);
  unlink(path);
  /* 4: end to end through the frame writer */
  cp_log_level = 0;
  snprintf(path, sizeof path, "%s/frames", dir);
  c0 = cpu_now();
  if (anim_write_frames(&o, &s, frames, n, path, &st, err, sizeof err) != 0) {
    fprintf(stderr, "bench_render: %s\n", err);
    fs_remove_tree(dir);
    return 1;
  }
  cpu_e2e = cpu_now() - c0;
  fs_remove_tree(dir);
  nd = (double)n;
  printf("  %-34s %8.2f ms/frame %8.1f frames/s  (drawn rectangle %.0f %% of the frame)\n", "draw (incl. MSAA resolve)",
         1e3 * draw / nd, nd / draw, 100 * area / (nd * (double)o.width * (double)o.height));
  printf("  %-34s %8.2f ms/frame %8.1f frames/s\n", "read-back (glReadPixels)", 1e3 * read / nd, nd / read);
  printf("  %-34s %8.2f ms/frame %8.1f frames/s\n", "render only (draw + read-back)", 1e3 * (draw + read) / nd,
         nd / (draw + read));
  printf("  %-34s %8.2f ms/frame %8.1f frames/s\n", "post only (FXAA + overlay, 1 thr)", 1e3 * post_s / nd,
         nd / post_s);
  printf("  %-34s %8.2f ms/frame %8.1f frames/s\n", "encode only (PNG + write, 1 thr)", 1e3 * enc_s / nd,
         nd / enc_s);
  printf("  %-34s %8.2f ms/frame %8.1f frames/s  (%d encoder threads, %.0f kB/frame)\n", "end to end", 1e3 / st.fps,
         st.fps, st.workers, st.bytes / 1e3 / (double)st.frames);
  /* CPU seconds do not depend on what else the machine runs; wall time does */
  printf("  CPU time per frame (all threads): render %.2f ms, post %.2f ms, encode %.2f ms; end to end %.2f ms\n",
         1e3 * cpu_render / nd, 1e3 * cpu_post / nd, 1e3 * cpu_enc / nd, 1e3 * cpu_e2e / nd);
  printf("  2-core bound (2 CPU-s per s / end-to-end CPU per frame): %.1f frames/s\n", 2.0 * nd / cpu_e2e);
  free(frames);
  free(raw.rgba);
  free(out);
  return 0;
}
