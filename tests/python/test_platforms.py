"""Every platform's library in every packaged FMU (`target/fmus/*.fmu`, `target/fmus/fmi3/*.fmu`),
checked before it ships.

- Static checks of each library, read from the archive: its file format and architecture
  (parsed here from the headers: ELF, PE32+, Mach-O and universal Mach-O), its exported
  symbols exactly the FMI functions of its version, its imports only the platform's C runtime
  and system libraries (no `libgcc_s_seh-1.dll` or `libwinpthread-1.dll` beside a Windows DLL,
  only `libSystem` on macOS), read with LLVM's tools.
- Runs: the C driver `tests/cross/fmu_driver.c` (a lifecycle with 1000 steps of sinusoidal
  inputs, every Real read back, FMU states got, serialized, deserialized and restored, misuse
  refused, load-unload cycles) on the Linux x86-64 library natively, on the Windows one under
  wine and on the Linux aarch64 one under qemu-user; every value of a foreign run must equal the
  native run's within TOLERANCE. macOS libraries cannot be run on this machine: only the static
  checks cover them.

A platform that this machine cannot build or run is skipped with the reason (which and why,
`pytest -rs`), and the summary at the end of the run (conftest.py) says which platforms were
checked how. The truths: the FMI standards' function lists, the Linux x86-64 run, the
restored-state runs of the same platform (bit for bit).
"""

import os
import re
import shutil
import struct
import subprocess
import sys
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import pytest

from target_paths import FMU3_DIR, FMU_DIR, ROOT, TARGET

sys.path.insert(0, str(Path(__file__).parent))
from test_fmus import FMI2_FUNCTIONS  # noqa: E402

DRIVER_C = ROOT / "tests" / "cross" / "fmu_driver.c"
WORK = TARGET / "cross-tests"
# The identifiers of the product, from the checked-in descriptions.
IDS = sorted(p.stem for p in (ROOT / "modelDescription").glob("*.xml"))

# Every function of fmi3Functions.h (the list of tests/fmi3_symbols.rs).
FMI3_FUNCTIONS = re.findall(
    r"fmi3\w+",
    (ROOT / "tests" / "fmi3_symbols.rs").read_text().split('const FMI3_FUNCTIONS: &str = "', 1)[1].split('";', 1)[0],
)
assert len(FMI3_FUNCTIONS) == 75 and len(FMI2_FUNCTIONS) == 44

# Platform directory -> (format, architecture). FMI 2.0 section 2.3 and FMI 3.0 section
# 2.5.1; `darwin64` holds a universal library (x86-64 and arm64).
PLATFORMS = {
    "2.0": {
        "linux64": ("elf", "x86_64"),
        "win64": ("pe", "x86_64"),
        "darwin64": ("macho", "universal"),
    },
    "3.0": {
        "x86_64-linux": ("elf", "x86_64"),
        "aarch64-linux": ("elf", "aarch64"),
        "x86_64-windows": ("pe", "x86_64"),
        "x86_64-darwin": ("macho", "x86_64"),
        "aarch64-darwin": ("macho", "aarch64"),
    },
}
EXTENSION = {"elf": "so", "pe": "dll", "macho": "dylib"}

# What a library may import: the C library and the dynamic loader (Linux); system DLLs that
# every Windows 10 has (the C runtime msvcrt, the Win32 API sets); libSystem (macOS).
LINUX_IMPORTS = re.compile(r"^(libc\.so\.6|libm\.so\.6|libgcc_s\.so\.1|libdl\.so\.2|libpthread\.so\.0|ld-linux-[\w-]+\.so\.\d)$")
WINDOWS_IMPORTS = re.compile(
    r"^(kernel32|msvcrt|ntdll|advapi32|bcrypt|bcryptprimitives|userenv|ws2_32|api-ms-win-[\w-]+)\.dll$", re.I
)
MACOS_IMPORTS = re.compile(r"^/usr/lib/libSystem\.B\.dylib$")

# Every value of a foreign run equals the Linux x86-64 run's within this relative tolerance
# (and ABS_TOLERANCE near zero). Measured when written (2026-12-23): every value of every FMU,
# both versions, on wine and on qemu, equal to the last bit; the summary (conftest.py) prints
# the largest difference of each run. The models call the platform's libm (MinGW-w64's on
# Windows, glibc's on Linux), which need not round every function alike, hence a tolerance
# of a few thousand ulps rather than none.
TOLERANCE = 1e-12
ABS_TOLERANCE = 1e-300

# Load-unload cycles per run, and the memory growth over them that fails (KiB): a TireRoad
# built without the unload hook grew by 1446 KiB over 200 cycles under wine (7 KiB of tables
# per load) and by 1627 KiB on Linux x86-64; with the hook by 8 and 18.
CYCLES = {"native": 200, "wine": 200, "qemu": 50}
MAX_UNLOAD_GROWTH_KIB = 512

# What the run reports, for the summary of conftest.py.
REPORT = {"checked": {}, "skipped": {}, "max_rel_diff": {}}


def note_checked(platform, how):
    REPORT["checked"].setdefault((platform, how), 0)
    REPORT["checked"][(platform, how)] += 1


def skip(platform, why):
    REPORT["skipped"][platform] = why
    pytest.skip(f"{platform}: {why}")


def fmu_path(version, identifier):
    path = (FMU_DIR if version == "2.0" else FMU3_DIR) / f"{identifier}.fmu"
    assert path.exists(), f"{path} not found: run `cargo xtask fmus` first"
    return path


def params(with_platforms):
    out = []
    for version, platforms in PLATFORMS.items():
        for identifier in IDS:
            for platform in platforms if with_platforms else [None]:
                tag = f"{version}-{identifier}" + (f"-{platform}" if platform else "")
                out.append(pytest.param(version, identifier, platform, id=tag))
    return out


def library_bytes(version, identifier, platform):
    """The platform's library in the FMU, or a skip saying that the build left it out."""
    fmt, _ = PLATFORMS[version][platform]
    entry = f"binaries/{platform}/{identifier}.{EXTENSION[fmt]}"
    with zipfile.ZipFile(fmu_path(version, identifier)) as z:
        if entry not in z.namelist():
            skip(platform, "not in the FMUs: `cargo xtask fmus` did not build it (its output says what is missing)")
        return z.read(entry)


def extracted(version, identifier, platform):
    data = library_bytes(version, identifier, platform)
    fmt, _ = PLATFORMS[version][platform]
    path = WORK / "libs" / version / platform / f"{identifier}.{EXTENSION[fmt]}"
    path.parent.mkdir(parents=True, exist_ok=True)
    if not path.exists() or path.read_bytes() != data:
        path.write_bytes(data)
    return path


# ------------------------------------------------------------------------ file headers


def header_format(data):
    """(format, architecture) read from the bytes of a shared library."""
    if data[:4] == b"\x7fELF":
        machine = struct.unpack_from("<H", data, 18)[0]
        is_dyn = struct.unpack_from("<H", data, 16)[0] == 3  # ET_DYN
        arch = {0x3E: "x86_64", 0xB7: "aarch64"}.get(machine, hex(machine))
        return ("elf" if is_dyn else "elf-not-shared", arch)
    if data[:2] == b"MZ":
        pe = struct.unpack_from("<I", data, 0x3C)[0]
        assert data[pe : pe + 4] == b"PE\0\0"
        machine, _, _, _, _, _, characteristics = struct.unpack_from("<HHIIIHH", data, pe + 4)
        magic = struct.unpack_from("<H", data, pe + 24)[0]
        is_dll = bool(characteristics & 0x2000)
        arch = {0x8664: "x86_64"}.get(machine, hex(machine))
        return ("pe" if is_dll and magic == 0x20B else "pe-not-dll64", arch)
    cpu = {0x01000007: "x86_64", 0x0100000C: "aarch64"}
    if data[:4] == b"\xcf\xfa\xed\xfe":  # MH_MAGIC_64, little-endian
        cputype, _, filetype = struct.unpack_from("<iII", data, 4)
        return ("macho" if filetype == 6 else "macho-not-dylib", cpu.get(cputype, hex(cputype)))  # MH_DYLIB
    if data[:4] == b"\xca\xfe\xba\xbe":  # FAT_MAGIC, big-endian
        n = struct.unpack_from(">I", data, 4)[0]
        archs = sorted(cpu.get(struct.unpack_from(">i", data, 8 + 20 * i)[0], "?") for i in range(n))
        return ("macho", "universal" if archs == ["aarch64", "x86_64"] else "+".join(archs))
    return ("unknown", "?")


def llvm_tool(name):
    for candidate in [name] + [f"{name}-{v}" for v in range(20, 13, -1)]:
        found = shutil.which(candidate)
        if found:
            return found
    return None


def run_tool(args):
    return subprocess.run(args, capture_output=True, text=True, check=True).stdout


def exports_and_imports(path, fmt):
    """The exported function names and the imported libraries of a library (LLVM's readers;
    every architecture of a universal Mach-O)."""
    if fmt == "elf":
        nm, readobj = llvm_tool("llvm-nm"), llvm_tool("llvm-readobj")
        if not (nm and readobj):
            skip("ELF checks", "llvm-nm and llvm-readobj not installed (Debian package llvm)")
        names = {l.split()[-1] for l in run_tool([nm, "-D", "--defined-only", path]).splitlines() if l.strip()}
        needed = re.findall(r"^\s+(\S+)$", run_tool([readobj, "--needed-libs", path]), re.M)
        return names, set(needed) - {"NeededLibraries", "["}
    if fmt == "pe":
        readobj = llvm_tool("llvm-readobj")
        if not readobj:
            skip("PE checks", "llvm-readobj not installed (Debian package llvm)")
        names = set(re.findall(r"^\s+Name: (\S+)$", run_tool([readobj, "--coff-exports", path]), re.M))
        dlls = set(re.findall(r"^\s+Name: (\S+\.dll)$", run_tool([readobj, "--coff-imports", path]), re.M | re.I))
        return names, dlls
    objdump = llvm_tool("llvm-objdump")
    if not objdump:
        skip("Mach-O checks", "llvm-objdump not installed (Debian package llvm)")
    # The export trie (what dyld resolves) of every architecture.
    trie = run_tool([objdump, "--macho", "--exports-trie", "--arch=all", path])
    names = {m.removeprefix("_") for m in re.findall(r"^0x[0-9A-Fa-f]+\s+(\S+)", trie, re.M)}
    # The libraries loaded (LC_LOAD_DYLIB and its weak and re-export forms), not the
    # library's own install name (LC_ID_DYLIB).
    headers = run_tool([objdump, "--macho", "--private-headers", "--arch=all", path])
    dylibs = set()
    for command in re.split(r"^Load command \d+$", headers, flags=re.M):
        kind = re.search(r"^\s+cmd (\S+)$", command, re.M)
        if kind and kind.group(1) in ("LC_LOAD_DYLIB", "LC_LOAD_WEAK_DYLIB", "LC_REEXPORT_DYLIB"):
            dylibs.add(re.search(r"^\s+name (\S+) \(offset", command, re.M).group(1))
    return names, dylibs


@pytest.mark.parametrize("version,identifier,platform", params(True))
def test_library_format_exports_and_imports(version, identifier, platform):
    fmt, arch = PLATFORMS[version][platform]
    data = library_bytes(version, identifier, platform)
    assert header_format(data) == (fmt, arch), f"{platform}: {header_format(data)}"
    path = extracted(version, identifier, platform)
    names, imports = exports_and_imports(path, fmt)
    expected = set(FMI2_FUNCTIONS if version == "2.0" else FMI3_FUNCTIONS)
    assert names == expected, f"missing {sorted(expected - names)}; extra {sorted(names - expected)}"
    allowed = {"elf": LINUX_IMPORTS, "pe": WINDOWS_IMPORTS, "macho": MACOS_IMPORTS}[fmt]
    assert imports and all(allowed.match(i) for i in imports), f"imports {sorted(imports)}"
    note_checked(platform, "static")


def test_every_fmu_carries_the_same_platforms():
    """Every FMU of a version has the same platform directories, Linux x86-64 among them, and
    only the standard's names."""
    for version in PLATFORMS:
        seen = {}
        for identifier in IDS:
            with zipfile.ZipFile(fmu_path(version, identifier)) as z:
                dirs = {n.split("/")[1] for n in z.namelist() if n.startswith("binaries/")}
            assert dirs <= set(PLATFORMS[version]), f"{version} {identifier}: {sorted(dirs)}"
            seen[identifier] = dirs
        assert len({frozenset(d) for d in seen.values()}) == 1, seen
        assert ("linux64" if version == "2.0" else "x86_64-linux") in next(iter(seen.values()))


# ----------------------------------------------------------------------------- the runs


def zig_cc():
    """`zig cc` from the project's venv (tools/cross-setup.sh), or None."""
    for python in [ROOT / ".venv" / "bin" / "python", Path(sys.executable)]:
        if python.exists() and subprocess.run([python, "-c", "import ziglang"], capture_output=True).returncode == 0:
            return [str(python), "-m", "ziglang", "cc"]
    zig = shutil.which("zig")
    return [zig, "cc"] if zig else None


def wine():
    for candidate in ["wine64", "wine", "/usr/lib/wine/wine64"]:
        found = shutil.which(candidate)
        if found:
            return found
    return None


def qemu():
    found = shutil.which("qemu-aarch64")
    sysroot = Path("/usr/aarch64-linux-gnu")
    return (found, sysroot) if found and (sysroot / "lib").is_dir() else None


C_FLAGS = ["-std=c99", "-O2", "-Wall", "-Werror", "-ffp-contract=off"]
_DRIVERS = {}


def driver(runner):
    """The driver built for `runner` (`native`, `wine`, `qemu`), or a skip saying why not."""
    if runner in _DRIVERS:
        return _DRIVERS[runner]
    out = WORK / "driver" / {"native": "fmu_driver", "wine": "fmu_driver.exe", "qemu": "fmu_driver-aarch64"}[runner]
    out.parent.mkdir(parents=True, exist_ok=True)
    if runner == "native":
        cmd = [shutil.which("cc") or "gcc", *C_FLAGS, "-o", str(out), str(DRIVER_C), "-ldl", "-lm"]
    elif runner == "wine":
        gcc = shutil.which("x86_64-w64-mingw32-gcc")
        if not gcc:
            skip("x86_64-windows", "not run: the MinGW-w64 compiler x86_64-w64-mingw32-gcc is not installed (tools/cross-setup.sh)")
        cmd = [gcc, *C_FLAGS, "-static", "-o", str(out), str(DRIVER_C), "-lpsapi"]
    else:
        zig = zig_cc()
        if not zig:
            skip("aarch64-linux", "not run: zig is not installed (tools/cross-setup.sh)")
        cmd = [*zig, "-target", "aarch64-linux-gnu.2.34", *C_FLAGS, "-o", str(out), str(DRIVER_C), "-ldl", "-lm"]
    env = dict(os.environ, ZIG_GLOBAL_CACHE_DIR=str(WORK / "zig-cache"))
    subprocess.run(cmd, check=True, capture_output=True, env=env)
    _DRIVERS[runner] = out
    return out


def runner_command(runner):
    if runner == "native":
        return [], {}
    if runner == "wine":
        w = wine()
        if not w:
            skip("x86_64-windows", "not run: wine64 is not installed (tools/cross-setup.sh)")
        prefix = WORK / "wineprefix"
        return [w], {"WINEPREFIX": str(prefix), "WINEDEBUG": "-all", "WINEDLLOVERRIDES": "mscoree,mshtml="}
    q = qemu()
    if not q:
        skip("aarch64-linux", "not run: qemu-aarch64 (qemu-user) or the arm64 C library (libc6-arm64-cross) is not installed (tools/cross-setup.sh)")
    return [q[0], "-L", str(q[1])], {}


def variables(version, identifier):
    """(token, step, Real input references, every Real reference) from the packaged
    description."""
    with zipfile.ZipFile(fmu_path(version, identifier)) as z:
        md = ET.fromstring(z.read("modelDescription.xml"))
    step = md.find("DefaultExperiment").get("stepSize")
    if version == "2.0":
        token = md.get("guid")
        reals = [v for v in md.iter("ScalarVariable") if v.find("Real") is not None]
    else:
        token = md.get("instantiationToken")
        reals = [v for v in md.find("ModelVariables") if v.tag == "Float64"]
    inputs = [v.get("valueReference") for v in reals if v.get("causality") == "input"]
    return token, step, inputs, [v.get("valueReference") for v in reals]


def run_driver(version, identifier, platform, runner):
    token, step, inputs, reals = variables(version, identifier)
    exe = driver(runner)
    prefix, env = runner_command(runner)
    lib = extracted(version, identifier, platform)
    lib_arg = "Z:" + str(lib).replace("/", "\\") if runner == "wine" else str(lib)
    args = [version[0], lib_arg, token, step, ",".join(inputs) or "-", ",".join(reals), str(CYCLES[runner])]
    run = subprocess.run(
        [*prefix, str(exe), *args], capture_output=True, text=True, timeout=600, env=dict(os.environ, **env)
    )
    out = run.stdout.replace("\r", "")
    assert run.returncode == 0 and out.endswith("done\n"), f"{platform} {runner}: exit {run.returncode}\n{out[-2000:]}\n{run.stderr[-2000:]}"
    return out


_NATIVE = {}


def native_run(version, identifier):
    key = (version, identifier)
    if key not in _NATIVE:
        linux = "linux64" if version == "2.0" else "x86_64-linux"
        _NATIVE[key] = run_driver(version, identifier, linux, "native")
    return _NATIVE[key]


def parse(out):
    lines = [l.split() for l in out.splitlines()]
    values = [(l[0], l[1], [float(x) for x in l[2:]]) for l in lines if l[0] in ("initial", "values")]
    facts = {l[0] if l[0] != "misuse" else f"misuse {l[1]}": l[-1] for l in lines if l[0] not in ("initial", "values")}
    return values, facts


def check_run(out, platform, runner):
    """What every run must show by itself: restored states equal bit for bit, misuse refused
    with fmi2Error/fmi3Error, memory flat over the load-unload cycles."""
    _, facts = parse(out)
    assert facts["restored_equal"] == "1" and facts["state_equal"] == "1", out[-500:]
    refused = [k for k in facts if k.startswith("misuse ") and k != "misuse step_after_errors"]
    assert len(refused) >= 5 and all(facts[k] == "3" for k in refused), {k: facts[k] for k in refused}
    # Each refusal leaves the instance in the Error state; restored to the state saved
    # before them, a correct step succeeds.
    assert facts["misuse step_after_errors"] == "0"
    growth = float(facts["unload_growth_kib"])
    assert growth <= MAX_UNLOAD_GROWTH_KIB, f"{platform} {runner}: {growth} KiB more over {CYCLES[runner]} unloads"
    return facts


@pytest.mark.parametrize("version,identifier", [p.values[:2] for p in params(False)], ids=[p.id for p in params(False)])
def test_linux_x86_64_lifecycle(version, identifier):
    linux = "linux64" if version == "2.0" else "x86_64-linux"
    check_run(native_run(version, identifier), linux, "native")
    note_checked(linux, "run natively")


FOREIGN = [("x86_64-windows", "win64", "wine"), ("aarch64-linux", None, "qemu")]


@pytest.mark.parametrize(
    "version,identifier,platform,runner",
    [
        pytest.param(v, i, (p3 if v == "3.0" else p2), r, id=f"{v}-{i}-{p3}")
        for (p3, p2, r) in FOREIGN
        for v in PLATFORMS
        for i in IDS
        if (p3 if v == "3.0" else p2)
    ],
)
def test_foreign_lifecycle_equals_linux(version, identifier, platform, runner):
    out = run_driver(version, identifier, platform, runner)
    facts = check_run(out, platform, runner)
    native_values, native_facts = parse(native_run(version, identifier))
    values, _ = parse(out)
    assert [v[:2] for v in values] == [v[:2] for v in native_values]
    worst = 0.0
    for (what, k, got), (_, _, want) in zip(values, native_values):
        assert len(got) == len(want)
        for j, (a, b) in enumerate(zip(got, want)):
            diff = abs(a - b)
            scale = max(abs(a), abs(b))
            rel = diff / scale if scale > 0 else 0.0
            worst = max(worst, rel)
            assert diff <= TOLERANCE * scale + ABS_TOLERANCE, (
                f"{platform}: {what} {k}, value {j}: {a!r} vs Linux x86-64 {b!r} (relative {rel:.3g})"
            )
    misuse = {k: v for k, v in facts.items() if k.startswith("misuse")}
    assert misuse == {k: v for k, v in native_facts.items() if k.startswith("misuse")}
    REPORT["max_rel_diff"][platform] = max(REPORT["max_rel_diff"].get(platform, 0.0), worst)
    note_checked(platform, f"run under {runner}")
