"""The gate: judging spec files, the rules a point can break, waivers, baselines and the project's config."""
