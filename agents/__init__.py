"""Valve controllers (classical and learned) and the benchmark. Filled by later issues."""
