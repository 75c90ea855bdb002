"""The version of fsm-engine, in a module of its own so that any layer may read it.

The package root re-exports it as ``fsm_engine.__version__``; :mod:`fsm_engine.trace` writes it
into trace headers without importing the root (which sits above the trace). Imports nothing.
"""

__version__ = "0.1.0"
"""The version of fsm-engine (of the ``robot-fsm-engine`` distribution)."""
