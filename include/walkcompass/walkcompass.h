/* walkcompass — C API of the streaming estimator, for C, Kotlin/JNI, Swift and other FFIs.
 *
 * The same engine as walkcompass::Estimator (include/walkcompass/estimator.hpp): push samples in
 * time order, each sensor at its own rate, and poll for step events (one per heel strike).
 *
 *     wc_settings s;
 *     wc_settings_default(&s);
 *     s.placement = WC_PLACEMENT_POCKET;                // optional overrides
 *     wc_estimator* h = NULL;
 *     if (wc_create(&s, &h) != WC_OK) { ... }
 *     wc_push_accelerometer(h, t, ax, ay, az);          // m/s^2, gravity included
 *     wc_push_gyroscope(h, t, gx, gy, gz);              // rad/s
 *     wc_step_event e;
 *     while (wc_poll(h, &e) == 1) { ... e.local ... }
 *     wc_finish(h);                                     // end of the recording: flush
 *     while (wc_poll(h, &e) == 1) { ... }
 *     wc_destroy(h);
 *
 * Units: seconds, m/s^2, rad/s, microtesla; vectors in the phone's own frame, Android convention
 * (x to the right of the screen, y to its top edge, z out of the screen). On iOS convert
 * CoreMotion's accelerometer (in g, sign opposite) to m/s^2 specific force: a = -9.81 * g_reading.
 *
 * Errors are status codes (wc_status); no C++ exception crosses this interface. A handle is not
 * thread-safe: use one handle from one thread at a time (different handles are independent).
 *
 * C99; every struct has fixed-width fields (enums are passed as int32_t) so that FFI layouts do
 * not depend on the compiler's enum size.
 */
#ifndef WALKCOMPASS_WALKCOMPASS_H
#define WALKCOMPASS_WALKCOMPASS_H

#include <stddef.h>
#include <stdint.h>

#if defined(_WIN32) || defined(__CYGWIN__)
#  if defined(WALKCOMPASS_C_SHARED_BUILD)
#    define WC_API __declspec(dllexport)
#  elif defined(WALKCOMPASS_C_SHARED)
#    define WC_API __declspec(dllimport)
#  else
#    define WC_API
#  endif
#elif defined(__GNUC__) || defined(__clang__)
#  define WC_API __attribute__((visibility("default")))
#else
#  define WC_API
#endif

#ifdef __cplusplus
extern "C" {
#endif

/** Version of this interface (bumped when a struct layout or a signature changes). */
#define WC_API_VERSION 7

/** Result of every call that can fail. WC_OK is 0; every error is negative. */
typedef enum wc_status {
  WC_OK = 0,
  WC_ERR_NULL_ARGUMENT = -1,     /**< a required pointer (handle, settings, out) is NULL */
  WC_ERR_INVALID_ARGUMENT = -2,  /**< a time or a reading is NaN or infinite: sample ignored */
  WC_ERR_OUT_OF_ORDER = -3,      /**< older than the previous sample of that sensor: ignored */
  WC_ERR_INVALID_SETTINGS = -4,  /**< a setting is out of range (see wc_last_error) */
  WC_ERR_OUT_OF_MEMORY = -5,
  WC_ERR_INTERNAL = -6           /**< unexpected failure inside the library (see wc_last_error) */
} wc_status;

/** Where the phone is carried. */
typedef enum wc_placement {
  WC_PLACEMENT_UNKNOWN = 0, /**< as a setting: classify automatically */
  WC_PLACEMENT_PALM = 1,
  WC_PLACEMENT_POCKET = 2,
  WC_PLACEMENT_SWING = 3,
  WC_PLACEMENT_EAR = 4
} wc_placement;

/** Which local-direction rules are used. */
typedef enum wc_method {
  WC_METHOD_HWA = 0,   /**< rules corrected by the human-walk analysis (default, docs/research/human-walk-analysis.md) */
  WC_METHOD_PAPER = 1  /**< the MobiSys 2014 paper's rules as written */
} wc_method;

/** Where north comes from for heading_deg (docs/research/north.md compares them on the corpus). */
typedef enum wc_north_source {
  WC_NORTH_ROBUST = 0,        /**< robust fit over the last 60 s of compass readings; steps in the palm take the complementary filter's north (default) */
  WC_NORTH_TRACKING = 1,      /**< gyro + compass filter that also learns the gyroscope's drift */
  WC_NORTH_COMPLEMENTARY = 2, /**< gyro + compass complementary filter, tau 10 s (baseline) */
  WC_NORTH_FUSION = 3,        /**< Kalman filter with gated, adaptive compass updates */
  WC_NORTH_IMT = 4,           /**< Iterative Magnetic Triangulation (the paper's, section 4.3) */
  WC_NORTH_COMPASS = 5        /**< the raw tilt-compensated compass */
} wc_north_source;

/** The leg a heel strike belongs to. */
typedef enum wc_leg {
  WC_LEG_PRIMARY = 0,  /**< the leg on the phone's side (the larger impacts) */
  WC_LEG_SECONDARY = 1
} wc_leg;

/** Bits of wc_step_event.flags (the same values as walkcompass::StepFlags). */
enum {
  WC_FLAG_WARMING_UP = 1u << 0,      /**< no estimate yet (first steps) */
  WC_FLAG_NO_GYROSCOPE = 1u << 1,    /**< no gyroscope samples: not de-rotated (degraded) */
  WC_FLAG_GAP_RESET = 1u << 2,       /**< state was reset by a sensor gap before this step */
  WC_FLAG_IRREGULAR_GAIT = 1u << 3,  /**< reserved: never set (kept so that old code compiles) */
  WC_FLAG_TURNING = 1u << 4,         /**< turning too fast: the median of earlier steps */
  WC_FLAG_INCOMPLETE = 1u << 5,      /**< the stride around the strike is incomplete */
  WC_FLAG_STEPS_DISAGREE = 1u << 6,  /**< the stride's two steps point apart: not used */
  WC_FLAG_WEAK = 1u << 7,            /**< the stride's forward signal is weak: not used */
  /** held in front, the output is not the phone's levelled +y (portrait) axis: its tilt puts it
   * landscape, or the walker goes against its top edge. Since WC_API_VERSION 6. */
  WC_FLAG_OFF_PHONE_AXIS = 1u << 8,
  /** the accelerometer clipped at its range or read beyond a body's acceleration within the
   * stride (those samples replaced by the last plausible one; wc_saturated_samples). Since
   * WC_API_VERSION 6. */
  WC_FLAG_SATURATED = 1u << 9,
  /** the direction's sigma (heading_sigma_deg, or local_sigma_deg without a heading) is above
   * 45 deg: do not trust it. Since WC_API_VERSION 6. */
  WC_FLAG_LOW_CONFIDENCE = 1u << 10,
  /** a sensor stream stopped or ran below 20 Hz within the stride (wc_sensor_status): the
   * degraded mode that fits (a gyroscope's also sets WC_FLAG_NO_GYROSCOPE: attitude from the
   * accelerometer alone, heading from the compass). Since WC_API_VERSION 7. */
  WC_FLAG_STREAM_DEGRADED = 1u << 11,
  /** samples arrived 0.1 s or more behind another sensor's within the stride (wc_late_samples):
   * the estimate there used the other sensors without them. Since WC_API_VERSION 7. */
  WC_FLAG_LATE_SAMPLES = 1u << 12,
  /** readings were in other units (accelerometer in g, gyroscope in deg/s, magnetometer in nT
   * or gauss), decided from the
   * data and rescaled; the state restarted at the decision. Since WC_API_VERSION 7. */
  WC_FLAG_UNITS_RESCALED = 1u << 13,
  /** the magnetometer is implausible (zero, stuck for 3 s, or a field magnitude not in uT nor
   * nT nor gauss; in nT or gauss until that is decided):
   * no compass or heading from it. Since WC_API_VERSION 7. */
  WC_FLAG_NO_COMPASS = 1u << 14
  /* 1u << 15: reserved for sensor health */
};

/** Bits of wc_sensor_status(): what the sensor-health checks found so far (each bit, once set,
 * stays set until wc_reset). Since WC_API_VERSION 7. docs/bad-input.md, "Sensor health". */
enum {
  WC_SENSOR_OK = 0,
  WC_SENSOR_ACCEL_IN_G = 1u << 0,         /**< accelerometer in g: rescaled to m/s^2 */
  WC_SENSOR_ACCEL_NO_GRAVITY = 1u << 1,   /**< accelerometer without gravity: pass the raw one */
  WC_SENSOR_GYRO_IN_DEGREES = 1u << 2,    /**< gyroscope in deg/s: rescaled to rad/s */
  WC_SENSOR_ACCEL_STOPPED = 1u << 3,      /**< accelerometer silent > gap_reset_s while others went on */
  WC_SENSOR_GYRO_STOPPED = 1u << 4,       /**< gyroscope silent > gap_reset_s: degraded mode */
  WC_SENSOR_MAG_STOPPED = 1u << 5,        /**< magnetometer silent > gap_reset_s */
  WC_SENSOR_ACCEL_STARVED = 1u << 6,      /**< accelerometer below 20 Hz */
  WC_SENSOR_GYRO_STARVED = 1u << 7,       /**< gyroscope below 20 Hz: degraded mode */
  WC_SENSOR_MAG_IMPLAUSIBLE = 1u << 8,    /**< field zero, stuck or not in uT: no compass */
  WC_SENSOR_LATE_SAMPLES = 1u << 9,       /**< samples pushed 0.1 s or more late (wc_late_samples) */
  WC_SENSOR_ACCEL_SATURATED = 1u << 10,   /**< accelerometer clipped (wc_saturated_samples) */
  WC_SENSOR_MAG_RESCALED = 1u << 11,      /**< magnetometer in nT or gauss: rescaled to uT */
  WC_SENSOR_DIP_OPPOSITE = 1u << 12       /**< with a site: the field dips the other way than the
                                               model's (an axis sign convention is wrong) */
};

/** The main tunable constants. Always start from wc_settings_default(). */
typedef struct wc_settings {
  int32_t placement;          /**< wc_placement; WC_PLACEMENT_UNKNOWN = classify (default) */
  int32_t method;             /**< wc_method (default WC_METHOD_HWA) */
  double history_s;           /**< s, samples kept for the step windows, bounds memory (5.0) */
  double gap_reset_s;         /**< s, a longer gap in any sensor resets the state (1.0) */
  double attitude_gain;       /**< 1/s, accelerometer correction gain of the attitude filter (0.5) */
  double step_min_interval_s; /**< s, shortest time between two heel strikes (0.28) */
  double step_max_interval_s; /**< s, longer without a strike: walk interrupted (1.6) */
  double step_min_prominence; /**< m/s^2, smallest heel-strike peak above its trough (0.6) */
  double max_turn_rate;       /**< rad/s, faster turning strides give no own estimate (0.785) */
  int32_t warmup_steps;       /**< steps before the first estimate is output (2) */
  double placement_min_confidence; /**< 0..1, below it the placement is unknown (0.5) */
  int32_t north_source;       /**< wc_north_source (default WC_NORTH_ROBUST) */
  /** 1: the recording's site is known (the four fields below): headings are from TRUE north, with
   * the declination, field strength and dip of the World Magnetic Model 2025 there; 0 (default):
   * headings are from MAGNETIC north. */
  int32_t has_site;
  double site_lat_deg;        /**< degrees north, -90..90 (with has_site) */
  double site_lon_deg;        /**< degrees east, -180..360 (with has_site) */
  double site_alt_km;         /**< km above the WGS-84 ellipsoid, -1..850 (with has_site) */
  double site_year;           /**< decimal year of the recording, 1900..2100 (2026.5: early July); outside WMM2025 (2025..2030) its field is extrapolated */
  /** s, 0..2: in the palm, the walking direction is turned toward a turn by atan(this x turn
   * rate): held ahead of the body, the phone moves sideways in a turn, and this is its own
   * direction of travel (0.5); 0 = the body's direction. Since WC_API_VERSION 3. */
  double palm_turn_lead_s;
  /** 1 (default): with WC_NORTH_ROBUST, steps in the palm take the complementary filter's north
   * (it was the better there on every set of real walks); 0: the robust fit for every step.
   * Since WC_API_VERSION 3. */
  int32_t palm_complementary_north;
  /** µT, 0..100: with WC_NORTH_ROBUST, a 1 s compass reading counts by 1 / (1 + (spread /
   * this)^2), spread = the RMS change of the levelled field within it (walking past steel
   * changes the field within the second; a clean field is steady) (8; 0 = every reading alike,
   * e.g. for a phone loose in a bag, whose own motion looks like an unsteady field).
   * Since WC_API_VERSION 5. */
  double north_spread_scale_ut;
} wc_settings;

/** One detected heel strike and the walking direction estimated for it. */
typedef struct wc_step_event {
  double t;                /**< s, heel-strike time on the clock of the pushed samples */
  uint64_t step;           /**< 0, 1, 2, ... in order of emission */
  int32_t leg;             /**< wc_leg */
  int32_t placement;       /**< wc_placement used for this step */
  int32_t has_local;       /**< 1 when local is set; 0 during warm-up (local is then 0,0,0) */
  uint32_t flags;          /**< WC_FLAG_* bit set */
  double local[3];         /**< unit walking direction, device frame at t, perpendicular to gravity */
  double gravity_dir[3];   /**< unit "up" (opposite of gravity), device frame at t */
  double step_period;      /**< s, current time between heel strikes */
  double impact;           /**< m/s^2, height of the heel-strike peak */
  int32_t has_heading;     /**< 1 when heading_deg is set (global direction estimator) */
  int32_t has_compass_heading; /**< 1 when compass_heading_deg is set */
  double heading_deg;      /**< degrees clockwise from north, [0, 360): true north with
                                settings.has_site, else magnetic; NaN when has_heading is 0 */
  double heading_sigma_deg;   /**< degrees, 1-sigma of heading_deg; NaN when not set */
  double compass_heading_deg; /**< degrees, raw-compass baseline; NaN when not set */
  double local_sigma_deg;  /**< degrees, 1-sigma of local (from the spread of the steps it
                                combines); NaN when has_local is 0 */
} wc_step_event;

/** Opaque estimator handle. */
typedef struct wc_estimator wc_estimator;

/** Fills *settings with the library defaults. NULL is ignored. */
WC_API void wc_settings_default(wc_settings* settings);

/** Creates an estimator. settings NULL = defaults. On success *out is a new handle; on failure
 * *out is NULL (the reason: wc_last_error(NULL)). */
WC_API wc_status wc_create(const wc_settings* settings, wc_estimator** out);

/** Destroys a handle (NULL is ignored). */
WC_API void wc_destroy(wc_estimator* h);

/** One accelerometer sample: t in s, specific force in m/s^2 with gravity. Push the samples of all
 * sensors in time order as the phone delivers them; a sample older than the previous one of the
 * same sensor is ignored (WC_ERR_OUT_OF_ORDER), so is a NaN/infinite time or reading
 * (WC_ERR_INVALID_ARGUMENT). Returns WC_OK otherwise. */
WC_API wc_status wc_push_accelerometer(wc_estimator* h, double t_s, double x, double y, double z);
/** One angular-rate sample, rad/s, counter-clockwise positive. */
WC_API wc_status wc_push_gyroscope(wc_estimator* h, double t_s, double x, double y, double z);
/** One magnetic-field sample, microtesla. */
WC_API wc_status wc_push_magnetometer(wc_estimator* h, double t_s, double x, double y, double z);

/** End of the recording: the steps still waiting for samples after their heel strike are
 * estimated with what there is; poll afterwards. */
WC_API wc_status wc_finish(wc_estimator* h);

/** Takes the next event: returns 1 and fills *out, 0 when there is none, or a negative
 * wc_status (NULL handle or out). */
WC_API int wc_poll(wc_estimator* h, wc_step_event* out);

/** Forgets everything pushed so far, the rejected-sample count included (settings are kept). */
WC_API wc_status wc_reset(wc_estimator* h);

/** Samples ignored so far because they were out of time order or not finite (0 for NULL). */
WC_API uint64_t wc_rejected_samples(const wc_estimator* h);

/** Events lost so far because more than 512 waited unpolled (the oldest are overwritten): poll
 * after every push. 0 for NULL; cleared by wc_reset. */
WC_API uint64_t wc_dropped_events(const wc_estimator* h);

/** Samples used although pushed 0.1 s or more after a newer sample of another sensor (e.g. a
 * gyroscope delivered late in batches): the estimate around them lags, so push every sensor as
 * it arrives, in time order. The steps around them carry WC_FLAG_LATE_SAMPLES (since
 * WC_API_VERSION 7) and wc_sensor_status() has WC_SENSOR_LATE_SAMPLES. 0 for NULL; cleared by
 * wc_reset. */
WC_API uint64_t wc_late_samples(const wc_estimator* h);

/** Accelerometer samples clipped at the sensor's range or beyond a body's acceleration (8 g)
 * so far; the steps around them carry WC_FLAG_SATURATED. 0 for NULL; cleared by wc_reset. Since
 * WC_API_VERSION 6. */
WC_API uint64_t wc_saturated_samples(const wc_estimator* h);

/** What the sensor-health checks found so far: a WC_SENSOR_* bit set (0 for NULL: nothing
 * found, or no handle). Every bit also has its sentence: wc_sensor_status_message(). A push
 * still returns WC_OK for such samples (they are used, rescaled or set aside as the bit says):
 * read this after a recording, or periodically. Cleared by wc_reset. Since WC_API_VERSION 7. */
WC_API uint32_t wc_sensor_status(const wc_estimator* h);

/** A static English sentence for one WC_SENSOR_* bit ("" for 0, several bits or an unknown
 * one; never NULL). Since WC_API_VERSION 7. */
WC_API const char* wc_sensor_status_message(uint32_t bit);

/** A static English description of a status code (never NULL). */
WC_API const char* wc_status_message(wc_status status);

/** The message of the last error on this handle ("" when the last call succeeded); for a NULL
 * handle, the last wc_create failure of this thread. Valid until the next call on the handle. */
WC_API const char* wc_last_error(const wc_estimator* h);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* WALKCOMPASS_WALKCOMPASS_H */
