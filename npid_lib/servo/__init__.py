"""servo layer."""
