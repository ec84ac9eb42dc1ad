"""The ``hydrocreep`` command line: a thin layer over the library and the reporters."""
