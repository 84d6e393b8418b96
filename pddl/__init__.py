"""Translation of the ontology and scenes to PDDL and to a unified-planning model, and cross-checking (needs the pddl extra)."""


def to_up(scene, goal, ontology=None, knowledge=None, actions=None):
    """The UP model of ``scene`` and ``goal`` (:func:`secplan.pddl.up_model.to_up`): a
    :class:`~secplan.pddl.up_model.UPTask` where the locality check passes, else a
    :class:`~secplan.pddl.up_model.Fallback` with the derived-predicate PDDL and a reason; ``actions`` restricts the model to those intermediate action ids."""
    from secplan.pddl.up_model import to_up as _to_up

    return _to_up(scene, goal, ontology, knowledge, actions)
