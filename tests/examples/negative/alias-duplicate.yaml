# a duplicate key made through an alias: reported at the alias's line
name: alias duplicate
transformer:
  &key pistons: 9
  piston_diameter: 20 mm
  *key : 11
