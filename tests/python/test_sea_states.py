"""Sea states: the synthesised JONSWAP elevation has the requested Hm0 and spectrum, the formula
agrees with an independent implementation (MHKiT), and the FMU warns when the scaled sea asks for
more than the rig can do."""
import os
import subprocess

import numpy as np
import pytest
from scipy import signal, stats

HS, TP = 1.5, 8.0


def hydrowave():
    return os.environ.get("HYDROWAVE_BIN", "target/release/hydrowave")


def synthesize(tmp_path, gamma, seed, duration=10800.0, dt=0.25):
    sea, spec = tmp_path / f"sea_{gamma}_{seed}.csv", tmp_path / f"spec_{gamma}.csv"
    subprocess.run([hydrowave(), "sea", "--hs", str(HS), "--tp", str(TP), "--gamma", str(gamma), "--seed", str(seed),
                    "--duration", str(duration), "--dt", str(dt), "--full-scale", "--out", str(sea), "--spectrum-out", str(spec)],
                   check=True, stdout=subprocess.DEVNULL)
    return (np.genfromtxt(sea, delimiter=",", names=True), np.genfromtxt(spec, delimiter=",", names=True))


@pytest.mark.parametrize("gamma,seed", [(3.3, 1), (3.3, 7), (1.0, 3)])
def test_hm0_is_the_requested_significant_height(tmp_path, gamma, seed):
    sea, _ = synthesize(tmp_path, gamma, seed)
    hm0 = 4.0 * np.std(sea["elevation"])
    print(f"gamma {gamma}, seed {seed}: Hm0 {hm0:.4f} m for Hs {HS} m ({100 * (hm0 / HS - 1):+.2f} %)")
    assert abs(hm0 / HS - 1.0) < 0.02


def expected_welch(f_formula, s_formula, f_bins, nperseg, fs):
    """What Welch's estimate of the formula spectrum should give: the formula smoothed by the Hann
    window's spectral kernel (the window's bias), evaluated at the estimate's bins."""
    w = signal.windows.hann(nperseg, sym=False)
    df = np.diff(f_formula).mean()
    offsets = np.arange(-8 * fs / nperseg, 8 * fs / nperseg + df / 2, df)
    n = np.arange(nperseg)
    kernel = np.abs(np.exp(-2j * np.pi * np.outer(offsets, n) / fs) @ w) ** 2
    kernel /= kernel.sum()
    smooth = np.convolve(s_formula, kernel[::-1], mode="same")
    return np.interp(f_bins, f_formula, smooth)


@pytest.mark.parametrize("gamma", [3.3, 1.0])
def test_welch_spectrum_matches_jonswap_within_its_confidence_band(tmp_path, gamma):
    sea, spec = synthesize(tmp_path, gamma, 11)
    fs, nperseg = 4.0, 512
    f, pxx = signal.welch(sea["elevation"], fs=fs, window="hann", nperseg=nperseg, noverlap=nperseg // 2)
    band = (f >= 0.6 / TP) & (f <= 3.0 / TP)
    expected = expected_welch(spec["frequency"], spec["density"], f[band], nperseg, fs)
    # Equivalent degrees of freedom of Welch with a Hann window at 50 % overlap (Welch 1967).
    k = (len(sea) - nperseg) // (nperseg // 2) + 1
    dof = 2 * k * 0.947
    lo, hi = stats.chi2.ppf([0.005, 0.995], dof) / dof
    ratio = pxx[band] / expected
    outside = np.mean((ratio < lo) | (ratio > hi))
    print(f"gamma {gamma}: {band.sum()} bins, 99 % band [{lo:.3f}, {hi:.3f}], ratio {ratio.min():.3f}..{ratio.max():.3f},"
          f" {100 * outside:.1f} % outside")
    assert outside <= 0.05


def test_formula_agrees_with_mhkit(tmp_path):
    from mhkit.wave.resource import jonswap_spectrum

    for gamma in (3.3, 1.0, 2.0):
        _, spec = synthesize(tmp_path, gamma, 1, duration=10.0)
        ref = np.asarray(jonswap_spectrum(spec["frequency"].copy(), TP, HS, gamma=gamma)).ravel()
        rel = np.max(np.abs(spec["density"] - ref)) / np.max(ref)
        print(f"gamma {gamma}: max |S - S_mhkit| / max S = {rel:.2e}")
        assert rel < 1e-9


def test_fmu_warns_when_the_scaled_sea_is_beyond_the_rig(rig_factory):
    rig = rig_factory(name="big", params={"reference.kind": 3, "wave.height": 1.5, "wave.period": 8.0})
    rig.slave.setDebugLogging(True, ["logStatusWarning"])
    for _ in range(20000):
        rig.step(1e-3)
    warnings = [m for _, cat, m in rig.messages if "m/s" in m and "cannot follow" in m]
    print(warnings[:2])
    assert warnings, rig.messages[:5]
    calm = rig_factory(name="calm", params={"reference.kind": 3, "wave.height": 0.4, "wave.period": 8.0})
    calm.slave.setDebugLogging(True, ["logStatusWarning"])
    for _ in range(20000):
        calm.step(1e-3)
    assert not [m for _, _, m in calm.messages if "cannot follow" in m or "beyond the stroke" in m]
