"""Exciters: electromagnets and their magnetic core, prescribed and impact forces, errors of the force line."""
