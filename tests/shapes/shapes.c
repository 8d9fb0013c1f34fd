/* A small FMI 2.0 Co-Simulation FMU in plain C, written independently of the project's Rust
 * exporter, to test the master against FMUs of other shapes: Real, Integer, Boolean, String and
 * Enumeration variables, a Real with a declaredType unit, and a slave that ends the simulation
 * with fmi2Discard and fmi2Terminated (FMI 2.0 section 4.2.3).
 *
 * Variables (value references):
 *   0 u        Real input (declaredType Speed, m/s)    5 odd       Boolean output (steps odd)
 *   1 y        Real output  = gain * u + 100 n + 1000 enable (declaredType Speed)
 *   2 n        Integer input                            6 mode      Enumeration parameter
 *   3 count    Integer output (steps done)              7 tag       String parameter
 *   4 enable   Boolean input                            8 label     String output (tag:count)
 *   9 stop_at  Real fixed parameter: a step past it ends at stop_at with fmi2Discard and
 *              fmi2Terminated (fmi2LastSuccessfulTime = stop_at)
 *  10 gain     Real tunable parameter                  11 mode_out  Integer output (= mode)
 *  12 fail_at  Real fixed parameter: fmi2DoStep from t >= fail_at returns fmi2Error
 *  13 note     String input                            14 echo      String output: the note
 *              and the step count it was read at ("note@count"), set by fmi2DoStep
 *
 * The FMI 2.0 types are declared here (the standard's headers are not needed).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef void *fmi2Component;
typedef void *fmi2ComponentEnvironment;
typedef void *fmi2FMUstate;
typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Integer;
typedef int fmi2Boolean;
typedef char fmi2Char;
typedef const fmi2Char *fmi2String;
typedef char fmi2Byte;
typedef enum { fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending } fmi2Status;
typedef enum { fmi2ModelExchange, fmi2CoSimulation } fmi2Type;
typedef enum {
    fmi2DoStepStatus,
    fmi2PendingStatus,
    fmi2LastSuccessfulTime,
    fmi2Terminated
} fmi2StatusKind;
typedef void (*fmi2CallbackLogger)(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String,
                                   fmi2String, ...);
typedef struct {
    fmi2CallbackLogger logger;
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(fmi2ComponentEnvironment, fmi2Status);
    fmi2ComponentEnvironment componentEnvironment;
} fmi2CallbackFunctions;

#define EXPORT __attribute__((visibility("default")))

typedef struct {
    fmi2CallbackFunctions cb;
    char name[64];
    double u, gain, stop_at, fail_at, last_time;
    int n, count, mode, enable, terminated;
    char tag[64];
    char label[96];
    char note[64];
    char echo[96];
} Shapes;

static void log_error(Shapes *s, const char *message) {
    if (s->cb.logger)
        s->cb.logger(s->cb.componentEnvironment, s->name, fmi2Error, "logStatusError", "%s",
                     message);
}

EXPORT const char *fmi2GetTypesPlatform(void) { return "default"; }
EXPORT const char *fmi2GetVersion(void) { return "2.0"; }
EXPORT fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n,
                                      const fmi2String cats[]) {
    (void)c, (void)on, (void)n, (void)cats;
    return fmi2OK;
}

EXPORT fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid,
                                     fmi2String location, const fmi2CallbackFunctions *cb,
                                     fmi2Boolean visible, fmi2Boolean logging) {
    (void)location, (void)visible, (void)logging;
    if (type != fmi2CoSimulation || !guid || strcmp(guid, "{shapes-0001}") != 0 || !cb)
        return NULL;
    Shapes *s = calloc(1, sizeof(Shapes));
    if (!s)
        return NULL;
    s->cb = *cb;
    snprintf(s->name, sizeof s->name, "%s", name ? name : "shapes");
    s->gain = 1.0;
    s->stop_at = 1e300;
    s->fail_at = 1e300;
    s->mode = 1;
    snprintf(s->tag, sizeof s->tag, "%s", "t");
    return s;
}

EXPORT void fmi2FreeInstance(fmi2Component c) { free(c); }
EXPORT fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean td, fmi2Real tol,
                                      fmi2Real start, fmi2Boolean sd, fmi2Real stop) {
    (void)td, (void)tol, (void)sd, (void)stop;
    ((Shapes *)c)->last_time = start;
    return fmi2OK;
}
EXPORT fmi2Status fmi2EnterInitializationMode(fmi2Component c) { (void)c; return fmi2OK; }
EXPORT fmi2Status fmi2ExitInitializationMode(fmi2Component c) { (void)c; return fmi2OK; }
EXPORT fmi2Status fmi2Terminate(fmi2Component c) { (void)c; return fmi2OK; }
EXPORT fmi2Status fmi2Reset(fmi2Component c) { (void)c; return fmi2OK; }

static double output_y(const Shapes *s) {
    return s->gain * s->u + 100.0 * s->n + 1000.0 * (s->enable != 0);
}

EXPORT fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                              fmi2Real value[]) {
    Shapes *s = c;
    for (size_t i = 0; i < nvr; i++) {
        switch (vr[i]) {
        case 0: value[i] = s->u; break;
        case 1: value[i] = output_y(s); break;
        case 9: value[i] = s->stop_at; break;
        case 10: value[i] = s->gain; break;
        case 12: value[i] = s->fail_at; break;
        default: log_error(s, "fmi2GetReal: not a Real"); return fmi2Error;
        }
    }
    return fmi2OK;
}

EXPORT fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                              const fmi2Real value[]) {
    Shapes *s = c;
    for (size_t i = 0; i < nvr; i++) {
        switch (vr[i]) {
        case 0: s->u = value[i]; break;
        case 9: s->stop_at = value[i]; break;
        case 10: s->gain = value[i]; break;
        case 12: s->fail_at = value[i]; break;
        default: log_error(s, "fmi2SetReal: not a settable Real"); return fmi2Error;
        }
    }
    return fmi2OK;
}

EXPORT fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                 fmi2Integer value[]) {
    Shapes *s = c;
    for (size_t i = 0; i < nvr; i++) {
        switch (vr[i]) {
        case 2: value[i] = s->n; break;
        case 3: value[i] = s->count; break;
        case 6: value[i] = s->mode; break;
        case 11: value[i] = s->mode; break;
        default: log_error(s, "fmi2GetInteger: not an Integer or Enumeration"); return fmi2Error;
        }
    }
    return fmi2OK;
}

EXPORT fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                 const fmi2Integer value[]) {
    Shapes *s = c;
    for (size_t i = 0; i < nvr; i++) {
        switch (vr[i]) {
        case 2: s->n = value[i]; break;
        case 6:
            if (value[i] != 1 && value[i] != 2) {
                log_error(s, "mode must be 1 or 2");
                return fmi2Error;
            }
            s->mode = value[i];
            break;
        default: log_error(s, "fmi2SetInteger: not a settable Integer"); return fmi2Error;
        }
    }
    return fmi2OK;
}

EXPORT fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                 fmi2Boolean value[]) {
    Shapes *s = c;
    for (size_t i = 0; i < nvr; i++) {
        switch (vr[i]) {
        case 4: value[i] = s->enable; break;
        case 5: value[i] = s->count % 2 == 1; break;
        default: log_error(s, "fmi2GetBoolean: not a Boolean"); return fmi2Error;
        }
    }
    return fmi2OK;
}

EXPORT fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                 const fmi2Boolean value[]) {
    Shapes *s = c;
    for (size_t i = 0; i < nvr; i++) {
        if (vr[i] != 4) {
            log_error(s, "fmi2SetBoolean: not a settable Boolean");
            return fmi2Error;
        }
        s->enable = value[i] != 0;
    }
    return fmi2OK;
}

EXPORT fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                fmi2String value[]) {
    Shapes *s = c;
    for (size_t i = 0; i < nvr; i++) {
        switch (vr[i]) {
        case 7: value[i] = s->tag; break;
        case 14: value[i] = s->echo; break;
        case 8:
            snprintf(s->label, sizeof s->label, "%s:%d", s->tag, s->count);
            value[i] = s->label;
            break;
        default: log_error(s, "fmi2GetString: not a String"); return fmi2Error;
        }
    }
    return fmi2OK;
}

EXPORT fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                const fmi2String value[]) {
    Shapes *s = c;
    for (size_t i = 0; i < nvr; i++) {
        if ((vr[i] != 7 && vr[i] != 13) || !value[i]) {
            log_error(s, "fmi2SetString: not a settable String");
            return fmi2Error;
        }
        if (vr[i] == 7)
            snprintf(s->tag, sizeof s->tag, "%s", value[i]);
        else
            snprintf(s->note, sizeof s->note, "%s", value[i]);
    }
    return fmi2OK;
}

EXPORT fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean no_prior) {
    Shapes *s = c;
    (void)no_prior;
    if (s->terminated) {
        log_error(s, "fmi2DoStep after the slave asked to terminate");
        return fmi2Error;
    }
    if (t >= s->fail_at) {
        log_error(s, "failing as asked (fail_at)");
        return fmi2Error;
    }
    if (t + h > s->stop_at + 1e-12) {
        /* The step ends early at stop_at: the slave asks the master to terminate. */
        s->last_time = s->stop_at > t ? s->stop_at : t;
        s->terminated = 1;
        if (s->cb.logger)
            s->cb.logger(s->cb.componentEnvironment, s->name, fmi2Discard, "logStatusDiscard",
                         "reached stop_at = %g s", s->stop_at);
        return fmi2Discard;
    }
    snprintf(s->echo, sizeof s->echo, "%s@%d", s->note, s->count);
    s->count += 1;
    s->last_time = t + h;
    return fmi2OK;
}

EXPORT fmi2Status fmi2CancelStep(fmi2Component c) { (void)c; return fmi2Error; }
EXPORT fmi2Status fmi2GetStatus(fmi2Component c, fmi2StatusKind k, fmi2Status *v) {
    (void)c, (void)k, (void)v;
    return fmi2Discard;
}
EXPORT fmi2Status fmi2GetRealStatus(fmi2Component c, fmi2StatusKind k, fmi2Real *v) {
    if (k != fmi2LastSuccessfulTime)
        return fmi2Discard;
    *v = ((Shapes *)c)->last_time;
    return fmi2OK;
}
EXPORT fmi2Status fmi2GetIntegerStatus(fmi2Component c, fmi2StatusKind k, fmi2Integer *v) {
    (void)c, (void)k, (void)v;
    return fmi2Discard;
}
EXPORT fmi2Status fmi2GetBooleanStatus(fmi2Component c, fmi2StatusKind k, fmi2Boolean *v) {
    if (k != fmi2Terminated)
        return fmi2Discard;
    *v = ((Shapes *)c)->terminated;
    return fmi2OK;
}
EXPORT fmi2Status fmi2GetStringStatus(fmi2Component c, fmi2StatusKind k, fmi2String *v) {
    (void)c, (void)k, (void)v;
    return fmi2Discard;
}

/* Not supported by this FMU (canGetAndSetFMUstate etc. are false). */
EXPORT fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *s) { (void)c, (void)s; return fmi2Error; }
EXPORT fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s) { (void)c, (void)s; return fmi2Error; }
EXPORT fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *s) { (void)c, (void)s; return fmi2Error; }
EXPORT fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t *n) {
    (void)c, (void)s, (void)n;
    return fmi2Error;
}
EXPORT fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte b[], size_t n) {
    (void)c, (void)s, (void)b, (void)n;
    return fmi2Error;
}
EXPORT fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte b[], size_t n,
                                          fmi2FMUstate *s) {
    (void)c, (void)b, (void)n, (void)s;
    return fmi2Error;
}
EXPORT fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[],
                                               size_t nu, const fmi2ValueReference z[], size_t nz,
                                               const fmi2Real dv[], fmi2Real dz[]) {
    (void)c, (void)u, (void)nu, (void)z, (void)nz, (void)dv, (void)dz;
    return fmi2Error;
}
EXPORT fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[],
                                              size_t n, const fmi2Integer o[], const fmi2Real v[]) {
    (void)c, (void)vr, (void)n, (void)o, (void)v;
    return fmi2Error;
}
EXPORT fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[],
                                               size_t n, const fmi2Integer o[], fmi2Real v[]) {
    (void)c, (void)vr, (void)n, (void)o, (void)v;
    return fmi2Error;
}
