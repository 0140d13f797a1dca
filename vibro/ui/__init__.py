"""User interfaces: the command line, scene descriptions, rerun recordings."""
