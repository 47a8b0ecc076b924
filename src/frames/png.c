/* PNG files of rendered frames, written with zlib alone (one IDAT chunk, no
 * filtering): the frames library needs no image library, and the test can
 * check the bytes. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <zlib.h>

#include "mcplan/frames.h"

static void be32(unsigned char *p, uint32_t v) {
  p[0] = (unsigned char)(v >> 24);
  p[1] = (unsigned char)(v >> 16);
  p[2] = (unsigned char)(v >> 8);
  p[3] = (unsigned char)v;
}

/* A PNG chunk: length, type, data, CRC over type and data. */
static int chunk(FILE *f, const char type[4], const unsigned char *data,
                 size_t len) {
  unsigned char head[8], tail[4];
  be32(head, (uint32_t)len);
  memcpy(head + 4, type, 4);
  uLong crc = crc32(0L, head + 4, 4);
  if (len) crc = crc32(crc, data, (uInt)len);
  be32(tail, (uint32_t)crc);
  return fwrite(head, 1, 8, f) == 8 && (len == 0 || fwrite(data, 1, len, f) == len) &&
                 fwrite(tail, 1, 4, f) == 4
             ? 0
             : -1;
}

int frm_png_write(FILE *f, const unsigned char *rgb, int width, int height) {
  if (!f || !rgb || width <= 0 || height <= 0) return -1;
  /* Every row is stored unfiltered (filter byte 0) before deflate. */
  size_t row = (size_t)width * 3;
  size_t raw_len = (row + 1) * (size_t)height;
  unsigned char *raw = malloc(raw_len);
  uLongf z_len = compressBound((uLong)raw_len);
  unsigned char *z = malloc(z_len);
  int rc = -1;
  if (raw && z) {
    for (int r = 0; r < height; r++) {
      raw[(row + 1) * (size_t)r] = 0;
      memcpy(raw + (row + 1) * (size_t)r + 1, rgb + row * (size_t)r, row);
    }
    static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    unsigned char ihdr[13];
    be32(ihdr, (uint32_t)width);
    be32(ihdr + 4, (uint32_t)height);
    ihdr[8] = 8; /* bits per channel */
    ihdr[9] = 2; /* truecolour RGB */
    ihdr[10] = ihdr[11] = ihdr[12] = 0;
    if (compress2(z, &z_len, raw, (uLong)raw_len, 9) == Z_OK &&
        fwrite(sig, 1, 8, f) == 8 && !chunk(f, "IHDR", ihdr, sizeof ihdr) &&
        !chunk(f, "IDAT", z, z_len) && !chunk(f, "IEND", NULL, 0))
      rc = 0;
  }
  free(raw);
  free(z);
  return rc;
}
