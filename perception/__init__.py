"""Perception plugins: the Edge-Preserving Filter and Embedded Visual Odometry (needs the perception extra)."""
