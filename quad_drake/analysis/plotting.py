"""What every figure module shares: matplotlib without a display, the legs'
titles, and one way to save a figure."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from quad_drake.files import atomic_path  # noqa: E402

LEG_TITLES = {"FL": "leg 1 (front left)", "FR": "leg 2 (front right)",
              "RL": "leg 3 (rear left)", "RR": "leg 4 (rear right)"}


def save_figure(fig, path, dpi=110):
    """``fig`` as a PNG at ``path``, written atomically, then closed."""
    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=dpi, format="png")
    plt.close(fig)
    return path
