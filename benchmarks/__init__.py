"""Benchmarks: ``jupp bench NAME [--json]``; each module has ``main(argv) -> int``."""
