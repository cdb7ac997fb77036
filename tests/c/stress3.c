/* The FMI 3.0 interfaces through the official FMI 3.0 headers, for valgrind (scripts/stress and
 * a short run in the tests): N co-simulation steps with state get/set/serialize and refused
 * calls on the way, a second instance made and freed many times, then N/10 model-exchange
 * integrator steps (midpoint rule, time events at every sample) with the same round trips.
 * Exit status 0 only if every call returned what it should. */
#include <stdio.h>
#include <stdlib.h>
#include "HydroWave_fmi3.h"

/* The number of continuous states, from the model description (the test passes -DNX). */
#ifndef NX
#error "compile with -DNX=<number of continuous states>"
#endif

static void logger(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category, fmi3String message) {
    (void)env; (void)status; (void)category; (void)message;
}

#define CHECK(call, want) do { fmi3Status s_ = (call); if (s_ != (want)) { \
    fprintf(stderr, "%s:%d: %s returned %d, expected %d\n", __FILE__, __LINE__, #call, s_, want); return 1; } } while (0)

static fmi3Instance make(const char *token, int model_exchange) {
    fmi3Instance c = model_exchange
        ? fmi3InstantiateModelExchange("stress3", token, NULL, fmi3False, fmi3False, NULL, logger)
        : fmi3InstantiateCoSimulation("stress3", token, NULL, fmi3False, fmi3False, fmi3False, fmi3False,
                                      NULL, 0, NULL, logger, NULL);
    if (!c) return NULL;
    if (fmi3EnterInitializationMode(c, fmi3False, 0, 0, fmi3False, 0) != fmi3OK) return NULL;
    if (fmi3ExitInitializationMode(c) != fmi3OK) return NULL;
    return c;
}

static int round_trip(fmi3Instance c) {
    fmi3FMUState saved = NULL, back = NULL;
    size_t n = 0;
    CHECK(fmi3GetFMUState(c, &saved), fmi3OK);
    CHECK(fmi3SerializedFMUStateSize(c, saved, &n), fmi3OK);
    fmi3Byte *buf = malloc(n);
    CHECK(fmi3SerializeFMUState(c, saved, buf, n), fmi3OK);
    CHECK(fmi3DeserializeFMUState(c, buf, n, &back), fmi3OK);
    CHECK(fmi3SetFMUState(c, back), fmi3OK);
    CHECK(fmi3FreeFMUState(c, &back), fmi3OK);
    CHECK(fmi3FreeFMUState(c, &saved), fmi3OK);
    free(buf);
    return 0;
}

static int co_simulation(const char *token, long steps) {
    fmi3Instance c = make(token, 0);
    if (!c) return 3;
    fmi3ValueReference vr[3] = {201, 205, 211};
    fmi3Float64 v[3], last;
    fmi3Boolean event, stop, early;
    for (long k = 0; k < steps; k++) {
        CHECK(fmi3DoStep(c, k * 1e-3, 1e-3, fmi3True, &event, &stop, &early, &last), fmi3OK);
        CHECK(fmi3GetFloat64(c, vr, 3, v, 3), fmi3OK);
        if (k % 10000 == 0) {
            if (round_trip(c)) return 4;
            CHECK(fmi3DoStep(c, 12345.0, 1e-3, fmi3True, &event, &stop, &early, &last), fmi3Error);
            CHECK(fmi3GetFloat64(c, vr, 3, v, 2), fmi3Error);
            fmi3Instance other = make(token, 0);
            if (!other) return 5;
            CHECK(fmi3DoStep(other, 0.0, 1e-3, fmi3True, &event, &stop, &early, &last), fmi3OK);
            fmi3FreeInstance(other);
        }
    }
    printf("co-simulation: %ld steps, position %.9f m, p_A %.1f Pa, command %.4f V\n", steps, v[0], v[1], v[2]);
    CHECK(fmi3Terminate(c), fmi3OK);
    fmi3FreeInstance(c);
    return 0;
}

static int event(fmi3Instance c, double *next) {
    fmi3Boolean update, stop, nominals, values, defined;
    CHECK(fmi3UpdateDiscreteStates(c, &update, &stop, &nominals, &values, &defined, next), fmi3OK);
    CHECK(fmi3EnterContinuousTimeMode(c), fmi3OK);
    return defined ? 0 : 1;
}

static int model_exchange(const char *token, long steps) {
    fmi3Instance c = make(token, 1);
    if (!c) return 6;
    double t = 0, h = 1e-5, next = 0, x[NX], k1[NX], mid[NX];
    fmi3Boolean enter, stop;
    if (event(c, &next)) return 7;
    CHECK(fmi3GetContinuousStates(c, x, NX), fmi3OK);
    for (long k = 0; k < steps; k++) {
        double t1 = t + h < next ? t + h : next, dt = t1 - t;
        CHECK(fmi3SetTime(c, t), fmi3OK);
        CHECK(fmi3SetContinuousStates(c, x, NX), fmi3OK);
        CHECK(fmi3GetContinuousStateDerivatives(c, k1, NX), fmi3OK);
        for (int i = 0; i < NX; i++) mid[i] = x[i] + 0.5 * dt * k1[i];
        CHECK(fmi3SetTime(c, t + 0.5 * dt), fmi3OK);
        CHECK(fmi3SetContinuousStates(c, mid, NX), fmi3OK);
        CHECK(fmi3GetContinuousStateDerivatives(c, k1, NX), fmi3OK);
        for (int i = 0; i < NX; i++) x[i] += dt * k1[i];
        t = t1;
        CHECK(fmi3SetTime(c, t), fmi3OK);
        CHECK(fmi3SetContinuousStates(c, x, NX), fmi3OK);
        CHECK(fmi3CompletedIntegratorStep(c, fmi3True, &enter, &stop), fmi3OK);
        CHECK(fmi3GetContinuousStateDerivatives(c, k1, 6), fmi3Error);
        if (t >= next - 1e-12) {
            CHECK(fmi3EnterEventMode(c), fmi3OK);
            if (k % 1000 == 0 && round_trip(c)) return 8;
            if (event(c, &next)) return 9;
        }
    }
    printf("model exchange: %ld steps to t = %.4f s, position %.9f m\n", steps, t, x[4]);
    CHECK(fmi3Terminate(c), fmi3OK);
    fmi3FreeInstance(c);
    return 0;
}

int main(int argc, char **argv) {
    if (argc < 3) { fprintf(stderr, "usage: stress3 TOKEN STEPS\n"); return 2; }
    long steps = atol(argv[2]);
    int rc = co_simulation(argv[1], steps);
    return rc ? rc : model_exchange(argv[1], steps / 10);
}
