"""matplotlib set-up for the plotting scripts: Agg backend, a common style, colours."""
from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

plt.rcParams.update({
    "figure.dpi": 110,
    "savefig.dpi": 130,
    "font.size": 10,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "axes.titlesize": 10,
    "legend.fontsize": 8,
    "legend.framealpha": 0.85,
    "lines.linewidth": 1.4,
})


def colors(n, cmap="viridis", lo=0.05, hi=0.85):
    """n distinct colours from a colormap (a single one in the default line colour)."""
    if n == 1:
        return ["C0"]
    cm = plt.get_cmap(cmap)
    return [cm(lo + (hi - lo) * i / max(n - 1, 1)) for i in range(n)]


def tab_colors(n):
    return [f"C{i % 10}" for i in range(n)]


def savefig(fig, path):
    from pathlib import Path
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, bbox_inches="tight")
    plt.close(fig)
    print(f"wrote {path}")
    return path
