"""python3 -m talus.plot DIR [--format png|svg]: the figures of a result folder into DIR/figures/."""
import argparse
import sys

from . import draw


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python3 -m talus.plot", description=__doc__.split(":", 1)[1].strip())
    ap.add_argument("folder", help="a folder of talus run, sweep, fea or calibrate")
    ap.add_argument("--format", default="png", choices=("png", "svg"))
    args = ap.parse_args(argv)
    try:
        written = draw(args.folder, args.format)
    except (ValueError, FileNotFoundError) as e:
        print("talus plot: error: {}".format(e), file=sys.stderr)
        return 2
    n = len(written)
    print("talus plot: {} figure{} in {}/figures".format(n, "" if n == 1 else "s", args.folder.rstrip("/")), file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
