/* png_probe.c: pixel colours of a PNG, for tests that check what a browser
 * or gnuplot drew.
 *
 *   png_probe IMAGE.png --size                 prints "WIDTH HEIGHT"
 *   png_probe IMAGE.png RRGGBB TOL RADIUS      reads "X Y" lines on stdin and
 *       prints "X Y HIT R G B" for each: HIT is 1 when some pixel within
 *       RADIUS (a square) of (X, Y), rounded, has every channel within TOL of
 *       RRGGBB; R G B is the colour at (X, Y) itself (-1s when outside).
 * Exit codes: 0 ok, 2 bad usage or an unreadable image. */
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct Image {
  int w, h;
  unsigned char *rgb; /* (h x w x 3) */
} Image;

static int load(const char *path, Image *im) {
  png_image img;
  memset(&img, 0, sizeof img);
  img.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&img, path)) {
    fprintf(stderr, "png_probe: %s: %s\n", path, img.message);
    return -1;
  }
  img.format = PNG_FORMAT_RGB;
  im->w = (int)img.width;
  im->h = (int)img.height;
  im->rgb = malloc(PNG_IMAGE_SIZE(img));
  if (!im->rgb || !png_image_finish_read(&img, NULL, im->rgb, 0, NULL)) {
    fprintf(stderr, "png_probe: %s: %s\n", path, im->rgb ? img.message : "out of memory");
    png_image_free(&img);
    return -1;
  }
  return 0;
}

static const unsigned char *at(const Image *im, int x, int y) {
  if (x < 0 || y < 0 || x >= im->w || y >= im->h) return NULL;
  return im->rgb + 3 * ((size_t)y * (size_t)im->w + (size_t)x);
}

int main(int argc, char **argv) {
  Image im;
  if (argc == 3 && !strcmp(argv[2], "--size")) {
    if (load(argv[1], &im) != 0) return 2;
    printf("%d %d\n", im.w, im.h);
    free(im.rgb);
    return 0;
  }
  unsigned rgb;
  int tol, radius;
  if (argc != 5 || sscanf(argv[2], "%6x", &rgb) != 1 || strlen(argv[2]) != 6 ||
      sscanf(argv[3], "%d", &tol) != 1 || sscanf(argv[4], "%d", &radius) != 1 || radius < 0) {
    fprintf(stderr, "usage: png_probe IMAGE.png --size | png_probe IMAGE.png RRGGBB TOL RADIUS < points\n");
    return 2;
  }
  if (load(argv[1], &im) != 0) return 2;
  int want[3] = {(int)(rgb >> 16) & 255, (int)(rgb >> 8) & 255, (int)rgb & 255};
  double fx, fy;
  while (scanf("%lf %lf", &fx, &fy) == 2) {
    int x = (int)(fx + 0.5), y = (int)(fy + 0.5), hit = 0;
    for (int dy = -radius; dy <= radius && !hit; dy++)
      for (int dx = -radius; dx <= radius && !hit; dx++) {
        const unsigned char *p = at(&im, x + dx, y + dy);
        hit = p && abs(p[0] - want[0]) <= tol && abs(p[1] - want[1]) <= tol &&
              abs(p[2] - want[2]) <= tol;
      }
    const unsigned char *c = at(&im, x, y);
    printf("%g %g %d %d %d %d\n", fx, fy, hit, c ? c[0] : -1, c ? c[1] : -1, c ? c[2] : -1);
  }
  free(im.rgb);
  return 0;
}
