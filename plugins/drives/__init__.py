"""Motors and prescribed motions: induction motors, servo-held rotors, the kinematic trough drive."""
