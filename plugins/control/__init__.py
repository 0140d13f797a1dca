"""Controllers that drive an exciter from MuJoCo sensors."""
