# pre-commit hook for design repositories: judge the spec files a commit changes.
# In .pre-commit-config.yaml of the design repository:
#   - repo: <this repository>
#     rev: <commit>                     # pin a full commit SHA: this repository has no release tag yet
#     hooks:
#       - id: hydrocreep-judge
#         files: ^designs/.*\.ya?ml$     # where your specs live (default below)
- id: hydrocreep-judge
  name: hydrocreep judge (transformer creep check)
  description: Fails when an operating point of a changed design spec creeps or a spec is invalid.
  # pre-commit runs from the repository's top: a spec may extend any base file in it, and a
  # staged base also judges every spec of the repository that extends it (--dependents)
  entry: hydrocreep judge --quiet --extends-root . --dependents
  language: python
  types: [yaml]
  files: (^|/)(designs|specs|configs)/.*\.ya?ml$
  require_serial: false
