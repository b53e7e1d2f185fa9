"""Walking pattern generation: pure math, no simulator (method.md §2-4)."""
