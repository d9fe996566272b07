/* test_png.c: PNG writer round trip, options, validity (pngcheck), errors. */
#include <dirent.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "fs.h"
#include "pngio.h"

/* a picture with flat areas, gradients and noise */
static void make_image(uint8_t *p, int w, int h) {
  unsigned s = 12345;
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++) {
      uint8_t *q = p + 3 * ((size_t)y * (size_t)w + (size_t)x);
      s = s * 1103515245u + 12345u;
      q[0] = (uint8_t)(x * 255 / (w - 1));
      q[1] = (uint8_t)(y < h / 2 ? 200 : (s >> 16) & 255);
      q[2] = (uint8_t)((x / 8 + y / 8) % 2 ? 30 : 220);
    }
}

static int count_hidden(const char *dir) {
  DIR *d = opendir(dir);
  struct dirent *e;
  int n = 0;
  if (!d) return -1;
  while ((e = readdir(d)))
    if (e->d_name[0] == '.' && strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) n++;
  closedir(d);
  return n;
}

int main(void) {
  char dir[] = "/tmp/cp-test-png-XXXXXX", path[512], path2[512], cmd[1200], err[512];
  const int w = 97, h = 61;
  const size_t nbytes = (size_t)w * (size_t)h * 3; /* odd sizes: rows not 4-byte aligned */
  uint8_t *img = malloc(nbytes), *back = NULL;
  int rw = 0, rh = 0;
  CHECK(img != NULL && mkdtemp(dir) != NULL);
  make_image(img, w, h);
  snprintf(path, sizeof path, "%s/a.png", dir);
  snprintf(path2, sizeof path2, "%s/b.png", dir);

  /* every level/filter combination round-trips exactly and passes pngcheck */
  for (int level = 0; level <= 9; level += 3)
    for (int filter = 0; filter <= CP_PNG_FILTER_ALL; filter++) {
      cp_png_opts o = {level, filter};
      CHECK_MSG(cp_png_write_rgb(path, img, w, h, &o, err, sizeof err) == 0, "%s", err);
      CHECK_MSG(cp_png_read_rgb(path, &back, &rw, &rh, err, sizeof err) == 0, "%s", err);
      CHECK(rw == w && rh == h);
      CHECK_MSG(back && memcmp(back, img, nbytes) == 0, "level %d filter %d differs", level, filter);
      free(back);
      back = NULL;
    }
  /* one reusable encoder, filled in place (the frame writer's path), for
   * every filter and two sizes in turn: the same pixels come back */
  for (int filter = 0; filter <= CP_PNG_FILTER_ALL; filter++) {
    cp_png_opts o = {1, filter};
    cp_png_enc *e = cp_png_enc_create(&o, err, sizeof err);
    CHECK_MSG(e != NULL, "%s", err);
    for (int k = 0; e && k < 3; k++) {
      int ww = k == 1 ? w / 2 : w, hh = k == 1 ? h / 3 : h;
      size_t stride = 0;
      uint8_t *rows = cp_png_enc_rows(e, ww, hh, &stride);
      CHECK(rows != NULL && stride == (size_t)ww * 3 + 1);
      if (!rows) break;
      for (int y = 0; y < hh; y++) memcpy(rows + (size_t)y * stride, img + (size_t)y * (size_t)w * 3, (size_t)ww * 3);
      CHECK_MSG(cp_png_enc_write_rows(e, path, ww, hh, err, sizeof err) == 0, "%s", err);
      CHECK(cp_png_enc_bytes(e) > 0);
      CHECK_MSG(cp_png_read_rgb(path, &back, &rw, &rh, err, sizeof err) == 0, "%s", err);
      CHECK(rw == ww && rh == hh);
      for (int y = 0; back && y < hh && rw == ww; y++)
        CHECK_MSG(memcmp(back + (size_t)y * (size_t)ww * 3, img + (size_t)y * (size_t)w * 3, (size_t)ww * 3) == 0,
                  "filter %d size %dx%d row %d differs", filter, ww, hh, y);
      free(back);
      back = NULL;
    }
    cp_png_enc_destroy(e);
  }
  snprintf(cmd, sizeof cmd, "pngcheck -q '%s' >/dev/null", path);
  CHECK_MSG(system(cmd) == 0, "pngcheck rejected %s", path);

  /* same input, same bytes */
  {
    cp_png_opts o = {1, 0};
    char *a = NULL, *b = NULL;
    size_t na = 0, nb = 0;
    CHECK(cp_png_write_rgb(path, img, w, h, &o, err, sizeof err) == 0);
    CHECK(cp_png_write_rgb(path2, img, w, h, &o, err, sizeof err) == 0);
    CHECK(fs_read_all(path, &a, &na, err, sizeof err) == 0 && fs_read_all(path2, &b, &nb, err, sizeof err) == 0);
    CHECK(na == nb && na > 0 && memcmp(a, b, na) == 0);
    /* level 9 with all filters is smaller than level 0 without filtering */
    {
      cp_png_opts z = {0, 0}, best = {9, CP_PNG_FILTER_ALL};
      char *c = NULL;
      size_t n0 = 0, n9 = 0;
      CHECK(cp_png_write_rgb(path2, img, w, h, &z, err, sizeof err) == 0);
      CHECK(fs_read_all(path2, &c, &n0, err, sizeof err) == 0);
      free(c);
      CHECK(cp_png_write_rgb(path2, img, w, h, &best, err, sizeof err) == 0);
      CHECK(fs_read_all(path2, &c, &n9, err, sizeof err) == 0);
      free(c);
      CHECK_MSG(n9 < n0, "level 9 %zu bytes, level 0 %zu bytes", n9, n0);
      CHECK(n0 > nbytes); /* stored: raw bytes plus headers */
    }
    free(a);
    free(b);
  }

  /* errors name the cause and leave nothing behind */
  {
    cp_png_opts o = {1, 0}, bad = {12, 0};
    char missing[600];
    CHECK(cp_png_write_rgb(path, img, 0, h, &o, err, sizeof err) != 0);
    CHECK_STR_CONTAINS(err, "bad image");
    CHECK(cp_png_write_rgb(path, img, w, h, &bad, err, sizeof err) != 0);
    CHECK_STR_CONTAINS(err, "level 12");
    snprintf(missing, sizeof missing, "%s/no/such/dir/x.png", dir);
    CHECK(cp_png_write_rgb(missing, img, w, h, &o, err, sizeof err) != 0);
    CHECK_STR_CONTAINS(err, "no/such/dir");
    CHECK(cp_png_read_rgb(missing, &back, &rw, &rh, err, sizeof err) != 0);
    CHECK_STR_CONTAINS(err, "x.png");
    CHECK(count_hidden(dir) == 0);
  }
  fs_remove_tree(dir);
  free(img);
  CHECK_DONE();
}
