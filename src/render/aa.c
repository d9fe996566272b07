/* aa.c: FXAA 3.11-style anti-aliasing of an RGB frame on the CPU. */
#include "aa.h"

#include <math.h>
#include <string.h>

#define EDGE_MIN 8        /* luma range (of 255) below which nothing is done */
#define EDGE_REL 0.125f   /* ... or below this fraction of the local maximum */
#define SEARCH 12         /* pixels searched each way for the edge's end */
#define SUBPIX 0.75f      /* strength of the sub-pixel blend */

#if EDGE_MIN != 8
#error "the eight-pixel skip below tests the bits of 0xF8, i.e. EDGE_MIN = 8"
#endif

/* rng[x] = local luma range (max - min of the pixel and its 4 neighbours)
 * for one row; a plain loop over bytes that the compiler vectorises. */
static void row_range(const uint8_t *restrict c, int w, uint8_t *restrict rng) {
  const uint8_t *n = c - w, *s = c + w;
  for (int x = 1; x < w - 1; x++) {
    uint8_t a = n[x] > s[x] ? n[x] : s[x], b = c[x - 1] > c[x + 1] ? c[x - 1] : c[x + 1];
    uint8_t e = n[x] < s[x] ? n[x] : s[x], f = c[x - 1] < c[x + 1] ? c[x - 1] : c[x + 1];
    uint8_t mx = a > b ? a : b, mn = e < f ? e : f;
    mx = c[x] > mx ? c[x] : mx;
    mn = c[x] < mn ? c[x] : mn;
    rng[x] = (uint8_t)(mx - mn);
  }
  rng[0] = rng[w - 1] = 0;
}

void aa_rgba_to_rgb(const uint8_t *restrict src, uint8_t *restrict dst, size_t n) {
  size_t i = 0;
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
  /* eight pixels as three 64-bit words: byte shuffles the compiler does not
   * find by itself without SSSE3; each word stored from a register (an
   * array on the stack would stall store-to-load forwarding) */
  for (; i + 8 <= n; i += 8) {
    uint64_t q[4], o0, o1, o2;
    memcpy(q, src + 4 * i, 32);
    for (int k = 0; k < 4; k++) q[k] = (q[k] & 0xffffffu) | (q[k] >> 8 & 0xffffff000000u);
    o0 = q[0] | q[1] << 48;
    o1 = q[1] >> 16 | q[2] << 32;
    o2 = q[2] >> 32 | q[3] << 16;
    memcpy(dst + 3 * i, &o0, 8);
    memcpy(dst + 3 * i + 8, &o1, 8);
    memcpy(dst + 3 * i + 16, &o2, 8);
  }
#endif
  for (; i < n; i++) {
    dst[3 * i] = src[4 * i];
    dst[3 * i + 1] = src[4 * i + 1];
    dst[3 * i + 2] = src[4 * i + 2];
  }
}

void aa_fxaa_rgba(const uint8_t *restrict src, uint8_t *restrict dst, size_t dst_stride, uint8_t *restrict luma, int w,
                  int h) {
  int aa = w >= 3 && h >= 3 && w <= CP_AA_MAX_W;
  /* row by row, copy and luma (Rec. 601 weights) while the row is in cache */
  for (int y = 0; y < h; y++) {
    const uint8_t *s = src + (size_t)y * (size_t)w * 4;
    uint8_t *l = luma + (size_t)y * (size_t)w;
    aa_rgba_to_rgb(s, dst + (size_t)y * dst_stride, (size_t)w);
    if (aa)
      for (int x = 0; x < w; x++) l[x] = (uint8_t)((77u * s[4 * x] + 150u * s[4 * x + 1] + 29u * s[4 * x + 2]) >> 8);
  }
  if (!aa) return;
  for (int y = 1; y < h - 1; y++) {
    const uint8_t *L = luma + (size_t)y * (size_t)w;
    uint8_t rng[CP_AA_MAX_W];
    row_range(L, w, rng);
    for (int x = 1; x < w - 1; x++) {
      /* skip eight flat pixels at a time (all ranges < EDGE_MIN = 8) */
      if (x + 8 <= w - 1) {
        uint64_t word;
        memcpy(&word, rng + x, 8);
        if (!(word & 0xF8F8F8F8F8F8F8F8ull)) {
          x += 7;
          continue;
        }
      }
      int range = rng[x];
      if (range < EDGE_MIN) continue;
      int m = L[x], no = L[x - w], so = L[x + w], we = L[x - 1], ea = L[x + 1];
      int lmax = m;
      lmax = no > lmax ? no : lmax;
      lmax = so > lmax ? so : lmax;
      lmax = we > lmax ? we : lmax;
      lmax = ea > lmax ? ea : lmax;
      if ((float)range < EDGE_REL * (float)lmax) continue;

      float M = (float)m, N = (float)no, S = (float)so, W = (float)we, E = (float)ea;
      float NW = (float)L[x - w - 1], NE = (float)L[x - w + 1], SW = (float)L[x + w - 1], SE = (float)L[x + w + 1];
      float eh = fabsf(-2 * W + NW + SW) + 2 * fabsf(-2 * M + N + S) + fabsf(-2 * E + NE + SE);
      float ev = fabsf(-2 * N + NW + NE) + 2 * fabsf(-2 * M + W + E) + fabsf(-2 * S + SW + SE);
      int horz = eh >= ev; /* the edge runs horizontally: blend with N or S */
      float l1 = horz ? N : W, l2 = horz ? S : E;
      float g1 = l1 - M, g2 = l2 - M;
      int steep1 = fabsf(g1) >= fabsf(g2);
      /* plain comparisons for fmaxf/fminf: no NaN can occur here, and the
       * library calls were a tenth of the pass */
      float ag1 = fabsf(g1), ag2 = fabsf(g2);
      float gscaled = 0.25f * (ag1 > ag2 ? ag1 : ag2);
      float lside = steep1 ? l1 : l2;
      float lavg = 0.5f * (lside + M);
      /* offsets: across the edge to the side pixel, along the edge */
      long across = horz ? (steep1 ? -w : w) : (steep1 ? -1 : 1);
      long along = horz ? 1 : w;
      int pos = horz ? x : y, lim = horz ? w : h;
      const uint8_t *c = L + x;
      float end1 = 0, end2 = 0;
      int d1 = 0, d2 = 0, done1 = 0, done2 = 0;
      for (int k = 1; k <= SEARCH && !(done1 && done2); k++) {
        if (!done1) {
          if (pos - k < 0) { done1 = 1; }
          else {
            end1 = 0.5f * ((float)c[-k * along] + (float)c[-k * along + across]) - lavg;
            d1 = k;
            if (fabsf(end1) >= gscaled) done1 = 1;
          }
        }
        if (!done2) {
          if (pos + k >= lim) { done2 = 1; }
          else {
            end2 = 0.5f * ((float)c[k * along] + (float)c[k * along + across]) - lavg;
            d2 = k;
            if (fabsf(end2) >= gscaled) done2 = 1;
          }
        }
      }
      float thick = (float)(d1 + d2);
      int dir1 = d1 < d2;
      float dmin = (float)(dir1 ? d1 : d2);
      float off = thick > 0 ? 0.5f - dmin / thick : 0;
      int center_smaller = M < lavg;
      if (((dir1 ? end1 : end2) < 0) == center_smaller) off = 0;
      /* sub-pixel aliasing: a lone bright or dark pixel */
      float lall = (2 * (N + S + W + E) + NW + NE + SW + SE) / 12.0f;
      float s1 = fabsf(lall - M) / (float)range;
      s1 = s1 < 1.0f ? s1 : 1.0f;
      float s2 = (-2 * s1 + 3) * s1 * s1;
      float sub = s2 * s2 * SUBPIX;
      if (sub > off) off = sub;
      if (off <= 0) continue;
      {
        size_t i = (size_t)y * (size_t)w + (size_t)x;
        const uint8_t *p = src + 4 * i, *q = src + 4 * (size_t)((long)i + across);
        uint8_t *d = dst + (size_t)y * dst_stride + 3 * (size_t)x;
        for (int ch = 0; ch < 3; ch++) d[ch] = (uint8_t)lrintf((float)p[ch] + off * ((float)q[ch] - (float)p[ch]));
      }
    }
  }
}
