/* aa.h: aliased RGBA frame (as read back) -> anti-aliased RGB frame (FXAA on the CPU).
 *
 * Why on the CPU: on llvmpipe (2 cores) a 4x multisampled 1280x720 frame
 * takes 13.4 ms to draw and resolve instead of 4.6 ms, and 25 ms of CPU
 * instead of 7 (end to end 53 instead of 127 frames/s, bench_render); an
 * FXAA shader pass (nine filtered texture reads per pixel) cost about 30 ms.
 * This C version tests local contrast 16 pixels at a time (SSE2)
 * and skips the flat areas that make up most of an illustration (1.4 ms
 * per 1280x720 frame beyond the RGBA -> RGB copy, 1.8 ms before) and runs
 * in the PNG encoder threads, beside the next frame's rendering.  The algorithm follows
 * Lottes' FXAA 3.11 (quality preset): local contrast test, edge direction,
 * search for the edge's ends, sub-pixel blend.  Integer luma, float blend:
 * deterministic. */
#ifndef CP_AA_H
#define CP_AA_H

#include <stddef.h>
#include <stdint.h>

/* Widest frame handled (the renderer's limit). */
#define CP_AA_MAX_W 8192

/* Anti-alias src (w*h*4 RGBA, alpha ignored, top row first) into dst (RGB
 * rows of w*3 bytes, dst_stride bytes apart, e.g. a PNG scanline buffer;
 * must not overlap src).  luma: scratch of w*h bytes.  box (x, y, w, h;
 * NULL: the whole frame): outside it src holds the RGBA pixel bg (as in
 * memory: R, G, B, A), read only next to the box; the output is that of
 * the whole frame (render.h, cp_raw).  Border
 * pixels are copied unchanged; w must not exceed CP_AA_MAX_W (wider frames
 * are copied unchanged).  Reading RGBA keeps glReadPixels a plain copy (no
 * conversion to 3-byte pixels in the driver): the conversion is this pass's
 * copy, which it makes anyway. */
void aa_fxaa_rgba(const uint8_t *src, uint8_t *dst, size_t dst_stride, uint8_t *luma, int w, int h, const int *box,
                  uint32_t bg);

/* The same without anti-aliasing: src -> dst rows, bg outside box. */
void aa_rgb_copy(const uint8_t *src, uint8_t *dst, size_t dst_stride, int w, int h, const int *box, uint32_t bg);

/* RGBA -> RGB copy (n pixels). */
void aa_rgba_to_rgb(const uint8_t *src, uint8_t *dst, size_t n);

#endif
