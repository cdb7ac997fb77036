"""report.html renders in a real headless browser (Debian's chromium): a screenshot that is not
blank, and no console errors. The page must be self-contained: no file beside it is needed."""
import json
import os
import shutil
import subprocess

import pytest
from PIL import Image


def hydrowave():
    return os.environ.get("HYDROWAVE_BIN", "target/release/hydrowave")


CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


@pytest.mark.skipif(CHROMIUM is None and not os.environ.get("CI"), reason="chromium not installed")
def test_report_html_renders_in_headless_chromium(tmp_path):
    assert CHROMIUM, "scripts/test installs Debian's chromium; it is missing"
    rec = tmp_path / "rec"
    subprocess.run([hydrowave(), "synth", "--out", str(rec), "--duration", "6", "--trust",
                    "--only", "position_only_leakage"], check=True, stdout=subprocess.DEVNULL)
    out = tmp_path / "out"
    subprocess.run([hydrowave(), "diagnose", str(rec / "position_only_leakage.csv"), "--out", str(out)],
                   check=True, capture_output=True)
    report = json.loads((out / "report.json").read_text())
    # Alone in a folder of its own: every plot is embedded.
    page = tmp_path / "alone" / "report.html"
    page.parent.mkdir()
    shutil.copy(out / "report.html", page)
    shot = tmp_path / "shot.png"
    run = subprocess.run(
        [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         f"--user-data-dir={tmp_path / 'profile'}", "--enable-logging=stderr", "--v=0",
         "--window-size=1200,2400", f"--screenshot={shot}", f"file://{page}"],
        capture_output=True, text=True, timeout=120)
    assert shot.exists(), run.stderr[-2000:]
    console = [l for l in run.stderr.splitlines() if "CONSOLE" in l or "Uncaught" in l]
    assert console == [], console
    img = Image.open(shot).convert("L")
    lo, hi = img.getextrema()
    assert hi - lo > 100, "blank screenshot"
    dark = sum(img.histogram()[:128]) / (img.width * img.height)
    assert dark > 0.01, f"almost nothing drawn ({dark:.4f} dark)"
    html = page.read_text()
    assert report["verdict"] in html and "data:image/png;base64," in html
    assert "src=\"overview.png\"" not in html
