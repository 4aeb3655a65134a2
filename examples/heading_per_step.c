/* walkcompass example (C): the walking heading at every heel strike of a trace directory.
 *
 *   heading_per_step_c TRACE_DIR [LAT LON ALT_KM YEAR]
 *
 * TRACE_DIR holds accelerometer.csv, gyroscope.csv and magnetometer.csv in the walkcompass trace
 * format (header "t,x,y,z"; s, m/s^2, rad/s, uT; docs/formats.md), e.g. data/sample. With the
 * site (degrees, km, decimal year) the headings are from true north, else from magnetic north.
 * Uses only the C API (walkcompass.h; links walkcompass::core or `pkg-config walkcompass`).
 * Prints "t_s,heading_deg" per step with a heading. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "walkcompass/walkcompass.h"

/* One sensor file read row by row. */
typedef struct {
  FILE* f;
  int has_row; /* 1 while `row` holds the next unread sample */
  double row[4]; /* t, x, y, z */
} stream;

static void next_row(stream* s) {
  s->has_row = s->f != NULL &&
               fscanf(s->f, "%lf,%lf,%lf,%lf", &s->row[0], &s->row[1], &s->row[2], &s->row[3]) == 4;
}

static int open_stream(stream* s, const char* dir, const char* name) {
  char path[4096];
  char header[256];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  s->f = fopen(path, "r");
  s->has_row = 0;
  if (s->f == NULL) return 0;
  if (fgets(header, sizeof header, s->f) == NULL || strncmp(header, "t,", 2) != 0) {
    fprintf(stderr, "%s:1: expected the header t,x,y,z\n", path);
    fclose(s->f);
    s->f = NULL;
    return 0;
  }
  next_row(s);
  return 1;
}

static void print_steps(wc_estimator* h) {
  wc_step_event e;
  while (wc_poll(h, &e) == 1)
    if (e.has_heading) printf("%.3f,%.1f\n", e.t, e.heading_deg);
}

int main(int argc, char** argv) {
  wc_settings settings;
  wc_estimator* h = NULL;
  stream s[3]; /* accelerometer, gyroscope, magnetometer */
  int i;
  if (argc != 2 && argc != 6) {
    fprintf(stderr, "usage: %s TRACE_DIR [LAT LON ALT_KM YEAR]\n", argv[0]);
    return 2;
  }
  wc_settings_default(&settings);
  if (argc == 6) {
    settings.has_site = 1;
    settings.site_lat_deg = atof(argv[2]);
    settings.site_lon_deg = atof(argv[3]);
    settings.site_alt_km = atof(argv[4]);
    settings.site_year = atof(argv[5]);
  }
  if (wc_create(&settings, &h) != WC_OK) {
    fprintf(stderr, "wc_create: %s\n", wc_last_error(NULL));
    return 2;
  }
  if (!open_stream(&s[0], argv[1], "accelerometer.csv")) {
    fprintf(stderr, "%s: no readable accelerometer.csv\n", argv[1]);
    wc_destroy(h);
    return 2;
  }
  open_stream(&s[1], argv[1], "gyroscope.csv"); /* optional: without, degraded mode */
  open_stream(&s[2], argv[1], "magnetometer.csv"); /* optional: without, no heading */
  printf("t_s,heading_deg\n");
  /* Merge the three files by time (on equal times the accelerometer first), as a phone delivers
   * its samples. */
  for (;;) {
    int k = -1;
    for (i = 0; i < 3; ++i)
      if (s[i].has_row && (k < 0 || s[i].row[0] < s[k].row[0])) k = i;
    if (k < 0) break;
    if (k == 0) wc_push_accelerometer(h, s[k].row[0], s[k].row[1], s[k].row[2], s[k].row[3]);
    if (k == 1) wc_push_gyroscope(h, s[k].row[0], s[k].row[1], s[k].row[2], s[k].row[3]);
    if (k == 2) wc_push_magnetometer(h, s[k].row[0], s[k].row[1], s[k].row[2], s[k].row[3]);
    next_row(&s[k]);
    print_steps(h);
  }
  wc_finish(h); /* the end of the recording: the last strides */
  print_steps(h);
  for (i = 0; i < 3; ++i)
    if (s[i].f != NULL) fclose(s[i].f);
  wc_destroy(h);
  return 0;
}
