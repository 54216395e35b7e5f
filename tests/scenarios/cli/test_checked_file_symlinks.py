"""checked_file on a dangling symlink agrees with what writing it does: accepted when writing creates its
target, refused by name when writing would fail; nothing is left behind either way.

The oracle is the operating system: after the check, the file is really written through the symlink.
"""

from __future__ import annotations

import os
import re
from pathlib import Path

import pytest

from motionlab.geometry.errors import InputError
from motionlab.scenarios.cli.conventions import checked_file


def test_a_dangling_symlink_whose_target_can_be_created_is_accepted(tmp_path: Path) -> None:
    link = tmp_path / "page.html"
    link.symlink_to("target.html")  # relative, as ln -s makes it
    assert checked_file(link, "--view") == link
    assert sorted(p.name for p in tmp_path.iterdir()) == ["page.html"] and link.is_symlink()  # nothing left behind
    link.write_text("x", encoding="utf-8")  # the oracle: writing it creates the target
    assert (tmp_path / "target.html").read_text(encoding="utf-8") == "x"


def test_a_dangling_symlink_into_a_missing_directory_is_refused_by_name(tmp_path: Path) -> None:
    link = tmp_path / "page.html"
    link.symlink_to(tmp_path / "gone" / "target.html")
    message = f"--view: {link} is a dangling symlink to {tmp_path / 'gone' / 'target.html'}, whose directory does not exist"
    with pytest.raises(InputError, match=f"^{re.escape(message)}$"):
        checked_file(link, "--view")
    with pytest.raises(FileNotFoundError):  # the oracle: writing it would fail
        link.write_text("x", encoding="utf-8")


@pytest.mark.skipif(os.geteuid() == 0, reason="root may write a read-only directory")
def test_a_dangling_symlink_into_a_read_only_directory_names_the_target(tmp_path: Path) -> None:
    locked = tmp_path / "locked"
    locked.mkdir()
    link = tmp_path / "page.html"
    link.symlink_to(locked / "target.html")
    locked.chmod(0o500)
    try:
        message = f"--view: cannot create {locked / 'target.html'} (the target of the dangling symlink {link}): Permission denied"
        with pytest.raises(InputError, match=f"^{re.escape(message)}$"):
            checked_file(link, "--view")
        with pytest.raises(PermissionError):  # the oracle: writing it would fail
            link.write_text("x", encoding="utf-8")
    finally:
        locked.chmod(0o700)
