"""The C-obstacle pictures of README and docs/answers.md come from ``docs_pictures`` and show what they claim."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from PIL import Image

from motionlab.scenarios import docs_pictures

NAMES = ("cobstacle_disk", "cobstacle_polygon", "cobstacle_rotating_disk", "cobstacle_pr", "cobstacle_sampled")


def test_docs_pictures_writes_every_cobstacle_picture(tmp_path: Path, capsys) -> None:
    assert docs_pictures.main([str(tmp_path), "--only", "cobstacle"]) == 0
    assert capsys.readouterr().out.split() == [str(tmp_path / f"{name}.png") for name in NAMES]
    for name in NAMES:
        pixels = np.asarray(Image.open(tmp_path / f"{name}.png").convert("RGB")).reshape(-1, 3).astype(int)
        r, g, b = pixels.T
        orange = ((r - b >= 60) & (r > g + 20)).sum()  # orange shades (tab:orange, translucent, or the Oranges map): the C-obstacle
        assert orange > 500 and len(np.unique(pixels, axis=0)) > 50, name
