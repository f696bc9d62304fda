"""Saving matplotlib figures: one resolution for every plot, written atomically."""

from __future__ import annotations

import io
from pathlib import Path

from drake_ferl.config_io import atomic_write_bytes

FIGURE_DPI = 110  # every PNG the package writes


def save_png(fig, path: str | Path, dpi: int = FIGURE_DPI) -> None:
    """Render ``fig`` to ``path`` as PNG (never half-written), then close it."""
    import matplotlib.pyplot as plt

    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=dpi)
    plt.close(fig)
    atomic_write_bytes(path, buffer.getvalue())
