/* Long run of the FMU through the official FMI 2.0 headers, for valgrind (scripts/stress):
 * N co-simulation steps of one instance with state get/set/serialize on the way, refused calls
 * mixed in, and a second instance created and freed many times; then N/10 model-exchange
 * integrator steps (midpoint rule, time events at every sample) with the same round trips and
 * refusals. Exit status 0 only if every call returned what it should. */
#include <stdio.h>
#include <stdlib.h>
#include <stdarg.h>
#include "HydroWave_fmi2.h"

/* The number of continuous states, from the model description (the test passes -DNX). */
#ifndef NX
#error "compile with -DNX=<number of continuous states>"
#endif

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    (void)env; (void)name; (void)status; (void)category; (void)message;
}

#define CHECK(call, want) do { fmi2Status s_ = (call); if (s_ != (want)) { \
    fprintf(stderr, "%s:%d: %s returned %d, expected %d\n", __FILE__, __LINE__, #call, s_, want); return 1; } } while (0)

static fmi2Component make_as(const char *guid, const fmi2CallbackFunctions *cb, fmi2Type type) {
    fmi2Component c = fmi2Instantiate("stress", type, guid, "file:///tmp", cb, fmi2False, fmi2False);
    if (!c) return NULL;
    if (fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0) != fmi2OK) return NULL;
    if (fmi2EnterInitializationMode(c) != fmi2OK) return NULL;
    if (fmi2ExitInitializationMode(c) != fmi2OK) return NULL;
    return c;
}

static fmi2Component make(const char *guid, const fmi2CallbackFunctions *cb) {
    return make_as(guid, cb, fmi2CoSimulation);
}

static int round_trip(fmi2Component c) {
    fmi2FMUstate saved = NULL, back = NULL;
    size_t n = 0;
    CHECK(fmi2GetFMUstate(c, &saved), fmi2OK);
    CHECK(fmi2SerializedFMUstateSize(c, saved, &n), fmi2OK);
    fmi2Byte *buf = malloc(n);
    CHECK(fmi2SerializeFMUstate(c, saved, buf, n), fmi2OK);
    CHECK(fmi2DeSerializeFMUstate(c, buf, n, &back), fmi2OK);
    CHECK(fmi2SetFMUstate(c, back), fmi2OK);
    CHECK(fmi2FreeFMUstate(c, &back), fmi2OK);
    CHECK(fmi2FreeFMUstate(c, &saved), fmi2OK);
    free(buf);
    return 0;
}

static int event(fmi2Component c, double *next) {
    fmi2EventInfo info;
    CHECK(fmi2NewDiscreteStates(c, &info), fmi2OK);
    CHECK(fmi2SetContinuousStates(c, NULL, 0), fmi2Error);
    CHECK(fmi2EnterContinuousTimeMode(c), fmi2OK);
    if (!info.nextEventTimeDefined) return 1;
    *next = info.nextEventTime;
    return 0;
}

static int model_exchange(const char *guid, const fmi2CallbackFunctions *cb, long steps) {
    fmi2Component c = make_as(guid, cb, fmi2ModelExchange);
    if (!c) return 5;
    double t = 0, h = 1e-5, next = 0, x[NX], k1[NX], mid[NX];
    fmi2Boolean enter, stop;
    if (event(c, &next)) return 6;
    CHECK(fmi2GetContinuousStates(c, x, NX), fmi2OK);
    for (long k = 0; k < steps; k++) {
        double t1 = t + h < next ? t + h : next, dt = t1 - t;
        CHECK(fmi2SetTime(c, t), fmi2OK);
        CHECK(fmi2SetContinuousStates(c, x, NX), fmi2OK);
        CHECK(fmi2GetDerivatives(c, k1, NX), fmi2OK);
        for (int i = 0; i < NX; i++) mid[i] = x[i] + 0.5 * dt * k1[i];
        CHECK(fmi2SetTime(c, t + 0.5 * dt), fmi2OK);
        CHECK(fmi2SetContinuousStates(c, mid, NX), fmi2OK);
        CHECK(fmi2GetDerivatives(c, k1, NX), fmi2OK);
        for (int i = 0; i < NX; i++) x[i] += dt * k1[i];
        t = t1;
        CHECK(fmi2SetTime(c, t), fmi2OK);
        CHECK(fmi2SetContinuousStates(c, x, NX), fmi2OK);
        CHECK(fmi2CompletedIntegratorStep(c, fmi2True, &enter, &stop), fmi2OK);
        CHECK(fmi2GetDerivatives(c, k1, 6), fmi2Error);
        if (t >= next - 1e-12) {
            CHECK(fmi2EnterEventMode(c), fmi2OK);
            if (k % 1000 == 0 && round_trip(c)) return 7;
            if (event(c, &next)) return 8;
        }
    }
    printf("model exchange: %ld steps to t = %.4f s, position %.9f m\n", steps, t, x[4]);
    CHECK(fmi2Terminate(c), fmi2OK);
    fmi2FreeInstance(c);
    return 0;
}

int main(int argc, char **argv) {
    if (argc < 3) { fprintf(stderr, "usage: stress GUID STEPS\n"); return 2; }
    long steps = atol(argv[2]);
    fmi2CallbackFunctions cb = {logger, NULL, NULL, NULL, NULL};
    fmi2Component c = make(argv[1], &cb);
    if (!c) return 3;
    fmi2ValueReference vr[3] = {201, 205, 211};
    fmi2Real v[3];
    fmi2FMUstate saved = NULL;
    for (long k = 0; k < steps; k++) {
        CHECK(fmi2DoStep(c, k * 1e-3, 1e-3, fmi2True), fmi2OK);
        CHECK(fmi2GetReal(c, vr, 3, v), fmi2OK);
        if (k % 10000 == 0) {
            CHECK(fmi2GetFMUstate(c, &saved), fmi2OK);
            size_t n = 0;
            CHECK(fmi2SerializedFMUstateSize(c, saved, &n), fmi2OK);
            fmi2Byte *buf = malloc(n);
            CHECK(fmi2SerializeFMUstate(c, saved, buf, n), fmi2OK);
            fmi2FMUstate back = NULL;
            CHECK(fmi2DeSerializeFMUstate(c, buf, n, &back), fmi2OK);
            CHECK(fmi2SetFMUstate(c, back), fmi2OK);
            CHECK(fmi2FreeFMUstate(c, &back), fmi2OK);
            free(buf);
            CHECK(fmi2DoStep(c, 12345.0, 1e-3, fmi2True), fmi2Error);
            CHECK(fmi2GetReal(c, NULL, 3, v), fmi2Error);
            fmi2Component other = make(argv[1], &cb);
            if (!other) return 4;
            CHECK(fmi2DoStep(other, 0.0, 1e-3, fmi2True), fmi2OK);
            fmi2FreeInstance(other);
        }
    }
    CHECK(fmi2FreeFMUstate(c, &saved), fmi2OK);
    printf("%ld steps, position %.9f m, p_A %.1f Pa, command %.4f V\n", steps, v[0], v[1], v[2]);
    CHECK(fmi2Terminate(c), fmi2OK);
    fmi2FreeInstance(c);
    return model_exchange(argv[1], &cb, steps / 10);
}
