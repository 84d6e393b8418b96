"""Robot execution plugins: DMPs, ruckig time parameterisation and a simulated cell (needs the robot extra)."""
