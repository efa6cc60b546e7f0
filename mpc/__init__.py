"""mpc: the manipulation primitives compiler (Felip, Laaksonen, Morales and Kyrki, RAS 2013)."""

__version__ = "0.1.0"
