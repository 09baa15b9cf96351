"""Running tasks.

Executors (in-process, processes, Ray), the resumable task store, run metadata, result packing.
"""
