"""Calibration of a scene against measured vibration (``vibro calibrate``): the measured data
(measured), the parameters to fit (parameters), the simulated experiment (experiment), the
least-squares fit and its statistics (fit), and the fitted scene and plot (output)."""
