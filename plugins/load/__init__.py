"""The bulk load: particles, their contact law, the open trough they lie in."""
