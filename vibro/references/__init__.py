"""Independent references that validation holds vibro against: closed forms and published methods.

Nothing here imports the step loop (``vibro.core.simulation``) or the analysis of its records, so a
validation row compares two computations that do not share the code under test
(``tests/test_layout.py`` checks it).
"""
