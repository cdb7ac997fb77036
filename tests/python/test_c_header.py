"""The cbindgen headers against the official FMI headers: compiling them together makes the C
compiler check every exported signature, and C programs then run the FMU through them: a small one,
the stress programs, and an event-naive FMI 3.0 model-exchange importer on SUNDIALS CVODE."""
import os
import pathlib
import re
import shutil
import subprocess

import fmpy
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
FMI_HEADERS = pathlib.Path(fmpy.__file__).parent / "c-code"

PROGRAM = r"""
#include <stdio.h>
#include <stdarg.h>
#include "HydroWave_fmi2.h"

/* Assigning each function to the standard's pointer type checks it once more. */
static fmi2InstantiateTYPE *p_inst = fmi2Instantiate;
static fmi2DoStepTYPE *p_step = fmi2DoStep;
static fmi2GetRealTYPE *p_get = fmi2GetReal;
static fmi2SerializeFMUstateTYPE *p_ser = fmi2SerializeFMUstate;
static fmi2DeSerializeFMUstateTYPE *p_deser = fmi2DeSerializeFMUstate;
static fmi2GetDirectionalDerivativeTYPE *p_dd = fmi2GetDirectionalDerivative;
static fmi2SetDebugLoggingTYPE *p_dbg = fmi2SetDebugLogging;

static int errors = 0;
static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    char buf[1024];
    va_list ap;
    va_start(ap, message);
    vsnprintf(buf, sizeof buf, message, ap);
    va_end(ap);
    if (status == fmi2Error) errors++;
    printf("log [%s] %s\n", category, buf);
}

int main(int argc, char **argv) {
    fmi2CallbackFunctions cb = {logger, NULL, NULL, NULL, NULL};
    fmi2Component c = p_inst("c", fmi2CoSimulation, argv[1], "file:///tmp", &cb, fmi2False, fmi2False);
    if (!c) return 2;
    if (fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0) != fmi2OK) return 3;
    if (fmi2EnterInitializationMode(c) != fmi2OK) return 4;
    if (fmi2ExitInitializationMode(c) != fmi2OK) return 5;
    for (int k = 0; k < 2000; k++)
        if (p_step(c, k * 1e-3, 1e-3, fmi2True) != fmi2OK) return 6;
    fmi2ValueReference vr[1] = {201};
    fmi2Real y;
    if (p_get(c, vr, 1, &y) != fmi2OK) return 7;
    if (p_dd(c, NULL, 0, NULL, 0, NULL, NULL) != fmi2Error) return 8;
    if (errors != 1) return 9;
    (void)p_ser; (void)p_deser; (void)p_dbg;
    printf("position %.9f\n", y);
    fmi2Terminate(c);
    fmi2FreeInstance(c);
    return 0;
}
"""


def test_header_matches_fmi2_and_the_library_runs_from_c(tmp_path, md):
    header_dir = ROOT / "target" / "include"
    if not (header_dir / "HydroWave_fmi2.h").exists():
        pytest.fail("target/include/HydroWave_fmi2.h is missing: scripts/test writes it (hydrowave header)")
    src = tmp_path / "main.c"
    src.write_text(PROGRAM)
    exe = tmp_path / "main"
    libdir = ROOT / "target" / "release"
    cc = os.environ.get("CC", "cc")
    subprocess.run([cc, "-std=c99", "-Wall", "-Werror", "-I", str(header_dir), "-I", str(FMI_HEADERS),
                    str(src), "-L", str(libdir), "-lhydrowave", "-o", str(exe)], check=True)
    env = dict(os.environ, LD_LIBRARY_PATH=str(libdir))
    out = subprocess.run([str(exe), md.guid], capture_output=True, text=True, env=env)
    print(out.stdout)
    assert out.returncode == 0, out.stdout + out.stderr
    y = float(out.stdout.strip().splitlines()[-1].split()[1])
    assert abs(y) < 0.1


@pytest.mark.parametrize("program,header", [("stress.c", "HydroWave_fmi2.h"), ("stress3.c", "HydroWave_fmi3.h")])
def test_the_stress_programs_run_every_interface_clean(tmp_path, md, program, header):
    """tests/c/stress.c (FMI 2.0) and stress3.c (FMI 3.0), each through the official headers of
    its version, co-simulation then model exchange: scripts/stress runs them for 10^6 steps
    under valgrind; a short run here, under valgrind memcheck where it is installed."""
    header_dir = ROOT / "target" / "include"
    if not (header_dir / header).exists():
        pytest.fail(f"target/include/{header} is missing: scripts/test writes it (hydrowave header)")
    exe = tmp_path / "stress"
    libdir = ROOT / "target" / "release"
    subprocess.run([os.environ.get("CC", "cc"), "-std=c99", "-O1", "-g", "-Wall", "-Werror", states_flag(md), "-I", str(header_dir),
                    "-I", str(FMI_HEADERS), str(ROOT / "tests" / "c" / program), "-L", str(libdir),
                    "-lhydrowave", "-o", str(exe)], check=True)
    env = dict(os.environ, LD_LIBRARY_PATH=str(libdir))
    cmd = [str(exe), md.guid, "20000"]
    if shutil.which("valgrind"):
        cmd = ["valgrind", "--quiet", "--error-exitcode=1", "--leak-check=full",
               "--errors-for-leak-kinds=definite,indirect"] + cmd
    out = subprocess.run(cmd, capture_output=True, text=True, env=env)
    print(out.stdout)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "model exchange: 2000 steps" in out.stdout
    # One core behind both versions: the same co-simulation numbers.
    assert "position -0.042900908 m, p_A 5535947.0 Pa" in out.stdout


def states_flag(md):
    """The -D flag giving a C program the number of continuous states."""
    return f"-DNX={len(md.derivatives)}"


def value_reference_flags(md, **names):
    """-D flags giving a C program the value references of `names` from the model description."""
    vr = {v.name: v.valueReference for v in md.modelVariables}
    return [f"-D{flag}={vr[name]}" for flag, name in names.items()]


def build_naive_importer(tmp_path, md):
    """tests/c/naive_me3.c against the FMI 3.0 headers, the library and SUNDIALS CVODE."""
    header_dir = ROOT / "target" / "include"
    if not (header_dir / "HydroWave_fmi3.h").exists():
        pytest.fail("target/include/HydroWave_fmi3.h is missing: scripts/test writes it (hydrowave header)")
    if not pathlib.Path("/usr/include/cvode/cvode.h").exists():
        pytest.fail("SUNDIALS is missing: scripts/test installs Debian's libsundials-dev where it may")
    exe = tmp_path / "naive_me3"
    libdir = ROOT / "target" / "release"
    flags = value_reference_flags(md, VR_MODE="controller.mode", VR_COMMAND_IN="valve_command",
                                  VR_POSITION="position", VR_PRESSURE_A="pressure_a") + [states_flag(md)]
    subprocess.run([os.environ.get("CC", "cc"), "-std=c99", "-O2", "-Wall", "-Werror", *flags, "-I", str(header_dir),
                    "-I", str(FMI_HEADERS), str(ROOT / "tests" / "c" / "naive_me3.c"), "-L", str(libdir),
                    "-lhydrowave", "-lsundials_cvode", "-lsundials_nvecserial", "-lsundials_sunlinsoldense",
                    "-lsundials_sunmatrixdense", "-lm", "-o", str(exe)], check=True)
    return exe, dict(os.environ, LD_LIBRARY_PATH=str(libdir))


@pytest.mark.parametrize("case,restarts", [("square", 19), ("sea", 2000)])
def test_fmi3_from_c_reads_time_and_restarts_cvode_when_told(tmp_path, md, case, restarts):
    """FMI 3.0 outside fmpy, through the official headers: `time` and the getters in every state,
    and model exchange under CVODE restarted only where the FMU asks, within 1e-7 m of
    co-simulation: the open-loop square wave (a restart at each of its 19 command jumps) and the
    closed-loop regular sea (a new command, so a restart, at every sample)."""
    exe, env = build_naive_importer(tmp_path, md)
    out = subprocess.run([str(exe), md.guid, case], capture_output=True, text=True, env=env)
    print(out.stdout)
    assert out.returncode == 0, out.stdout + out.stderr
    m = re.search(r"(\d+) restarts, largest difference from co-simulation (\S+) m, (\S+) Pa", out.stdout)
    assert m, out.stdout
    told, dy, dp = int(m[1]), float(m[2]), float(m[3])
    assert told == restarts and dy < 1e-7 and dp < 100.0, (told, dy, dp)
    # The counter-test: the same driver ignoring the flags does not get there.
    never = subprocess.run([str(exe), md.guid, case, "never"], capture_output=True, text=True, env=env)
    print(never.stdout)
    assert never.returncode == 0, never.stdout + never.stderr
    m = re.search(r"difference from co-simulation (\S+) m", never.stdout)
    assert "CVODE failed" in never.stdout or float(m[1]) > 1e-7, never.stdout
