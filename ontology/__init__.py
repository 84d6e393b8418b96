"""Built-in action ontology data (YAML) and its JSON Schema; loaded by secplan.sec.ontology."""
