"""The packaged FMU ships a stripped library: the whole package stays under 1 MB (the FMI
project's reference FMUs are tens to hundreds of kB)."""
import os
import zipfile


def test_packaged_fmu_is_under_one_megabyte():
    fmu = os.environ.get("HYDROWAVE_FMU", "target/fmu/HydroWave.fmu")
    size = os.path.getsize(fmu)
    print(f"{fmu}: {size / 1024:.0f} KiB")
    assert size < 1_000_000, f"{size} bytes"
    with zipfile.ZipFile(fmu) as z:
        libs = [i for i in z.infolist() if i.filename.startswith("binaries/")]
        assert libs and all(i.file_size < 2_000_000 for i in libs), [(i.filename, i.file_size) for i in libs]
