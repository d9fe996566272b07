/* aa.c: FXAA 3.11-style anti-aliasing of an RGB frame on the CPU.
 *
 * One pass down the frame: row y is copied to RGB and its luma computed,
 * then the edges of row y - SEARCH are resolved, whose search reaches at
 * most SEARCH rows down; so the rows worked on stay in cache.  The edge
 * arithmetic is in integers scaled by 4 (every quantity up to the blend
 * factor is a multiple of 1/4 of a luma step, exact in float too), then the
 * same float sequence as before for the blend: identical pixels. */
#include "aa.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#define EDGE_MIN 8        /* luma range (of 255) below which nothing is done */
#define EDGE_REL 8        /* ... or below 1/EDGE_REL of the local maximum */
#define SEARCH 12         /* pixels searched each way for the edge's end */
#define SUBPIX 0.75f      /* strength of the sub-pixel blend */

#if EDGE_MIN != 8 || EDGE_REL != 8
#error "the 16-pixel contrast test below is written for EDGE_MIN = EDGE_REL = 8"
#endif

/* Rec. 601 luma of n RGBA pixels, (77 R + 150 G + 29 B) >> 8 */
static void row_luma(const uint8_t *restrict s, uint8_t *restrict l, int n) {
  int x = 0;
#if defined(__SSE2__)
  /* 16 pixels a step: bytes widened to 16 bits, R,G and B,A pairs
   * multiplied and summed by pmaddwd, the pairs added: the same integers */
  const __m128i z = _mm_setzero_si128(), wt = _mm_setr_epi16(77, 150, 29, 0, 77, 150, 29, 0);
  for (; x + 16 <= n; x += 16) {
    __m128i q[4];
    for (int k = 0; k < 4; k++) {
      __m128i px = _mm_loadu_si128((const __m128i *)(const void *)(s + 4 * x + 16 * k));
      __m128 lo = _mm_castsi128_ps(_mm_madd_epi16(_mm_unpacklo_epi8(px, z), wt));
      __m128 hi = _mm_castsi128_ps(_mm_madd_epi16(_mm_unpackhi_epi8(px, z), wt));
      __m128i ev = _mm_castps_si128(_mm_shuffle_ps(lo, hi, _MM_SHUFFLE(2, 0, 2, 0)));
      __m128i od = _mm_castps_si128(_mm_shuffle_ps(lo, hi, _MM_SHUFFLE(3, 1, 3, 1)));
      q[k] = _mm_srli_epi32(_mm_add_epi32(ev, od), 8);
    }
    _mm_storeu_si128((__m128i *)(void *)(l + x),
                     _mm_packus_epi16(_mm_packs_epi32(q[0], q[1]), _mm_packs_epi32(q[2], q[3])));
  }
#endif
  for (; x < n; x++) l[x] = (uint8_t)((77u * s[4 * x] + 150u * s[4 * x + 1] + 29u * s[4 * x + 2]) >> 8);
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

/* The frame being anti-aliased. */
typedef struct {
  const uint8_t *src;   /* RGBA */
  uint8_t *dst;         /* RGB rows, stride apart */
  size_t stride;
  const uint8_t *luma;  /* w*h */
  int w, h;
} frame;

/* Walk from c along the edge (step `along`, k = 1..kmax) until the mean of
 * the pair (c[k], c[k + across]) differs from the edge's mean by a quarter
 * of its gradient: in units of 1/2 luma, |2 e| >= g with e = pair sum - sum.
 * Returns the steps taken (0 when kmax is 0) and the last e in *e. */
static int search(const uint8_t *c, long along, long across, int kmax, int sum, int g, int *e) {
  int k = 0, v = 0;
  while (k < kmax) {
    k++;
    v = (int)c[k * along] + (int)c[k * along + across] - sum;
    if (2 * abs(v) >= g) break;
  }
  *e = v;
  return k;
}

/* FXAA of pixel (x, y), whose luma range passed the contrast test. */
static void edge_pixel(const frame *f, int x, int y, int range) {
  const int w = f->w;
  const uint8_t *c = f->luma + (size_t)y * (size_t)w + (size_t)x;
  int m = c[0], no = c[-w], so = c[w], we = c[-1], ea = c[1];
  int nw = c[-w - 1], ne = c[-w + 1], sw = c[w - 1], se = c[w + 1];
  int eh = abs(-2 * we + nw + sw) + 2 * abs(-2 * m + no + so) + abs(-2 * ea + ne + se);
  int ev = abs(-2 * no + nw + ne) + 2 * abs(-2 * m + we + ea) + abs(-2 * so + sw + se);
  int horz = eh >= ev; /* the edge runs horizontally: blend with N or S */
  int l1 = horz ? no : we, l2 = horz ? so : ea;
  int g1 = abs(l1 - m), g2 = abs(l2 - m);
  int steep1 = g1 >= g2;
  int g = g1 > g2 ? g1 : g2;       /* 4 x the end test's threshold */
  int lside = steep1 ? l1 : l2;
  int sum = lside + m;             /* 2 x the edge's mean luma */
  /* offsets: across the edge to the side pixel, along the edge */
  long across = horz ? (steep1 ? -w : w) : (steep1 ? -1 : 1);
  long along = horz ? 1 : w;
  int pos = horz ? x : y, lim = horz ? w : f->h;
  int e1, e2;
  int d1 = search(c, -along, across, pos < SEARCH ? pos : SEARCH, sum, g, &e1);
  int d2 = search(c, along, across, lim - 1 - pos < SEARCH ? lim - 1 - pos : SEARCH, sum, g, &e2);
  float thick = (float)(d1 + d2);
  int dir1 = d1 < d2;
  float dmin = (float)(dir1 ? d1 : d2);
  float off = thick > 0 ? 0.5f - dmin / thick : 0;
  /* the nearer end on the centre's side of the mean: no blend along it */
  if (((dir1 ? e1 : e2) < 0) == (m < lside)) off = 0;
  /* sub-pixel aliasing: a lone bright or dark pixel */
  float lall = (float)(2 * (no + so + we + ea) + nw + ne + sw + se) / 12.0f;
  float s1 = fabsf(lall - (float)m) / (float)range;
  s1 = s1 < 1.0f ? s1 : 1.0f;
  float s2 = (-2 * s1 + 3) * s1 * s1;
  float sub = s2 * s2 * SUBPIX;
  if (sub > off) off = sub;
  if (off <= 0) return;
  {
    size_t i = (size_t)y * (size_t)w + (size_t)x;
    const uint8_t *p = f->src + 4 * i, *q = f->src + 4 * (size_t)((long)i + across);
    uint8_t *d = f->dst + (size_t)y * f->stride + 3 * (size_t)x;
    for (int ch = 0; ch < 3; ch++) d[ch] = (uint8_t)lrintf((float)p[ch] + off * ((float)q[ch] - (float)p[ch]));
  }
}

/* Local contrast test of FXAA: the luma range r (max - min of the pixel and
 * its 4 neighbours) at least EDGE_MIN and at least 1/EDGE_REL of the
 * maximum mx: r >= 8 and 8 r >= mx, i.e. r > max(7, (mx - 1) / 8). */
static int contrast(int mx, int mn) {
  int r = mx - mn;
  return r >= EDGE_MIN && EDGE_REL * r >= mx ? r : 0;
}

/* the edges of row y (1 <= y <= h - 2) in columns xa..xe - 1 (1 <= xa,
 * xe <= w - 1) */
static void edge_row(const frame *f, int y, int xa, int xe) {
  const int w = f->w;
  const uint8_t *c = f->luma + (size_t)y * (size_t)w;
  int x = xa;
#if defined(__SSE2__)
  /* the test on 16 pixels at once, a bit mask of those that pass: most
   * of an illustration is flat, and a row with none costs a few loads */
  const __m128i seven = _mm_set1_epi8(7), one = _mm_set1_epi8(1), low5 = _mm_set1_epi8(0x1f);
  for (; x + 16 <= xe; x += 16) {
    __m128i m = _mm_loadu_si128((const __m128i *)(const void *)(c + x));
    __m128i l = _mm_loadu_si128((const __m128i *)(const void *)(c + x - 1));
    __m128i r = _mm_loadu_si128((const __m128i *)(const void *)(c + x + 1));
    __m128i n = _mm_loadu_si128((const __m128i *)(const void *)(c + x - w));
    __m128i s = _mm_loadu_si128((const __m128i *)(const void *)(c + x + w));
    __m128i mx = _mm_max_epu8(_mm_max_epu8(_mm_max_epu8(m, l), _mm_max_epu8(r, n)), s);
    __m128i mn = _mm_min_epu8(_mm_min_epu8(_mm_min_epu8(m, l), _mm_min_epu8(r, n)), s);
    __m128i rg = _mm_sub_epi8(mx, mn);
    /* (mx - 1) >> 3 per byte (mx >= 1 wherever rg >= 1) */
    __m128i t = _mm_and_si128(_mm_srli_epi16(_mm_sub_epi8(mx, one), 3), low5);
    __m128i fail = _mm_cmpeq_epi8(_mm_subs_epu8(rg, _mm_max_epu8(t, seven)), _mm_setzero_si128());
    unsigned bits = (unsigned)_mm_movemask_epi8(fail) ^ 0xffffu;
    if (!bits) continue;
    uint8_t rr[16];
    _mm_storeu_si128((__m128i *)(void *)rr, rg);
    while (bits) {
      int k = __builtin_ctz(bits);
      bits &= bits - 1;
      edge_pixel(f, x + k, y, rr[k]);
    }
  }
#endif
  for (; x < xe; x++) {
    int m = c[x], no = c[x - w], so = c[x + w], we = c[x - 1], ea = c[x + 1];
    int mx = m, mn = m, r;
    mx = no > mx ? no : mx, mn = no < mn ? no : mn;
    mx = so > mx ? so : mx, mn = so < mn ? so : mn;
    mx = we > mx ? we : mx, mn = we < mn ? we : mn;
    mx = ea > mx ? ea : mx, mn = ea < mn ? ea : mn;
    if ((r = contrast(mx, mn)) != 0) edge_pixel(f, x, y, r);
  }
}

/* n RGB pixels of the colour of RGBA pixel v (bytes R, G, B, A in memory) */
static void fill_rgb(uint8_t *d, int n, uint32_t v) {
  uint8_t pat[48], px[4];
  int i = 0;
  memcpy(px, &v, 4);
  for (int k = 0; k < 16; k++) memcpy(pat + 3 * k, px, 3);
  for (; i + 16 <= n; i += 16) memcpy(d + 3 * i, pat, 48);
  if (i < n) memcpy(d + 3 * i, pat, 3 * (size_t)(n - i));
}

/* The box x0..x1 - 1 by y0..y1 - 1 (NULL: the whole frame; empty: all 0). */
typedef struct {
  int x0, x1, y0, y1;
} rect;

static rect rect_of(const int *box, int w, int h) {
  rect b = {0, w, 0, h};
  if (box) {
    b.x0 = box[0], b.x1 = box[0] + box[2], b.y0 = box[1], b.y1 = box[1] + box[3];
    if (box[2] <= 0 || box[3] <= 0) b.x0 = b.x1 = b.y0 = b.y1 = 0;
  }
  return b;
}

/* Output row y (and its luma into l unless NULL): the background bg (luma
 * bl) outside the box, src converted inside. */
static void out_row(const uint8_t *src, uint8_t *d, uint8_t *l, int y, int w, rect b, uint32_t bg, uint8_t bl) {
  const uint8_t *s = src + ((size_t)y * (size_t)w + (size_t)b.x0) * 4;
  if (y < b.y0 || y >= b.y1) {
    fill_rgb(d, w, bg);
    if (l) memset(l, bl, (size_t)w);
    return;
  }
  fill_rgb(d, b.x0, bg);
  aa_rgba_to_rgb(s, d + 3 * (size_t)b.x0, (size_t)(b.x1 - b.x0));
  fill_rgb(d + 3 * (size_t)b.x1, w - b.x1, bg);
  if (l) {
    memset(l, bl, (size_t)b.x0);
    row_luma(s, l + b.x0, b.x1 - b.x0);
    memset(l + b.x1, bl, (size_t)(w - b.x1));
  }
}

void aa_rgb_copy(const uint8_t *src, uint8_t *dst, size_t dst_stride, int w, int h, const int *box, uint32_t bg) {
  rect b = rect_of(box, w, h);
  for (int y = 0; y < h; y++) out_row(src, dst + (size_t)y * dst_stride, NULL, y, w, b, bg, 0);
}

void aa_fxaa_rgba(const uint8_t *restrict src, uint8_t *restrict dst, size_t dst_stride, uint8_t *restrict luma, int w,
                  int h, const int *box, uint32_t bg) {
  int aa = w >= 3 && h >= 3 && w <= CP_AA_MAX_W;
  rect b = rect_of(box, w, h);
  uint8_t px[4], bl;
  frame f = {src, dst, dst_stride, luma, w, h};
  memcpy(px, &bg, 4);
  bl = (uint8_t)((77u * px[0] + 150u * px[1] + 29u * px[2]) >> 8);
  for (int y = 0; y < h + SEARCH; y++) {
    int ye = y - SEARCH;
    if (y < h) out_row(src, dst + (size_t)y * dst_stride, aa ? luma + (size_t)y * (size_t)w : NULL, y, w, b, bg, bl);
    /* row y - SEARCH: every luma row its search can reach is in place.
     * Beyond one pixel around the box every pixel and its neighbours are
     * background: no contrast, nothing to do. */
    if (aa && ye >= 1 && ye <= h - 2 && ye >= b.y0 - 1 && ye <= b.y1 && b.x1 > b.x0)
      edge_row(&f, ye, b.x0 > 1 ? b.x0 - 1 : 1, b.x1 < w - 2 ? b.x1 + 1 : w - 1);
  }
}
