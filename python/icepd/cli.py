"""Argument types shared by the scripts (argparse everywhere)."""
import argparse


def labelled_run(text):
    """LABEL=RUN_DIR as (label, folder); the last '=' splits, so a label may hold '='."""
    label, sep, d = text.rpartition("=")
    if not sep or not d:
        raise argparse.ArgumentTypeError("'%s' is not LABEL=RUN_DIR" % text)
    return label, d


def floats(text):
    """A comma-separated list of numbers."""
    try:
        return [float(v) for v in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError("'%s' is not a comma-separated list of numbers" % text)


def parser(doc):
    """An ArgumentParser whose description is the script's first doc line and whose epilog is the rest."""
    return argparse.ArgumentParser(description=doc.strip().split("\n")[0], epilog=doc,
                                   formatter_class=argparse.RawDescriptionHelpFormatter)
