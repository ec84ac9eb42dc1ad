#!/usr/bin/env bash
# Regenerate the figures shown in the documentation (needs the plot extra: pip install '.[plot]').
set -euo pipefail
cd "$(dirname "$0")/.."
hydrocreep critical-line --spec configs/light-rotor.yaml --plot docs/critical-line.png > /dev/null
hydrocreep nameplate configs/prototype.yaml --plot docs/nameplate.png > /dev/null
hydrocreep sweep configs/light-rotor.yaml --param transformer.rotor_inertia \
    --range "1e-4 kg*m^2..1 kg*m^2" --log --points 200 --plot docs/sweep-inertia.png > /dev/null
hydrocreep sweep configs/prototype.yaml --param load_flow --range "1 L/min..60 L/min" --points 400 \
    --param2 supply_pressure --range2 "5 MPa..30 MPa" --points2 200 --plot docs/creep-map.png > /dev/null
hydrocreep simulate configs/prototype.yaml --cavitation ignore --duration 0.5s --plot docs/stick-slip.png > /dev/null
# the creep-probability figures (need the uncertainty extra too: pip install '.[plot,uncertainty]')
# (the Sobol' indices are the closed form's at every fidelity; the curve is the page's, at linear)
hydrocreep uncertainty configs/prototype-tolerances.yaml --samples 100000 --seed 1 --sensitivity --fidelity linear \
    --plot docs/sensitivity.png > /dev/null
hydrocreep uncertainty configs/prototype-tolerances.yaml --param load_flow --range "15..60 L/min" --points 10 \
    --samples 20000 --fidelity linear --plot docs/creep-probability.png > /dev/null
# the comparison with the synthetic rig run, after the fit of the README's rig section
fitted="$(mktemp -d)/fitted.yaml"
hydrocreep fit configs/prototype.yaml docs/rig/prototype-low-flow-synthetic.csv --params T_s,J \
    --point low-flow --breakaway-time "0.05 s" --write "$fitted" > /dev/null
hydrocreep simulate "$fitted" --compare docs/rig/prototype-low-flow-synthetic.csv --breakaway-time "0.05 s" \
    --plot docs/rig/compare.png > /dev/null
rm -r "$(dirname "$fitted")"
