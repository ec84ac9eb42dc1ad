"""``python -m hydrocreep``: the command line."""

from hydrocreep.cli.app import main

if __name__ == "__main__":
    main()
