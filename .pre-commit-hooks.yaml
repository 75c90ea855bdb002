# pre-commit hooks for repositories that keep fsm-engine machines (docs/hooks.md).
# `fsm-engine init` writes a .pre-commit-config.yaml that runs these same entries as local hooks.
- id: fsm-validate
  name: fsm-engine validate
  description: Check machine files against the format; every problem as file:line:col.
  entry: fsm-engine validate
  language: python
  files: (^|/)machines/[^/]+\.ya?ml$|\.fsm\.ya?ml$
  types: [yaml]
- id: fsm-check
  name: fsm-engine check
  description: Prove reachability, determinism and liveness of machine files.
  entry: fsm-engine check
  language: python
  files: (^|/)machines/[^/]+\.ya?ml$|\.fsm\.ya?ml$
  types: [yaml]
