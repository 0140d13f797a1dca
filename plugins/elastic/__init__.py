"""The elastic system: bushings, springs, torsion-bar frames, elastic trough bottoms."""
