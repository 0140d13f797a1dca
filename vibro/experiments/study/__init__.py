"""Parameter studies (``vibro study``): the study file (spec), one point on a worker (task), the
results table that a resumed study completes (store), the distributed engine (engine) and the
plots (plots)."""
