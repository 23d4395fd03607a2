"""`python -m rtglint`."""

from rtglint.cli import run

if __name__ == "__main__":
    run()
