"""Perception: scorers that say how well text matches each object, and the scene concepts built on them."""
