/* walkcompass — the C API driven from plain C99 (no C++ in this file).
 *
 *   c_api_test events TRACE_DIR OUT_FILE [--placement NAME] [--method hwa|paper]
 *       Reads TRACE_DIR/{accelerometer,gyroscope,magnetometer}.csv with stdio, merges the samples
 *       by time (on equal times accelerometer, then gyroscope, then magnetometer: the order of
 *       walkcompass::merged_samples), pushes them through the C API, writes every event to
 *       OUT_FILE (the format of reference_events.cpp), then runs the stream again after
 *       wc_reset() and checks that the events are identical.
 *   c_api_test bad-args
 *       Bad arguments give error codes, not crashes.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "walkcompass/walkcompass.h"

typedef struct {
  int kind; /* 0 accelerometer, 1 gyroscope, 2 magnetometer */
  double t, x, y, z;
} sample;

typedef struct {
  sample* v;
  size_t n, cap;
} sample_array;

static int push_sample(sample_array* a, const sample* s) {
  if (a->n == a->cap) {
    size_t cap = a->cap ? 2 * a->cap : 1024;
    sample* v = (sample*)realloc(a->v, cap * sizeof(sample));
    if (!v) return 0;
    a->v = v;
    a->cap = cap;
  }
  a->v[a->n++] = *s;
  return 1;
}

/* Reads DIR/NAME (t,x,y,z). Returns 1 on success, 0 when the file does not exist (optional
 * sensors), -1 on a malformed file. */
static int read_csv(const char* dir, const char* name, int kind, sample_array* out) {
  char path[4096];
  char line[512];
  FILE* f;
  size_t lineno = 0;
  snprintf(path, sizeof path, "%s/%s", dir, name);
  f = fopen(path, "r");
  if (!f) return 0;
  while (fgets(line, sizeof line, f)) {
    sample s;
    char* p = line;
    char* end;
    double* fields[4];
    int i;
    ++lineno;
    if (lineno == 1) {
      if (strncmp(line, "t,x,y,z", 7) != 0) {
        fprintf(stderr, "%s:1: expected header t,x,y,z\n", path);
        fclose(f);
        return -1;
      }
      continue;
    }
    if (line[0] == '\n' || line[0] == '\r' || line[0] == '\0') continue;
    s.kind = kind;
    fields[0] = &s.t;
    fields[1] = &s.x;
    fields[2] = &s.y;
    fields[3] = &s.z;
    for (i = 0; i < 4; ++i) {
      *fields[i] = strtod(p, &end);
      if (end == p || (i < 3 && *end != ',')) {
        fprintf(stderr, "%s:%lu: malformed row\n", path, (unsigned long)lineno);
        fclose(f);
        return -1;
      }
      p = end + 1;
    }
    if (!push_sample(out, &s)) {
      fclose(f);
      return -1;
    }
  }
  fclose(f);
  return 1;
}

/* Three-way merge by time; ties: accelerometer < gyroscope < magnetometer. */
static sample* merge3(const sample_array* a, const sample_array* g, const sample_array* m,
                      size_t* n_out) {
  size_t ia = 0, ig = 0, im = 0, k = 0;
  const size_t n = a->n + g->n + m->n;
  sample* out = (sample*)malloc((n ? n : 1) * sizeof(sample));
  if (!out) return NULL;
  while (k < n) {
    const sample* best = NULL;
    size_t* which = NULL;
    if (ia < a->n) {
      best = &a->v[ia];
      which = &ia;
    }
    if (ig < g->n && (!best || g->v[ig].t < best->t)) {
      best = &g->v[ig];
      which = &ig;
    }
    if (im < m->n && (!best || m->v[im].t < best->t)) {
      best = &m->v[im];
      which = &im;
    }
    out[k++] = *best;
    ++*which;
  }
  *n_out = n;
  return out;
}

typedef struct {
  wc_step_event* v;
  size_t n, cap;
} event_array;

static int push_event(event_array* a, const wc_step_event* e) {
  if (a->n == a->cap) {
    size_t cap = a->cap ? 2 * a->cap : 256;
    wc_step_event* v = (wc_step_event*)realloc(a->v, cap * sizeof(wc_step_event));
    if (!v) return 0;
    a->v = v;
    a->cap = cap;
  }
  a->v[a->n++] = *e;
  return 1;
}

static int drain(wc_estimator* h, event_array* events) {
  wc_step_event e;
  int r;
  while ((r = wc_poll(h, &e)) == 1)
    if (!push_event(events, &e)) return 0;
  if (r < 0) {
    fprintf(stderr, "wc_poll: %s\n", wc_last_error(h));
    return 0;
  }
  return 1;
}

/* Pushes the whole stream, finishes, collects every event. */
static int run_stream(wc_estimator* h, const sample* s, size_t n, event_array* events) {
  size_t i;
  for (i = 0; i < n; ++i) {
    wc_status st;
    switch (s[i].kind) {
      case 0: st = wc_push_accelerometer(h, s[i].t, s[i].x, s[i].y, s[i].z); break;
      case 1: st = wc_push_gyroscope(h, s[i].t, s[i].x, s[i].y, s[i].z); break;
      default: st = wc_push_magnetometer(h, s[i].t, s[i].x, s[i].y, s[i].z); break;
    }
    if (st != WC_OK) {
      fprintf(stderr, "push of sample %lu: %s (%s)\n", (unsigned long)i, wc_status_message(st),
              wc_last_error(h));
      return 0;
    }
    if (!drain(h, events)) return 0;
  }
  if (wc_finish(h) != WC_OK) return 0;
  return drain(h, events);
}

static void write_event(FILE* f, const wc_step_event* e) {
  fprintf(f, "%llu %.17g %d %d %d %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %u",
          (unsigned long long)e->step, e->t, (int)e->leg, (int)e->placement, (int)e->has_local,
          e->local[0], e->local[1], e->local[2], e->gravity_dir[0], e->gravity_dir[1],
          e->gravity_dir[2], e->step_period, e->impact, (unsigned)e->flags);
  /* Absent headings are NaN; written as 0 so that both sides print them alike. */
  fprintf(f, " %d %.17g %.17g %d %.17g %.17g\n", (int)e->has_heading,
          e->has_heading ? e->heading_deg : 0.0,
          isnan(e->heading_sigma_deg) ? 0.0 : e->heading_sigma_deg, (int)e->has_compass_heading,
          e->has_compass_heading ? e->compass_heading_deg : 0.0,
          isnan(e->local_sigma_deg) ? 0.0 : e->local_sigma_deg);
}

static int same_event(const wc_step_event* a, const wc_step_event* b) {
  int k;
  if (a->step != b->step || a->t != b->t || a->leg != b->leg || a->placement != b->placement ||
      a->has_local != b->has_local || a->flags != b->flags || a->step_period != b->step_period ||
      a->impact != b->impact || a->has_heading != b->has_heading ||
      a->has_compass_heading != b->has_compass_heading ||
      (a->has_heading && a->heading_deg != b->heading_deg) ||
      (a->has_compass_heading && a->compass_heading_deg != b->compass_heading_deg) ||
      (a->has_local && a->local_sigma_deg != b->local_sigma_deg))
    return 0;
  for (k = 0; k < 3; ++k)
    if (a->local[k] != b->local[k] || a->gravity_dir[k] != b->gravity_dir[k]) return 0;
  return 1;
}

static int parse_placement(const char* s, int32_t* out) {
  if (strcmp(s, "unknown") == 0) *out = WC_PLACEMENT_UNKNOWN;
  else if (strcmp(s, "palm") == 0) *out = WC_PLACEMENT_PALM;
  else if (strcmp(s, "pocket") == 0) *out = WC_PLACEMENT_POCKET;
  else if (strcmp(s, "swing") == 0) *out = WC_PLACEMENT_SWING;
  else if (strcmp(s, "ear") == 0) *out = WC_PLACEMENT_EAR;
  else return 0;
  return 1;
}

static int parse_north(const char* s, int32_t* out) {
  if (strcmp(s, "robust") == 0) *out = WC_NORTH_ROBUST;
  else if (strcmp(s, "tracking") == 0) *out = WC_NORTH_TRACKING;
  else if (strcmp(s, "complementary") == 0) *out = WC_NORTH_COMPLEMENTARY;
  else if (strcmp(s, "fusion") == 0) *out = WC_NORTH_FUSION;
  else if (strcmp(s, "imt") == 0) *out = WC_NORTH_IMT;
  else if (strcmp(s, "compass") == 0) *out = WC_NORTH_COMPASS;
  else return 0;
  return 1;
}

/* "LAT,LON,ALT_KM,YEAR" */
static int parse_site(const char* s, wc_settings* c) {
  if (sscanf(s, "%lf,%lf,%lf,%lf", &c->site_lat_deg, &c->site_lon_deg, &c->site_alt_km,
             &c->site_year) != 4)
    return 0;
  c->has_site = 1;
  return 1;
}

static int cmd_events(int argc, char** argv) {
  const char* dir;
  const char* out_path;
  sample_array acc = {NULL, 0, 0}, gyr = {NULL, 0, 0}, mag = {NULL, 0, 0};
  event_array first = {NULL, 0, 0}, second = {NULL, 0, 0};
  sample* stream;
  size_t n, i;
  wc_settings settings;
  wc_estimator* h = NULL;
  wc_status st;
  FILE* out;
  int a;
  if (argc < 4) {
    fprintf(stderr, "usage: c_api_test events TRACE_DIR OUT_FILE [--placement P] [--method M]"
                    " [--north SRC] [--site LAT,LON,ALT_KM,YEAR]\n");
    return 2;
  }
  dir = argv[2];
  out_path = argv[3];
  wc_settings_default(&settings);
  for (a = 4; a + 1 < argc; a += 2) {
    if (strcmp(argv[a], "--placement") == 0) {
      if (!parse_placement(argv[a + 1], &settings.placement)) return 2;
    } else if (strcmp(argv[a], "--method") == 0) {
      settings.method = strcmp(argv[a + 1], "paper") == 0 ? WC_METHOD_PAPER : WC_METHOD_HWA;
    } else if (strcmp(argv[a], "--north") == 0) {
      if (!parse_north(argv[a + 1], &settings.north_source)) return 2;
    } else if (strcmp(argv[a], "--site") == 0) {
      if (!parse_site(argv[a + 1], &settings)) return 2;
    } else {
      fprintf(stderr, "unknown option %s\n", argv[a]);
      return 2;
    }
  }
  if (read_csv(dir, "accelerometer.csv", 0, &acc) != 1 ||
      read_csv(dir, "gyroscope.csv", 1, &gyr) < 0 || read_csv(dir, "magnetometer.csv", 2, &mag) < 0) {
    fprintf(stderr, "cannot read the trace %s\n", dir);
    return 1;
  }
  stream = merge3(&acc, &gyr, &mag, &n);
  if (!stream) return 1;

  st = wc_create(&settings, &h);
  if (st != WC_OK) {
    fprintf(stderr, "wc_create: %s: %s\n", wc_status_message(st), wc_last_error(NULL));
    return 1;
  }
  if (!run_stream(h, stream, n, &first)) return 1;
  if (wc_rejected_samples(h) != 0) {
    fprintf(stderr, "%lu samples rejected\n", (unsigned long)wc_rejected_samples(h));
    return 1;
  }
  /* The same stream after a reset gives the same events. */
  if (wc_reset(h) != WC_OK || !run_stream(h, stream, n, &second)) return 1;
  if (second.n != first.n) {
    fprintf(stderr, "after wc_reset: %lu events instead of %lu\n", (unsigned long)second.n,
            (unsigned long)first.n);
    return 1;
  }
  for (i = 0; i < first.n; ++i) {
    if (!same_event(&first.v[i], &second.v[i])) {
      fprintf(stderr, "after wc_reset: event %lu differs\n", (unsigned long)i);
      return 1;
    }
    if ((first.v[i].has_heading != 0) == (isnan(first.v[i].heading_deg) != 0) ||
        (first.v[i].has_compass_heading != 0) == (isnan(first.v[i].compass_heading_deg) != 0)) {
      fprintf(stderr, "event %lu: has_heading / has_compass_heading disagree with NaN\n",
              (unsigned long)i);
      return 1;
    }
  }
  wc_destroy(h);

  out = fopen(out_path, "w");
  if (!out) {
    fprintf(stderr, "cannot write %s\n", out_path);
    return 1;
  }
  fprintf(out, "# walkcompass events %lu\n", (unsigned long)first.n);
  for (i = 0; i < first.n; ++i) write_event(out, &first.v[i]);
  if (fclose(out) != 0) return 1;
  printf("c_api_test: %lu samples (%lu accelerometer, %lu gyroscope, %lu magnetometer), %lu events\n",
         (unsigned long)n, (unsigned long)acc.n, (unsigned long)gyr.n, (unsigned long)mag.n,
         (unsigned long)first.n);
  free(stream);
  free(acc.v);
  free(gyr.v);
  free(mag.v);
  free(first.v);
  free(second.v);
  return 0;
}

static int failures = 0;

#define CHECK(cond)                                                     \
  do {                                                                  \
    if (!(cond)) {                                                      \
      fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond); \
      ++failures;                                                       \
    }                                                                   \
  } while (0)

static int cmd_bad_args(void) {
  wc_settings s;
  wc_estimator* h = NULL;
  wc_estimator* bad = (wc_estimator*)1; /* must be overwritten with NULL on failure */
  wc_step_event e;
  const double nan = strtod("nan", NULL);
  const double inf = strtod("inf", NULL);
  int code;

  /* NULL handle everywhere. */
  CHECK(wc_push_accelerometer(NULL, 0.0, 0.0, 0.0, 9.81) == WC_ERR_NULL_ARGUMENT);
  CHECK(strlen(wc_last_error(NULL)) > 0);
  CHECK(wc_push_gyroscope(NULL, 0.0, 0.0, 0.0, 0.0) == WC_ERR_NULL_ARGUMENT);
  CHECK(wc_push_magnetometer(NULL, 0.0, 0.0, 0.0, 0.0) == WC_ERR_NULL_ARGUMENT);
  CHECK(wc_poll(NULL, &e) == WC_ERR_NULL_ARGUMENT);
  CHECK(wc_reset(NULL) == WC_ERR_NULL_ARGUMENT);
  CHECK(wc_finish(NULL) == WC_ERR_NULL_ARGUMENT);
  CHECK(wc_rejected_samples(NULL) == 0);
  CHECK(wc_last_error(NULL) != NULL);
  wc_destroy(NULL);
  wc_settings_default(NULL);
  CHECK(wc_create(NULL, NULL) == WC_ERR_NULL_ARGUMENT);

  /* Out-of-range settings: an error code and no handle. */
  wc_settings_default(&s);
  s.placement = 7;
  CHECK(wc_create(&s, &bad) == WC_ERR_INVALID_SETTINGS);
  CHECK(bad == NULL);
  CHECK(strstr(wc_last_error(NULL), "placement") != NULL);
  wc_settings_default(&s);
  s.method = 5;
  CHECK(wc_create(&s, &h) == WC_ERR_INVALID_SETTINGS && h == NULL);
  wc_settings_default(&s);
  s.history_s = nan;
  CHECK(wc_create(&s, &h) == WC_ERR_INVALID_SETTINGS && h == NULL);
  wc_settings_default(&s);
  s.step_max_interval_s = s.step_min_interval_s;
  CHECK(wc_create(&s, &h) == WC_ERR_INVALID_SETTINGS && h == NULL);
  wc_settings_default(&s);
  s.placement_min_confidence = 1.5;
  CHECK(wc_create(&s, &h) == WC_ERR_INVALID_SETTINGS && h == NULL);
  /* Impossible values the C++ validate() refuses: a history no bounded memory holds, a gap of
   * 0 s, a site outside the World Magnetic Model; the message names the field, its value and its
   * range. */
  wc_settings_default(&s);
  s.history_s = 1e19;
  CHECK(wc_create(&s, &h) == WC_ERR_INVALID_SETTINGS && h == NULL);
  CHECK(strstr(wc_last_error(NULL), "settings.history_s") != NULL);
  CHECK(strstr(wc_last_error(NULL), "1e+19") != NULL);
  CHECK(strstr(wc_last_error(NULL), "(0, 60] s") != NULL);
  wc_settings_default(&s);
  s.gap_reset_s = 0.0;
  CHECK(wc_create(&s, &h) == WC_ERR_INVALID_SETTINGS && h == NULL);
  CHECK(strstr(wc_last_error(NULL), "settings.gap_reset_s") != NULL);
  wc_settings_default(&s);
  s.warmup_steps = -1;
  s.max_turn_rate = inf;
  CHECK(wc_create(&s, &h) == WC_ERR_INVALID_SETTINGS && h == NULL);
  CHECK(strstr(wc_last_error(NULL), "settings.warmup_steps") != NULL);
  CHECK(strstr(wc_last_error(NULL), "settings.max_turn_rate") != NULL);
  wc_settings_default(&s);
  s.has_site = 1;
  s.site_lat_deg = 45.2;
  s.site_lon_deg = 5.8;
  s.site_alt_km = 0.2;
  s.site_year = 1850.0;
  CHECK(wc_create(&s, &h) == WC_ERR_INVALID_SETTINGS && h == NULL);
  CHECK(strstr(wc_last_error(NULL), "settings.site_year") != NULL);
  s.site_year = 2026.5;
  s.site_lat_deg = 95.0;
  CHECK(wc_create(&s, &h) == WC_ERR_INVALID_SETTINGS && h == NULL);
  CHECK(strstr(wc_last_error(NULL), "settings.site_lat_deg") != NULL);
  s.site_lat_deg = 45.2;
  CHECK(wc_create(&s, &h) == WC_OK && h != NULL);
  wc_destroy(h);
  h = NULL;

  /* Defaults are sane and create a handle (NULL settings = defaults). */
  wc_settings_default(&s);
  CHECK(s.placement == WC_PLACEMENT_UNKNOWN && s.method == WC_METHOD_HWA);
  CHECK(s.history_s > 0.0 && s.gap_reset_s > 0.0 && s.step_min_interval_s > 0.0);
  CHECK(wc_create(NULL, &h) == WC_OK && h != NULL);
  CHECK(strcmp(wc_last_error(NULL), "") == 0);
  wc_destroy(h);
  h = NULL;
  CHECK(wc_create(&s, &h) == WC_OK && h != NULL);
  if (!h) return 1;

  /* NaN / infinite samples: refused and counted, the handle stays usable. */
  CHECK(wc_push_accelerometer(h, nan, 0.0, 0.0, 9.81) == WC_ERR_INVALID_ARGUMENT);
  CHECK(strlen(wc_last_error(h)) > 0);
  CHECK(wc_push_gyroscope(h, inf, 0.0, 0.0, 0.0) == WC_ERR_INVALID_ARGUMENT);
  CHECK(wc_push_magnetometer(h, 0.0, nan, 0.0, 0.0) == WC_ERR_INVALID_ARGUMENT);
  CHECK(wc_push_accelerometer(h, 0.0, 0.0, -inf, 9.81) == WC_ERR_INVALID_ARGUMENT);
  CHECK(wc_rejected_samples(h) == 4);
  CHECK(wc_push_accelerometer(h, 1.0, 0.0, 0.0, 9.81) == WC_OK);
  CHECK(strcmp(wc_last_error(h), "") == 0);
  /* Time going backwards for one sensor. */
  CHECK(wc_push_accelerometer(h, 0.5, 0.0, 0.0, 9.81) == WC_ERR_OUT_OF_ORDER);
  CHECK(wc_rejected_samples(h) == 5);
  CHECK(wc_push_accelerometer(h, 1.01, 0.0, 0.0, 9.81) == WC_OK);
  CHECK(wc_poll(h, NULL) == WC_ERR_NULL_ARGUMENT);
  code = wc_poll(h, &e);
  CHECK(code == 0);
  CHECK(wc_finish(h) == WC_OK);
  CHECK(wc_reset(h) == WC_OK);
  CHECK(wc_rejected_samples(h) == 0);
  CHECK(wc_push_accelerometer(h, 0.0, 0.0, 0.0, 9.81) == WC_OK);
  wc_destroy(h);
  h = NULL;

  /* Sensor health (WC_API_VERSION 7): a NULL handle reports nothing; a gyroscope pushed 0.5 s
   * behind the accelerometer is used (WC_OK) but late; a magnetometer of zeros is implausible;
   * an accelerometer in g is rescaled; wc_reset clears all of it. */
  CHECK(WC_API_VERSION >= 7);
  CHECK(wc_sensor_status(NULL) == WC_SENSOR_OK);
  CHECK(wc_late_samples(NULL) == 0);
  CHECK(wc_sensor_status_message(WC_SENSOR_OK) != NULL && strlen(wc_sensor_status_message(WC_SENSOR_OK)) == 0);
  CHECK(strlen(wc_sensor_status_message(WC_SENSOR_LATE_SAMPLES | WC_SENSOR_GYRO_STOPPED)) == 0);
  CHECK(strlen(wc_sensor_status_message(1u << 31)) == 0);
  CHECK(strstr(wc_sensor_status_message(WC_SENSOR_MAG_IMPLAUSIBLE), "no compass") != NULL);
  CHECK(wc_create(NULL, &h) == WC_OK && h != NULL);
  if (!h) return 1;
  for (code = 0; code <= 100; ++code)
    CHECK(wc_push_accelerometer(h, code * 0.01, 0.0, 0.0, 1.0) == WC_OK); /* in g */
  CHECK(wc_sensor_status(h) & WC_SENSOR_ACCEL_IN_G);
  CHECK(wc_push_gyroscope(h, 0.5, 0.0, 0.0, 0.0) == WC_OK);
  CHECK(wc_late_samples(h) == 1);
  CHECK(wc_sensor_status(h) & WC_SENSOR_LATE_SAMPLES);
  for (code = 0; code < 40; ++code)
    CHECK(wc_push_magnetometer(h, 1.0 + code * 0.02, 0.0, 0.0, 0.0) == WC_OK);
  CHECK(wc_sensor_status(h) & WC_SENSOR_MAG_IMPLAUSIBLE);
  CHECK(!(wc_sensor_status(h) & WC_SENSOR_GYRO_IN_DEGREES));
  CHECK(wc_reset(h) == WC_OK);
  CHECK(wc_sensor_status(h) == WC_SENSOR_OK && wc_late_samples(h) == 0);
  wc_destroy(h);

  /* Every status has a message, unknown codes too. */
  CHECK(strcmp(wc_status_message(WC_OK), "ok") == 0);
  for (code = WC_ERR_INTERNAL; code <= WC_ERR_NULL_ARGUMENT; ++code)
    CHECK(wc_status_message((wc_status)code) != NULL && strlen(wc_status_message((wc_status)code)) > 0);
  CHECK(wc_status_message((wc_status)42) != NULL);

  if (failures) {
    fprintf(stderr, "c_api_test bad-args: %d checks failed\n", failures);
    return 1;
  }
  printf("c_api_test bad-args: all checks passed\n");
  return 0;
}

int main(int argc, char** argv) {
  if (argc >= 2 && strcmp(argv[1], "events") == 0) return cmd_events(argc, argv);
  if (argc >= 2 && strcmp(argv[1], "bad-args") == 0) return cmd_bad_args();
  fprintf(stderr, "usage: c_api_test events TRACE_DIR OUT_FILE [...] | bad-args\n");
  return 2;
}
