"""Names vulture (``make test``) would call unused, and why each is used after all.

vulture reads this file with the sources (``[tool.vulture]`` in pyproject.toml); it is
never imported. Every entry names a use vulture cannot see: a framework calling back, an
attribute of a foreign object, a record field read by name, or a documented function that
only users and tests call. A function nothing calls is deleted, not listed here.
"""

_ = None  # stands for any object below; nothing here runs

# unified-planning engine API (pddl/up_engine.py SecplanEngine): UP calls these class
# methods and mixin hooks, with these parameter names, on every registered engine
_.satisfies
_.optimality_guarantee
_.ensures
_.get_credits
_._solve
_._get_solutions
_._update_initial_value
_._resolve
_._add_goal
_._remove_goal
_._add_action
_._remove_action
_.output_stream
# unified-planning engines' attribute: None keeps UP's credits banner off standard output
_.credits_stream

# ruckig's InputParameter fields, set for the library to read (robot/trajectory.py)
_.current_position
_.current_velocity
_.current_acceleration
_.target_position
_.target_velocity
_.target_acceleration
_.max_velocity
_.max_acceleration
_.max_jerk

# Dask WorkerPlugin.setup(worker), called by each worker (secplan/_dask_plugins.py)
_.setup
_.worker

# warnings.showwarning(message, category, filename, lineno, file, line): the CLI replaces
# it with its own one-line printer, which must take the same parameters (secplan/cli/main.py)
_.showwarning
_.file
_.lineno

# fields of result records, read by users and written out by asdict()/as_dict() by name
_.symk_raw  # pddl/crosscheck.py TopKResult: SymK's plans before the filter
_.impulse_height  # perception/epf/noise.py NoiseEstimate
_.used_points  # perception/evo/pipeline.py RunResult: inliers per frame

# the third weighting code of the EPF kernels (classify_scatter's docstring names all three;
# the kernel's last branch is the centre reading)
_.WEIGHT_CENTRE

# documented functions that only users and tests call
_.count_states  # sec/blocksworld.py: docs/generators.md, the number of Blocksworld states
_.expected_length  # sec/generate.py: docs/generators.md, "Why the lengths are exact"
_.denoise_reference  # perception/epf/reference.py: docs/epf.md, the tests' yardstick
_.scale_factor  # perception/evo/camera.py: docs/evo.md, the mirror's scale factor s
# the camera models' projections: the ground truth the EVO tracking and rendering tests
# measure against (perception/evo/camera.py)
_.world_to_image
_.image_to_world
_.pixel_to_ray

# dead, in a file another branch changes now (sec/scene.py, Scene.with_state): delete it
# once that branch is merged
_.with_state

# the kinds registry (sec/kinds.py): functions registered with @kinds.implement are called
# through the registry's tables, which vulture cannot follow
_._bind_rests_on
_._bind_ground
_._bind_contents
_._bind_new
_._bind_touching
_._effect_grounded
_._effect_structure
# Kind.meaning: each kind's documented meaning (docs/differential.md lists them; test_registry reads it)
_.meaning
# GroundedProblem._ctx: the grounding context, read by tests/pddl/test_grounded.py to build state facts
_._ctx
# uvicorn.Server's flag, set for uvicorn to read: the studio's server stops (studio/server.py)
_.should_exit
