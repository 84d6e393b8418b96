"""3D geometric reasoning on point clouds and scene relations for Enriched SECs (plugin; needs the geometry extra)."""
