"""drake-director: a Python operator interface with shared autonomy for Drake robots."""

__version__ = "0.1.0"
