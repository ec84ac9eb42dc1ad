extends: extends-cycle-a.yaml
name: cycle b
