"""Drake LeafSystems of the FERL diagram, one per module."""
