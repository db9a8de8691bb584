"""Small shared helpers (atomic file writes, provenance of result files)."""
