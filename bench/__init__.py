"""The bench: the cases that measure vibro against its references (the seeds' tables, closed
forms, another code) and its speed, and the figures of docs/ drawn from their results.

``python -m bench --list`` names every case, its kind, the results it writes to bench/results and
the figures that read them; ``python -m bench run NAME [ARGS]`` runs one (bench/suite.py).
"""
