/*
 * jsbsim_shim.h: the C interface of imcpitch's thin shim over JSBSim 1.3.3.
 *
 * Conventions
 * - Every function that can fail returns an int status: JSB_OK (0) or one of
 *   the JSB_E_* codes. Values come back through out-parameters.
 * - On failure the message is stored in the handle: jsb_last_error(h). The
 *   handle owns that buffer; it stays valid until the next call on h.
 * - No C++ exception ever leaves these functions.
 * - Units are JSBSim's own (feet, slugs, pounds, radians); the Rust wrapper
 *   converts them to SI.
 * - A handle may be moved between threads but must not be used by two threads
 *   at once.
 */
#ifndef JSBSIM_SHIM_H
#define JSBSIM_SHIM_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/** Status codes. */
enum jsb_status {
  /** Success. */
  JSB_OK = 0,
  /** A JSBSim::BaseException (or subclass) was thrown. */
  JSB_E_JSBSIM = 1,
  /** A std::exception was thrown. */
  JSB_E_STD = 2,
  /** A std::string or const char* was thrown. */
  JSB_E_STRING = 3,
  /** Something else was thrown. */
  JSB_E_UNKNOWN = 4,
  /** A JSBSim call returned false (LoadModel, RunIC, Run, Load ...). */
  JSB_E_FAILED = 5,
  /** The property does not exist. */
  JSB_E_NO_PROPERTY = 6,
  /** Invalid argument (null pointer, negative count, bad mode ...). */
  JSB_E_ARG = 7,
  /** The trim did not converge. */
  JSB_E_TRIM = 8,
  /** The vehicle state became non-finite (NaN or infinity). */
  JSB_E_DIVERGED = 9,
  /** The property cannot be written. */
  JSB_E_READ_ONLY = 10,
  /** The call needs a loaded model (jsb_load_model) first. */
  JSB_E_NO_MODEL = 11,
  /** Out of memory. */
  JSB_E_NO_MEMORY = 12,
  /** The executive is not open (jsb_open failed or was not called). */
  JSB_E_NOT_OPEN = 13
};

/** Log levels, as JSBSim's JSBSim::LogLevel. */
enum jsb_log_level {
  JSB_LOG_BULK = 0,
  JSB_LOG_DEBUG = 1,
  JSB_LOG_INFO = 2,
  JSB_LOG_WARN = 3,
  JSB_LOG_ERROR = 4,
  JSB_LOG_FATAL = 5,
  JSB_LOG_STDOUT = 6
};

/** Which linearisation array jsb_lin_array copies. */
enum jsb_lin_array {
  /** State matrix A (nx by nx, row-major). */
  JSB_LIN_A = 0,
  /** Input matrix B (nx by nu, row-major). */
  JSB_LIN_B = 1,
  /** Output matrix C (ny by nx, row-major). */
  JSB_LIN_C = 2,
  /** Feed-through matrix D (ny by nu, row-major). */
  JSB_LIN_D = 3,
  /** Operating-point state x0 (nx). */
  JSB_LIN_X0 = 4,
  /** Operating-point input u0 (nu). */
  JSB_LIN_U0 = 5,
  /** Operating-point output y0 (ny). */
  JSB_LIN_Y0 = 6
};

/** Which linearisation label list jsb_lin_label reads. */
enum jsb_lin_labels {
  JSB_LIN_STATE_NAME = 0,
  JSB_LIN_STATE_UNIT = 1,
  JSB_LIN_INPUT_NAME = 2,
  JSB_LIN_INPUT_UNIT = 3,
  JSB_LIN_OUTPUT_NAME = 4,
  JSB_LIN_OUTPUT_UNIT = 5
};

/** An executive (FGFDMExec) plus its error and log buffers. */
typedef struct jsb_fdm jsb_fdm;
/** A property node of one executive's tree; valid while the model is loaded. */
typedef struct jsb_node jsb_node;

/** The bundled JSBSim version string (static storage). */
const char *jsb_version(void);

/** Allocates an empty handle; NULL only when out of memory. */
jsb_fdm *jsb_new(void);
/** Destroys the executive (if any) and the handle. NULL is ignored. */
void jsb_free(jsb_fdm *h);
/** The last error message of h ("" when none); owned by h. */
const char *jsb_last_error(const jsb_fdm *h);

/**
 * Creates the executive with JSBSim's root directory and the aircraft,
 * engine and systems paths (relative to root, or absolute; none may be
 * empty). The first call in the process also runs the process-wide
 * initialisation once (see jsbsim_shim.cpp), on the calling thread, while any
 * concurrent caller waits.
 */
int jsb_open(jsb_fdm *h, const char *root_dir, const char *aircraft_path,
             const char *engine_path, const char *systems_path);

/** FGFDMExec::LoadModel(model): loads aircraft_path/model/model.xml. */
int jsb_load_model(jsb_fdm *h, const char *model);
/** FGInitialCondition::Load(file, use_aircraft_path != 0). */
int jsb_load_ic(jsb_fdm *h, const char *file, int use_aircraft_path);
/** FGFDMExec::RunIC(): initialises from the IC, without advancing time. */
int jsb_run_ic(jsb_fdm *h);
/**
 * Keeps a copy of the current initial conditions (FGInitialCondition) in h,
 * for jsb_restore_ic. A model load discards it.
 */
int jsb_save_ic(jsb_fdm *h);

/**
 * Puts the initial conditions jsb_save_ic kept back, every field of them
 * (setting an IC field recomputes the others from their current values, so
 * the same settings made from different states differ in the last bits),
 * the simulation clock back to 0, and the winds' transient state (gust,
 * turbulence and its filters' past values: FGWinds::InitModel; the steady
 * wind is the caller's to set). JSB_E_FAILED when none was saved.
 */
int jsb_restore_ic(jsb_fdm *h);

/** Sets the integration step (seconds, > 0). */
int jsb_set_dt(jsb_fdm *h, double dt_s);
/** The integration step (seconds). */
int jsb_get_dt(jsb_fdm *h, double *out);
/** Simulation time (seconds). */
int jsb_sim_time(jsb_fdm *h, double *out);

/**
 * Runs one step; JSB_E_FAILED when Run() returns false, JSB_E_DIVERGED when
 * the vehicle state (position, attitude, body velocities and rates) is not
 * finite afterwards.
 */
int jsb_run(jsb_fdm *h);
/** Runs up to n steps with jsb_run's checks; *done gets the steps completed. */
int jsb_run_n(jsb_fdm *h, long n, long *done);
/** Benchmark reference: n bare FGFDMExec::Run() calls, no checks at all. */
int jsb_run_raw_loop(jsb_fdm *h, long n);

/** *out = 1 when the property exists, else 0. */
int jsb_has_property(jsb_fdm *h, const char *name, int *out);
/** Value of a property by name; JSB_E_NO_PROPERTY when it does not exist. */
int jsb_get_property(jsb_fdm *h, const char *name, double *out);
/** Sets a property by name; JSB_E_NO_PROPERTY when it does not exist. */
int jsb_set_property(jsb_fdm *h, const char *name, double value);
/** Sets a property by name, creating it when it does not exist (a property a
 *  model reads from its host simulator). */
int jsb_create_property(jsb_fdm *h, const char *name, double value);
/** Looks a property up once; *out stays valid until the next load_model/free. */
int jsb_get_node(jsb_fdm *h, const char *name, jsb_node **out);
/** Value of a property node (the fast path). */
int jsb_node_get(jsb_fdm *h, const jsb_node *node, double *out);
/** Sets a property node (the fast path); JSB_E_READ_ONLY when not writable. */
int jsb_node_set(jsb_fdm *h, jsb_node *node, double value);
/** Values of n property nodes into out[0..n) in one call (a flight loop's
 *  measurement: one guarded call instead of n). */
int jsb_nodes_get(jsb_fdm *h, const jsb_node *const *nodes, long n, double *out);
/** Sets a property node and runs one step with jsb_run's checks, in one call
 *  (a flight loop's step: the command written and the step taken).
 *  JSB_E_READ_ONLY when the node is not writable (nothing run). */
int jsb_node_set_run(jsb_fdm *h, jsb_node *node, double value);

/**
 * Runs JSBSim's trim (FGFDMExec::DoTrim; mode as JSBSim::TrimMode:
 * 0 longitudinal, 1 full, 2 ground, 3 pullup, 4 custom, 5 turn, 6 none).
 * acc6 (may be NULL) receives the body accelerations left at the end, as in
 * jsb_evaluate, whether or not the trim succeeded (the trim cost is built
 * from them); JSB_E_TRIM when the trim did not converge.
 */
int jsb_trim(jsb_fdm *h, int mode, double *acc6);

/**
 * Evaluates every model at the current state without advancing time (as
 * JSBSim's trim does: trim status on, integration suspended, one Run()),
 * and copies the body accelerations into out6 (6 doubles):
 * {udot, vdot, wdot (ft/s^2), pdot, qdot, rdot (rad/s^2)}. Actuators and
 * filters are re-initialised to their inputs, as in JSBSim's trim.
 */
int jsb_evaluate(jsb_fdm *h, double *out6);

/**
 * Brings every engine to its steady state at the current controls and flight
 * condition without advancing time: one jsb_evaluate-style pass (so the FCS
 * turns throttle commands into positions), then
 * FGPropulsion::GetSteadyState (what FGTrim and FGLinearization use);
 * JSB_E_DIVERGED when a thrust is not finite.
 */
int jsb_propulsion_steady_state(jsb_fdm *h);

/**
 * The engines' propeller states: *n receives the number of engines, and
 * for the first min(n, cap) of them rpm[i] and pitch_deg[i] receive the
 * propeller's rpm and blade angle (NaN for an engine without a propeller).
 */
int jsb_propeller_states(jsb_fdm *h, double *rpm, double *pitch_deg, size_t cap, size_t *n);

/**
 * Sets each propeller's rpm and blade angle to rpm[i] and pitch_deg[i] (a
 * NaN leaves it; other thrusters ignore them), the engines' own state left
 * as it is. n must be the number of engines.
 */
int jsb_set_propellers(jsb_fdm *h, const double *rpm, const double *pitch_deg, size_t n);

/**
 * Resets every engine to the state JSBSim starts it in, whatever it flew
 * before: one jsb_evaluate-style pass (the engines read the current
 * throttle positions), then per engine FGEngine::ResetToIC and
 * InitRunning (its running flag kept as it was), and each propeller's rpm
 * and blade angle set to rpm[i] and pitch_deg[i] (a NaN leaves them as
 * the reset left them; other thrusters ignore them). n must be the number
 * of engines. Follow it with jsb_propulsion_steady_state.
 */
int jsb_reset_engines(jsb_fdm *h, const double *rpm, const double *pitch_deg, size_t n);

/**
 * Linearises the model at the current state (FGLinearization) and keeps the
 * result in h; *nx, *nu, *ny receive the dimensions. The model needs at
 * least one engine (FGLinearization reads engine 0).
 */
int jsb_linearize(jsb_fdm *h, size_t *nx, size_t *nu, size_t *ny);
/** Copies one array of the last linearisation into out (len doubles). */
int jsb_lin_array(jsb_fdm *h, int which, double *out, size_t len);
/** One label (jsb_lin_labels) of the last linearisation; owned by h. */
int jsb_lin_label(jsb_fdm *h, int which, size_t index, const char **out);

/** Number of JSBSim log records held by h (the newest ones are kept). */
size_t jsb_log_count(const jsb_fdm *h);
/** Log record i: level (jsb_log_level) and text (owned by h). */
int jsb_log_record(const jsb_fdm *h, size_t i, int *level, const char **text);
/** Number of log records discarded because the buffer was full. */
size_t jsb_log_dropped(const jsb_fdm *h);
/** Clears h's log records. */
void jsb_log_clear(jsb_fdm *h);

#ifdef __cplusplus
}
#endif

#endif /* JSBSIM_SHIM_H */
