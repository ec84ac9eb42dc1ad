extends: extends-cycle-b.yaml
name: cycle a
