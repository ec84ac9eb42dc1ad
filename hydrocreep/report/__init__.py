"""Renderers of judge results: rich text tables and JSON."""
