"""Simulation: seeded scene generation (and, as it grows, users, baselines and the benchmark)."""
