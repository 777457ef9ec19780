"""Benchmarks of medialedit, side by side with scikit-image in one run (ratios, not absolute times)."""
