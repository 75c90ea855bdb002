"""The guard language: a typed AST, its parser and its evaluator.

Imports only :mod:`fsm_engine.errors`; never the model, the loader or the interpreter.
"""
