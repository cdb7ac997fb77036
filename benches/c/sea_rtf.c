/* Real-time factor of one build's FMU binary through the FMI 2.0 C API, for `scripts/bench
 * --against REV`: loads the shared library named on the command line (so two builds run from
 * one harness, interleaved), runs one co-simulation instance with 1 ms fmi2DoStep calls and
 * reads the position after every step, as an importer does.
 *
 *   sea_rtf LIB GUID STOP_S POSITION_VR [VR=VALUE | iVR=VALUE]...   (i: an Integer variable)
 *
 * Prints "wall_s <seconds> position_m <final position>"; exit status 1 on any refused call. */
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

typedef void *Component;
typedef struct {
    void (*logger)(void *, const char *, int, const char *, const char *, ...);
    void *(*allocate)(size_t, size_t);
    void (*release)(void *);
    void *step_finished;
    void *env;
} Callbacks;

typedef Component (*Instantiate)(const char *, int, const char *, const char *, const Callbacks *,
                                 int, int);
typedef int (*Setup)(Component, int, double, double, int, double);
typedef int (*Phase)(Component);
typedef int (*SetReal)(Component, const unsigned int *, size_t, const double *);
typedef int (*SetInteger)(Component, const unsigned int *, size_t, const int *);
typedef int (*GetReal)(Component, const unsigned int *, size_t, double *);
typedef int (*DoStep)(Component, double, double, int);
typedef void (*FreeInstance)(Component);

static void quiet(void *env, const char *name, int status, const char *cat, const char *msg, ...) {
    (void)env; (void)name; (void)status; (void)cat; (void)msg;
}

static void *symbol(void *lib, const char *name) {
    void *f = dlsym(lib, name);
    if (!f) {
        fprintf(stderr, "sea_rtf: %s not exported\n", name);
        exit(1);
    }
    return f;
}

static double now_s(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

int main(int argc, char **argv) {
    if (argc < 5) {
        fprintf(stderr, "usage: sea_rtf LIB GUID STOP_S POSITION_VR [VR=VALUE | iVR=VALUE]...\n");
        return 2;
    }
    void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        fprintf(stderr, "sea_rtf: %s\n", dlerror());
        return 1;
    }
    Instantiate instantiate = (Instantiate)symbol(lib, "fmi2Instantiate");
    Setup setup = (Setup)symbol(lib, "fmi2SetupExperiment");
    Phase enter = (Phase)symbol(lib, "fmi2EnterInitializationMode");
    Phase exit_init = (Phase)symbol(lib, "fmi2ExitInitializationMode");
    SetReal set_real = (SetReal)symbol(lib, "fmi2SetReal");
    SetInteger set_integer = (SetInteger)symbol(lib, "fmi2SetInteger");
    GetReal get_real = (GetReal)symbol(lib, "fmi2GetReal");
    DoStep do_step = (DoStep)symbol(lib, "fmi2DoStep");
    FreeInstance free_instance = (FreeInstance)symbol(lib, "fmi2FreeInstance");
    Callbacks cb = {quiet, calloc, free, NULL, NULL};
    double stop = atof(argv[3]);
    unsigned int position_vr = (unsigned int)atol(argv[4]);
    Component c = instantiate("bench", 1, argv[2], "file:///tmp", &cb, 0, 0);
    if (!c || setup(c, 0, 0.0, 0.0, 0, 0.0) != 0 || enter(c) != 0) {
        fprintf(stderr, "sea_rtf: the FMU did not instantiate (GUID %s)\n", argv[2]);
        return 1;
    }
    for (int i = 5; i < argc; i++) {
        int integer = argv[i][0] == 'i';
        unsigned int vr = (unsigned int)atol(argv[i] + integer);
        const char *eq = strchr(argv[i], '=');
        double v = eq ? atof(eq + 1) : 0.0;
        int iv = (int)v;
        int status = integer ? set_integer(c, &vr, 1, &iv) : set_real(c, &vr, 1, &v);
        if (!eq || status != 0) {
            fprintf(stderr, "sea_rtf: cannot set %s\n", argv[i]);
            return 1;
        }
    }
    if (exit_init(c) != 0) return 1;
    long n = (long)(stop / 1e-3 + 0.5);
    double y = 0.0;
    double start = now_s();
    for (long k = 0; k < n; k++) {
        if (do_step(c, k * 1e-3, 1e-3, 1) != 0 || get_real(c, &position_vr, 1, &y) != 0) {
            fprintf(stderr, "sea_rtf: step %ld refused\n", k);
            return 1;
        }
    }
    double wall = now_s() - start;
    free_instance(c);
    printf("wall_s %.6f position_m %.12e\n", wall, y);
    return 0;
}
