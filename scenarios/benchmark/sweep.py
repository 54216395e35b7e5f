"""Run a list of specs through a back end into a result store, with a progress bar."""

from __future__ import annotations

import logging
import sys
from collections.abc import Sequence

from tqdm import tqdm
from tqdm.contrib.logging import logging_redirect_tqdm

from motionlab.scenarios.benchmark.executors import Backend
from motionlab.scenarios.benchmark.runs import RunSpec
from motionlab.scenarios.benchmark.store import ResultStore
from motionlab.scenarios.benchmark.record import RunRecord
from motionlab.scenarios.benchmark.warm_processes import overrun_message

logger = logging.getLogger(__name__)


def run_sweep(
    specs: Sequence[RunSpec], store: ResultStore, backend: Backend, show_progress: bool = True, label: str | None = None
) -> list[RunRecord]:
    """Run the specs not yet in ``store`` and return the records of all ``specs``.

    Each record is stored as soon as its run finishes, so an interrupted sweep
    (``KeyboardInterrupt``) keeps every finished run; rerunning resumes. A run
    that overran its deadline is stored as a failure (``RunRecord.overran``),
    with one warning logged (through the bar, when it is shown), and the sweep goes on.
    The progress bar (on stderr, with ``show_progress``) shows ``label``,
    done/total, running runs and the ETA.
    """
    todo = [spec for spec in specs if spec.key not in store.records]
    if len(todo) < len(specs):
        logger.info("resuming: %d of %d runs already finished", len(specs) - len(todo), len(specs))
    # On a terminal the bar redraws in place; into a file or pipe it would add a line per update.
    redraw_s = 0.1 if sys.stderr.isatty() else 10.0
    with tqdm(
        total=len(specs),
        initial=len(specs) - len(todo),
        disable=not show_progress,
        desc=label,
        unit="run",
        dynamic_ncols=True,
        mininterval=redraw_s,
    ) as bar, logging_redirect_tqdm():
        remaining = len(todo)
        bar.set_postfix(running=min(backend.jobs, remaining))
        records = backend.run(todo)
        by_key = {spec.key: spec for spec in todo}
        try:
            for record in records:
                store.append(record)
                if record.overran:
                    logger.warning("%s", overrun_message(by_key[record.key], record))
                remaining -= 1
                bar.update(1)
                bar.set_postfix(running=min(backend.jobs, remaining), refresh=False)
        finally:
            records.close()  # cancels what has not run yet
    return [store.records[spec.key] for spec in specs]
