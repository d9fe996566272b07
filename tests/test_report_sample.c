/* test_report_sample.c: OUT [nframes] -> the synthetic sample report at OUT
 * (assets drawn into OUT-assets).  The browser test and the screenshots
 * open what this writes. */
#include <stdio.h>
#include <stdlib.h>

#include "test_report_fixture.h"

int main(int argc, char **argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: %s OUT [nframes]\n", argv[0]);
    return 2;
  }
  int nframes = argc > 2 ? atoi(argv[2]) : 48;
  char assets[1100], err[1024];
  snprintf(assets, sizeof assets, "%s-assets", argv[1]);
  if (fixture_assets(assets, nframes, 480, 270, err, sizeof err) != 0 ||
      fixture_report(argv[1], assets, 0, err, sizeof err) != 0) {
    fprintf(stderr, "test_report_sample: %s\n", err);
    fixture_cleanup();
    return 1;
  }
  fixture_cleanup();
  printf("sample report written to %s/index.html\n", argv[1]);
  return 0;
}
