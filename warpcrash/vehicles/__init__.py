"""Parametric vehicle models (the JRC generic N2A/N3D truck)."""
