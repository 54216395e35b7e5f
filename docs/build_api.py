"""Build the API reference with pdoc from the docstrings: ``python docs/build_api.py [OUT]`` (default ``docs/api``).

``make docs`` runs this. The reference is generated, never committed (``docs/api/``
is in ``.gitignore``). Every module of the four packages gets a page, found by
walking the installed ``motionlab.*`` packages: their ``__init__`` files set
``__all__`` to the names they re-export, which would otherwise hide the
submodules from pdoc. Private modules (``_name``, e.g. the CLI's ``__main__``)
are left out, as pdoc does by default. Any warning pdoc raises (a module that
fails to import, an unresolvable reference) fails the build, so the reference
never silently misses a page.
"""

from __future__ import annotations

import importlib
import pkgutil
import sys
import warnings
from pathlib import Path

PACKAGES = ("motionlab", "motionlab.geometry", "motionlab.robots", "motionlab.planning", "motionlab.scenarios")
"""The import roots; the repository keeps the last four as top-level folders (see pyproject's package-dir)."""


def module_names() -> list[str]:
    """Every public module under ``PACKAGES``, parents before children."""
    names: list[str] = []
    for root in PACKAGES:
        names.append(root)
        package = importlib.import_module(root)
        for info in pkgutil.walk_packages(package.__path__, prefix=f"{root}."):
            if not any(part.startswith("_") for part in info.name.split(".")) and info.name not in names:
                names.append(info.name)
    return names


def build(out: Path) -> list[str]:
    """Write the reference into ``out``; returns the modules documented. Raises ``RuntimeError`` on any pdoc warning."""
    import pdoc
    import pdoc.extract
    import pdoc.render

    pdoc.render.configure(docformat="numpy", footer_text="motionlab API reference")
    names = module_names()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        # pdoc walks a spec's submodules itself where no __all__ hides them: name each module once
        specs: list[str] = []
        reached: set[str] = set()
        for name in names:
            if name not in reached:
                specs.append(name)
                reached.update(pdoc.extract.walk_specs([name]))
        pdoc.pdoc(*specs, output_directory=out)
    ours = [w for w in caught if "pdoc" in Path(w.filename).parts]
    if ours:
        raise RuntimeError("pdoc warned:\n" + "\n".join(str(w.message) for w in ours))
    if reached != set(names):
        raise RuntimeError(f"pdoc would document {sorted(reached ^ set(names))} differently from the walk")
    return names


if __name__ == "__main__":
    target = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).resolve().parent / "api"
    documented = build(target)
    print(f"{len(documented)} modules documented in {target}/index.html")
