/* test_anim.c: frame sequences on disk.
 *
 * Frame timing; numbered, valid, correctly sized PNG frames with no
 * temporary files left; identical bytes on a second run and with
 * llvmpipe's own rasteriser threads (LP_NUM_THREADS=2; the default draws on
 * the calling thread) and one encoder thread (child process); failures (bad
 * size, fps <= 0, too many frames, a frame that cannot be drawn) leave no
 * frames behind; stale frames of a longer run are removed; a still; the
 * optional video.  Exits 77 only when no OpenGL context can be made
 * (render_gate.h); a renderer that fails after that fails the test. */
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "anim.h"
#include "check.h"
#include "fs.h"
#include "log.h"
#include "pngio.h"
#include "render_gate.h"

#define W 320
#define H 180
#define NF 12

static void opts(cp_anim_opts *o) {
  render_opts_defaults(o);
  o->width = W;
  o->height = H;
  o->fps = 10;
  o->t_start = 0;
  o->t_end = (NF - 1) / o->fps;
}

static void states(cp_frame *f, long n, const cp_anim_opts *o) {
  for (long i = 0; i < n; i++) {
    double t = anim_frame_time(o, i);
    memset(&f[i], 0, sizeof f[i]);
    f[i].t_s = t;
    f[i].X_m = 0.05 * sin(2.5 * t);
    f[i].xi = f[i].X_m / 0.5;
    f[i].theta = 0.9 * sin(2.1 * t);
    f[i].force_N = cos(2.6 * t);
    f[i].force_max_N = 1;
    f[i].label = "anim";
  }
}

/* number of entries of dir (without . and ..); hidden ones counted apart */
static int count(const char *dir, int *hidden) {
  DIR *d = opendir(dir);
  struct dirent *e;
  int n = 0;
  if (hidden) *hidden = 0;
  if (!d) return -1;
  while ((e = readdir(d))) {
    if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
    n++;
    if (hidden && e->d_name[0] == '.') (*hidden)++;
  }
  closedir(d);
  return n;
}

static int write_run(const char *outdir) {
  cp_anim_opts o;
  cp_scene s;
  cp_frame f[NF];
  char err[2048];
  opts(&o);
  render_scene_defaults(&s, 0.5);
  states(f, NF, &o);
  if (anim_write_frames(&o, &s, f, NF, outdir, NULL, err, sizeof err) != 0) {
    fprintf(stderr, "anim_write_frames: %s\n", err);
    return 1;
  }
  return 0;
}

static int same_files(const char *d1, const char *d2, long n) {
  int same = 1;
  for (long i = 1; i <= n && same; i++) {
    char p1[700], p2[700], nm[32], err[256], *a = NULL, *b = NULL;
    size_t na = 0, nb = 0;
    if (anim_frame_name(nm, sizeof nm, i - 1) != 0) return 0;
    snprintf(p1, sizeof p1, "%s/%s", d1, nm);
    snprintf(p2, sizeof p2, "%s/%s", d2, nm);
    if (fs_read_all(p1, &a, &na, err, sizeof err) || fs_read_all(p2, &b, &nb, err, sizeof err) || na != nb ||
        memcmp(a, b, na))
      same = 0;
    free(a);
    free(b);
  }
  return same;
}

int main(int argc, char **argv) {
  cp_anim_opts o;
  cp_scene s;
  cp_frame f[NF];
  cp_anim_stats st;
  char dir[] = "/tmp/cp-test-anim-XXXXXX", d1[600], d2[600], d3[600], d4[600], cmd[2000], err[2048];
  int hidden = 0;
  if (argc == 3 && !strcmp(argv[1], "--run")) return write_run(argv[2]);
  cp_log_level = 0;
  render_scene_defaults(&s, 0.5);
  opts(&o);
  states(f, NF, &o);
  /* frame file names: one spelling, numbered from 1, refused when too long */
  {
    char nm[32], tiny[8];
    CHECK(anim_frame_name(nm, sizeof nm, 0) == 0 && !strcmp(nm, "frame_000001.png"));
    CHECK(anim_frame_name(nm, sizeof nm, 999999) == 0 && !strcmp(nm, "frame_1000000.png"));
    CHECK(anim_frame_name(tiny, sizeof tiny, 0) == -1);
    CHECK(anim_frame_name(nm, sizeof nm, -1) == -1);
  }
  render_gate(NULL);
  CHECK(mkdtemp(dir) != NULL);
  snprintf(d1, sizeof d1, "%s/run1", dir);
  snprintf(d2, sizeof d2, "%s/run2", dir);
  snprintf(d3, sizeof d3, "%s/run3", dir);
  snprintf(d4, sizeof d4, "%s/bad", dir);

  /* frame timing: both ends of the window, checks of fps and window */
  {
    cp_anim_opts t = o;
    t.t_start = 1.0;
    t.t_end = 3.0;
    t.fps = 25;
    CHECK(anim_frame_count(&t, 0, 10, err, sizeof err) == 51);
    CHECK_NEAR(anim_frame_time(&t, 50), 3.0, 1e-12);
    CHECK_NEAR(anim_frame_time(&t, 1), 1.04, 1e-12);
    t.fps = 0;
    CHECK(anim_frame_count(&t, 0, 10, err, sizeof err) == -1);
    CHECK_STR_CONTAINS(err, "fps must be > 0");
    t.fps = 25;
    CHECK(anim_frame_count(&t, 0, 2.5, err, sizeof err) == -1);
    CHECK_STR_CONTAINS(err, "outside the simulated range [0, 2.5] s");
    t.time_in_tau = 1;
    t.t_end = 0.5;
    CHECK(anim_frame_count(&t, 0, 10, err, sizeof err) == -1);
    CHECK_STR_CONTAINS(err, "empty or reversed");
  }

  /* a run: numbered frames, right size, valid, nothing temporary left */
  CHECK_MSG(anim_write_frames(&o, &s, f, NF, d1, &st, err, sizeof err) == 0, "%s", err);
  CHECK(count(d1, &hidden) == NF && hidden == 0);
  CHECK(st.frames == NF && st.workers >= 1 && st.bytes > 0 && st.fps > 0);
  for (int i = 1; i <= NF; i++) {
    char p[700], nm[32];
    uint8_t *rgb = NULL;
    int w = 0, h = 0;
    CHECK(anim_frame_name(nm, sizeof nm, i - 1) == 0);
    snprintf(p, sizeof p, "%s/%s", d1, nm);
    CHECK_MSG(cp_png_read_rgb(p, &rgb, &w, &h, err, sizeof err) == 0, "%s", err);
    CHECK(w == W && h == H);
    free(rgb);
  }
  snprintf(cmd, sizeof cmd, "pngcheck -q '%s'/frame_*.png >/dev/null", d1);
  CHECK_MSG(system(cmd) == 0, "pngcheck rejected frames in %s", d1);
  /* consecutive frames differ: the state moves */
  {
    char p1[700], p2[700], *a = NULL, *b = NULL;
    size_t na = 0, nb = 0;
    snprintf(p1, sizeof p1, "%s/frame_000001.png", d1);
    snprintf(p2, sizeof p2, "%s/frame_000002.png", d1);
    CHECK(fs_read_all(p1, &a, &na, err, sizeof err) == 0 && fs_read_all(p2, &b, &nb, err, sizeof err) == 0);
    CHECK(a && b && (na != nb || memcmp(a, b, na) != 0));
    free(a);
    free(b);
  }

  /* determinism: same run, same bytes; also two llvmpipe threads and one encoder */
  CHECK(anim_write_frames(&o, &s, f, NF, d2, NULL, err, sizeof err) == 0);
  CHECK_MSG(same_files(d1, d2, NF), "second run differs");
  snprintf(cmd, sizeof cmd, "LP_NUM_THREADS=2 CARTPEND_ENCODERS=1 '%s' --run '%s'", argv[0], d3);
  CHECK_MSG(system(cmd) == 0, "%s", cmd);
  CHECK_MSG(same_files(d1, d3, NF), "LP_NUM_THREADS=2 run differs");

  /* stale frames of a longer earlier run go */
  CHECK(anim_write_frames(&o, &s, f, 5, d2, NULL, err, sizeof err) == 0);
  CHECK(count(d2, NULL) == 5);

  /* bad inputs: clear error, no frames */
  {
    cp_anim_opts b = o;
    b.width = 0;
    CHECK(anim_write_frames(&b, &s, f, NF, d4, NULL, err, sizeof err) != 0);
    CHECK_STR_CONTAINS(err, "picture size 0x180");
    b = o;
    b.height = 20000;
    CHECK(anim_write_frames(&b, &s, f, NF, d4, NULL, err, sizeof err) != 0);
    CHECK_STR_CONTAINS(err, "outside");
    b.width = b.height = 8000;
    CHECK(anim_write_frames(&b, &s, f, NF, d4, NULL, err, sizeof err) != 0);
    CHECK_STR_CONTAINS(err, "more than");
    b = o;
    b.fps = -1;
    CHECK(anim_write_frames(&b, &s, f, NF, d4, NULL, err, sizeof err) != 0);
    CHECK_STR_CONTAINS(err, "fps must be > 0");
    b = o;
    b.max_frames = 10;
    CHECK(anim_write_frames(&b, &s, f, NF, d4, NULL, err, sizeof err) != 0);
    CHECK_STR_CONTAINS(err, "exceed max_frames = 10");
    CHECK(!fs_exists(d4));
    /* a huge run is refused by the disk estimate unless forced */
    b = o;
    b.width = 7680;
    b.height = 4320;
    b.max_frames = 0;
    CHECK(anim_check(&b, 5000000, d4, err, sizeof err) != 0);
    CHECK_STR_CONTAINS(err, "GB");
    /* forced past max_frames it runs */
    b = o;
    b.max_frames = 3;
    b.force = 1;
    CHECK(anim_write_frames(&b, &s, f, 4, d4, NULL, err, sizeof err) == 0);
    CHECK(count(d4, NULL) == 4);
    fs_remove_tree(d4);
  }
  /* a frame that cannot be drawn (NaN state) half-way: nothing left behind */
  {
    cp_frame g[NF];
    memcpy(g, f, sizeof g);
    g[7].theta = NAN;
    CHECK(anim_write_frames(&o, &s, g, NF, d4, NULL, err, sizeof err) != 0);
    CHECK_STR_CONTAINS(err, "frame 8: render: non-finite");
    CHECK_MSG(count(d4, &hidden) == 0, "%d files left after a failed run", count(d4, NULL));
  }
  /* an unwritable output directory */
  {
    char ro[700];
    snprintf(ro, sizeof ro, "%s/frame_000001.png/sub", d1);
    CHECK(anim_write_frames(&o, &s, f, NF, ro, NULL, err, sizeof err) != 0);
  }

  /* a still */
  {
    char p[700];
    uint8_t *rgb = NULL;
    int w = 0, h = 0;
    snprintf(p, sizeof p, "%s/still.png", dir);
    CHECK_MSG(anim_write_still(&o, &s, &f[3], p, err, sizeof err) == 0, "%s", err);
    CHECK(cp_png_read_rgb(p, &rgb, &w, &h, err, sizeof err) == 0 && w == W && h == H);
    /* the still is frame 4 of the sequence, byte for byte in pixels */
    {
      uint8_t *fr = NULL;
      char q[700];
      snprintf(q, sizeof q, "%s/frame_000004.png", d1);
      CHECK(cp_png_read_rgb(q, &fr, &w, &h, err, sizeof err) == 0);
      CHECK(fr && rgb && memcmp(fr, rgb, (size_t)W * H * 3) == 0);
      free(fr);
    }
    free(rgb);
  }
  /* video: made when ffmpeg is there, else a clear "not installed" */
  {
    char v[700];
    int rc;
    snprintf(v, sizeof v, "%s/anim.mp4", dir);
    rc = anim_make_video(d1, o.fps, v, err, sizeof err);
    if (rc == 1) {
      CHECK_STR_CONTAINS(err, "ffmpeg is not installed");
      CHECK(!fs_exists(v));
      printf("ffmpeg not installed: video not tested\n");
    } else {
      CHECK_MSG(rc == 0 && fs_exists(v), "%s", err);
    }
  }
  fs_remove_tree(dir);
  CHECK_DONE();
}
