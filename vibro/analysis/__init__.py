"""Analysis of a record: periodic figures, summary, transport, trajectories, modes, sweeps."""
