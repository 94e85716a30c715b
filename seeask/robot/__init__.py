"""Interfaces a robot stack implements to carry out what the dialogue decided."""
