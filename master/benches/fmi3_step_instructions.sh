#!/usr/bin/env bash
# Instructions per doStep through the FMI 3.0 and the FMI 2.0 C API, per component, with
# callgrind (deterministic, unlike wall time on a loaded machine): the fmi3_step bench
# binary runs N1 and N2 steps of one instance (FMI3_STEP_COUNT, see fmi3_step.rs); the
# difference of the two totals over N2 - N1 is the cost of one step, loading and
# instantiation cancelled. Prints: component, 2.0 and 3.0 instructions per step, ratio.
# Needs valgrind and the FMUs of `cargo xtask fmus`. Usage: fmi3_step_instructions.sh [Id ...]
set -euo pipefail
cd "$(dirname "$0")/../.."
N1=${N1:-1000}
N2=${N2:-6000}
bin=$(cargo bench -p cosim --bench fmi3_step --no-run --message-format=json 2>/dev/null |
  python3 -c 'import json,sys
for l in sys.stdin:
    m = json.loads(l)
    if m.get("reason") == "compiler-artifact" and m["target"]["name"] == "fmi3_step" and m.get("executable"):
        print(m["executable"])')
ids=("$@")
# Default: every FMU of the product, one checked-in description each.
[ ${#ids[@]} -gt 0 ] || ids=($(cd modelDescription/fmi3 && ls -- *.xml | sed 's/\.xml$//'))
ir() { # id version steps -> total instructions
  FMI3_STEP_COUNT="$1:$2:$3" valgrind --tool=callgrind --callgrind-out-file=/dev/null "$bin" 2>&1 |
    sed -n 's/.*Collected : \([0-9]*\).*/\1/p'
}
printf '%-26s %12s %12s %7s\n' component fmi2/step fmi3/step ratio
for id in "${ids[@]}"; do
  a1=$(ir "$id" 2.0 $N1); a2=$(ir "$id" 2.0 $N2)
  b1=$(ir "$id" 3.0 $N1); b2=$(ir "$id" 3.0 $N2)
  python3 -c "a=($a2-$a1)/($N2-$N1); b=($b2-$b1)/($N2-$N1); print(f'{\"$id\":<26} {a:12.0f} {b:12.0f} {b/a:7.3f}')"
done
