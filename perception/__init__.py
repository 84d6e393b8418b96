"""Perception plugins: the Edge-Preserving Filter and Embedded Visual Odometry (needs the perception extra).

What every entry point of the group ``secplan.perception`` provides is the protocol of
:mod:`secplan.perception.plugin`.
"""
