"""The closing summary of the platform checks (test_platforms.py): which platforms' libraries
were checked and how, the largest difference of a foreign run from the Linux x86-64 one, and
which platforms were not checked and why."""


def pytest_terminal_summary(terminalreporter):
    try:
        from test_platforms import REPORT, TOLERANCE
    except ImportError:
        return
    checked, skipped = REPORT["checked"], REPORT["skipped"]
    if not checked and not skipped:
        return
    tr = terminalreporter
    platforms = sorted({p for p, _ in checked})
    tr.write_sep("-", f"FMU libraries: {len(platforms)} platform directories checked")
    for p in platforms:
        hows = ", ".join(f"{how} ({n} libraries)" for (q, how), n in sorted(checked.items()) if q == p)
        diff = REPORT["max_rel_diff"].get(p)
        extra = f"; largest relative difference from Linux x86-64 {diff:.3g} (tolerance {TOLERANCE:g})" if diff is not None else ""
        tr.write_line(f"{p}: {hows}{extra}")
    for p, why in sorted(skipped.items()):
        if p not in platforms or "not run" in why:
            tr.write_line(f"{p}: NOT CHECKED: {why}")
