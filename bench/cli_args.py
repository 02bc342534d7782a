"""Command-line argument types shared by the bench scripts (argparse `type=` callables)."""
import argparse


def seed_list(text):
    """--seeds A-B (inclusive) or a comma list of whole numbers."""
    try:
        if "-" in text:
            a, b = (int(x) for x in text.split("-"))
            return list(range(a, b + 1))
        return [int(x) for x in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(f"--seeds: got '{text}', expected A-B or a comma list of whole numbers")
