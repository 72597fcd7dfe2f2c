/* Foreign3: an FMI 3.0 Co-Simulation FMU written in C against the standard's headers (the
 * copies FMPy ships), to test the bundled master on an FMU it did not write:
 *   - every variable type of FMI 3.0 but Clock: for each numeric type T an input u_T and an
 *     output y_T (Float: y = 2 u + time; integers: y = u + n, n the number of steps taken),
 *     Boolean (y = u xor n odd), String (label), Binary (y_bin = each byte of u_bin + n),
 *     Enumeration (mode = 1 + n mod 3);
 *   - arrays: a Float64 parameter gains[3] and output v[3] = gains time, and an Int32 output
 *     w whose size is the structural parameter n_w (w[i] = n (i + 1));
 *   - it ends the simulation itself: the step that reaches t_end sets terminateSimulation,
 *     with lastSuccessfulTime at the step's end;
 *   - units from declared types only (Float64Type Time, Force, Position).
 * The start values of the 32- and 64-bit inputs do not fit 32 bits. */
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi3Functions.h"

#define TOKEN "{0c5e3f4a-9b1d-4e2f-8a7c-foreign3}"
#define MAX_W 16
#define MAX_BIN 32

typedef struct {
    double time, t_end, x;
    float u_f32, y_f32;
    double u_f64;
    int8_t u_i8; uint8_t u_u8; int16_t u_i16; uint16_t u_u16;
    int32_t u_i32; uint32_t u_u32; int64_t u_i64; uint64_t u_u64;
    bool u_bool;
    int64_t n;
    char prefix[64], label[160];
    uint8_t u_bin[MAX_BIN], y_bin[MAX_BIN];
    size_t n_bin;
    double gains[3];
    uint64_t n_w;
    bool terminated;
    fmi3InstanceEnvironment env;
    fmi3LogMessageCallback log;
} Instance;

enum {
    VR_TIME, VR_T_END, VR_U_F32, VR_Y_F32, VR_U_F64, VR_Y_F64, VR_U_I8, VR_Y_I8, VR_U_U8, VR_Y_U8,
    VR_U_I16, VR_Y_I16, VR_U_U16, VR_Y_U16, VR_U_I32, VR_Y_I32, VR_U_U32, VR_Y_U32, VR_U_I64,
    VR_Y_I64, VR_U_U64, VR_Y_U64, VR_U_BOOL, VR_Y_BOOL, VR_PREFIX, VR_LABEL, VR_U_BIN, VR_Y_BIN,
    VR_MODE, VR_GAINS, VR_V, VR_N_W, VR_W
};

static fmi3Status fail(Instance *m, const char *msg) {
    if (m && m->log) m->log(m->env, fmi3Error, "logStatusError", msg);
    return fmi3Error;
}

static void defaults(Instance *m) {
    m->time = 0; m->t_end = 1e9; m->x = 0; m->n = 0; m->terminated = false;
    m->u_f32 = 1.5f; m->u_f64 = 0.25;
    m->u_i8 = -3; m->u_u8 = 200; m->u_i16 = -300; m->u_u16 = 60000;
    m->u_i32 = -70000; m->u_u32 = 4000000000u; m->u_i64 = -5000000000LL; m->u_u64 = 10000000000ULL;
    m->u_bool = false;
    strcpy(m->prefix, "step");
    m->u_bin[0] = 0x0a; m->u_bin[1] = 0x0b; m->n_bin = 2;
    m->gains[0] = 1; m->gains[1] = 2; m->gains[2] = 3;
    m->n_w = 2;
}

static void update(Instance *m) {
    m->y_f32 = (float)(2.0 * m->u_f32 + m->time);
    snprintf(m->label, sizeof m->label, "%s %lld, \"t=%g\"", m->prefix, (long long)m->n, m->time);
    for (size_t i = 0; i < m->n_bin; i++) m->y_bin[i] = (uint8_t)(m->u_bin[i] + m->n);
}

const char *fmi3GetVersion(void) { return fmi3Version; }
fmi3Status fmi3SetDebugLogging(fmi3Instance c, fmi3Boolean on, size_t n, const fmi3String cats[]) {
    return fmi3OK;
}

fmi3Instance fmi3InstantiateCoSimulation(fmi3String name, fmi3String token, fmi3String res,
    fmi3Boolean visible, fmi3Boolean logging, fmi3Boolean eventMode, fmi3Boolean earlyReturn,
    const fmi3ValueReference req[], size_t nReq, fmi3InstanceEnvironment env,
    fmi3LogMessageCallback log, fmi3IntermediateUpdateCallback intermediate) {
    if (!token || strcmp(token, TOKEN) != 0) return NULL;
    Instance *m = calloc(1, sizeof *m);
    if (!m) return NULL;
    m->env = env; m->log = log;
    defaults(m);
    update(m);
    return m;
}
void fmi3FreeInstance(fmi3Instance c) { free(c); }
fmi3Status fmi3EnterInitializationMode(fmi3Instance c, fmi3Boolean tolDefined, fmi3Float64 tol,
    fmi3Float64 start, fmi3Boolean stopDefined, fmi3Float64 stop) {
    Instance *m = c;
    m->time = start;
    return fmi3OK;
}
fmi3Status fmi3ExitInitializationMode(fmi3Instance c) {
    Instance *m = c;
    if (m->n_w > MAX_W) return fail(m, "n_w exceeds 16");
    update(m);
    return fmi3OK;
}
fmi3Status fmi3EnterStepMode(fmi3Instance c) { return fmi3OK; }
fmi3Status fmi3Terminate(fmi3Instance c) { return fmi3OK; }
fmi3Status fmi3Reset(fmi3Instance c) { defaults(c); update(c); return fmi3OK; }

fmi3Status fmi3DoStep(fmi3Instance c, fmi3Float64 t, fmi3Float64 h, fmi3Boolean noSetPrior,
    fmi3Boolean *event, fmi3Boolean *terminate, fmi3Boolean *early, fmi3Float64 *last) {
    Instance *m = c;
    if (m->terminated) return fail(m, "fmi3DoStep: the simulation has ended");
    m->x += h * 2.0 * m->u_f64;
    m->time = t + h;
    m->n += 1;
    update(m);
    *event = false; *early = false; *last = m->time;
    *terminate = m->time >= m->t_end - 1e-12;
    m->terminated = *terminate;
    return fmi3OK;
}

/* Get and set of one numeric type: the scalars by value reference, then the arrays. */
#define NUMERIC(T, CT, BODY_GET, BODY_SET)                                                      \
    fmi3Status fmi3Get##T(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,          \
                          CT v[], size_t nv) {                                                \
        Instance *m = c; size_t k = 0;                                                        \
        for (size_t i = 0; i < nvr; i++) {                                                    \
            switch (vr[i]) { BODY_GET default: return fail(m, "fmi3Get" #T ": no such variable"); } \
        }                                                                                     \
        return k == nv ? fmi3OK : fail(m, "fmi3Get" #T ": wrong number of values");           \
    }                                                                                         \
    fmi3Status fmi3Set##T(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,          \
                          const CT v[], size_t nv) {                                          \
        Instance *m = c; size_t k = 0;                                                        \
        for (size_t i = 0; i < nvr; i++) {                                                    \
            switch (vr[i]) { BODY_SET default: return fail(m, "fmi3Set" #T ": no such variable"); } \
        }                                                                                     \
        if (k != nv) return fail(m, "fmi3Set" #T ": wrong number of values");                 \
        update(m);                                                                            \
        return fmi3OK;                                                                        \
    }

#define PAIR(VR_U, VR_Y, U, Y) \
    case VR_U: v[k++] = m->U; break; case VR_Y: v[k++] = (Y); break;

NUMERIC(Float32, fmi3Float32, PAIR(VR_U_F32, VR_Y_F32, u_f32, m->y_f32),
        case VR_U_F32: m->u_f32 = v[k++]; break;)
NUMERIC(Float64, fmi3Float64,
        case VR_TIME: v[k++] = m->time; break;
        case VR_T_END: v[k++] = m->t_end; break;
        PAIR(VR_U_F64, VR_Y_F64, u_f64, m->x)
        case VR_GAINS: for (int j = 0; j < 3; j++) v[k++] = m->gains[j]; break;
        case VR_V: for (int j = 0; j < 3; j++) v[k++] = m->gains[j] * m->time; break;,
        case VR_T_END: m->t_end = v[k++]; break;
        case VR_U_F64: m->u_f64 = v[k++]; break;
        case VR_GAINS: for (int j = 0; j < 3; j++) m->gains[j] = v[k++]; break;)
NUMERIC(Int8, fmi3Int8, PAIR(VR_U_I8, VR_Y_I8, u_i8, (int8_t)(m->u_i8 + m->n)),
        case VR_U_I8: m->u_i8 = v[k++]; break;)
NUMERIC(UInt8, fmi3UInt8, PAIR(VR_U_U8, VR_Y_U8, u_u8, (uint8_t)(m->u_u8 + m->n)),
        case VR_U_U8: m->u_u8 = v[k++]; break;)
NUMERIC(Int16, fmi3Int16, PAIR(VR_U_I16, VR_Y_I16, u_i16, (int16_t)(m->u_i16 + m->n)),
        case VR_U_I16: m->u_i16 = v[k++]; break;)
NUMERIC(UInt16, fmi3UInt16, PAIR(VR_U_U16, VR_Y_U16, u_u16, (uint16_t)(m->u_u16 + m->n)),
        case VR_U_U16: m->u_u16 = v[k++]; break;)
NUMERIC(Int32, fmi3Int32,
        PAIR(VR_U_I32, VR_Y_I32, u_i32, (int32_t)(m->u_i32 + m->n))
        case VR_W: for (uint64_t j = 0; j < m->n_w; j++) v[k++] = (int32_t)(m->n * (int64_t)(j + 1)); break;,
        case VR_U_I32: m->u_i32 = v[k++]; break;)
NUMERIC(UInt32, fmi3UInt32, PAIR(VR_U_U32, VR_Y_U32, u_u32, (uint32_t)(m->u_u32 + m->n)),
        case VR_U_U32: m->u_u32 = v[k++]; break;)
NUMERIC(Int64, fmi3Int64,
        PAIR(VR_U_I64, VR_Y_I64, u_i64, m->u_i64 + m->n)
        case VR_MODE: v[k++] = 1 + m->n % 3; break;,
        case VR_U_I64: m->u_i64 = v[k++]; break;)
NUMERIC(UInt64, fmi3UInt64,
        PAIR(VR_U_U64, VR_Y_U64, u_u64, m->u_u64 + (uint64_t)m->n)
        case VR_N_W: v[k++] = m->n_w; break;,
        case VR_U_U64: m->u_u64 = v[k++]; break;
        case VR_N_W: m->n_w = v[k++]; break;)
NUMERIC(Boolean, fmi3Boolean, PAIR(VR_U_BOOL, VR_Y_BOOL, u_bool, m->u_bool != (m->n % 2 == 1)),
        case VR_U_BOOL: m->u_bool = v[k++]; break;)

fmi3Status fmi3GetString(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                         fmi3String v[], size_t nv) {
    Instance *m = c;
    if (nv != nvr) return fail(m, "fmi3GetString: wrong number of values");
    for (size_t i = 0; i < nvr; i++) {
        if (vr[i] == VR_PREFIX) v[i] = m->prefix;
        else if (vr[i] == VR_LABEL) v[i] = m->label;
        else return fail(m, "fmi3GetString: no such variable");
    }
    return fmi3OK;
}
fmi3Status fmi3SetString(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                         const fmi3String v[], size_t nv) {
    Instance *m = c;
    if (nv != nvr) return fail(m, "fmi3SetString: wrong number of values");
    for (size_t i = 0; i < nvr; i++) {
        if (vr[i] != VR_PREFIX || !v[i]) return fail(m, "fmi3SetString: not settable");
        snprintf(m->prefix, sizeof m->prefix, "%s", v[i]);
    }
    update(m);
    return fmi3OK;
}
fmi3Status fmi3GetBinary(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                         size_t sizes[], fmi3Binary v[], size_t nv) {
    Instance *m = c;
    if (nv != nvr) return fail(m, "fmi3GetBinary: wrong number of values");
    for (size_t i = 0; i < nvr; i++) {
        if (vr[i] == VR_U_BIN) v[i] = m->u_bin;
        else if (vr[i] == VR_Y_BIN) v[i] = m->y_bin;
        else return fail(m, "fmi3GetBinary: no such variable");
        sizes[i] = m->n_bin;
    }
    return fmi3OK;
}
fmi3Status fmi3SetBinary(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                         const size_t sizes[], const fmi3Binary v[], size_t nv) {
    Instance *m = c;
    if (nv != nvr) return fail(m, "fmi3SetBinary: wrong number of values");
    for (size_t i = 0; i < nvr; i++) {
        if (vr[i] != VR_U_BIN) return fail(m, "fmi3SetBinary: not settable");
        if (sizes[i] > MAX_BIN) return fail(m, "fmi3SetBinary: more than 32 bytes");
        memcpy(m->u_bin, v[i], sizes[i]);
        m->n_bin = sizes[i];
    }
    update(m);
    return fmi3OK;
}

/* Declared by the header, not offered by this FMU (Model Exchange, Scheduled Execution,
 * clocks, FMU states, derivatives): every one returns fmi3Error (or NULL). */
fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName, fmi3String
    instantiationToken, fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
    fmi3InstanceEnvironment instanceEnvironment, fmi3LogMessageCallback logMessage) { return NULL; }
fmi3Instance fmi3InstantiateScheduledExecution(fmi3String instanceName, fmi3String
    instantiationToken, fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
    fmi3InstanceEnvironment instanceEnvironment, fmi3LogMessageCallback logMessage,
    fmi3ClockUpdateCallback clockUpdate, fmi3LockPreemptionCallback lockPreemption,
    fmi3UnlockPreemptionCallback unlockPreemption) { return NULL; }
fmi3Status fmi3EnterEventMode(fmi3Instance instance) { return fmi3Error; }
fmi3Status fmi3GetClock(fmi3Instance instance, const fmi3ValueReference valueReferences[],
    size_t nValueReferences, fmi3Clock values[]) { return fmi3Error; }
fmi3Status fmi3SetClock(fmi3Instance instance, const fmi3ValueReference valueReferences[],
    size_t nValueReferences, const fmi3Clock values[]) { return fmi3Error; }
fmi3Status fmi3GetNumberOfVariableDependencies(fmi3Instance instance, fmi3ValueReference
    valueReference, size_t* nDependencies) { return fmi3Error; }
fmi3Status fmi3GetVariableDependencies(fmi3Instance instance, fmi3ValueReference dependent,
    size_t elementIndicesOfDependent[], fmi3ValueReference independents[], size_t
    elementIndicesOfIndependents[], fmi3DependencyKind dependencyKinds[], size_t nDependencies) {
    return fmi3Error; }
fmi3Status fmi3GetFMUState(fmi3Instance instance, fmi3FMUState* FMUState) { return fmi3Error; }
fmi3Status fmi3SetFMUState(fmi3Instance instance, fmi3FMUState FMUState) { return fmi3Error; }
fmi3Status fmi3FreeFMUState(fmi3Instance instance, fmi3FMUState* FMUState) { return fmi3Error; }
fmi3Status fmi3SerializedFMUStateSize(fmi3Instance instance, fmi3FMUState FMUState, size_t*
    size) { return fmi3Error; }
fmi3Status fmi3SerializeFMUState(fmi3Instance instance, fmi3FMUState FMUState, fmi3Byte
    serializedState[], size_t size) { return fmi3Error; }
fmi3Status fmi3DeserializeFMUState(fmi3Instance instance, const fmi3Byte serializedState[],
    size_t size, fmi3FMUState* FMUState) { return fmi3Error; }
fmi3Status fmi3GetDirectionalDerivative(fmi3Instance instance, const fmi3ValueReference
    unknowns[], size_t nUnknowns, const fmi3ValueReference knowns[], size_t nKnowns, const
    fmi3Float64 seed[], size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity) { return
    fmi3Error; }
fmi3Status fmi3GetAdjointDerivative(fmi3Instance instance, const fmi3ValueReference unknowns[],
    size_t nUnknowns, const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[],
    size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity) { return fmi3Error; }
fmi3Status fmi3EnterConfigurationMode(fmi3Instance instance) { return fmi3Error; }
fmi3Status fmi3ExitConfigurationMode(fmi3Instance instance) { return fmi3Error; }
fmi3Status fmi3GetIntervalDecimal(fmi3Instance instance, const fmi3ValueReference
    valueReferences[], size_t nValueReferences, fmi3Float64 intervals[], fmi3IntervalQualifier
    qualifiers[]) { return fmi3Error; }
fmi3Status fmi3GetIntervalFraction(fmi3Instance instance, const fmi3ValueReference
    valueReferences[], size_t nValueReferences, fmi3UInt64 counters[], fmi3UInt64 resolutions[],
    fmi3IntervalQualifier qualifiers[]) { return fmi3Error; }
fmi3Status fmi3GetShiftDecimal(fmi3Instance instance, const fmi3ValueReference
    valueReferences[], size_t nValueReferences, fmi3Float64 shifts[]) { return fmi3Error; }
fmi3Status fmi3GetShiftFraction(fmi3Instance instance, const fmi3ValueReference
    valueReferences[], size_t nValueReferences, fmi3UInt64 counters[], fmi3UInt64 resolutions[]) {
    return fmi3Error; }
fmi3Status fmi3SetIntervalDecimal(fmi3Instance instance, const fmi3ValueReference
    valueReferences[], size_t nValueReferences, const fmi3Float64 intervals[]) { return fmi3Error; }
fmi3Status fmi3SetIntervalFraction(fmi3Instance instance, const fmi3ValueReference
    valueReferences[], size_t nValueReferences, const fmi3UInt64 counters[], const fmi3UInt64
    resolutions[]) { return fmi3Error; }
fmi3Status fmi3SetShiftDecimal(fmi3Instance instance, const fmi3ValueReference
    valueReferences[], size_t nValueReferences, const fmi3Float64 shifts[]) { return fmi3Error; }
fmi3Status fmi3SetShiftFraction(fmi3Instance instance, const fmi3ValueReference
    valueReferences[], size_t nValueReferences, const fmi3UInt64 counters[], const fmi3UInt64
    resolutions[]) { return fmi3Error; }
fmi3Status fmi3EvaluateDiscreteStates(fmi3Instance instance) { return fmi3Error; }
fmi3Status fmi3UpdateDiscreteStates(fmi3Instance instance, fmi3Boolean*
    discreteStatesNeedUpdate, fmi3Boolean* terminateSimulation, fmi3Boolean*
    nominalsOfContinuousStatesChanged, fmi3Boolean* valuesOfContinuousStatesChanged, fmi3Boolean*
    nextEventTimeDefined, fmi3Float64* nextEventTime) { return fmi3Error; }
fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance instance) { return fmi3Error; }
fmi3Status fmi3CompletedIntegratorStep(fmi3Instance instance, fmi3Boolean
    noSetFMUStatePriorToCurrentPoint, fmi3Boolean* enterEventMode, fmi3Boolean* terminateSimulation)
    { return fmi3Error; }
fmi3Status fmi3SetTime(fmi3Instance instance, fmi3Float64 time) { return fmi3Error; }
fmi3Status fmi3SetContinuousStates(fmi3Instance instance, const fmi3Float64 continuousStates[],
    size_t nContinuousStates) { return fmi3Error; }
fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance instance, fmi3Float64 derivatives[],
    size_t nContinuousStates) { return fmi3Error; }
fmi3Status fmi3GetEventIndicators(fmi3Instance instance, fmi3Float64 eventIndicators[], size_t
    nEventIndicators) { return fmi3Error; }
fmi3Status fmi3GetContinuousStates(fmi3Instance instance, fmi3Float64 continuousStates[], size_t
    nContinuousStates) { return fmi3Error; }
fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance instance, fmi3Float64 nominals[],
    size_t nContinuousStates) { return fmi3Error; }
fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance instance, size_t* nEventIndicators) {
    return fmi3Error; }
fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance instance, size_t* nContinuousStates) {
    return fmi3Error; }
fmi3Status fmi3GetOutputDerivatives(fmi3Instance instance, const fmi3ValueReference
    valueReferences[], size_t nValueReferences, const fmi3Int32 orders[], fmi3Float64 values[],
    size_t nValues) { return fmi3Error; }
fmi3Status fmi3ActivateModelPartition(fmi3Instance instance, fmi3ValueReference clockReference,
    fmi3Float64 activationTime) { return fmi3Error; }
