/* Foreign2: an FMI 2.0 Co-Simulation FMU written in C against the standard's headers (the
 * copies FMPy ships), to test the bundled master on an FMU it did not write:
 *   - it ends the simulation itself: the step that reaches t_end returns fmi2Discard with
 *     fmi2Terminated true and fmi2LastSuccessfulTime at the step's end;
 *   - String outputs and a String parameter (the text holds a comma and quotes);
 *   - units that come from the declared types only (SimpleType Position, Force, Time).
 * Model: x' = k u (explicit Euler over each communication step, exact for a held u),
 * y = x, n = number of steps, done = (time >= t_end),
 * label = "<prefix> <n>, \"t=<time>\"". */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"

enum { VR_T_END, VR_K, VR_U, VR_Y, VR_N, VR_DONE, VR_PREFIX, VR_LABEL };

typedef struct {
    fmi2Real time, t_end, k, u, x;
    fmi2Integer n;
    fmi2Boolean terminated;
    char prefix[64];
    char label[160];
    fmi2CallbackFunctions cb;
    char name[64];
} Instance;

static void relabel(Instance *m) {
    snprintf(m->label, sizeof m->label, "%s %d, \"t=%g\"", m->prefix, (int)m->n, m->time);
}

static fmi2Status fail(Instance *m, const char *msg) {
    if (m && m->cb.logger) m->cb.logger(m->cb.componentEnvironment, m->name, fmi2Error, "logError", msg);
    return fmi2Error;
}

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }
fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cats[]) {
    (void)c; (void)on; (void)n; (void)cats; return fmi2OK;
}

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String res,
                              const fmi2CallbackFunctions *cb, fmi2Boolean visible, fmi2Boolean logging) {
    (void)res; (void)visible; (void)logging;
    if (type != fmi2CoSimulation || !guid || strcmp(guid, "{6a3c2b1e-f0e2-4d1c-9a1b-foreign2}") != 0) return NULL;
    Instance *m = calloc(1, sizeof *m);
    if (!m) return NULL;
    if (cb) m->cb = *cb;
    snprintf(m->name, sizeof m->name, "%s", name ? name : "");
    m->t_end = 1e9; m->k = 2.0; m->u = 1.0;
    strcpy(m->prefix, "step");
    relabel(m);
    return m;
}

void fmi2FreeInstance(fmi2Component c) { free(c); }

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tolDefined, fmi2Real tol, fmi2Real start,
                               fmi2Boolean stopDefined, fmi2Real stop) {
    Instance *m = c; (void)tolDefined; (void)tol; (void)stopDefined; (void)stop;
    m->time = start;
    return fmi2OK;
}
fmi2Status fmi2EnterInitializationMode(fmi2Component c) { (void)c; return fmi2OK; }
fmi2Status fmi2ExitInitializationMode(fmi2Component c) { relabel(c); return fmi2OK; }
fmi2Status fmi2Terminate(fmi2Component c) { (void)c; return fmi2OK; }
fmi2Status fmi2Reset(fmi2Component c) {
    Instance *m = c;
    m->time = 0; m->t_end = 1e9; m->k = 2.0; m->u = 1.0; m->x = 0; m->n = 0; m->terminated = 0;
    strcpy(m->prefix, "step");
    relabel(m);
    return fmi2OK;
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real v[]) {
    Instance *m = c;
    for (size_t i = 0; i < n; i++) {
        switch (vr[i]) {
        case VR_T_END: v[i] = m->t_end; break;
        case VR_K: v[i] = m->k; break;
        case VR_U: v[i] = m->u; break;
        case VR_Y: v[i] = m->x; break;
        default: return fail(m, "fmi2GetReal: not a Real");
        }
    }
    return fmi2OK;
}
fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer v[]) {
    Instance *m = c;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] != VR_N) return fail(m, "fmi2GetInteger: not an Integer");
        v[i] = m->n;
    }
    return fmi2OK;
}
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]) {
    Instance *m = c;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] != VR_DONE) return fail(m, "fmi2GetBoolean: not a Boolean");
        v[i] = m->time >= m->t_end;
    }
    return fmi2OK;
}
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[]) {
    Instance *m = c;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] == VR_PREFIX) v[i] = m->prefix;
        else if (vr[i] == VR_LABEL) v[i] = m->label;
        else return fail(m, "fmi2GetString: not a String");
    }
    return fmi2OK;
}
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real v[]) {
    Instance *m = c;
    for (size_t i = 0; i < n; i++) {
        switch (vr[i]) {
        case VR_T_END: m->t_end = v[i]; break;
        case VR_K: m->k = v[i]; break;
        case VR_U: m->u = v[i]; break;
        default: return fail(m, "fmi2SetReal: not a settable Real");
        }
    }
    return fmi2OK;
}
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]) {
    (void)vr; (void)v; return n ? fail(c, "fmi2SetInteger: no settable Integer") : fmi2OK;
}
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) {
    (void)vr; (void)v; return n ? fail(c, "fmi2SetBoolean: no settable Boolean") : fmi2OK;
}
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[]) {
    Instance *m = c;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] != VR_PREFIX || !v[i]) return fail(m, "fmi2SetString: not a settable String");
        snprintf(m->prefix, sizeof m->prefix, "%s", v[i]);
    }
    relabel(m);
    return fmi2OK;
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean noSetPrior) {
    Instance *m = c; (void)noSetPrior;
    if (m->terminated) return fail(m, "fmi2DoStep: the simulation has ended");
    m->x += h * m->k * m->u;
    m->time = t + h;
    m->n += 1;
    relabel(m);
    if (m->time >= m->t_end - 1e-12) {
        m->terminated = fmi2True;
        return fmi2Discard;
    }
    return fmi2OK;
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *v) {
    (void)c; (void)s; (void)v; return fmi2Discard;
}
fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *v) {
    Instance *m = c;
    if (s != fmi2LastSuccessfulTime) return fmi2Discard;
    *v = m->time;
    return fmi2OK;
}
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *v) {
    (void)c; (void)s; (void)v; return fmi2Discard;
}
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *v) {
    Instance *m = c;
    if (s != fmi2Terminated) return fmi2Discard;
    *v = m->terminated;
    return fmi2OK;
}
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *v) {
    (void)c; (void)s; (void)v; return fmi2Discard;
}

/* Declared by the header, not offered by this FMU (canGetAndSetFMUstate and the rest are
 * false in its description): every one returns fmi2Error. */
#define REFUSE(decl) decl { return fmi2Error; }
REFUSE(fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *s))
REFUSE(fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s))
REFUSE(fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *s))
REFUSE(fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t *n))
REFUSE(fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte b[], size_t n))
REFUSE(fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte b[], size_t n, fmi2FMUstate *s))
REFUSE(fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[], size_t nu,
       const fmi2ValueReference z[], size_t nz, const fmi2Real dv[], fmi2Real dz[]))
REFUSE(fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
       const fmi2Integer o[], const fmi2Real v[]))
REFUSE(fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
       const fmi2Integer o[], fmi2Real v[]))
REFUSE(fmi2Status fmi2CancelStep(fmi2Component c))
