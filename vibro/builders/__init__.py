"""Builders: scenes generated from a few design numbers (MjSpec), and variants of shipped ones."""
