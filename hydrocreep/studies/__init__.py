"""Studies over the engines: sweeps, the nameplate rating, tolerances, advice, rig fits and simulations."""
