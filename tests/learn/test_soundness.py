"""Soundness (docs/learning.md): a learned precondition is never weaker than the generating
ontology's on the states play observed.

For play from any seed: on the first keyframe of every observed instance (successful or
not) and for every assignment of an action's argument roles to the objects there, when the
learned action's precondition (binding, layer 1, structures, ``same_support``) holds, the
shipped action's holds too.
"""

from __future__ import annotations

import itertools

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from secplan.robot.play import play
from secplan.sec.engine import try_action
from secplan.sec.learn.traces import state_of
from secplan.sec.learn.model import learn
from secplan.sec.learn.traces import instances
from secplan.sec.ontology import load_ontology

SHIPPED = load_ontology()


@settings(max_examples=4, deadline=None, suppress_health_check=list(HealthCheck))
@given(seeds=st.lists(st.integers(3 * 10**9, 4 * 10**9), min_size=2, max_size=3, unique=True))
def test_learned_preconditions_are_never_weaker_than_the_generating_ones(seeds):
    import json

    episodes = [json.loads(s) for s in play(seeds, SHIPPED, steps=4, tries=4)]
    insts = list(instances(episodes))
    learned = learn(insts, SHIPPED).ontology()
    checked = 0
    for inst in insts:
        world, state, an = state_of(inst.frames[0])
        present = [i for i in range(world.n) if not state.absent >> i & 1]
        for la in learned:
            truth = SHIPPED.get(la.id)
            for combo in itertools.permutations(present, len(la.args)):
                args = dict(zip(la.args, combo))
                if try_action(la, world, state, an, args, simulate=False, explain=False).ok:
                    checked += 1
                    ok = try_action(truth, world, state, an, args, simulate=False)
                    assert ok.ok, (la.id, {r: world.names[i] for r, i in args.items()},
                                   str(ok.denial))
    assert checked > 0
