"""Experiments: what runs simulations to measure a machine (modes, sweeps, synchronizing torque,
control step tests, calibration, studies). Above the analysis of a record, below validation and ui."""
