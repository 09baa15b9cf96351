"""Vehicle dynamics without pymunk: the tyre law, its settings and the bicycle's axle impulses."""
