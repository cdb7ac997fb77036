/* FMI 3.0 outside fmpy, through the official headers: `time` read with fmi3GetFloat64 (value
 * reference 0) in every state of both interfaces, every getter with variables accepted there, and
 * two cases through co-simulation at 0.5 ms communication steps and through model exchange under
 * SUNDIALS CVODE, driven the way an event-naive importer drives it: CVODE is restarted only when
 * fmi3UpdateDiscreteStates says valuesOfContinuousStatesChanged or
 * nominalsOfContinuousStatesChanged, never on its own. The cases: "square", the open-loop +-1 V
 * square wave (steps half-way between the 1 ms samples), and "sea", the closed loop on the
 * built-in regular sea (a new command at every sample).
 *
 * usage: naive_me3 TOKEN square|sea [never]   ("never" ignores the flags: the counter-test)
 * Prints the largest position and pressure differences of model exchange from co-simulation;
 * exit status 0 only if every call returned what it should. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include "HydroWave_fmi3.h"

/* The number of continuous states, from the model description (the test passes -DNX). */
#ifndef NX
#error "compile with -DNX=<number of continuous states>"
#endif
#define STOP 2.0
#define SAMPLES 2000 /* outputs at every 1 ms sample, 0 .. STOP */
#define VR_TIME 0
/* The other value references come from the model description, as -D flags of the build
   (tests/python/test_c_header.py): controller.mode, valve_command, position, pressure_a. */
#if !defined(VR_MODE) || !defined(VR_COMMAND_IN) || !defined(VR_POSITION) || !defined(VR_PRESSURE_A)
#error "build with -DVR_MODE, -DVR_COMMAND_IN, -DVR_POSITION and -DVR_PRESSURE_A from the model description"
#endif

/* Quiet: the refusals this program provokes on purpose are checked by their status. */
static void logger(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category, fmi3String message) {
    (void)env; (void)status; (void)category; (void)message;
}

#define CHECK(call, want) do { fmi3Status s_ = (call); if (s_ != (want)) { \
    fprintf(stderr, "%s:%d: %s returned %d, expected %d\n", __FILE__, __LINE__, #call, s_, want); exit(1); } } while (0)

/* The square wave's value at t: +1 V, switching at 0.1005 s and every 0.1 s after. */
static double square(double t) {
    long edges = t < 0.1005 ? 0 : (long)floor((t - 0.1005) / 0.1 + 1e-9) + 1;
    return edges % 2 ? -1.0 : 1.0;
}

static double next_edge(double t) {
    if (t < 0.1005 - 1e-12) return 0.1005;
    return 0.1005 + 0.1 * (floor((t - 0.1005) / 0.1 + 1e-9) + 1);
}

static void set_command(fmi3Instance c, double u) {
    fmi3ValueReference vr = VR_COMMAND_IN;
    CHECK(fmi3SetFloat64(c, &vr, 1, &u, 1), fmi3OK);
}

static void sample(fmi3Instance c, double out[2]) {
    fmi3ValueReference vr[2] = {VR_POSITION, VR_PRESSURE_A};
    CHECK(fmi3GetFloat64(c, vr, 2, out, 2), fmi3OK);
}

/* `time` and the other getters with variables, as the state allows them. */
static void check_getters(fmi3Instance c, double want_time) {
    fmi3ValueReference t_vr = VR_TIME, vr[2] = {VR_POSITION, VR_PRESSURE_A}, mode_vr = VR_MODE;
    fmi3Float64 t = -1.0, v[2];
    fmi3Int32 mode;
    CHECK(fmi3GetFloat64(c, &t_vr, 1, &t, 1), fmi3OK);
    if (t != want_time) { fprintf(stderr, "time = %g, expected %g\n", t, want_time); exit(1); }
    CHECK(fmi3GetFloat64(c, vr, 2, v, 2), fmi3OK);
    CHECK(fmi3GetInt32(c, &mode_vr, 1, &mode, 1), fmi3OK);
    CHECK(fmi3SetFloat64(c, &t_vr, 1, &t, 1), fmi3Error);
}

static int open_loop_case = 1; /* "square"; 0 for "sea" */

static void set_input(fmi3Instance c, double t) {
    if (open_loop_case) set_command(c, square(t + 1e-9));
}

static fmi3Instance make(const char *token, int model_exchange, double tolerance) {
    fmi3Instance c = model_exchange
        ? fmi3InstantiateModelExchange("naive", token, NULL, fmi3False, fmi3False, NULL, logger)
        : fmi3InstantiateCoSimulation("naive", token, NULL, fmi3False, fmi3False, fmi3False, fmi3False,
                                      NULL, 0, NULL, logger, NULL);
    if (!c) { fprintf(stderr, "instantiation failed\n"); exit(1); }
    check_getters(c, 0.0);
    CHECK(fmi3EnterInitializationMode(c, fmi3True, tolerance, 0.0, fmi3False, 0.0), fmi3OK);
    check_getters(c, 0.0);
    fmi3ValueReference vr = VR_MODE;
    fmi3Int32 mode = open_loop_case ? 0 : 1;
    CHECK(fmi3SetInt32(c, &vr, 1, &mode, 1), fmi3OK);
    set_input(c, 0.0);
    CHECK(fmi3ExitInitializationMode(c), fmi3OK);
    return c;
}

static void co_simulation(const char *token, double out[SAMPLES + 1][2]) {
    fmi3Instance c = make(token, 0, 1e-10);
    fmi3Boolean event, stop, early;
    fmi3Float64 last;
    sample(c, out[0]);
    for (long k = 0; k < 2 * SAMPLES; k++) {
        double t = k * 5e-4;
        set_input(c, t);
        CHECK(fmi3DoStep(c, t, 5e-4, fmi3True, &event, &stop, &early, &last), fmi3OK);
        if (k % 2 == 1) sample(c, out[(k + 1) / 2]);
    }
    check_getters(c, STOP);
    CHECK(fmi3Terminate(c), fmi3OK);
    check_getters(c, STOP);
    fmi3FreeInstance(c);
}

static int rhs(sunrealtype t, N_Vector x, N_Vector dx, void *user) {
    fmi3Instance c = user;
    if (fmi3SetTime(c, t) != fmi3OK) return -1;
    if (fmi3SetContinuousStates(c, NV_DATA_S(x), NX) != fmi3OK) return -1;
    return fmi3GetContinuousStateDerivatives(c, NV_DATA_S(dx), NX) == fmi3OK ? 0 : -1;
}

static void quiet(int code, const char *module, const char *function, char *message, void *data) {
    (void)code; (void)module; (void)function; (void)message; (void)data;
}

/* One event: the discrete updates until the FMU is done; returns whether it asked for a restart. */
static int event_iteration(fmi3Instance c, double *next_event) {
    fmi3Boolean again = fmi3True, terminate, nominals, values, defined;
    int told = 0;
    while (again) {
        CHECK(fmi3UpdateDiscreteStates(c, &again, &terminate, &nominals, &values, &defined, next_event), fmi3OK);
        told |= nominals || values;
        if (!defined) *next_event = INFINITY;
    }
    return told;
}

/* Returns the number of restarts, or -1 if CVODE failed. */
static int model_exchange(const char *token, int obey, double out[SAMPLES + 1][2]) {
    const double rtol = 1e-8;
    fmi3Instance c = make(token, 1, rtol);
    double next_event;
    event_iteration(c, &next_event);
    check_getters(c, 0.0);
    CHECK(fmi3EnterContinuousTimeMode(c), fmi3OK);
    check_getters(c, 0.0);
    SUNContext ctx;
    SUNContext_Create(NULL, &ctx);
    N_Vector x = N_VNew_Serial(NX, ctx), atol = N_VNew_Serial(NX, ctx);
    CHECK(fmi3GetContinuousStates(c, NV_DATA_S(x), NX), fmi3OK);
    CHECK(fmi3GetNominalsOfContinuousStates(c, NV_DATA_S(atol), NX), fmi3OK);
    N_VScale(rtol, atol, atol);
    void *cvode = CVodeCreate(CV_BDF, ctx);
    SUNMatrix a = SUNDenseMatrix(NX, NX, ctx);
    SUNLinearSolver ls = SUNLinSol_Dense(x, a, ctx);
    CVodeInit(cvode, rhs, 0.0, x);
    CVodeSetUserData(cvode, c);
    CVodeSVtolerances(cvode, rtol, atol);
    CVodeSetLinearSolver(cvode, ls, a);
    CVodeSetMaxNumSteps(cvode, 100000);
    CVodeSetMaxStep(cvode, STOP / 50);
    CVodeSetErrHandlerFn(cvode, quiet, NULL);
    int restarts = 0;
    double t = 0.0;
    sample(c, out[0]);
    for (long k = 1; k <= SAMPLES;) {
        double regular = k * 1e-3, edge = open_loop_case ? next_edge(t) : INFINITY, t_next = fmin(fmin(regular, edge), next_event);
        sunrealtype reached;
        if (CVode(cvode, t_next, x, &reached, CV_NORMAL) < 0) { restarts = -1; break; }
        t = t_next;
        CHECK(fmi3SetTime(c, t), fmi3OK);
        CHECK(fmi3SetContinuousStates(c, NV_DATA_S(x), NX), fmi3OK);
        if (fabs(t - edge) < 1e-12 || fabs(t - next_event) < 1e-12) {
            CHECK(fmi3EnterEventMode(c), fmi3OK);
            check_getters(c, t);
            set_input(c, t);
            int told = event_iteration(c, &next_event);
            CHECK(fmi3EnterContinuousTimeMode(c), fmi3OK);
            if (told && obey) {
                CHECK(fmi3GetContinuousStates(c, NV_DATA_S(x), NX), fmi3OK);
                CVodeReInit(cvode, t, x);
                restarts++;
            }
        }
        if (fabs(t - regular) < 1e-12) sample(c, out[k++]);
    }
    if (restarts >= 0) {
        check_getters(c, t);
        CHECK(fmi3Terminate(c), fmi3OK);
        check_getters(c, t);
    }
    CVodeFree(&cvode);
    SUNLinSolFree(ls);
    SUNMatDestroy(a);
    N_VDestroy(x);
    N_VDestroy(atol);
    SUNContext_Free(&ctx);
    fmi3FreeInstance(c);
    return restarts;
}

int main(int argc, char **argv) {
    if (argc < 3) { fprintf(stderr, "usage: naive_me3 TOKEN square|sea [never]\n"); return 2; }
    open_loop_case = strcmp(argv[2], "square") == 0;
    int obey = !(argc > 3 && strcmp(argv[3], "never") == 0);
    static double cs[SAMPLES + 1][2], me[SAMPLES + 1][2];
    co_simulation(argv[1], cs);
    int restarts = model_exchange(argv[1], obey, me);
    if (restarts < 0) {
        printf("model exchange: CVODE failed\n");
        return 0;
    }
    double dy = 0, dp = 0;
    for (int k = 0; k <= SAMPLES; k++) {
        dy = fmax(dy, fabs(me[k][0] - cs[k][0]));
        dp = fmax(dp, fabs(me[k][1] - cs[k][1]));
    }
    printf("model exchange: %d restarts, largest difference from co-simulation %.3e m, %.3e Pa\n",
           restarts, dy, dp);
    return 0;
}
