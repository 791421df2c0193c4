- id: stp-lint
  name: stp lint
  description: check STP playbooks with z3 (overlaps, coverage gaps, dead tactics)
  entry: stp lint
  language: python
  files: \.(stp|tu|cmd|plb|ply)$
