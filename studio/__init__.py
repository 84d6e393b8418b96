"""``secplan studio``: a local web workbench for the ontology, scenes and the planner.

A plugin (extra ``studio``; its command registers through the ``secplan.cli`` entry-point
group): the studio imports the core, the core never imports the studio. Start it with
``secplan studio PATH`` (:mod:`secplan.studio.cli`); the server is
:func:`secplan.studio.server.serve`, the application :func:`secplan.studio.app.build_app`,
the security rules :mod:`secplan.studio.security`. docs/studio.md describes the panes.

This module stays cheap to import (``secplan --help`` lists the plugin's command without
loading Starlette).
"""
