"""Design specs in YAML with units: reading, validation and the messages for mistakes."""
