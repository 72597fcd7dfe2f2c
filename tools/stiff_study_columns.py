"""The study columns of the stiff components at three integrator settings, side by side.

The stiff variants (TunableDamper 5, 6 and HydroPneumaticSuspension 4, 5) changed their
default method and tolerance after the work-precision study of
docs/stiff-integrator-choice.md: ROS34PW2 at rtol 1e-4 before (both components), now RODAS4
at 3e-4 with the absolute tolerance capped at 1e-4 (damper; the diagram alone gave 1e-2, which
these columns showed too loose for Fig. 4.15) and ROS3 at 1e-3 (strut). Every study of chapters 4 and 6 that runs one of
these variants is run here

* `old`: the FMUs built with the former method (ROS34PW2) at rtol 1e-4,
* `new`: the FMUs of the tree at their default settings (no tolerance given),
* `ref`: the ROS34PW2 FMUs at rtol 1e-10 (the reference of the work-precision study),

with the grid restricted to the stiff variants (the others are algebraic or integrate with
fixed steps: the tolerance does not reach them) and no plots, and every reduced quantity of
`old` and `new` is compared with `ref`. A column's deviation is `|x - x_ref| / |x_ref|` for
each row, except for signed means and final values, which cross or sit near zero: there it is
`|x - x_ref| / max |x_ref|` over the column. The accuracy rule is 1e-3. A frequency sweep's
row counts periods until its amplitudes change by less than the sweep's settling tolerance
(1e-3); rows that settled after another number of periods than the reference's carry that
tolerance too, so the tables also give the deviation over the rows with the same periods.

    .venv/bin/python tools/stiff_study_columns.py --build-old     # builds the ROS34PW2 FMUs first
    .venv/bin/python tools/stiff_study_columns.py                 # reuses target/stiff-old-fmus and
                                                                  # the CSVs of target/stiff-study-columns

Needs `target/release/cosim` and `target/fmus` (`cargo xtask fmus`). `--build-old` patches the
two `DEFAULT_METHOD` constants to ROS34PW2 in the working tree, builds the two FMU crates,
packages their libraries into copies of target/fmus/{TunableDamper,HydroPneumaticSuspension}.fmu
under target/stiff-old-fmus, then restores the files and rebuilds the crates. Writes
docs/stiff-study-columns.csv (every value side by side) and prints the Markdown summary table of
docs/stiff-integrator-choice.md.
"""

import argparse
import csv
import json
import math
import pathlib
import shutil
import subprocess
import sys
import tempfile
import time
import zipfile

ROOT = pathlib.Path(__file__).resolve().parents[1]
TARGET = ROOT / "target"
OLD_DIR = TARGET / "stiff-old-fmus"
CRATES = {"TunableDamper": "fmu-tunable-damper", "HydroPneumaticSuspension": "fmu-hydropneumatic-suspension"}
CONSTANTS = {
    ROOT / "src/physics/relief_damper/mod.rs":
        ("pub const DEFAULT_METHOD: super::stiff::StiffMethod = super::stiff::StiffMethod::Rodas4;",
         "pub const DEFAULT_METHOD: super::stiff::StiffMethod = super::stiff::StiffMethod::Ros34Pw2;"),
    ROOT / "src/components/hydropneumatic.rs":
        ("pub const DEFAULT_METHOD: StiffMethod = StiffMethod::Ros3;",
         "pub const DEFAULT_METHOD: StiffMethod = StiffMethod::Ros34Pw2;"),
}
# The studies of chapters 4 and 6 that run a stiff variant, and which grid values are stiff.
STUDIES = [
    "fig4_3_damper_loops", "fig4_6_loops_bulk_modulus", "fig4_7_loops_bulk_modulus",
    "fig4_8_loops_bulk_modulus", "fig4_9_gas_spring_loops", "fig4_10_gas_spring_loops",
    "fig4_15_transmissibility", "fig4_20_transmissibility_bulk_modulus",
    "fig4_22_transmissibility_tuning", "fig4_25_shock", "fig4_28_shock_bulk_modulus",
    "fig6_8_roll_steady_turn", "fig6_17_roll_right_step", "fig6_30_roll_right_harmonic",
    "fig6_37_roll_harmonic_tuning",
]
STIFF_VALUES = {"damper.damper_model": {5, 6}, "struts.suspension_model": {4, 5}}
SETTINGS = {"old": 1e-4, "new": None, "ref": 1e-10}
SIGNED = ("mean", "final")


def build_old():
    """ROS34PW2 builds of the two stiff FMUs in OLD_DIR (see the module doc)."""
    saved = {p: p.read_text() for p in CONSTANTS}
    cargo = ["nice", "-n", "10", "cargo", "build", "--release"] + sum((["-p", c] for c in CRATES.values()), [])
    try:
        for p, (new, old) in CONSTANTS.items():
            text = saved[p]
            if text.count(new) != 1:
                sys.exit(f"{p}: the default-method line was not found once: {new}")
            p.write_text(text.replace(new, old))
        subprocess.run(cargo, cwd=ROOT, check=True)
        OLD_DIR.mkdir(parents=True, exist_ok=True)
        for ident in CRATES:
            src = TARGET / "fmus" / f"{ident}.fmu"
            lib = TARGET / "release" / f"lib{ident}.so"
            with zipfile.ZipFile(src) as zin, zipfile.ZipFile(OLD_DIR / f"{ident}.fmu", "w", zipfile.ZIP_DEFLATED) as zout:
                for item in zin.infolist():
                    data = lib.read_bytes() if item.filename == f"binaries/linux64/{ident}.so" else zin.read(item)
                    zout.writestr(item, data)
    finally:
        for p, text in saved.items():
            p.write_text(text)
    subprocess.run(cargo, cwd=ROOT, check=True)


def prepare(study_name, setting, work):
    """The study and its system for one setting, in `work`; returns the study path."""
    study_path = ROOT / "examples/studies" / f"{study_name}.json"
    study = json.loads(study_path.read_text())
    system_path = (study_path.parent / study["system"]).resolve()
    system = json.loads(system_path.read_text())
    for comp in system["components"]:
        ident = comp["fmu"]
        if ident.endswith(".fmu"):
            continue
        fmu_dir = OLD_DIR if (setting != "new" and ident in CRATES) else TARGET / "fmus"
        comp["fmu"] = str(fmu_dir / f"{ident}.fmu")
    exp = system.setdefault("experiment", {})
    exp.pop("tolerance", None)
    if SETTINGS[setting] is not None:
        exp["tolerance"] = SETTINGS[setting]
    system.pop("recording", None)
    sys_out = work / f"{study_name}.{setting}.system.json"
    sys_out.write_text(json.dumps(system, indent=1))
    for axis in study.get("grid", []):
        keep = STIFF_VALUES.get(axis["parameter"])
        if keep and isinstance(axis["values"], list):
            idx = [i for i, v in enumerate(axis["values"]) if v in keep]
            axis["values"] = [axis["values"][i] for i in idx]
            if "labels" in axis:
                axis["labels"] = [axis["labels"][i] for i in idx]
    study["system"] = str(sys_out)
    study["csv"] = str(work / f"{study_name}.{setting}.csv")
    study["plots"] = []
    study["analysis"].pop("histories", None)
    out = work / f"{study_name}.{setting}.study.json"
    out.write_text(json.dumps(study, indent=1))
    return out, pathlib.Path(study["csv"])


def read(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def number(s):
    try:
        return float(s)
    except (TypeError, ValueError):
        return None


def compare(rows, ref, grid_cols, same_periods=False):
    """Per column: the largest deviation of `rows` from `ref` and the row where it is; with
    `same_periods`, over the rows of a frequency sweep that settled after as many periods as
    the reference's (elsewhere the settling test's own tolerance, 1e-3, is in the deviation)."""
    if same_periods:
        keep = [i for i, (r, q) in enumerate(zip(rows, ref)) if r.get("periods") == q.get("periods")]
        rows, ref = [rows[i] for i in keep], [ref[i] for i in keep]
        if not ref:
            return {}
    out = {}
    for col in ref[0]:
        if col in grid_cols or col in ("periods", "settled", "error"):
            continue
        vals = [number(r[col]) for r in ref]
        if any(v is None for v in vals):
            continue
        scale = max(abs(v) for v in vals)
        worst = (0.0, None)
        for i, (r, v) in enumerate(zip(rows, vals)):
            x = number(r[col])
            if x is None:
                worst = (math.inf, i)
                break
            denom = scale if any(k in col for k in SIGNED) else abs(v)
            d = abs(x - v) / denom if denom > 0 else (0.0 if x == v else math.inf)
            if d > worst[0] or worst[1] is None:
                worst = (d, i)
        out[col] = worst
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--build-old", action="store_true", help="build the ROS34PW2 FMUs first")
    ap.add_argument("--rerun", action="store_true", help="run again the studies whose CSV is in --work")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--studies", nargs="*", default=STUDIES)
    ap.add_argument("--settings", nargs="*", default=list(SETTINGS))
    ap.add_argument("--work", type=pathlib.Path, default=TARGET / "stiff-study-columns")
    ap.add_argument("--csv", type=pathlib.Path, default=ROOT / "docs/stiff-study-columns.csv")
    args = ap.parse_args()
    if args.build_old:
        build_old()
        args.rerun = True  # new FMUs: no result of an earlier invocation is kept
    cosim = TARGET / "release" / "cosim"
    for p in [cosim] + [OLD_DIR / f"{i}.fmu" for i in CRATES]:
        if not p.is_file():
            sys.exit(f"{p} missing (`cargo build --release -p cosim`, `--build-old`)")
    args.work.mkdir(parents=True, exist_ok=True)
    for name in args.studies:
        for setting in args.settings:
            study, out = prepare(name, setting, args.work)
            if out.is_file() and not args.rerun:
                continue  # kept from an earlier invocation (--rerun runs it again)
            t0 = time.time()
            res = subprocess.run([str(cosim), "study", str(study), "--quiet", "--threads", str(args.threads)],
                                 cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
            print(f"{name} {setting}: {time.time() - t0:.0f} s, exit {res.returncode}", file=sys.stderr, flush=True)
            if res.returncode != 0:
                print(res.stderr[-2000:], file=sys.stderr)
    # Side by side, and the summary.
    table, summary = [], []
    for name in args.studies:
        paths = {s: args.work / f"{name}.{s}.csv" for s in SETTINGS}
        if not all(p.is_file() for p in paths.values()):
            continue
        data = {s: read(p) for s, p in paths.items()}
        study = json.loads((ROOT / "examples/studies" / f"{name}.json").read_text())
        grid_cols = {g["parameter"] for g in study.get("grid", [])}
        for g in study.get("grid", []):
            grid_cols.update(g.get("also", []))
        if study["analysis"]["type"] == "frequency":
            grid_cols.add(study["analysis"]["parameter"])
        dev = {s: compare(data[s], data["ref"], grid_cols) for s in ("old", "new")}
        same = {s: compare(data[s], data["ref"], grid_cols, True) for s in ("old", "new")}
        for i, r in enumerate(data["ref"]):
            for col in dev["old"]:
                grid = [f"{c}={r[c]}" for c in sorted(grid_cols) if c in r][:3]
                table.append([name, i] + grid + [""] * (3 - len(grid))
                             + [col, data["old"][i][col], data["new"][i][col], r[col]])
        errors = {s: sum(1 for r in data[s] if r.get("error")) for s in SETTINGS}
        periods = {s: [r.get("periods") for r in data[s]] for s in SETTINGS}
        for col in dev["old"]:
            (do, io), (dn, inn) = dev["old"][col], dev["new"][col]
            so, sn = (same[s].get(col, (math.nan, None))[0] for s in ("old", "new"))
            summary.append((name, col, len(data["ref"]), do, dn, so, sn, errors,
                            sum(a != b for a, b in zip(periods["old"], periods["ref"])),
                            sum(a != b for a, b in zip(periods["new"], periods["ref"]))))
    with open(args.csv, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["study", "row", "grid_1", "grid_2", "grid_3", "quantity", "old (ROS34PW2 1e-4)",
                    "new (default)", "ref (ROS34PW2 1e-10)"])
        w.writerows(table)
    print("| study | quantity | rows | old | new | old, same periods | new, same periods |")
    print("|---|---|---|---|---|---|---|")
    flag = lambda d: f"{d:.1e}" + (" **> 1e-3**" if d > 1e-3 else "")
    for name, col, n, do, dn, so, sn, errors, po, pn in summary:
        print(f"| {name} | {col} | {n} | {flag(do)} | {flag(dn)} | {flag(so)} | {flag(sn)} |")
    worst = {}
    for name, col, n, do, dn, so, sn, errors, po, pn in summary:
        w = worst.setdefault(name, [0.0, 0.0, 0.0, 0.0, errors, po, pn, n])
        for k, d in enumerate((do, dn, so, sn)):
            w[k] = max(w[k], d) if not math.isnan(d) else w[k]
    print()
    print("| study | rows | old (ROS34PW2 1e-4) | new (default) | old, same periods | new, same periods | "
          "rows settled after other periods than ref, old/new | failed runs old/new/ref |")
    print("|---|---|---|---|---|---|---|---|")
    for name, (do, dn, so, sn, errors, po, pn, n) in worst.items():
        print(f"| {name} | {n} | {flag(do)} | {flag(dn)} | {flag(so)} | {flag(sn)} | {po}/{pn} | "
              f"{errors['old']}/{errors['new']}/{errors['ref']} |")


if __name__ == "__main__":
    main()
