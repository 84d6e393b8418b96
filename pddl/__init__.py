"""Translation of the ontology and scenes to PDDL via unified-planning, and cross-checking (needs the pddl extra)."""
