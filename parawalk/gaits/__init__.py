"""gaits."""
