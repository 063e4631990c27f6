"""Paper-ready figures for the adse tools: one style, the width of a column or a page, the
output format from the file's extension.

  --width 3.5   one IEEE column (the default 7 is a full page width), inches
  --out F.pdf   PDF (vector; pdflatex), .svg SVG, .png PNG (300 dpi)

Fonts are 8 pt at any width (legible when the figure is printed at its own size). Saving is
atomic (a temporary file in the same folder, renamed) and deterministic: no timestamps or
version strings in the file, so identical inputs give identical bytes.
"""

import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

FORMATS = {".png": "png", ".pdf": "pdf", ".svg": "svg"}
WIDTHS = (3.5, 7.0)
DPI = 300

STYLE = {
    "font.size": 8, "axes.titlesize": 8, "axes.labelsize": 8, "legend.fontsize": 7,
    "xtick.labelsize": 7, "ytick.labelsize": 7, "lines.linewidth": 1.0, "axes.linewidth": 0.6,
    "grid.linewidth": 0.4, "legend.handlelength": 1.8, "legend.borderaxespad": 0.3,
    "svg.hashsalt": "adse", "pdf.fonttype": 42,
}
matplotlib.rcParams.update(STYLE)


def add_args(ap, default_out):
    ap.add_argument("--out", default=default_out, metavar="FILE",
                    help="output file; the format from its extension: .png, .pdf or .svg (default %s)" % default_out)
    ap.add_argument("--width", type=float, default=7.0, metavar="IN",
                    help="figure width in inches: 3.5 (one column) or 7 (a page, the default); any value in [2, 12]")


def check_args(args):
    """None if --out and --width are usable, else the error message."""
    ext = os.path.splitext(args.out)[1].lower()
    if ext not in FORMATS:
        return "--out %s: unknown extension '%s' (expected .png, .pdf or .svg)" % (args.out, ext)
    if not (2.0 <= args.width <= 12.0):
        return "--width %g: expected inches in [2, 12] (3.5: one column, 7: a page)" % args.width
    return None


def save(fig, path):
    """Write fig to path in the format of its extension, atomically and without metadata that varies."""
    fmt = FORMATS[os.path.splitext(path)[1].lower()]
    meta = {"png": {"Software": None}, "pdf": {"Creator": None, "Producer": None, "CreationDate": None},
            "svg": {"Creator": None, "Date": None}}[fmt]
    out = os.path.abspath(path)
    tmp = os.path.join(os.path.dirname(out), ".%s.tmp%d" % (os.path.basename(out), os.getpid()))
    try:
        fig.savefig(tmp, format=fmt, dpi=DPI, metadata=meta)
        os.replace(tmp, out)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
        plt.close(fig)
