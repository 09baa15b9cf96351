"""Vehicle dynamics: the tyre law and the bicycle's impulses (pure), and the cffi fast path into Chipmunk."""
