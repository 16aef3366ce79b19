// jsbsim_shim.cpp: imcpitch's thin extern "C" layer over JSBSim 1.3.3.
//
// The only C++ the project writes. Every entry point runs its body inside
// JSB_GUARD, which turns every C++ exception into a status code plus a message
// stored in the handle; nothing propagates across extern "C".
//
// Process-wide state of JSBSim 1.3.3 and how it is handled (run once, see
// global_init):
// - FGJSBBase::debug_lvl (static): set to 0 before the first executive exists,
//   unless the user set JSBSIM_DEBUG (then JSBSim's constructor reads it, and
//   prints its banner). With JSBSIM_DEBUG unset no constructor writes it.
// - Element::convert / Element::converterIsInitialized (static unit table,
//   filled lazily by the first Element constructor): filled here, once.
// - The first FGFDMExec is created and destroyed here, on the calling thread,
//   before any other thread can create one (JSBSim issue #666: "wait for the
//   completion of the creation of the first instance of FGFDMExec before going
//   multithread"). std::call_once makes concurrent first callers wait.
// - The logger is thread-local in JSBSim 1.3 (SetLogger): each thread that
//   enters the shim installs one CaptureLogger, which appends records to the
//   handle in use on that thread, so the console stays quiet and messages
//   reach the Rust error.
// Not handled: simgear/magvar/coremag.cxx keeps static scratch arrays used by
// FGMagnetometer; models with a <magnetometer> component are not safe to run
// on several threads at once.

#include "jsbsim_shim.h"

#include <cmath>
#include <cstdlib>
#include <deque>
#include <memory>
#include <mutex>
#include <new>
#include <string>
#include <vector>

#include "FGFDMExec.h"
#include "initialization/FGInitialCondition.h"
#include "initialization/FGLinearization.h"
#include "initialization/FGTrim.h"
#include "input_output/FGLog.h"
#include "input_output/FGPropertyManager.h"
#include "input_output/FGXMLElement.h"
#include "models/FGAccelerations.h"
#include "models/FGOutput.h"
#include "models/FGPropagate.h"
#include "models/atmosphere/FGWinds.h"
#include "models/FGPropulsion.h"
#include "models/propulsion/FGEngine.h"
#include "models/propulsion/FGPropeller.h"

namespace {

/// Most log records kept per handle (the oldest are dropped beyond this).
constexpr size_t kMaxLogRecords = 512;

#ifdef _WIN32
constexpr const char* kNullDevice = "NUL";
#else
constexpr const char* kNullDevice = "/dev/null";
#endif

struct LogRecord {
  unsigned long long seq;
  int level;
  std::string text;
};

}  // namespace

struct jsb_fdm {
  std::unique_ptr<JSBSim::FGFDMExec> exec;
  JSBSim::FGPropagate* propagate = nullptr;  // cached after load_model
  bool model_loaded = false;
  std::string error;
  std::deque<LogRecord> log;
  unsigned long long log_seq = 0;
  size_t log_dropped = 0;
  // Last linearisation.
  std::vector<std::vector<double>> lin_m[4];
  std::vector<double> lin_v[3];
  std::vector<std::string> lin_labels[6];
  // jsb_save_ic's copy of the initial conditions.
  std::unique_ptr<JSBSim::FGInitialCondition> saved_ic;
};

namespace {

/// Receives JSBSim's log records on one thread and files them into the
/// handle currently in use on that thread (or drops them when none is).
class CaptureLogger : public JSBSim::FGLogger {
 public:
  jsb_fdm* target = nullptr;

  // These are called from JSBSim's FGLogging destructor too, so none of
  // them may throw: an allocation failure drops the text instead.
  void SetLevel(JSBSim::LogLevel level) override {
    commit();
    log_level = level;
  }
  void FileLocation(const std::string& filename, int line) override {
    try {
      pending.append("In file " + filename + ": line " + std::to_string(line) + ": ");
    } catch (...) {
    }
  }
  void Message(const std::string& message) override {
    try {
      pending.append(message);
    } catch (...) {
    }
  }
  void Flush() override { commit(); }

 private:
  std::string pending;

  void commit() noexcept {
    try {
      // Trim surrounding whitespace; skip empty records.
      size_t b = pending.find_first_not_of(" \t\r\n");
      if (b != std::string::npos && target != nullptr) {
        size_t e = pending.find_last_not_of(" \t\r\n");
        jsb_fdm* h = target;
        h->log.push_back(LogRecord{h->log_seq++, static_cast<int>(log_level),
                                   pending.substr(b, e - b + 1)});
        while (h->log.size() > kMaxLogRecords) {
          h->log.pop_front();
          h->log_dropped++;
        }
      }
    } catch (...) {
      // Out of memory: the record is lost, the simulation goes on.
    }
    pending.clear();
  }
};

thread_local std::shared_ptr<CaptureLogger> tl_logger;

/// Installs this thread's CaptureLogger once (JSBSim's logger is thread-local).
CaptureLogger* thread_logger() {
  if (!tl_logger) {
    tl_logger = std::make_shared<CaptureLogger>();
    JSBSim::SetLogger(tl_logger);
  }
  return tl_logger.get();
}

/// Gives access to the protected static FGJSBBase::debug_lvl.
struct DebugLevel : JSBSim::FGJSBBase {
  static void set(short level) { debug_lvl = level; }
};

std::once_flag g_once;
int g_init_status = JSB_OK;
std::string g_init_error;

/// Process-wide initialisation; runs once, before any executive is used.
void global_init() {
  try {
    thread_logger()->target = nullptr;  // discard what is logged here
    if (std::getenv("JSBSIM_DEBUG") == nullptr) DebugLevel::set(0);
    {
      // Fills Element's static unit-conversion table.
      JSBSim::Element_ptr el = new JSBSim::Element("jsbsim-shim-init");
    }
    {
      // The first executive, created and destroyed before any concurrency.
      JSBSim::FGFDMExec first;
    }
  } catch (const std::exception& e) {
    g_init_status = JSB_E_JSBSIM;
    g_init_error = std::string("process-wide JSBSim initialisation failed: ") + e.what();
  } catch (...) {
    g_init_status = JSB_E_UNKNOWN;
    g_init_error = "process-wide JSBSim initialisation failed: unknown C++ exception";
  }
}

/// Per-call scope: routes the log to h, clears the error, and composes the
/// error message (with the log records of this call) on failure.
class Scope {
 public:
  explicit Scope(jsb_fdm* h) : h_(h), mark_(h->log_seq) {
    CaptureLogger* l = thread_logger();
    prev_ = l->target;
    l->target = h;
    h->error.clear();
  }
  ~Scope() {
    if (tl_logger) {
      tl_logger->Flush();  // noexcept in effect (CaptureLogger::commit)
      tl_logger->target = prev_;
    }
  }
  Scope(const Scope&) = delete;
  Scope& operator=(const Scope&) = delete;

  int fail(int code, const char* op, const char* what) noexcept {
    try {
      if (tl_logger) tl_logger->Flush();
      std::string msg = op;
      msg += ": ";
      std::string w = (what != nullptr) ? what : "";
      const size_t b = w.find_first_not_of(" \t\r\n");
      const size_t e = w.find_last_not_of(" \t\r\n");
      msg += (b == std::string::npos) ? std::string("(no message)") : w.substr(b, e - b + 1);
      // Warnings and errors JSBSim logged during this call explain the failure.
      for (const LogRecord& r : h_->log) {
        if (r.seq >= mark_ && r.level >= static_cast<int>(JSBSim::LogLevel::WARN) &&
            r.level != static_cast<int>(JSBSim::LogLevel::STDOUT)) {
          msg += "\n  JSBSim: ";
          msg += r.text;
        }
      }
      h_->error = std::move(msg);
    } catch (...) {
      h_->error.clear();  // out of memory while composing: keep the code
    }
    return code;
  }

 private:
  jsb_fdm* h_;
  unsigned long long mark_;
  jsb_fdm* prev_ = nullptr;
};

int null_handle() { return JSB_E_ARG; }

bool state_finite(const JSBSim::FGPropagate* p) {
  const JSBSim::FGColumnVector3& uvw = p->GetUVW();
  const JSBSim::FGColumnVector3& pqr = p->GetPQR();
  const JSBSim::FGLocation& loc = p->GetLocation();
  return std::isfinite(uvw(1)) && std::isfinite(uvw(2)) && std::isfinite(uvw(3)) &&
         std::isfinite(pqr(1)) && std::isfinite(pqr(2)) && std::isfinite(pqr(3)) &&
         std::isfinite(loc(1)) && std::isfinite(loc(2)) && std::isfinite(loc(3)) &&
         std::isfinite(p->GetEuler(1)) && std::isfinite(p->GetEuler(2)) &&
         std::isfinite(p->GetEuler(3));
}

/// One zero-time evaluation of every model, as FGTrim does: trim status on
/// (actuators and filters follow their inputs; propulsion is held),
/// integration suspended, one Run(). Restores both flags, also on exceptions.
bool evaluate_models(JSBSim::FGFDMExec* exec) {
  // The step is restored as it was (not by ResumeIntegration, which
  // restores whatever the last SuspendIntegration saved: 0 when the
  // executive was left suspended, and then time would never run again).
  struct Restore {
    JSBSim::FGFDMExec* exec;
    bool trim_status;
    double dt;
    ~Restore() {
      exec->Setdt(dt);
      exec->SetTrimStatus(trim_status);
    }
  } restore{exec, exec->GetTrimStatus(), exec->GetDeltaT()};
  exec->SetTrimStatus(true);
  exec->SuspendIntegration();
  return exec->Run();
}

/// Puts engine `e`'s propeller (if it has one) at `rpm` and `pitch_deg`; a
/// NaN leaves that one as it is.
void set_propeller(const std::shared_ptr<JSBSim::FGEngine>& e, double rpm, double pitch_deg) {
  auto t = e->GetThruster();
  if (t->GetType() != JSBSim::FGThruster::ttPropeller) return;
  auto p = static_cast<JSBSim::FGPropeller*>(t);
  if (std::isfinite(rpm)) p->SetRPM(rpm);
  if (std::isfinite(pitch_deg)) p->SetPitch(pitch_deg);
}

}  // namespace

// The single exception guard around every entry point's body (modelled on
// JSBSim's python/ExceptionManagement.h). `op` names the operation.
#define JSB_GUARD(h, op, ...)                                                   \
  if ((h) == nullptr) return null_handle();                                     \
  try {                                                                         \
    Scope scope_(h);                                                            \
    try {                                                                       \
      __VA_ARGS__                                                               \
    } catch (const JSBSim::TrimFailureException& e) {                           \
      return scope_.fail(JSB_E_TRIM, op, e.what());                             \
    } catch (const JSBSim::BaseException& e) {                                  \
      return scope_.fail(JSB_E_JSBSIM, op, e.what());                           \
    } catch (const std::bad_alloc&) {                                           \
      return scope_.fail(JSB_E_NO_MEMORY, op, "out of memory");                 \
    } catch (const std::exception& e) {                                         \
      return scope_.fail(JSB_E_STD, op, e.what());                              \
    } catch (const std::string& s) {                                            \
      return scope_.fail(JSB_E_STRING, op, s.c_str());                          \
    } catch (const char* s) {                                                   \
      return scope_.fail(JSB_E_STRING, op, s);                                  \
    } catch (...) {                                                             \
      return scope_.fail(JSB_E_UNKNOWN, op, "unknown C++ exception");           \
    }                                                                           \
  } catch (...) {                                                               \
    return JSB_E_NO_MEMORY; /* the scope itself could not be set up */          \
  }

#define REQUIRE_OPEN(op)                                                        \
  if (!h->exec) return scope_.fail(JSB_E_NOT_OPEN, op, "the executive is not open");

#define REQUIRE_MODEL(op)                                                       \
  REQUIRE_OPEN(op)                                                              \
  if (!h->model_loaded) return scope_.fail(JSB_E_NO_MODEL, op, "no model is loaded");

#define REQUIRE_ARG(cond, op, msg)                                              \
  if (!(cond)) return scope_.fail(JSB_E_ARG, op, msg);

extern "C" {

const char* jsb_version(void) { return JSBSIM_VERSION; }

jsb_fdm* jsb_new(void) {
  try {
    return new jsb_fdm();
  } catch (...) {
    return nullptr;
  }
}

void jsb_free(jsb_fdm* h) {
  if (h == nullptr) return;
  try {
    Scope scope_(h);
    h->propagate = nullptr;
    h->exec.reset();
  } catch (...) {
    // Destructors of JSBSim do not throw in practice; never let it escape.
  }
  delete h;
}

const char* jsb_last_error(const jsb_fdm* h) {
  if (h == nullptr) return "null handle";
  return h->error.c_str();
}

int jsb_open(jsb_fdm* h, const char* root_dir, const char* aircraft_path,
             const char* engine_path, const char* systems_path) {
  JSB_GUARD(h, "open", {
    std::call_once(g_once, global_init);
    if (g_init_status != JSB_OK) return scope_.fail(g_init_status, "open", g_init_error.c_str());
    REQUIRE_ARG(root_dir && aircraft_path && engine_path && systems_path, "open",
                "null path");
    REQUIRE_ARG(*aircraft_path && *engine_path && *systems_path, "open",
                "the aircraft, engine and systems paths must not be empty");
    REQUIRE_ARG(!h->exec, "open", "the executive is already open");
    auto exec = std::make_unique<JSBSim::FGFDMExec>();
    exec->SetRootDir(SGPath::fromUtf8(root_dir));
    exec->SetAircraftPath(SGPath::fromUtf8(aircraft_path));
    exec->SetEnginePath(SGPath::fromUtf8(engine_path));
    exec->SetSystemsPath(SGPath::fromUtf8(systems_path));
    h->exec = std::move(exec);
    return JSB_OK;
  })
}

int jsb_load_model(jsb_fdm* h, const char* model) {
  JSB_GUARD(h, "load_model", {
    REQUIRE_OPEN("load_model")
    REQUIRE_ARG(model && *model, "load_model", "empty model name");
    h->model_loaded = false;
    h->propagate = nullptr;
    h->saved_ic.reset();
    if (!h->exec->LoadModel(model)) {
      std::string what = std::string("LoadModel(\"") + model + "\") returned false (aircraft path " +
                         h->exec->GetFullAircraftPath().utf8Str() + ")";
      return scope_.fail(JSB_E_FAILED, "load_model", what.c_str());
    }
    // The harness records what it needs; aircraft <output> directives would
    // make every instance write (and open at RunIC) the same files: point
    // them at the null device and switch the output model off.
    {
      auto output = h->exec->GetOutput();
      for (unsigned i = 0; i < 1000 && output->SetOutputName(i, kNullDevice); ++i) {
      }
      output->Disable();
    }
    h->propagate = h->exec->GetPropagate().get();
    h->model_loaded = true;
    return JSB_OK;
  })
}

int jsb_load_ic(jsb_fdm* h, const char* file, int use_aircraft_path) {
  JSB_GUARD(h, "load_ic", {
    REQUIRE_MODEL("load_ic")
    REQUIRE_ARG(file && *file, "load_ic", "empty file name");
    if (!h->exec->GetIC()->Load(SGPath::fromUtf8(file), use_aircraft_path != 0)) {
      std::string what = std::string("FGInitialCondition::Load(\"") + file + "\") returned false";
      return scope_.fail(JSB_E_FAILED, "load_ic", what.c_str());
    }
    return JSB_OK;
  })
}

int jsb_run_ic(jsb_fdm* h) {
  JSB_GUARD(h, "run_ic", {
    REQUIRE_MODEL("run_ic")
    // RunIC suspends integration around its Run() and resumes it after; an
    // exception from a model inside (a property the model reads that does
    // not exist) skips the resume, and the next RunIC would save and
    // restore the zero step: time would never run again. Restored here
    // unless the caller had suspended it.
    struct RestoreStep {
      JSBSim::FGFDMExec* exec;
      double dt;
      ~RestoreStep() {
        if (dt > 0.0) exec->Setdt(dt);
      }
    } restore_step{h->exec.get(), h->exec->GetDeltaT()};
    if (!h->exec->RunIC()) return scope_.fail(JSB_E_FAILED, "run_ic", "RunIC() returned false");
    if (!state_finite(h->propagate))
      return scope_.fail(JSB_E_DIVERGED, "run_ic", "the initial state is not finite");
    return JSB_OK;
  })
}

int jsb_save_ic(jsb_fdm* h) {
  JSB_GUARD(h, "save_ic", {
    REQUIRE_MODEL("save_ic")
    h->saved_ic = std::make_unique<JSBSim::FGInitialCondition>(*h->exec->GetIC());
    return JSB_OK;
  })
}

int jsb_restore_ic(jsb_fdm* h) {
  JSB_GUARD(h, "restore_ic", {
    REQUIRE_MODEL("restore_ic")
    if (!h->saved_ic)
      return scope_.fail(JSB_E_FAILED, "restore_ic", "no initial conditions saved (jsb_save_ic)");
    *h->exec->GetIC() = *h->saved_ic;
    h->exec->Setsim_time(0.0);
    // Gusts, turbulence and the turbulence filters' past values back to
    // zero (the steady wind is the caller's to set).
    h->exec->GetWinds()->InitModel();
    return JSB_OK;
  })
}

int jsb_set_dt(jsb_fdm* h, double dt_s) {
  JSB_GUARD(h, "set_dt", {
    REQUIRE_OPEN("set_dt")
    REQUIRE_ARG(std::isfinite(dt_s) && dt_s > 0.0, "set_dt", "dt must be finite and > 0");
    h->exec->Setdt(dt_s);
    return JSB_OK;
  })
}

int jsb_get_dt(jsb_fdm* h, double* out) {
  JSB_GUARD(h, "get_dt", {
    REQUIRE_OPEN("get_dt")
    REQUIRE_ARG(out, "get_dt", "null out");
    *out = h->exec->GetDeltaT();
    return JSB_OK;
  })
}

int jsb_sim_time(jsb_fdm* h, double* out) {
  JSB_GUARD(h, "sim_time", {
    REQUIRE_OPEN("sim_time")
    REQUIRE_ARG(out, "sim_time", "null out");
    *out = h->exec->GetSimTime();
    return JSB_OK;
  })
}

int jsb_run(jsb_fdm* h) {
  JSB_GUARD(h, "run", {
    REQUIRE_MODEL("run")
    if (!h->exec->Run()) return scope_.fail(JSB_E_FAILED, "run", "Run() returned false");
    if (!state_finite(h->propagate))
      return scope_.fail(JSB_E_DIVERGED, "run", "the vehicle state is not finite");
    return JSB_OK;
  })
}

int jsb_run_n(jsb_fdm* h, long n, long* done) {
  JSB_GUARD(h, "run_n", {
    if (done) *done = 0;
    REQUIRE_MODEL("run_n")
    REQUIRE_ARG(n >= 0, "run_n", "negative step count");
    JSBSim::FGFDMExec* exec = h->exec.get();
    for (long i = 0; i < n; ++i) {
      if (!exec->Run()) return scope_.fail(JSB_E_FAILED, "run_n", "Run() returned false");
      if (!state_finite(h->propagate))
        return scope_.fail(JSB_E_DIVERGED, "run_n", "the vehicle state is not finite");
      if (done) *done = i + 1;
    }
    return JSB_OK;
  })
}

int jsb_run_raw_loop(jsb_fdm* h, long n) {
  JSB_GUARD(h, "run_raw_loop", {
    REQUIRE_MODEL("run_raw_loop")
    REQUIRE_ARG(n >= 0, "run_raw_loop", "negative step count");
    JSBSim::FGFDMExec* exec = h->exec.get();
    for (long i = 0; i < n; ++i) exec->Run();
    return JSB_OK;
  })
}

int jsb_has_property(jsb_fdm* h, const char* name, int* out) {
  JSB_GUARD(h, "has_property", {
    REQUIRE_OPEN("has_property")
    REQUIRE_ARG(name && out, "has_property", "null argument");
    *out = h->exec->GetPropertyManager()->HasNode(name) ? 1 : 0;
    return JSB_OK;
  })
}

int jsb_get_property(jsb_fdm* h, const char* name, double* out) {
  JSB_GUARD(h, "get_property", {
    REQUIRE_OPEN("get_property")
    REQUIRE_ARG(name && out, "get_property", "null argument");
    SGPropertyNode* node = h->exec->GetPropertyManager()->GetNode(name);
    if (node == nullptr) {
      std::string what = std::string("no property \"") + name + "\"";
      return scope_.fail(JSB_E_NO_PROPERTY, "get_property", what.c_str());
    }
    *out = node->getDoubleValue();
    return JSB_OK;
  })
}

int jsb_set_property(jsb_fdm* h, const char* name, double value) {
  JSB_GUARD(h, "set_property", {
    REQUIRE_OPEN("set_property")
    REQUIRE_ARG(name, "set_property", "null name");
    SGPropertyNode* node = h->exec->GetPropertyManager()->GetNode(name);
    if (node == nullptr) {
      std::string what = std::string("no property \"") + name + "\"";
      return scope_.fail(JSB_E_NO_PROPERTY, "set_property", what.c_str());
    }
    if (!node->setDoubleValue(value)) {
      std::string what = std::string("property \"") + name + "\" is not writable";
      return scope_.fail(JSB_E_READ_ONLY, "set_property", what.c_str());
    }
    return JSB_OK;
  })
}

int jsb_create_property(jsb_fdm* h, const char* name, double value) {
  JSB_GUARD(h, "create_property", {
    REQUIRE_OPEN("create_property")
    REQUIRE_ARG(name, "create_property", "null name");
    SGPropertyNode* node = h->exec->GetPropertyManager()->GetNode(name, true);
    if (node == nullptr) {
      std::string what = std::string("cannot create property \"") + name + "\"";
      return scope_.fail(JSB_E_NO_PROPERTY, "create_property", what.c_str());
    }
    if (!node->setDoubleValue(value)) {
      std::string what = std::string("property \"") + name + "\" is not writable";
      return scope_.fail(JSB_E_READ_ONLY, "create_property", what.c_str());
    }
    return JSB_OK;
  })
}

int jsb_get_node(jsb_fdm* h, const char* name, jsb_node** out) {
  JSB_GUARD(h, "get_node", {
    REQUIRE_OPEN("get_node")
    REQUIRE_ARG(name && out, "get_node", "null argument");
    *out = nullptr;
    SGPropertyNode* node = h->exec->GetPropertyManager()->GetNode(name);
    if (node == nullptr) {
      std::string what = std::string("no property \"") + name + "\"";
      return scope_.fail(JSB_E_NO_PROPERTY, "get_node", what.c_str());
    }
    *out = reinterpret_cast<jsb_node*>(node);
    return JSB_OK;
  })
}

int jsb_node_get(jsb_fdm* h, const jsb_node* node, double* out) {
  JSB_GUARD(h, "node_get", {
    REQUIRE_ARG(node && out, "node_get", "null argument");
    *out = reinterpret_cast<const SGPropertyNode*>(node)->getDoubleValue();
    return JSB_OK;
  })
}

int jsb_node_set(jsb_fdm* h, jsb_node* node, double value) {
  JSB_GUARD(h, "node_set", {
    REQUIRE_ARG(node, "node_set", "null node");
    SGPropertyNode* n = reinterpret_cast<SGPropertyNode*>(node);
    if (!n->setDoubleValue(value)) {
      std::string what = "property \"" + n->getPath() + "\" is not writable";
      return scope_.fail(JSB_E_READ_ONLY, "node_set", what.c_str());
    }
    return JSB_OK;
  })
}

int jsb_nodes_get(jsb_fdm* h, const jsb_node* const* nodes, long n, double* out) {
  JSB_GUARD(h, "nodes_get", {
    REQUIRE_ARG(nodes && out && n >= 0, "nodes_get", "null argument or negative count");
    for (long i = 0; i < n; ++i) {
      REQUIRE_ARG(nodes[i], "nodes_get", "null node");
      out[i] = reinterpret_cast<const SGPropertyNode*>(nodes[i])->getDoubleValue();
    }
    return JSB_OK;
  })
}

int jsb_node_set_run(jsb_fdm* h, jsb_node* node, double value) {
  JSB_GUARD(h, "node_set_run", {
    REQUIRE_MODEL("node_set_run")
    REQUIRE_ARG(node, "node_set_run", "null node");
    SGPropertyNode* p = reinterpret_cast<SGPropertyNode*>(node);
    if (!p->setDoubleValue(value)) {
      std::string what = "property \"" + p->getPath() + "\" is not writable";
      return scope_.fail(JSB_E_READ_ONLY, "node_set_run", what.c_str());
    }
    if (!h->exec->Run()) return scope_.fail(JSB_E_FAILED, "node_set_run", "Run() returned false");
    if (!state_finite(h->propagate))
      return scope_.fail(JSB_E_DIVERGED, "node_set_run", "the vehicle state is not finite");
    return JSB_OK;
  })
}

int jsb_trim(jsb_fdm* h, int mode, double* acc6) {
  JSB_GUARD(h, "trim", {
    if (acc6)
      for (int i = 0; i < 6; ++i) acc6[i] = NAN;
    REQUIRE_MODEL("trim")
    REQUIRE_ARG(mode >= JSBSim::tLongitudinal && mode <= JSBSim::tNone, "trim",
                "trim mode outside 0..6");
    int status = JSB_OK;
    std::string what;
    // FGTrim suspends integration and resumes it at its end; an exception
    // from a model inside it (the fokker100's) skips the resume and would
    // leave the executive with a zero step for good. Restored here on
    // every path.
    struct RestoreStep {
      JSBSim::FGFDMExec* exec;
      double dt;
      ~RestoreStep() {
        exec->Setdt(dt);
        exec->SetTrimStatus(false);
      }
    } restore_step{h->exec.get(), h->exec->GetDeltaT()};
    try {
      h->exec->DoTrim(mode);
    } catch (const JSBSim::TrimFailureException& e) {
      status = JSB_E_TRIM;
      what = e.what();
    }
    if (acc6) {
      auto acc = h->exec->GetAccelerations();
      for (int i = 0; i < 3; ++i) {
        acc6[i] = acc->GetUVWdot(i + 1);
        acc6[3 + i] = acc->GetPQRdot(i + 1);
      }
    }
    if (status != JSB_OK) return scope_.fail(status, "trim", what.c_str());
    return JSB_OK;
  })
}

int jsb_evaluate(jsb_fdm* h, double* out6) {
  JSB_GUARD(h, "evaluate", {
    REQUIRE_MODEL("evaluate")
    REQUIRE_ARG(out6, "evaluate", "null out");
    if (!evaluate_models(h->exec.get()))
      return scope_.fail(JSB_E_FAILED, "evaluate", "Run() returned false");
    auto acc = h->exec->GetAccelerations();
    for (int i = 0; i < 3; ++i) {
      out6[i] = acc->GetUVWdot(i + 1);
      out6[3 + i] = acc->GetPQRdot(i + 1);
    }
    return JSB_OK;
  })
}

// JSBSim's steady-state marcher (FGPropulsion::GetSteadyState) steps every
// engine with a fixed 0.5 s and stops after 6000 steps or when the thrust
// moved less than 1e-4 lbf for 120 steps in a row. A propeller's rpm is
// explicit Euler in that step, rpm += excess torque / Ixx * dt: where the
// torque's slope with the rpm exceeds 4 Ixx per second (a light propeller
// on a powerful engine: the c310's, the fokker50's) the march does not
// converge but oscillates, and the thrust it leaves is the last step of
// that oscillation (the c310 at 97.7 m/s and full throttle: 31 N one call,
// 1800 N another, where level flight needs about 2000). After JSBSim's
// march, each engine with a propeller is marched on from where it stands
// with the step halved every time the thrust's change reverses sign, until
// the thrust's rate of change is below JSBSim's own criterion
// (1e-4 lbf per 0.5 s) for 120 steps in a row, or for at most 4000 steps
// (an engine that never settles, one stopping and starting at the bottom of
// its rpm, is left where the march ends); an engine JSBSim's march settled
// meets that at once. The engines' forces are then summed again by
// one propulsion run at the smallest step (FGPropulsion keeps them from
// its last run).
constexpr int kSettleMaxSteps = 4000;
constexpr int kSettleCalmSteps = 120;
constexpr double kSettleMinStep = 1.0 / 4096.0;

static void settle_propellers(JSBSim::FGFDMExec* exec, JSBSim::FGPropulsion* prop) {
  bool any = false;
  for (unsigned i = 0; i < prop->GetNumEngines(); ++i)
    any |= prop->GetEngine(i)->GetThruster()->GetType() == JSBSim::FGThruster::ttPropeller;
  if (!any) return;
  struct Restore {
    JSBSim::FGFDMExec* exec;
    JSBSim::FGPropulsion* prop;
    bool trim_status;
    double total_dt;
    ~Restore() {
      prop->in.TotalDeltaT = total_dt;
      exec->SetTrimStatus(trim_status);
    }
  } restore{exec, prop, exec->GetTrimStatus(), prop->in.TotalDeltaT};
  exec->SetTrimStatus(true);
  for (unsigned i = 0; i < prop->GetNumEngines(); ++i) {
    auto engine = prop->GetEngine(i);
    if (engine->GetThruster()->GetType() != JSBSim::FGThruster::ttPropeller) continue;
    double dt = 0.5;
    double last = engine->GetThrust();
    double last_change = 0.0;
    int calm = 0;
    for (int k = 0; k < kSettleMaxSteps && calm < kSettleCalmSteps; ++k) {
      prop->in.TotalDeltaT = dt;
      engine->Calculate();
      const double thrust = engine->GetThrust();
      const double change = thrust - last;
      last = thrust;
      if (!std::isfinite(thrust)) return;  // reported by the caller
      if (std::fabs(change) < 1e-4 * dt / 0.5) {
        ++calm;
      } else {
        calm = 0;
      }
      if (change * last_change < 0.0 && dt > kSettleMinStep) dt *= 0.5;
      last_change = change;
    }
  }
  prop->in.TotalDeltaT = kSettleMinStep;
  prop->Run(false);
}

int jsb_propulsion_steady_state(jsb_fdm* h) {
  JSB_GUARD(h, "propulsion_steady_state", {
    REQUIRE_MODEL("propulsion_steady_state")
    // The FCS turns the throttle commands into positions first.
    if (!evaluate_models(h->exec.get()))
      return scope_.fail(JSB_E_FAILED, "propulsion_steady_state", "Run() returned false");
    auto prop = h->exec->GetPropulsion();
    // Returns true only when the propulsion model is disabled (nothing done).
    prop->GetSteadyState();
    settle_propellers(h->exec.get(), prop.get());
    for (unsigned i = 0; i < prop->GetNumEngines(); ++i) {
      if (!std::isfinite(prop->GetEngine(i)->GetThrust())) {
        std::string what = "engine " + std::to_string(i) + " thrust is not finite";
        return scope_.fail(JSB_E_DIVERGED, "propulsion_steady_state", what.c_str());
      }
    }
    return JSB_OK;
  })
}

int jsb_propeller_states(jsb_fdm* h, double* rpm, double* pitch_deg, size_t cap, size_t* n) {
  JSB_GUARD(h, "propeller_states", {
    REQUIRE_MODEL("propeller_states")
    REQUIRE_ARG(n, "propeller_states", "null n");
    REQUIRE_ARG(cap == 0 || (rpm && pitch_deg), "propeller_states", "null rpm or pitch_deg");
    auto prop = h->exec->GetPropulsion();
    *n = prop->GetNumEngines();
    for (size_t i = 0; i < *n && i < cap; ++i) {
      auto t = prop->GetEngine(static_cast<unsigned>(i))->GetThruster();
      if (t->GetType() == JSBSim::FGThruster::ttPropeller) {
        auto p = static_cast<JSBSim::FGPropeller*>(t);
        rpm[i] = p->GetRPM();
        pitch_deg[i] = p->GetPitch();
      } else {
        rpm[i] = pitch_deg[i] = std::nan("");
      }
    }
    return JSB_OK;
  })
}

int jsb_set_propellers(jsb_fdm* h, const double* rpm, const double* pitch_deg, size_t n) {
  JSB_GUARD(h, "set_propellers", {
    REQUIRE_MODEL("set_propellers")
    auto prop = h->exec->GetPropulsion();
    REQUIRE_ARG(n == prop->GetNumEngines(), "set_propellers", "n is not the number of engines");
    REQUIRE_ARG(n == 0 || (rpm && pitch_deg), "set_propellers", "null rpm or pitch_deg");
    for (unsigned i = 0; i < n; ++i) set_propeller(prop->GetEngine(i), rpm[i], pitch_deg[i]);
    return JSB_OK;
  })
}

int jsb_reset_engines(jsb_fdm* h, const double* rpm, const double* pitch_deg, size_t n) {
  JSB_GUARD(h, "reset_engines", {
    REQUIRE_MODEL("reset_engines")
    auto prop = h->exec->GetPropulsion();
    REQUIRE_ARG(n == prop->GetNumEngines(), "reset_engines", "n is not the number of engines");
    REQUIRE_ARG(n == 0 || (rpm && pitch_deg), "reset_engines", "null rpm or pitch_deg");
    // The engines' own Calculate() reads the throttle positions the FCS
    // makes of the current commands (a turbine's InitRunning starts its
    // spools from the throttle its last Calculate saw).
    if (!evaluate_models(h->exec.get()))
      return scope_.fail(JSB_E_FAILED, "reset_engines", "Run() returned false");
    for (unsigned i = 0; i < n; ++i) {
      auto e = prop->GetEngine(i);
      const bool running = e->GetRunning();
      e->ResetToIC();
      e->InitRunning();
      e->SetRunning(running);
      set_propeller(e, rpm[i], pitch_deg[i]);
    }
    return JSB_OK;
  })
}

int jsb_linearize(jsb_fdm* h, size_t* nx, size_t* nu, size_t* ny) {
  JSB_GUARD(h, "linearize", {
    REQUIRE_MODEL("linearize")
    REQUIRE_ARG(nx && nu && ny, "linearize", "null out");
    auto prop = h->exec->GetPropulsion();
    if (prop->GetNumEngines() == 0 || prop->GetEngine(0)->GetThruster() == nullptr)
      return scope_.fail(JSB_E_ARG, "linearize",
                         "FGLinearization needs a model with at least one engine and thruster");
    const double dt0 = h->exec->GetDeltaT();
    JSBSim::FGLinearization lin(h->exec.get());
    h->exec->Setdt(dt0);
    h->lin_m[0] = lin.GetSystemMatrix();
    h->lin_m[1] = lin.GetInputMatrix();
    h->lin_m[2] = lin.GetOutputMatrix();
    h->lin_m[3] = lin.GetFeedforwardMatrix();
    h->lin_v[0] = lin.GetInitialState();
    h->lin_v[1] = lin.GetInitialInput();
    h->lin_v[2] = lin.GetInitialOutput();
    h->lin_labels[0] = lin.GetStateNames();
    h->lin_labels[1] = lin.GetStateUnits();
    h->lin_labels[2] = lin.GetInputNames();
    h->lin_labels[3] = lin.GetInputUnits();
    h->lin_labels[4] = lin.GetOutputNames();
    h->lin_labels[5] = lin.GetOutputUnits();
    *nx = h->lin_v[0].size();
    *nu = h->lin_v[1].size();
    *ny = h->lin_v[2].size();
    return JSB_OK;
  })
}

int jsb_lin_array(jsb_fdm* h, int which, double* out, size_t len) {
  JSB_GUARD(h, "lin_array", {
    REQUIRE_ARG(out || len == 0, "lin_array", "null out");
    REQUIRE_ARG(which >= JSB_LIN_A && which <= JSB_LIN_Y0, "lin_array", "unknown array");
    size_t k = 0;
    auto put = [&](double v) -> bool {
      if (k >= len) return false;
      out[k++] = v;
      return true;
    };
    if (which <= JSB_LIN_D) {
      for (const auto& row : h->lin_m[which])
        for (double v : row)
          if (!put(v)) return scope_.fail(JSB_E_ARG, "lin_array", "buffer too small");
    } else {
      for (double v : h->lin_v[which - JSB_LIN_X0])
        if (!put(v)) return scope_.fail(JSB_E_ARG, "lin_array", "buffer too small");
    }
    if (k != len) return scope_.fail(JSB_E_ARG, "lin_array", "buffer size does not match");
    return JSB_OK;
  })
}

int jsb_lin_label(jsb_fdm* h, int which, size_t index, const char** out) {
  JSB_GUARD(h, "lin_label", {
    REQUIRE_ARG(out, "lin_label", "null out");
    REQUIRE_ARG(which >= JSB_LIN_STATE_NAME && which <= JSB_LIN_OUTPUT_UNIT, "lin_label",
                "unknown label list");
    const auto& v = h->lin_labels[which];
    REQUIRE_ARG(index < v.size(), "lin_label", "index out of range");
    *out = v[index].c_str();
    return JSB_OK;
  })
}

size_t jsb_log_count(const jsb_fdm* h) { return h ? h->log.size() : 0; }

int jsb_log_record(const jsb_fdm* h, size_t i, int* level, const char** text) {
  if (h == nullptr || level == nullptr || text == nullptr) return JSB_E_ARG;
  if (i >= h->log.size()) return JSB_E_ARG;
  *level = h->log[i].level;
  *text = h->log[i].text.c_str();
  return JSB_OK;
}

size_t jsb_log_dropped(const jsb_fdm* h) { return h ? h->log_dropped : 0; }

void jsb_log_clear(jsb_fdm* h) {
  if (h == nullptr) return;
  h->log.clear();
  h->log_dropped = 0;
}

}  // extern "C"
