"""Small shared helpers: the configuration tree's file form and the checks of its fields, atomic
file writes and the versions recorded in result files, intervals for the benchmarks' means."""
