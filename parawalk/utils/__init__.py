"""Small shared helpers: atomic file writes and the versions recorded in result files."""
