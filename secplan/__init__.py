"""secplan: planning for robot manipulation with Semantic Event Chains.

The front door. Typical use::

    import secplan
    onto = secplan.load_ontology()
    scene = secplan.load_scene("examples/board_onto_plate.yaml")
    result = secplan.plan(scene, "put_on_top(cutting_board, plate)", ontology=onto)
    print([step.label() for step in result.plan])
"""

from __future__ import annotations

__version__ = "0.1.0"
__all__ = ["__version__"]
