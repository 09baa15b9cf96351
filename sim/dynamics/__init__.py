"""Vehicle dynamics shared by both vehicles: the private cffi fast path into Chipmunk."""
