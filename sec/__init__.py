"""Semantic Event Chains: scene model (SEMs as networkx graphs), ontology, affordance and the native planner."""
