"""Scene loading and the step loop: MJCF + vibro.* parameters -> model, force models, record."""
