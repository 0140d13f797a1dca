"""The human body: the operator's hand and arm holding a tool."""
